//! n-way junctions: conservation of mass and continuity of total pressure.
//!
//! Each vessel i meets the junction with orientation `s_i = +1` if it *ends* there (its forward
//! invariant `W1 = u + 4c` arrives from the interior) or `s_i = -1` if it *starts* there (its
//! backward invariant `W2 = u - 4c` arrives). With the area `A_i` as unknown,
//! `u_i(A_i) = W_i - 4 s_i c_i(A_i)`, `du_i/dA_i = -s_i c_i / A_i`, and
//!
//! ```text
//! R_0 = sum_i s_i A_i u_i                                  = 0   (mass)
//! R_i = (p_i + rho u_i^2 / 2) - (p_1 + rho u_1^2 / 2)      = 0   (total pressure, i = 2..n)
//! ```
//! The Jacobian is an arrow matrix (first row full, then diagonal plus the first column), so
//! each Newton step is solved exactly in O(n) by eliminating `dA_2..dA_n` in favour of `dA_1`.
//! Reference: Formaggia, Lamponi & Quarteroni, J. Eng. Math. 47:251 (2003) (total pressure
//! continuity); Sherwin et al., J. Eng. Math. 47:217 (2003), §3.4.

use super::tube_law::Wall;

/// Largest number of vessels one junction may join.
pub const MAX_JUNCTION_VESSELS: usize = 16;

/// One vessel end at a junction.
#[derive(Clone, Copy, Debug)]
pub struct End {
    pub wall: Wall,
    /// +1: the vessel ends at the junction; -1: it starts there.
    pub sign: f64,
    /// Interior trace.
    pub a: f64,
    pub u: f64,
}

/// Solves the junction; `a_out` holds the initial areas (e.g. the traces, or the previous
/// solution) and receives the upwind areas, `u_out` the upwind velocities.
/// Returns the final mass residual relative to the largest flow, or `None` if Newton fails.
pub fn solve(ends: &[End], rho: f64, a_out: &mut [f64], u_out: &mut [f64]) -> Option<f64> {
    let n = ends.len();
    debug_assert!((2..=MAX_JUNCTION_VESSELS).contains(&n));
    let mut w = [0.0; MAX_JUNCTION_VESSELS];
    for (i, e) in ends.iter().enumerate() {
        w[i] = e.u + 4.0 * e.sign * e.wall.wave_speed(e.a);
        if !(a_out[i] > 0.0) {
            a_out[i] = e.a;
        }
    }
    let mut m = [0.0; MAX_JUNCTION_VESSELS]; // d R_0 / d A_i
    let mut dp = [0.0; MAX_JUNCTION_VESSELS]; // d P_i / d A_i
    let mut ptot = [0.0; MAX_JUNCTION_VESSELS];
    for _iter in 0..50 {
        let mut r0 = 0.0;
        let mut qscale: f64 = 0.0;
        for (i, e) in ends.iter().enumerate() {
            let a = a_out[i];
            let sa = a.sqrt();
            let c = e.wall.k * sa.sqrt();
            let u = w[i] - 4.0 * e.sign * c;
            u_out[i] = u;
            r0 += e.sign * a * u;
            qscale += a * c;
            m[i] = e.sign * u - c;
            ptot[i] = e.wall.p_ext + e.wall.beta * (sa - e.wall.sqrt_a0) + 0.5 * rho * u * u;
            dp[i] = e.wall.beta * 0.5 / sa - rho * u * e.sign * c / a;
        }
        // Residual check: mass relative to sum A c (the round-off scale of u = W -+ 4c times A),
        // pressures relative to beta sqrt(A0).
        let pscale = ends[0].wall.beta * ends[0].wall.sqrt_a0;
        let mut converged = r0.abs() <= 1e-12 * qscale;
        for i in 1..n {
            converged &= (ptot[i] - ptot[0]).abs() <= 1e-11 * pscale;
        }
        if converged {
            return Some(r0.abs() / qscale);
        }
        // Arrow solve: dA_i = (-(P_i - P_1) + P_1' dA_1) / P_i'  (i >= 2);
        // dA_1 (M_1 + sum M_i P_1'/P_i') = -R_0 + sum M_i (P_i - P_1)/P_i'.
        let mut lhs = m[0];
        let mut rhs = -r0;
        for i in 1..n {
            let ri = ptot[i] - ptot[0];
            lhs += m[i] * dp[0] / dp[i];
            rhs += m[i] * ri / dp[i];
        }
        if lhs == 0.0 || !lhs.is_finite() || !rhs.is_finite() {
            return None;
        }
        let da1 = rhs / lhs;
        let mut step = [0.0; MAX_JUNCTION_VESSELS];
        step[0] = da1;
        for i in 1..n {
            step[i] = (-(ptot[i] - ptot[0]) + dp[0] * da1) / dp[i];
        }
        // Damping: keep every area positive.
        let mut lambda: f64 = 1.0;
        for i in 0..n {
            if a_out[i] + lambda * step[i] <= 0.0 {
                lambda = lambda.min(0.5 * a_out[i] / step[i].abs());
            }
        }
        let mut rel: f64 = 0.0;
        for i in 0..n {
            a_out[i] += lambda * step[i];
            rel = rel.max((lambda * step[i]).abs() / a_out[i]);
        }
        // Quadratic convergence: after a full step this small the remaining error is below
        // round-off, so finish without another residual evaluation.
        if lambda == 1.0 && rel < 1e-7 {
            for (i, e) in ends.iter().enumerate() {
                u_out[i] = w[i] - 4.0 * e.sign * e.wall.wave_speed(a_out[i]);
            }
            return Some(r0.abs() / qscale);
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Reference: the defining equations (mass conservation, total pressure continuity,
    /// invariants kept) on an asymmetric bifurcation with a forward wave arriving.
    #[test]
    fn bifurcation_conserves_mass_and_total_pressure() {
        let rho = 1050.0;
        let parent = Wall::new(4.0e5, 5e-4, 0.0, rho);
        let d1 = Wall::new(9.0e5, 2.6e-4, 0.0, rho);
        let d2 = Wall::new(2.0e6, 1.1e-4, 0.0, rho);
        let ends = [
            End {
                wall: parent,
                sign: 1.0,
                a: 5.6e-4,
                u: 0.4,
            },
            End {
                wall: d1,
                sign: -1.0,
                a: 2.7e-4,
                u: 0.2,
            },
            End {
                wall: d2,
                sign: -1.0,
                a: 1.15e-4,
                u: 0.1,
            },
        ];
        let mut a = [0.0; 3];
        let mut u = [0.0; 3];
        // Zero initial areas: start from the traces.
        solve(&ends, rho, &mut a, &mut u).expect("converges");
        let mass = a[0] * u[0] - a[1] * u[1] - a[2] * u[2];
        assert!(mass.abs() < 1e-12 * a[0] * u[0]);
        let pt = |w: &Wall, a: f64, u: f64| w.pressure(a) + 0.5 * rho * u * u;
        assert!((pt(&parent, a[0], u[0]) - pt(&d1, a[1], u[1])).abs() < 1e-6);
        assert!((pt(&parent, a[0], u[0]) - pt(&d2, a[2], u[2])).abs() < 1e-6);
        for (i, e) in ends.iter().enumerate() {
            let w_in = e.u + 4.0 * e.sign * e.wall.wave_speed(e.a);
            let w_out = u[i] + 4.0 * e.sign * e.wall.wave_speed(a[i]);
            assert!((w_in - w_out).abs() < 1e-12);
        }
    }
}
