//! `gaitmix plot`: the picture of a simulated walk drawn from its MCAP log. The trace read back
//! must be the run's own figures, the picture must hold one footprint per step (numbered, in its
//! foot's colour), a long walk split into panels, text no smaller than 12 px, and a log that is
//! not one (garbage, a message without its schema's fields, a log with no walk) is a typed error.

use std::collections::BTreeMap;
use std::io::Cursor;

use gaitmix::core::model::Side;
use gaitmix::mixer::footprint::Footprint;
use gaitmix::mixer::main_planner::Script;
use gaitmix::plot::{MIN_TEXT_PX, PlotError, STEPS_PER_PANEL, TorsoSample, WalkTrace, panels, svg};
use gaitmix::robots::h6::LIBRARY as H6_LIBRARY;
use gaitmix::sim::closed_loop::{LoopConfig, run};
use gaitmix::sim::log::{LogEnd, LogError, TOPIC_ZMP};

#[test]
fn the_picture_of_a_walk_holds_its_footprints_and_zmp() {
    let robot = gaitmix::robots::h6::robot().expect("H6");
    let dir = std::env::temp_dir().join(format!("gaitmix-plot-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let log = dir.join("walk.mcap");
    let fps = vec![
        Footprint::from_mm_deg(90.0, 0.0, 0.0),
        Footprint::from_mm_deg(120.0, 0.0, 0.0),
        Footprint::from_mm_deg(60.0, 60.0, 0.0),
        Footprint::from_mm_deg(0.0, 0.0, 0.0),
    ];
    let r = run(
        &robot,
        H6_LIBRARY,
        Script::Footprints {
            list: &fps,
            clamp: false,
            step_times: &[],
        },
        &LoopConfig::for_robot(&robot),
        Some(&log),
        &mut |_| {},
    )
    .expect("runs");
    assert!(!r.fell);
    let trace = WalkTrace::from_mcap(&std::fs::read(&log).expect("log")).expect("a walk");
    // One entry per step played, each landed where the run's report says (the log's JSON holds
    // every f64 exactly).
    assert_eq!(trace.steps.len(), r.steps);
    assert_eq!(trace.steps.len(), r.footprints.len());
    for (s, f) in trace.steps.iter().zip(&r.footprints) {
        assert_eq!(s.index, f.index);
        assert_eq!(s.foot, Some(f.foot));
        assert_eq!(s.commanded, [f.commanded.x, f.commanded.y, f.commanded.yaw]);
        assert_eq!(
            s.achieved,
            Some([f.achieved.x, f.achieved.y, f.achieved.yaw])
        );
        assert!(s.land_s.is_some_and(|t| t > s.start_s), "step {}", s.index);
    }
    // Every frame's joint angles, one per joint of the robot.
    assert_eq!(trace.joints.len(), trace.zmp.len());
    assert_eq!(trace.joint_names, robot.joint_names);
    // A frame every `log_every` ticks, each with the ZMP and the torso.
    let cfg = LoopConfig::for_robot(&robot);
    let frames = (r.sim_s / (cfg.log_every as f64 * cfg.sim.dt)).round() as usize;
    assert!(
        trace.zmp.len().abs_diff(frames) <= 1,
        "{} ZMP samples for {frames} frames",
        trace.zmp.len()
    );
    assert_eq!(trace.torso.len(), trace.zmp.len());
    let text = svg(&trace, &robot.model, "test walk").expect("draws");
    assert!(text.starts_with("<svg") && text.trim_end().ends_with("</svg>"));
    // A filled polygon per commanded footprint, nothing else drawn as a polygon, each in the
    // colour of its foot.
    assert_eq!(text.matches("<polygon").count(), r.steps);
    let fill = |c: &str| {
        text.matches(&format!("<polygon opacity=\"0.22\" fill=\"{c}\""))
            .count()
    };
    let feet = |side| r.footprints.iter().filter(|f| f.foot == side).count();
    assert_eq!(fill("#1F77B4"), feet(Side::Left));
    assert_eq!(fill("#E67800"), feet(Side::Right));
    // Each step's number, once, as a text of its own.
    for f in &r.footprints {
        assert_eq!(
            text.matches(&format!(">\n{}\n</text>", f.index)).count(),
            1,
            "step number {}",
            f.index
        );
    }
    // One panel (a short walk), and the side view's figures, one caption each.
    assert_eq!(text.matches("\nsteps 1-").count(), 1);
    assert_eq!(text.matches("\nt = ").count(), 8, "8 stick figures");
    assert_text_readable(&text);
    // The CLI path reads the file and draws the same picture; a finished run's log is complete.
    let (read, drawn) = gaitmix::plot::plot_log(&log, &robot.model, "test walk").expect("plots");
    assert_eq!(read.steps.len(), r.steps);
    assert_eq!(read.end, LogEnd::Complete);
    assert_eq!(drawn, text);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_file_that_is_not_a_walk_log_is_a_typed_error() {
    assert!(matches!(
        WalkTrace::from_mcap(b"this is not an MCAP file at all"),
        Err(PlotError::Log(LogError::NotMcap))
    ));
    assert!(matches!(
        gaitmix::plot::plot_log(
            std::path::Path::new("/nonexistent/walk.mcap"),
            &gaitmix::robots::h6::robot().expect("H6").model,
            "x"
        ),
        Err(PlotError::Log(LogError::Io(_)))
    ));

    // A well-formed MCAP whose /zmp message lacks the schema's fields.
    let mut bytes = Vec::new();
    {
        let mut w = mcap::Writer::new(Cursor::new(&mut bytes)).expect("writer");
        let schema = w
            .add_schema("gaitmix.Zmp", "jsonschema", b"{}")
            .expect("schema");
        let ch = w
            .add_channel(schema, TOPIC_ZMP, "json", &BTreeMap::new())
            .expect("channel");
        let header = mcap::records::MessageHeader {
            channel_id: ch,
            sequence: 0,
            log_time: 0,
            publish_time: 0,
        };
        w.write_to_known_channel(&header, br#"{"reference": 3}"#)
            .expect("message");
        w.finish().expect("finish");
    }
    match WalkTrace::from_mcap(&bytes) {
        Err(PlotError::Log(LogError::Message { topic, index, .. })) => {
            assert_eq!((topic.as_str(), index), (TOPIC_ZMP, 0));
        }
        other => panic!("expected a message error, got {other:?}"),
    }

    // A well-formed MCAP with no walk in it.
    let mut empty = Vec::new();
    {
        let mut w = mcap::Writer::new(Cursor::new(&mut empty)).expect("writer");
        w.finish().expect("finish");
    }
    assert!(matches!(
        WalkTrace::from_mcap(&empty),
        Err(PlotError::Empty(TOPIC_ZMP))
    ));
}

#[test]
fn a_log_with_absurd_coordinates_is_refused_not_plotted_forever() {
    // Finite JSON numbers, far beyond any walk: the axis would span infinity.
    let model = gaitmix::robots::h6::robot().expect("H6").model;
    let torso = |t: f64, x: f64| TorsoSample {
        t,
        position: [x, 0.0, 0.5],
        orientation: [0.0, 0.0, 0.0, 1.0],
    };
    // The torso across the whole f64 range; a measured ZMP at 1e300 m.
    for (zmp, torso) in [
        (
            vec![(0.0, [0.0, 0.0], None), (0.02, [0.0, 0.0], None)],
            vec![torso(0.0, -1.7e308), torso(0.02, 1.7e308)],
        ),
        (
            vec![(0.0, [0.0, 0.0], Some([1e300, 0.0]))],
            vec![torso(0.0, 0.0)],
        ),
    ] {
        let trace = WalkTrace {
            zmp,
            torso,
            steps: Vec::new(),
            joint_names: Vec::new(),
            joints: Vec::new(),
            end: LogEnd::Complete,
        };
        assert!(matches!(
            svg(&trace, &model, "absurd"),
            Err(PlotError::OutOfRange(_))
        ));
    }
}

/// Every `font-size` of an SVG picture is at least [`MIN_TEXT_PX`].
fn assert_text_readable(text: &str) {
    let sizes: Vec<f64> = text
        .split("font-size=\"")
        .skip(1)
        .map(|r| {
            r.split('"')
                .next()
                .and_then(|v| v.parse().ok())
                .expect("a size")
        })
        .collect();
    assert!(!sizes.is_empty());
    let smallest = sizes.iter().copied().fold(f64::INFINITY, f64::min);
    assert!(smallest >= MIN_TEXT_PX, "text of {smallest} px");
}

/// A long walk is cut into the fewest panels of consecutive steps, at most [`STEPS_PER_PANEL`]
/// each, their lengths within one of each other, tiling every step once.
#[test]
fn a_long_walk_is_cut_into_even_panels() {
    assert_eq!(panels(45), vec![0..12, 12..23, 23..34, 34..45]);
    assert_eq!(panels(12).len(), 1);
    assert_eq!(panels(12)[0], 0..12);
    assert_eq!(panels(13), vec![0..7, 7..13]);
    assert_eq!(panels(0).len(), 1);
    assert!(panels(0)[0].is_empty());
    for n in 1..200 {
        let p = panels(n);
        assert_eq!(p.len(), n.div_ceil(STEPS_PER_PANEL), "{n} steps");
        assert_eq!(p[0].start, 0);
        assert_eq!(p.last().map(|r| r.end), Some(n));
        for w in p.windows(2) {
            assert_eq!(w[0].end, w[1].start);
        }
        let (lo, hi) = (
            p.iter().map(|r| r.len()).min().unwrap_or(0),
            p.iter().map(|r| r.len()).max().unwrap_or(0),
        );
        assert!(hi <= STEPS_PER_PANEL && hi - lo <= 1, "{n}: {p:?}");
    }
}

#[test]
fn the_sweep_heat_maps_draw_every_grid_point() {
    // `gaitmix verify --svg` on a 3 x 3 grid: one rectangle per grid point of every multi-cell
    // sweep (evaluated or skipped), the colour bar's bands and its grey swatch, 1 for the
    // background. Per foot 5 straight sweeps, 4 x 2 x 2 of the turning segments and 6 of
    // turning to any footprint; the twelve turning-angle sweeps here every 5 deg over 0..20 deg:
    // 5 x 5 points each.
    let robot = gaitmix::robots::h6::robot().expect("H6");
    let all =
        gaitmix::patterns::verify::sweeps_at(&robot.model, H6_LIBRARY, 3, 5, 2).expect("sweeps");
    let text = gaitmix::plot::sweep_svg(&all, "sweeps").expect("draws");
    let grid_points: usize = all
        .iter()
        .filter(|s| s.grid.len() > 1)
        .map(|s| s.grid.len())
        .sum();
    assert_eq!(grid_points, 2 * (5 + 4 * 2 * 2 + 6) * 9 + 12 * 5 * 5);
    assert_eq!(
        text.matches("<rect").count(),
        grid_points + gaitmix::plot::COLOUR_STEPS + 1 + 1
    );
    assert_text_readable(&text);
    // Every axis of every panel named in words, after the pattern catalogue's coordinates and
    // the turning angles of the 1 deg sweeps.
    for sym in ["x1", "x2", "y1", "y2", "θ1", "θ2"] {
        let title = gaitmix::plot::axis_title(sym).expect("a coordinate");
        assert!(text.contains(title), "{sym}: {title}");
    }
    let named: usize = ["x1", "x2", "y1", "y2", "θ1", "θ2"]
        .iter()
        .filter_map(|s| gaitmix::plot::axis_title(s))
        .map(|t| text.matches(&format!("\n{t}\n")).count())
        .sum();
    let panels = all.iter().filter(|s| s.grid.len() > 1).count();
    assert_eq!(named, 2 * panels, "two named axes per panel");
    // Each turning row named by its angle and direction.
    for row in ["10° turns, walking forward", "20° turns, walking backward"] {
        assert!(text.contains(row), "{row}");
    }
}
