//! `gaitmix plot`: the picture of a simulated walk drawn from its MCAP log. The trace read back
//! must be the run's own figures, the picture must hold one footprint per step, and a log that is
//! not one (garbage, a message without its schema's fields, a log with no walk) is a typed error.

use std::collections::BTreeMap;
use std::io::Cursor;

use gaitmix::mixer::footprint::Footprint;
use gaitmix::mixer::main_planner::Script;
use gaitmix::plot::{PlotError, WalkTrace, svg};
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
        assert_eq!(s.0, [f.commanded.x, f.commanded.y, f.commanded.yaw]);
        assert_eq!(s.1, Some([f.achieved.x, f.achieved.y, f.achieved.yaw]));
    }
    // A frame every `log_every` ticks, each with the ZMP and the torso.
    let cfg = LoopConfig::for_robot(&robot);
    let frames = (r.sim_s / (cfg.log_every as f64 * cfg.sim.dt)).round() as usize;
    assert!(
        trace.zmp.len().abs_diff(frames) <= 1,
        "{} ZMP samples for {frames} frames",
        trace.zmp.len()
    );
    assert_eq!(trace.torso.len(), trace.zmp.len());
    let text = svg(&trace, [0.2, 0.12], "test walk").expect("draws");
    assert!(text.starts_with("<svg") && text.trim_end().ends_with("</svg>"));
    // A filled polygon per commanded footprint, nothing else drawn as a polygon.
    assert_eq!(text.matches("<polygon").count(), r.steps);
    // The CLI path reads the file and draws the same picture; a finished run's log is complete.
    let (read, drawn) = gaitmix::plot::plot_log(&log, [0.2, 0.12], "test walk").expect("plots");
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
            [0.2, 0.1],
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
    let trace = WalkTrace {
        zmp: vec![(0.0, [0.0, 0.0], None), (0.02, [0.0, 0.0], None)],
        torso: vec![[-1.7e308, 0.0], [1.7e308, 0.0]],
        steps: Vec::new(),
        end: LogEnd::Complete,
    };
    assert!(matches!(
        svg(&trace, [0.2, 0.1], "absurd"),
        Err(PlotError::OutOfRange(_))
    ));
    let trace = WalkTrace {
        zmp: vec![(0.0, [0.0, 0.0], Some([1e300, 0.0]))],
        torso: vec![[0.0, 0.0]],
        steps: Vec::new(),
        end: LogEnd::Complete,
    };
    assert!(matches!(
        svg(&trace, [0.2, 0.1], "absurd"),
        Err(PlotError::OutOfRange(_))
    ));
}

#[test]
fn the_sweep_heat_maps_draw_every_grid_point() {
    // `gaitmix verify --svg` on a 3 x 3 grid: one rectangle per grid point of every multi-cell
    // sweep (evaluated or skipped), 50 for the colour bar, 1 for the background. The twelve
    // turning-angle sweeps (issue 14) are at 1 deg whatever the grid: 21 x 21 points each.
    let robot = gaitmix::robots::h6::robot().expect("H6");
    let all = gaitmix::patterns::verify::sweeps(&robot.model, H6_LIBRARY, 3, 2).expect("sweeps");
    let text = gaitmix::plot::sweep_svg(&all, "sweeps").expect("draws");
    let grid_points: usize = all
        .iter()
        .filter(|s| s.grid.len() > 1)
        .map(|s| s.grid.len())
        .sum();
    assert_eq!(grid_points, 2 * (5 + 4 * 2 * 2) * 9 + 12 * 21 * 21);
    assert_eq!(text.matches("<rect").count(), grid_points + 50 + 1);
}
