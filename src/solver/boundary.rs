//! Inlet and outlet conditions, each giving the upwind state `(A*, u*)` at the boundary.
//!
//! The outgoing characteristic comes from the interior trace; the boundary supplies the other
//! relation. With `c(A) = k A^{1/4}`:
//!
//! ```text
//! inlet  (x = 0): W2 = u - 4c from inside,   A* u* = Q_in(t)
//!                 g(A) = A (W2 + 4 k A^{1/4}) - Q = 0,      g' = W2 + 5 c(A)
//! outlet (x = L): W1 = u + 4c from inside,   A* u* = (p(A*) - p_C) / R1      (RCR windkessel)
//!                 h(A) = A (W1 - 4 k A^{1/4}) - (p(A) - p_C)/R1,  h' = W1 - 5 c(A) - beta/(2 R1 sqrt(A))
//!                 and dp_C/dt = (A* u* - (p_C - p_v)/R2) / C
//! reflection:     W2* - W2_0 = -Rt (W1 - W1_0), W1,2_0 = +-4 c0
//! ```
//! Both scalar equations are solved by Newton from the interior trace (Brault et al. 2017,
//! §2.1.2; Alastruey et al., CiCP 4:317 (2008)), with the fourth root `b = A^{1/4}` as the
//! unknown: `A = b^4`, `c = k b` and `sqrt(A) = b^2` make both residuals polynomials in `b`,
//!
//! ```text
//! g(b) = b^4 (W2 + 4 k b) - Q,                          g' = 4 b^3 (W2 + 5 k b)
//! R1 h(b) = R1 b^4 (W1 - 4 k b) - (p(b) - p_C),         (R1 h)' = 4 R1 b^3 (W1 - 5 k b) - 2 beta b
//! ```
//! so an iteration costs one division and no square root (the windkessel residual is scaled
//! by R1 so that it needs no division by R1 either).

use super::tube_law::Wall;

const NEWTON_MAX: usize = 50;

/// Relative step in `b` below which Newton stops: the iteration converges quadratically near
/// the (simple, in subcritical flow) root, so the error left after such a step is of order
/// its square, 1e-16 relative: round-off. (The area's relative error is 4 times that.)
const STEP_TOL: f64 = 1e-8;

/// Damped scalar Newton for a root in b > 0 (`f` returns the residual and its derivative).
/// Returns `b`, or, when it fails, the smallest |residual| it reached: where there is no
/// root (an inflow the outgoing characteristic cannot carry) that is the distance of the
/// closest state from satisfying the condition, whereas the last iterate may have wandered
/// far off. (The iteration is repeated to find it, so the common path keeps no record.)
#[inline]
fn newton_root(b: f64, f: impl Fn(f64) -> (f64, f64)) -> Result<f64, f64> {
    iterate::<false>(b, &f).or_else(|_| iterate::<true>(b, &f))
}

/// The iteration of [`newton_root`]; with `TRACK` the error is the smallest |residual|.
#[inline(always)]
fn iterate<const TRACK: bool>(mut b: f64, f: &impl Fn(f64) -> (f64, f64)) -> Result<f64, f64> {
    let mut best = f64::INFINITY;
    for _ in 0..NEWTON_MAX {
        let (r, dr) = f(b);
        if TRACK {
            best = best.min(r.abs());
        }
        if !(r.is_finite() && dr.is_finite()) || dr == 0.0 {
            return Err(best);
        }
        let mut step = r / dr;
        // Keep b (so the area) positive: halve the step until it is.
        while b - step <= 0.0 {
            step *= 0.5;
            if step.abs() < 1e-30 {
                return Err(best);
            }
        }
        b -= step;
        if step.abs() <= STEP_TOL * b {
            return Ok(b);
        }
    }
    Err(best)
}

/// Prescribed-flow inlet. `a_tr, u_tr`: interior trace at x = 0; `q`: inflow [m^3/s].
/// Returns `(A*, u*)`, or the smallest Newton residual [m^3/s] when there is no solution.
#[inline]
pub fn inlet(wall: &Wall, a_tr: f64, u_tr: f64, q: f64) -> Result<(f64, f64), f64> {
    let k = wall.k;
    let b_tr = a_tr.sqrt().sqrt();
    let w2 = u_tr - 4.0 * k * b_tr;
    let b = newton_root(b_tr, |b| {
        let b2 = b * b;
        let kb = k * b;
        (
            b2 * b2 * (w2 + 4.0 * kb) - q,
            4.0 * b2 * b * (w2 + 5.0 * kb),
        )
    })?;
    let b2 = b * b;
    Ok((b2 * b2, w2 + 4.0 * k * b))
}

/// RCR windkessel outlet. `a_tr, u_tr`: interior trace at x = L; `p_c`: capacitor pressure.
/// Returns `(A*, u*)`, or the smallest Newton residual [m^3/s] when Newton fails.
#[inline]
pub fn windkessel(wall: &Wall, a_tr: f64, u_tr: f64, r1: f64, p_c: f64) -> Result<(f64, f64), f64> {
    let k = wall.k;
    let b_tr = a_tr.sqrt().sqrt();
    let w1 = u_tr + 4.0 * k * b_tr;
    // p(b) - p_C = beta b^2 - p_rest.
    let p_rest = p_c - wall.p_ext + wall.beta * wall.sqrt_a0;
    let b = newton_root(b_tr, |b| {
        let b2 = b * b;
        let kb = k * b;
        (
            r1 * b2 * b2 * (w1 - 4.0 * kb) - (wall.beta * b2 - p_rest),
            4.0 * r1 * b2 * b * (w1 - 5.0 * kb) - 2.0 * wall.beta * b,
        )
    })
    .map_err(|r| r / r1)?;
    let b2 = b * b;
    Ok((b2 * b2, w1 - 4.0 * k * b))
}

/// Linear reflection outlet with coefficient `rt` (0 = non-reflecting for small waves).
#[inline]
pub fn reflection(wall: &Wall, a_tr: f64, u_tr: f64, rt: f64) -> (f64, f64) {
    let c0 = wall.c0();
    let w1 = u_tr + 4.0 * wall.wave_speed(a_tr);
    let w2 = -4.0 * c0 - rt * (w1 - 4.0 * c0);
    let u = 0.5 * (w1 + w2);
    let c = 0.125 * (w1 - w2);
    (wall.area_from_wave_speed(c), u)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Reference: the defining relations themselves (flow imposed, W2 kept).
    #[test]
    fn inlet_imposes_the_flow_and_keeps_w2() {
        let w = Wall::new(1.0e6, 5e-4, 0.0, 1050.0);
        let (a_tr, u_tr) = (5.2e-4, 0.1);
        let q = 4e-4;
        let (a, u) = inlet(&w, a_tr, u_tr, q).expect("converges");
        assert!((a * u - q).abs() < 1e-12 * q.abs().max(1e-9));
        let w2 = u_tr - 4.0 * w.wave_speed(a_tr);
        assert!((u - 4.0 * w.wave_speed(a) - w2).abs() < 1e-10);
    }

    /// Reference: Q* = (p(A*) - p_C)/R1 and W1 kept.
    #[test]
    fn windkessel_couples_flow_and_pressure() {
        let w = Wall::new(2.0e7, 1e-5, 0.0, 1050.0);
        let (a_tr, u_tr) = (1.2e-5, 0.3);
        let (r1, p_c) = (1e9, 8000.0);
        let (a, u) = windkessel(&w, a_tr, u_tr, r1, p_c).expect("converges");
        assert!((a * u - (w.pressure(a) - p_c) / r1).abs() < 1e-12);
        let w1 = u_tr + 4.0 * w.wave_speed(a_tr);
        assert!((u + 4.0 * w.wave_speed(a) - w1).abs() < 1e-10);
    }

    /// Reference: an outflow beyond the largest the outgoing characteristic carries has no
    /// inlet state: min_b b^4 (W2 + 4 k b) = b*^4 W2 / 5 at b* = -W2 / (5 k) (W2 < 0). The
    /// reported residual is the smallest |A u - Q| reached, so at least the gap to that
    /// minimum and, as Newton passes near it, not far above.
    #[test]
    fn impossible_inlet_reports_the_gap_to_the_largest_outflow() {
        let w = Wall::new(1.0e6, 3e-4, 0.0, 1050.0);
        let (a_tr, u_tr) = (3e-4, 0.0);
        let w2 = u_tr - 4.0 * w.wave_speed(a_tr);
        let b_star = -w2 / (5.0 * w.k);
        let q_min = b_star.powi(4) * w2 / 5.0;
        let q = 2.0 * q_min;
        let gap = q_min - q;
        let r = inlet(&w, a_tr, u_tr, q).expect_err("no inlet state");
        assert!(
            r >= gap * (1.0 - 1e-9) && r < 2.0 * gap,
            "residual {r:.4e}, gap {gap:.4e}"
        );
    }
}
