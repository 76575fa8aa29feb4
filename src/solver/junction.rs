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
    let mut w = [0.0; MAX_JUNCTION_VESSELS];
    for (i, e) in ends.iter().enumerate() {
        w[i] = e.u + 4.0 * e.sign * e.wall.wave_speed(e.a);
    }
    let mut sa = [0.0; MAX_JUNCTION_VESSELS];
    solve_invariants(ends, &w[..n], rho, a_out, u_out, &mut sa[..n])
}

/// [`solve`] with the arriving invariants `w_i = u_i + 4 s_i c(A_i)` given; also returns
/// `sqrt(A*)` of every end in `sa_out` (for the flux's pressure without another square root).
///
/// Newton on the areas; one residual evaluation per iteration, with one division per end
/// for `1/sqrt(A)` and one for `1/P_i'`. It stops when the residuals are at round-off
/// (checked first, so a start at the solution costs one evaluation) or after a full step
/// smaller than 1e-7 relative (quadratic convergence: the remaining error is then below
/// round-off, so no further evaluation is needed).
pub fn solve_invariants(
    ends: &[End],
    w: &[f64],
    rho: f64,
    a_out: &mut [f64],
    u_out: &mut [f64],
    sa_out: &mut [f64],
) -> Option<f64> {
    // Specialised for the common junction sizes (bifurcations, trifurcations, ...) so that
    // the loops over the ends unroll and the scratch arrays are no longer than needed.
    match ends.len() {
        2 => newton::<2, true>(ends, w, rho, a_out, u_out, sa_out),
        3 => newton::<3, true>(ends, w, rho, a_out, u_out, sa_out),
        4 => newton::<4, true>(ends, w, rho, a_out, u_out, sa_out),
        _ => newton::<MAX_JUNCTION_VESSELS, false>(ends, w, rho, a_out, u_out, sa_out),
    }
}

/// The Newton iteration of [`solve_invariants`] for `N` ends (`EXACT`) or at most `N`.
#[inline(always)]
fn newton<const N: usize, const EXACT: bool>(
    ends: &[End],
    w: &[f64],
    rho: f64,
    a_out: &mut [f64],
    u_out: &mut [f64],
    sa_out: &mut [f64],
) -> Option<f64> {
    let n = if EXACT { N } else { ends.len() };
    debug_assert!((2..=N).contains(&n));
    let (ends, w) = (&ends[..n], &w[..n]);
    let (a_out, u_out, sa_out) = (&mut a_out[..n], &mut u_out[..n], &mut sa_out[..n]);
    for (i, e) in ends.iter().enumerate() {
        if !(a_out[i] > 0.0) {
            a_out[i] = e.a;
        }
    }
    let mut m = [0.0; N]; // d R_0 / d A_i
    let mut idp = [0.0; N]; // 1 / (d P_i / d A_i)
    let mut ptot = [0.0; N];
    // Residual check: mass relative to sum A c (the round-off scale of u = W -+ 4c times A),
    // pressures relative to beta sqrt(A0).
    let pscale = ends[0].wall.beta * ends[0].wall.sqrt_a0;
    for _iter in 0..50 {
        let mut r0 = 0.0;
        let mut qscale: f64 = 0.0;
        for (i, e) in ends.iter().enumerate() {
            let a = a_out[i];
            let sa = a.sqrt();
            let isa = 1.0 / sa;
            let c = e.wall.k * sa.sqrt();
            let u = w[i] - 4.0 * e.sign * c;
            u_out[i] = u;
            sa_out[i] = sa;
            r0 += e.sign * a * u;
            qscale += a * c;
            m[i] = e.sign * u - c;
            ptot[i] = e.wall.p_ext + e.wall.beta * (sa - e.wall.sqrt_a0) + 0.5 * rho * u * u;
            // dP/dA = beta / (2 sqrt A) - rho u s c / A, with c / A = c (1/sqrt A)^2.
            idp[i] = 1.0 / (e.wall.beta * 0.5 * isa - rho * u * e.sign * c * isa * isa);
        }
        let mut converged = r0.abs() <= 1e-12 * qscale;
        for i in 1..n {
            converged &= (ptot[i] - ptot[0]).abs() <= 1e-11 * pscale;
        }
        if converged {
            return Some(r0.abs() / qscale);
        }
        // Arrow solve: dA_i = (-(P_i - P_1) + P_1' dA_1) / P_i'  (i >= 2);
        // dA_1 (M_1 + sum M_i P_1'/P_i') = -R_0 + sum M_i (P_i - P_1)/P_i'.
        let dp0 = 1.0 / idp[0];
        let mut lhs = m[0];
        let mut rhs = -r0;
        for i in 1..n {
            let ri = ptot[i] - ptot[0];
            lhs += m[i] * dp0 * idp[i];
            rhs += m[i] * ri * idp[i];
        }
        if lhs == 0.0 || !lhs.is_finite() || !rhs.is_finite() {
            return None;
        }
        let da1 = rhs / lhs;
        let mut step = [0.0; N];
        step[0] = da1;
        for i in 1..n {
            step[i] = (-(ptot[i] - ptot[0]) + dp0 * da1) * idp[i];
        }
        // Damping: keep every area positive.
        let mut lambda: f64 = 1.0;
        for i in 0..n {
            if a_out[i] + lambda * step[i] <= 0.0 {
                lambda = lambda.min(0.5 * a_out[i] / step[i].abs());
            }
        }
        let mut small = lambda == 1.0;
        for i in 0..n {
            a_out[i] += lambda * step[i];
            small &= (lambda * step[i]).abs() < 1e-7 * a_out[i];
        }
        // Quadratic convergence: after a full step this small the remaining error is below
        // round-off, so finish without another residual evaluation.
        if small {
            for (i, e) in ends.iter().enumerate() {
                let sa = a_out[i].sqrt();
                sa_out[i] = sa;
                u_out[i] = w[i] - 4.0 * e.sign * e.wall.k * sa.sqrt();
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
