//! The pendulum bound on stepping to catch a push (`gaitmix_mixer::push_bound`) against a
//! numerical integration of the same pendulum, and the touchdown timeline it waits for.

use gaitmix_mixer::push_bound::{PushBound, first_touchdown, worst_touchdown};

/// About H6's figures (55 kg, its centre of mass 0.635 m up, its 160 mm step limit) with a 0.8 s
/// quickest pace, and the sweep's 0.1 s push.
const H6: PushBound = PushBound {
    mass: 55.0,
    height: 0.65,
    push_s: 0.1,
    reach: 0.16,
    step_s: 0.8,
};

/// The capture point's lead over the centre of pressure, `ξ − p`, at `t_end` s, of the linear
/// inverted pendulum `c̈ = ω² (c − p) + F / m` integrated by classical Runge-Kutta at 0.1 ms from
/// rest at `c = 0`: pushed by `force` N for `b.push_s` s, the centre of pressure at `a` m until
/// the first touchdown at `tau` s, then `b.reach` further at it and at every touchdown
/// `b.step_s` later. Positive: the robot falls on in the push's direction.
fn lead(b: &PushBound, force: f64, a: f64, tau: f64, t_end: f64) -> f64 {
    let w2 = 9.81 / b.height;
    let p = |t: f64| {
        let steps = if t < tau {
            0.0
        } else {
            1.0 + ((t - tau) / b.step_s).floor()
        };
        a + b.reach * steps
    };
    let f = |t: f64| if t < b.push_s { force / b.mass } else { 0.0 };
    let acc = |t: f64, c: f64| w2 * (c - p(t)) + f(t);
    let dt = 1e-4;
    let n = (t_end / dt).round() as usize;
    let (mut c, mut v) = (0.0f64, 0.0f64);
    for i in 0..n {
        let t = i as f64 * dt;
        let (k1c, k1v) = (v, acc(t, c));
        let (k2c, k2v) = (v + 0.5 * dt * k1v, acc(t + 0.5 * dt, c + 0.5 * dt * k1c));
        let (k3c, k3v) = (v + 0.5 * dt * k2v, acc(t + 0.5 * dt, c + 0.5 * dt * k2c));
        let (k4c, k4v) = (v + dt * k3v, acc(t + dt, c + dt * k3c));
        c += dt / 6.0 * (k1c + 2.0 * k2c + 2.0 * k3c + k4c);
        v += dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    }
    c + v / w2.sqrt() - p(t_end)
}

/// The largest push the balancer alone holds with the centre of pressure `a` m ahead.
fn balancer_alone(b: &PushBound, a: f64) -> f64 {
    a / b.margin_used(1.0)
}

#[test]
fn the_closed_form_is_the_edge_between_standing_and_falling_in_the_integrated_pendulum() {
    // Touchdowns after 0.05 s (a foot about to land), 0.3 s, the swing of a 0.8 s step
    // (0.64 s) and its worst wait (0.82 s); margins of 30 and 80 mm. Six touchdowns fit before
    // the end; the closed form's later ones add e^(-ω (τ + 6 T)) < 1e-9 of the bound.
    for tau in [0.05, 0.3, 0.64, 0.82] {
        for a in [0.03, 0.08] {
            let edge = balancer_alone(&H6, a) + H6.extra_force(tau);
            let t_end = tau + 5.0 * H6.step_s + 0.5;
            let stands = lead(&H6, edge * (1.0 - 1e-3), a, tau, t_end);
            let falls = lead(&H6, edge * (1.0 + 1e-3), a, tau, t_end);
            assert!(
                stands < 0.0 && falls > 0.0,
                "tau {tau} s, a {a} m, edge {edge:.2} N: lead {stands:.3e} m at -0.1 %, {falls:.3e} m at +0.1 %"
            );
        }
    }
}

#[test]
fn without_a_step_the_edge_is_the_balancers_own() {
    let still = PushBound { reach: 0.0, ..H6 };
    assert_eq!(still.extra_force(0.3), 0.0);
    let a = 0.09;
    let edge = balancer_alone(&still, a);
    // No touchdown within the run: the centre of pressure stays at the sole's edge.
    assert!(lead(&still, edge * (1.0 - 1e-3), a, 10.0, 4.0) < 0.0);
    assert!(lead(&still, edge * (1.0 + 1e-3), a, 10.0, 4.0) > 0.0);
    // And the margin a push uses is the inverse.
    assert!((still.margin_used(edge) - a).abs() < 1e-12);
}

#[test]
fn the_landing_for_an_extra_force_inverts_the_extra_force() {
    for tau in [0.0, 0.1, 0.5, 1.3] {
        let extra = H6.extra_force(tau);
        let back = H6.landing_for(extra).expect("reachable");
        assert!((back - tau).abs() < 1e-12, "{tau} -> {extra} N -> {back}");
    }
    // More than a touchdown at the push's own start gives, and nonsense, have no landing.
    assert_eq!(H6.landing_for(H6.extra_force(0.0) * 1.01), None);
    assert_eq!(H6.landing_for(f64::NAN), None);
    assert_eq!(H6.landing_for(-1.0), None);
    let bad = PushBound {
        height: f64::NAN,
        ..H6
    };
    assert!(bad.extra_force(0.5).is_nan());
    assert!(H6.extra_force(f64::NAN).is_nan());
    assert_eq!(bad.landing_for(10.0), None);
}

#[test]
fn the_first_touchdown_follows_the_walks_timeline() {
    // H6: 1.0 s steps with 0.2 s of double support (0.1 s at each end), taken at 0.8 s when
    // quick (0.08 s halves): the quick touchdown 0.72 s after the step's start, the normal one
    // at 0.9 s.
    let td = |phase: f64| first_touchdown(phase, 1.0, 0.8, 0.2);
    let cases = [
        (0.0, 0.72),     // the first double support: the coming swing, quick
        (0.5, 0.22),     // in the air before the quick touchdown
        (0.8, 0.0),      // in the air after it: a step re-timed between 0.8 and 1.0 s lands now
        (0.899, 0.0),    // just before the normal touchdown
        (0.9, 0.82),     // at the touchdown instant the foot is down: the next step, quick
        (0.901, 0.819),  // just landed
        (0.95, 0.77),    // later in the last double support
        (1.05, 0.67),    // the next step's start, as 0.05
        (-0.099, 0.819), // the previous step's end, as 0.901
    ];
    for (phase, want) in cases {
        assert!(
            (td(phase) - want).abs() < 1e-12,
            "phase {phase}: {} s, want {want} s",
            td(phase)
        );
    }
    let worst = worst_touchdown(1.0, 0.8, 0.2);
    assert!((worst - 0.82).abs() < 1e-12);
    // The worst over a fine grid of phases is that one.
    let grid = (0..10_000).map(|i| td(i as f64 * 1e-4)).fold(0.0, f64::max);
    assert!((grid - worst).abs() < 1e-9, "grid {grid}, worst {worst}");
}

#[test]
fn h6s_bound_takes_its_figures_from_its_robot_files() {
    let robot = gaitmix_robots::h6::robot().expect("H6");
    let rb = gaitmix_mixer::push_bound::RobotBound::new(&robot, 0.1).expect("H6's pendulum");
    // robot.toml: 1.0 s steps, 0.2 s double support, pace families from 0.6 to 1.4 s; limits
    // 160 mm forwards and backwards, 140 mm sideward; the URDF's 55 kg (its masses to 10 mg).
    assert_eq!((rb.normal, rb.double_support, rb.quick), (1.0, 0.2, 0.6));
    assert!(
        (rb.pendulum.mass - 55.0).abs() < 1e-3,
        "{}",
        rb.pendulum.mass
    );
    // Its centre of mass stands above the hips (0.49 m) and below the hips with straight legs
    // plus the torso's own (0.58 + 0.16 m, the figures' zero pose).
    assert!(
        rb.pendulum.height > 0.49 && rb.pendulum.height < 0.74,
        "{}",
        rb.pendulum.height
    );
    // Sideways: a foot in the air on the push's side lands 176 mm (the stance) + 140 mm out, its
    // outer edge 70 mm beyond, from the stance sole's inner edge 70 mm inside its centre.
    let side = 0.176 + 0.14 + 0.07 - 0.07;
    let d = std::f64::consts::PI / 180.0;
    for (deg, want) in [
        (0.0, 0.16),
        (180.0, 0.16),
        (90.0, side),
        (270.0, side),
        (45.0, 0.16 / (45.0 * d).cos()),
        (30.0, 0.16 / (30.0 * d).cos()),
        (80.0, side / (80.0 * d).sin()),
    ] {
        let got = rb.reach(deg * d);
        assert!(
            (got - want).abs() < 1e-9,
            "{deg} deg: {got} m, want {want} m"
        );
    }
    // The worst wait: the last double support's 0.1 s, then the 0.6 s step less its own 0.06 s;
    // the quick swing is 0.6 s less its 0.12 s of double support.
    assert!((rb.worst_touchdown() - 0.64).abs() < 1e-12);
    assert!((rb.swing() - 0.48).abs() < 1e-12);
    // Forwards, the extra force is the pendulum's at the first touchdown: 0.3 s into the step,
    // the quick step lands at 0.54 s.
    let e = rb.extra_force(0.3, 0.0);
    assert!((e - rb.pendulum.extra_force(0.24)).abs() < 1e-9, "{e}");
}
