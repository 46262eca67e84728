//! The scenario parser (`gaitmix run` / `sim` files): any bytes either parse into a scenario
//! whose numbers are all finite and in range, or are a typed error; never a panic.
#![no_main]

use gaitmix_core::model::RobotParams;
use gaitmix_mixer::scenario::{Commands, Scenario};
use libfuzzer_sys::fuzz_target;
use std::sync::OnceLock;

/// H6's walking parameters, loaded once.
fn h6_params() -> RobotParams {
    static PARAMS: OnceLock<RobotParams> = OnceLock::new();
    *PARAMS.get_or_init(|| gaitmix_robots::h6::robot().expect("H6").model.params)
}

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(sc) = Scenario::parse(text) else {
        return;
    };
    match &sc.commands {
        Commands::Footprints(v) => {
            assert!(!v.is_empty());
            for f in v {
                assert!(f.forward.is_finite() && f.sideward.is_finite() && f.turn.is_finite());
            }
        }
        Commands::Timeline(v) => {
            assert!(!v.is_empty());
            for w in v.windows(2) {
                assert!(w[0].t <= w[1].t, "inputs in time order");
            }
            for i in v {
                assert!(i.t.is_finite() && i.t >= 0.0);
                assert!(i.input.check().is_ok());
            }
        }
    }
    let params = h6_params();
    if let Some(d) = sc.duration_bound(&params) {
        assert!(d >= 0.0);
    }
    let _ = sc.script();
});
