//! Fast ZMP-following generation on the cart-table model (Kagami et al., the paper's ref. \[7\]),
//! extended to position **and velocity** boundary conditions at both ends (Section 4.1).
//!
//! Discretised at period `Δt`, the cart-table equation for one horizontal axis is
//!
//! ```text
//! p_i = x_i − c (x_{i+1} − 2 x_i + x_{i−1}),    c = z_c / (g Δt²),    i = 1 .. N−1
//! ```
//!
//! a tridiagonal system in `x` solved in O(N) (Thomas algorithm). It takes one condition per end.
//! Velocities enter through the same equation at the boundary sample, with a ghost sample beyond
//! it: the boundary velocity `v_0` is the central difference `(x_1 − x_{−1}) / 2Δt` of the motion
//! that continues to follow the cart-table with ZMP `p_0`, which gives
//!
//! ```text
//! x_1     = x_0 + Δt v_0 + (x_0 − p_0) / 2c          (start)
//! x_{N−1} = x_N − Δt v_N + (x_N − p_N) / 2c          (end)
//! ```
//!
//! so two connected steps that agree on `x`, `v` and `p` at their boundary follow the cart-table
//! *across* the boundary too. An extra boundary acceleration `a` adds `½ Δt² a` to `x_1` (and to
//! `x_{N−1}`); two steps that agree on it still meet with the central-difference velocity `v`. With `x_0, x_1, x_{N−1}, x_N` fixed, equations `i = 2 .. N−2` are a
//! tridiagonal system in `x_2 .. x_{N−2}`, and the equations at `i = 1` and `i = N−1` are two
//! more conditions. They are met with two free parameters of the designed ZMP: the amplitudes
//! `α, β` of two bumps `φ, ψ` placed inside the first and the last double-support phase (where the
//! support polygon spans both feet), `p = p_design + α φ + β ψ`. The solution is linear in
//! `(α, β)`, so three tridiagonal solves and a 2×2 system give it exactly.

/// Solves `a_i x_{i−1} + b_i x_i + a_i x_{i+1} = d_i` (constant off-diagonal `a`, diagonal `b`)
/// for `x` in place of `d`, with `x` outside the range already folded into `d`. Thomas algorithm
/// ([`Sweep`]).
fn thomas_const(a: f64, b: f64, d: &mut [f64]) {
    Sweep::new(a, b, d.len()).solve(d);
}

/// The forward sweep of the Thomas algorithm for a system of constant off-diagonal `a` and
/// diagonal `b`: its pivots `m_0 = b`, `m_i = b − a f_{i−1}` and factors `f_i = a / m_i` depend
/// on the system alone, so one sweep serves every right-hand side.
#[derive(Clone, Debug, PartialEq)]
struct Sweep {
    a: f64,
    pivot: Vec<f64>,
    factor: Vec<f64>,
}

impl Sweep {
    /// The sweep of the system of size `n`.
    fn new(a: f64, b: f64, n: usize) -> Self {
        let (mut pivot, mut factor) = (Vec::with_capacity(n), Vec::with_capacity(n));
        for i in 0..n {
            let m = if i == 0 { b } else { b - a * factor[i - 1] };
            pivot.push(m);
            factor.push(a / m);
        }
        Sweep { a, pivot, factor }
    }

    /// Solves for `x` in place of the right-hand side `d` (of the system's size).
    fn solve(&self, d: &mut [f64]) {
        let n = d.len().min(self.pivot.len());
        if n == 0 {
            return;
        }
        d[0] /= self.pivot[0];
        for i in 1..n {
            d[i] = (d[i] - self.a * d[i - 1]) / self.pivot[i];
        }
        for i in (0..n - 1).rev() {
            d[i] -= self.factor[i] * d[i + 1];
        }
    }
}

/// Result of [`solve`].
#[derive(Clone, Debug, PartialEq)]
pub struct CartSolution {
    /// Positions `x_0 .. x_N`.
    pub x: Vec<f64>,
    /// Amplitude of the start bump `φ`.
    pub alpha: f64,
    /// Amplitude of the end bump `ψ`.
    pub beta: f64,
}

/// Boundary conditions of one axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Boundary {
    /// Position at the start, m.
    pub x0: f64,
    /// Velocity at the start, m/s.
    pub v0: f64,
    /// Position at the end, m.
    pub xn: f64,
    /// Velocity at the end, m/s.
    pub vn: f64,
    /// Acceleration at the start boundary beyond the cart-table's own, m/s² (see
    /// [`crate::build`]: it makes the *whole-body* ZMP meet the reference at the boundary).
    pub a0: f64,
    /// Acceleration at the end boundary beyond the cart-table's own, m/s².
    pub an: f64,
}

/// The cart-table constant `c = z_c / (g Δt²)`.
pub fn cart_constant(z_c: f64, dt: f64) -> f64 {
    z_c / (gaitmix_core::GRAVITY * dt * dt)
}

/// Positions `x_0 .. x_N` that follow `p + α φ + β ψ` on the cart-table with constant `c`, with
/// the boundary conditions `bc` met exactly. `p`, `phi`, `psi` have `N + 1` samples, `N ≥ 4`.
/// Returns `None` when the bumps cannot reach the velocity conditions (singular 2×2 system).
pub fn solve(
    p: &[f64],
    phi: &[f64],
    psi: &[f64],
    bc: Boundary,
    dt: f64,
    c: f64,
) -> Option<CartSolution> {
    Cart::new(phi, psi, c)?.solve(p, bc, dt)
}

/// What [`solve`] computes of the bumps `φ`, `ψ` and the constant `c` alone: the Thomas sweep
/// of the interior system and the bumps' responses. One for a pattern serves every solve of its
/// correction loop and its reshaping searches (they move the torso and the designed ZMP, never
/// the bumps), each [`Cart::solve`] to the bit the [`solve`] of the same numbers.
#[derive(Clone, Debug, PartialEq)]
pub struct Cart {
    c: f64,
    sweep: Sweep,
    /// `φ` at samples 1 and N − 1.
    phi: [f64; 2],
    /// `ψ` at samples 1 and N − 1.
    psi: [f64; 2],
    /// The interior positions of `φ` alone (zero boundary positions).
    with_phi: Vec<f64>,
    /// The interior positions of `ψ` alone.
    with_psi: Vec<f64>,
}

impl Cart {
    /// The system of the bumps `phi`, `psi` (`N + 1` samples each, `N ≥ 4`) and the constant
    /// `c`; `None` for fewer samples or bumps of two lengths.
    pub fn new(phi: &[f64], psi: &[f64], c: f64) -> Option<Self> {
        if phi.len() < 5 || psi.len() != phi.len() {
            return None;
        }
        let n = phi.len() - 1;
        let sweep = Sweep::new(-c, 1.0 + 2.0 * c, n - 3);
        let mut cart = Cart {
            c,
            sweep,
            phi: [phi[1], phi[n - 1]],
            psi: [psi[1], psi[n - 1]],
            with_phi: Vec::new(),
            with_psi: Vec::new(),
        };
        cart.with_phi = cart.interior(phi, 0.0, 0.0);
        cart.with_psi = cart.interior(psi, 0.0, 0.0);
        Some(cart)
    }

    /// Interior unknowns x_2 .. x_{N−2} of the right-hand side `rhs` with `x_1 = left`,
    /// `x_{N−1} = right`: −c x_{i−1} + (1 + 2c) x_i − c x_{i+1} = rhs_i.
    fn interior(&self, rhs: &[f64], left: f64, right: f64) -> Vec<f64> {
        let n = rhs.len() - 1;
        let mut d: Vec<f64> = rhs[2..=n - 2].to_vec();
        let last = d.len() - 1;
        d[0] += self.c * left;
        d[last] += self.c * right;
        self.sweep.solve(&mut d);
        d
    }

    /// [`solve`] of the designed ZMP `p` (as many samples as the bumps) with the boundary
    /// conditions `bc` at period `dt`.
    pub fn solve(&self, p: &[f64], bc: Boundary, dt: f64) -> Option<CartSolution> {
        if p.len() != self.with_phi.len() + 4 {
            return None;
        }
        let (n, c) = (p.len() - 1, self.c);
        let (phi, psi) = (self.phi, self.psi);
        let (with_phi, with_psi) = (&self.with_phi, &self.with_psi);
        let x1 = bc.x0 + dt * bc.v0 + (bc.x0 - p[0]) / (2.0 * c) + 0.5 * dt * dt * bc.a0;
        let xm = bc.xn - dt * bc.vn + (bc.xn - p[n]) / (2.0 * c) + 0.5 * dt * dt * bc.an;
        let base = self.interior(p, x1, xm);
        // Residual of the equation at i = 1 and i = N−1 as affine functions of (α, β):
        // r_1 = x_1 − c (x_2 − 2 x_1 + x_0) − (p_1 + α φ_1 + β ψ_1) = 0.
        let last = base.len() - 1;
        let r1 = x1 - c * (base[0] - 2.0 * x1 + bc.x0) - p[1];
        let r1a = -c * with_phi[0] - phi[0];
        let r1b = -c * with_psi[0] - psi[0];
        let rn = xm - c * (bc.xn - 2.0 * xm + base[last]) - p[n - 1];
        let rna = -c * with_phi[last] - phi[1];
        let rnb = -c * with_psi[last] - psi[1];
        let det = r1a * rnb - r1b * rna;
        if !(det.abs() > 1e-300) {
            return None;
        }
        let alpha = (-r1 * rnb + r1b * rn) / det;
        let beta = (-r1a * rn + rna * r1) / det;
        let mut x = Vec::with_capacity(n + 1);
        x.push(bc.x0);
        x.push(x1);
        for k in 0..base.len() {
            x.push(base[k] + alpha * with_phi[k] + beta * with_psi[k]);
        }
        x.push(xm);
        x.push(bc.xn);
        Some(CartSolution { x, alpha, beta })
    }
}

/// Cart-table ZMP of a sampled trajectory at the interior samples (the ends copy `x_0`, `x_N`).
pub fn zmp_of(x: &[f64], c: f64) -> Vec<f64> {
    let n = x.len() - 1;
    let mut p = vec![0.0; n + 1];
    for i in 1..n {
        p[i] = x[i] - c * (x[i + 1] - 2.0 * x[i] + x[i - 1]);
    }
    p[0] = x[0];
    p[n] = x[n];
    p
}

/// Boundary velocities of a sampled trajectory with ZMP `p_0`, `p_N` at its ends (the inverse of
/// the ghost-sample relation in the module docs).
pub fn boundary_velocities(x: &[f64], p0: f64, pn: f64, dt: f64, c: f64) -> (f64, f64) {
    let n = x.len() - 1;
    let v0 = (x[1] - x[0] - (x[0] - p0) / (2.0 * c)) / dt;
    let vn = (x[n] - x[n - 1] + (x[n] - pn) / (2.0 * c)) / dt;
    (v0, vn)
}

/// Positions `x_0 .. x_N` that follow `p` exactly at the interior samples with only the
/// positions fixed at both ends (the original method of ref. \[7\]).
pub fn solve_positions(p: &[f64], x0: f64, xn: f64, c: f64) -> Vec<f64> {
    let n = p.len() - 1;
    let mut d: Vec<f64> = (1..n).map(|i| p[i]).collect();
    let last = d.len() - 1;
    d[0] += c * x0;
    d[last] += c * xn;
    thomas_const(-c, 1.0 + 2.0 * c, &mut d);
    let mut x = Vec::with_capacity(n + 1);
    x.push(x0);
    x.extend_from_slice(&d);
    x.push(xn);
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bump(n: usize, from: usize, to: usize) -> Vec<f64> {
        (0..=n)
            .map(|i| {
                if i <= from || i >= to {
                    0.0
                } else {
                    let s = (i - from) as f64 / (to - from) as f64;
                    (core::f64::consts::PI * s).sin().powi(2)
                }
            })
            .collect()
    }

    /// [`solve`] as it was, its three Thomas sweeps run in full for every solve.
    fn solve_in_full(
        p: &[f64],
        phi: &[f64],
        psi: &[f64],
        bc: Boundary,
        dt: f64,
        c: f64,
    ) -> Option<CartSolution> {
        fn thomas(a: f64, b: f64, d: &mut [f64]) {
            let n = d.len();
            let mut scratch = vec![0.0; n];
            scratch[0] = a / b;
            d[0] /= b;
            for i in 1..n {
                let m = b - a * scratch[i - 1];
                scratch[i] = a / m;
                d[i] = (d[i] - a * d[i - 1]) / m;
            }
            for i in (0..n - 1).rev() {
                d[i] -= scratch[i] * d[i + 1];
            }
        }
        let n = p.len() - 1;
        let x1 = bc.x0 + dt * bc.v0 + (bc.x0 - p[0]) / (2.0 * c) + 0.5 * dt * dt * bc.a0;
        let xm = bc.xn - dt * bc.vn + (bc.xn - p[n]) / (2.0 * c) + 0.5 * dt * dt * bc.an;
        let interior = |rhs: &[f64], left: f64, right: f64| -> Vec<f64> {
            let mut d: Vec<f64> = (2..=n - 2).map(|i| rhs[i]).collect();
            let last = d.len() - 1;
            d[0] += c * left;
            d[last] += c * right;
            thomas(-c, 1.0 + 2.0 * c, &mut d);
            d
        };
        let base = interior(p, x1, xm);
        let with_phi = interior(phi, 0.0, 0.0);
        let with_psi = interior(psi, 0.0, 0.0);
        let last = base.len() - 1;
        let r1 = x1 - c * (base[0] - 2.0 * x1 + bc.x0) - p[1];
        let r1a = -c * with_phi[0] - phi[1];
        let r1b = -c * with_psi[0] - psi[1];
        let rn = xm - c * (bc.xn - 2.0 * xm + base[last]) - p[n - 1];
        let rna = -c * with_phi[last] - phi[n - 1];
        let rnb = -c * with_psi[last] - psi[n - 1];
        let det = r1a * rnb - r1b * rna;
        if !(det.abs() > 1e-300) {
            return None;
        }
        let alpha = (-r1 * rnb + r1b * rn) / det;
        let beta = (-r1a * rn + rna * r1) / det;
        let mut x = vec![bc.x0, x1];
        for k in 0..base.len() {
            x.push(base[k] + alpha * with_phi[k] + beta * with_psi[k]);
        }
        x.push(xm);
        x.push(bc.xn);
        Some(CartSolution { x, alpha, beta })
    }

    /// One system of the bumps solves any designed ZMP and boundary conditions to the bit as
    /// the full solve does (its sweeps once, not once per solve).
    #[test]
    fn one_system_of_the_bumps_solves_as_the_full_solve() {
        let (n, dt) = (700, 1e-3);
        let c = cart_constant(0.63, dt);
        let phi = bump(n, 0, 80);
        let psi = bump(n, 620, 700);
        let cart = Cart::new(&phi, &psi, c).expect("a system");
        let mut rng = gaitmix_core::rng::SplitMix64::new(5);
        for _ in 0..50 {
            let (f, a) = (rng.range(0.001, 0.05), rng.range(-0.1, 0.1));
            let p: Vec<f64> = (0..=n).map(|i| a * (i as f64 * f).sin()).collect();
            let bc = Boundary {
                x0: rng.range(-0.1, 0.1),
                v0: rng.range(-0.3, 0.3),
                xn: rng.range(-0.1, 0.1),
                vn: rng.range(-0.3, 0.3),
                a0: rng.range(-1.0, 1.0),
                an: if rng.below(2) == 0 {
                    0.0
                } else {
                    rng.range(-1.0, 1.0)
                },
            };
            let want = solve_in_full(&p, &phi, &psi, bc, dt, c);
            let got = cart.solve(&p, bc, dt);
            assert_eq!(format!("{got:?}"), format!("{want:?}"));
            assert_eq!(
                format!("{:?}", solve(&p, &phi, &psi, bc, dt, c)),
                format!("{want:?}")
            );
        }
        assert!(
            cart.solve(
                &phi[1..],
                Boundary {
                    x0: 0.0,
                    v0: 0.0,
                    xn: 0.0,
                    vn: 0.0,
                    a0: 0.0,
                    an: 0.0
                },
                dt
            )
            .is_none()
        );
        assert!(Cart::new(&phi[..4], &psi[..4], c).is_none());
    }

    #[test]
    fn meets_all_four_boundary_conditions_and_follows_the_zmp() {
        let (n, dt) = (1000, 1e-3);
        let c = cart_constant(0.6, dt);
        let p: Vec<f64> = (0..=n).map(|i| 0.05 * ((i as f64) * 0.01).sin()).collect();
        let phi = bump(n, 0, 100);
        let psi = bump(n, 900, 1000);
        let bc = Boundary {
            x0: 0.01,
            v0: 0.2,
            xn: -0.02,
            vn: 0.15,
            a0: 0.3,
            an: -0.2,
        };
        let s = solve(&p, &phi, &psi, bc, dt, c).expect("solvable");
        let (v0, vn) = boundary_velocities(&s.x, p[0], p[n], dt, c);
        assert!((s.x[0] - bc.x0).abs() < 1e-15 && (s.x[n] - bc.xn).abs() < 1e-15);
        // One-sided differences carry half a sample of the extra boundary acceleration.
        assert!((v0 - (bc.v0 + 0.5 * dt * bc.a0)).abs() < 1e-9, "v0 {v0}");
        assert!((vn - (bc.vn - 0.5 * dt * bc.an)).abs() < 1e-9, "vn {vn}");
        // Every interior sample follows the designed ZMP plus the bumps.
        let zmp = zmp_of(&s.x, c);
        for i in 1..n {
            let want = p[i] + s.alpha * phi[i] + s.beta * psi[i];
            assert!(
                (zmp[i] - want).abs() < 1e-9,
                "sample {i}: {} vs {want}",
                zmp[i]
            );
        }
    }
}
