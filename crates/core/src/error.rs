//! The crate's one error type, [`Error`]: every module's error as a variant of its own, so a
//! caller that runs several steps (load a robot, parse its library, solve its posture) holds one
//! type and still matches on the cause. Each module keeps its own small error for the functions
//! that can fail only one way.
//!
//! Each variant is transparent: it shows its cause's message and gives its cause's source.
//! [`transparent_error!`](crate::transparent_error) declares such an enum, here and in the
//! crates above this one.

use crate::ik::IkError;
use crate::kinematics::FkError;
use crate::library::LibraryError;
use crate::model::ModelError;
use crate::posture::LegsError;
use crate::support::SupportError;
use crate::zmp::ZmpError;

/// A result whose error is the crate's [`Error`] unless another is named.
pub type Result<T, E = Error> = core::result::Result<T, E>;

/// Declares an error enum whose every variant holds one cause and is transparent over it: its
/// `Display` is the cause's, its `source` the cause's source, and `From` each cause. Variants may
/// be documented and carry one `#[cfg(...)]`. A `no_std` crate's errors implement
/// `core::error::Error` by hand; this writes that code once for each of them.
#[macro_export]
macro_rules! transparent_error {
    (
        $(#[$meta:meta])*
        $vis:vis enum $name:ident {
            $(
                $(#[doc = $doc:literal])*
                $(#[cfg($cfg:meta)])?
                $variant:ident($ty:ty),
            )*
        }
    ) => {
        $(#[$meta])*
        $vis enum $name {
            $(
                $(#[doc = $doc])*
                $(#[cfg($cfg)])?
                $variant($ty),
            )*
        }

        impl $name {
            /// The cause this variant carries.
            fn cause(&self) -> &(dyn ::core::error::Error + 'static) {
                match self {
                    $($(#[cfg($cfg)])? $name::$variant(e) => e,)*
                }
            }
        }

        impl ::core::fmt::Display for $name {
            fn fmt(&self, f: &mut ::core::fmt::Formatter<'_>) -> ::core::fmt::Result {
                ::core::fmt::Display::fmt(self.cause(), f)
            }
        }

        impl ::core::error::Error for $name {
            fn source(&self) -> Option<&(dyn ::core::error::Error + 'static)> {
                self.cause().source()
            }
        }

        $(
            $(#[cfg($cfg)])?
            impl From<$ty> for $name {
                fn from(e: $ty) -> Self {
                    $name::$variant(e)
                }
            }
        )*
    };
}

crate::transparent_error! {
    /// Why an operation of gaitmix-core failed.
    #[derive(Debug)]
    #[non_exhaustive]
    pub enum Error {
        /// An invalid robot model or `robot.toml` parameter.
        Model(ModelError),
        /// Forward kinematics failed.
        Fk(FkError),
        /// A leg's inverse kinematics has no solution.
        Ik(IkError),
        /// One of both legs has no solution.
        Legs(LegsError),
        /// The whole-body or cart-table ZMP does not exist.
        Zmp(ZmpError),
        /// A support polygon cannot be formed.
        Support(SupportError),
        /// A pattern library is unreadable or not for this robot.
        Library(LibraryError),
        /// A robot (URDF + `robot.toml`) does not load.
        #[cfg(feature = "std")]
        Load(crate::load::LoadError),
        /// A mesh file cannot be found or read.
        #[cfg(feature = "std")]
        Mesh(crate::mesh::MeshError),
        /// A URDF cannot be exported with plain mesh paths.
        #[cfg(feature = "std")]
        Export(crate::urdf_export::ExportError),
    }
}
