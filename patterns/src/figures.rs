//! The quality figures of a library measured from its own bytes: every stored pattern played
//! sample by sample (as the reader gives it, so a compact library's spline too) and evaluated on
//! the whole body ([`crate::wholebody::evaluate`]: legs by IK, the ZMP of Eqs. (1)-(2)).
//!
//! `gaitmix patterns compact` writes these into the compact library's manifest, so that its
//! figures are its own and not the full library's. They differ slightly from the builder's
//! (which also evaluates each boundary sample with its continuation outside the pattern):
//! here the first and the last sample of a pattern carry no ZMP of their own.

use gaitmix_core::library::{CHANNELS, LibraryError, PatternLibrary, channel};
use gaitmix_core::model::{ModelError, RobotModel, Side};

use crate::wholebody::{EvalError, Motion, evaluate};

/// One pattern's figures.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PatternFigures {
    /// Mean whole-body ZMP error over the interior samples, m.
    pub avg_error: f64,
    /// Largest whole-body ZMP error, m.
    pub max_error: f64,
    /// Smallest margin of the whole-body ZMP to the support polygon's edge, m.
    pub min_zmp_margin: f64,
    /// Smallest margin of any leg joint to its limit, rad.
    pub min_joint_margin: f64,
}

/// Why a library's figures cannot be measured.
#[derive(Debug, thiserror::Error)]
pub enum FiguresError {
    /// The bytes are not a library for this robot.
    #[error("the library: {0}")]
    Library(LibraryError),
    /// The robot's mirror image (for right-foot patterns of its own) is not a valid model.
    #[error("the robot's mirror image: {0}")]
    Mirror(ModelError),
    /// A pattern cannot be evaluated.
    #[error("pattern {index}: {error}")]
    Eval {
        /// Its index in the library.
        index: usize,
        /// Why.
        error: EvalError,
    },
}

/// The figures of every pattern of the library `bytes`, built for `model`, in library order.
pub fn measure(model: &RobotModel, bytes: &[u8]) -> Result<Vec<PatternFigures>, FiguresError> {
    let lib = PatternLibrary::parse_for(bytes, model.hash()).map_err(FiguresError::Library)?;
    let mut mirrored: Option<RobotModel> = None;
    let mut out = Vec::with_capacity(lib.len());
    for index in 0..lib.len() {
        let info = lib
            .info(index)
            .ok_or(FiguresError::Library(LibraryError::BadField(
                "pattern entry",
            )))?;
        // Right-foot patterns of their own are left steps of the mirror image.
        let m = match info.foot {
            Side::Left => model,
            Side::Right => {
                if mirrored.is_none() {
                    mirrored = Some(model.mirrored().map_err(FiguresError::Mirror)?);
                }
                mirrored.as_ref().unwrap_or(model)
            }
        };
        let mut motion = Motion {
            dt: lib.sample_period,
            torso: Default::default(),
            swing: Default::default(),
            zmp: Default::default(),
        };
        for k in 0..info.samples {
            let v: [f64; CHANNELS] =
                lib.sample(&info, k)
                    .ok_or(FiguresError::Library(LibraryError::BadField(
                        "pattern entry",
                    )))?;
            for (a, c) in [
                channel::TORSO_X,
                channel::TORSO_Y,
                channel::TORSO_Z,
                channel::TORSO_YAW,
            ]
            .into_iter()
            .enumerate()
            {
                motion.torso[a].push(v[c]);
            }
            for (a, c) in [
                channel::SWING_X,
                channel::SWING_Y,
                channel::SWING_Z,
                channel::SWING_YAW,
            ]
            .into_iter()
            .enumerate()
            {
                motion.swing[a].push(v[c]);
            }
            motion.zmp[0].push(v[channel::ZMP_X]);
            motion.zmp[1].push(v[channel::ZMP_Y]);
        }
        let e = evaluate(m, &motion.references(), lib.sample_period)
            .map_err(|error| FiguresError::Eval { index, error })?;
        out.push(PatternFigures {
            avg_error: e.avg,
            max_error: e.max,
            min_zmp_margin: e.min_zmp_margin,
            min_joint_margin: e.min_joint_margin,
        });
    }
    Ok(out)
}
