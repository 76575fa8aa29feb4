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
//! §2.1.2; Alastruey et al., CiCP 4:317 (2008)).

use super::tube_law::Wall;

const NEWTON_MAX: usize = 50;

/// Damped scalar Newton for a root in A > 0. Returns `(A, |residual|)`, or the last
/// residual when it fails.
#[inline]
fn newton_area(mut a: f64, scale: f64, f: impl Fn(f64) -> (f64, f64)) -> Result<(f64, f64), f64> {
    let mut last = f64::INFINITY;
    for _ in 0..NEWTON_MAX {
        let (r, dr) = f(a);
        if !(r.is_finite() && dr.is_finite()) || dr == 0.0 {
            return Err(if r.is_finite() { r.abs() } else { last });
        }
        last = r.abs();
        let mut step = r / dr;
        // Keep the area positive: halve the step until it is.
        while a - step <= 0.0 {
            step *= 0.5;
            if step.abs() < 1e-30 {
                return Err(last);
            }
        }
        a -= step;
        if step.abs() <= 1e-13 * a {
            let (r, _) = f(a);
            if r.abs() <= 1e-9 * scale.max(f64::MIN_POSITIVE) || step.abs() <= 1e-15 * a {
                return Ok((a, r.abs()));
            }
        }
    }
    Err(last)
}

/// Prescribed-flow inlet. `a_tr, u_tr`: interior trace at x = 0; `q`: inflow [m^3/s].
/// Returns `(A*, u*)`, or the last Newton residual [m^3/s] when there is no solution.
#[inline]
pub fn inlet(wall: &Wall, a_tr: f64, u_tr: f64, q: f64) -> Result<(f64, f64), f64> {
    let w2 = u_tr - 4.0 * wall.wave_speed(a_tr);
    let k = wall.k;
    let scale = q.abs().max(a_tr * wall.c0() * 1e-3);
    let (a, _) = newton_area(a_tr, scale, |a| {
        let c = k * a.sqrt().sqrt();
        (a * (w2 + 4.0 * c) - q, w2 + 5.0 * c)
    })?;
    Ok((a, w2 + 4.0 * wall.wave_speed(a)))
}

/// RCR windkessel outlet. `a_tr, u_tr`: interior trace at x = L; `p_c`: capacitor pressure.
/// Returns `(A*, u*)`, or the last Newton residual [m^3/s] when Newton fails.
#[inline]
pub fn windkessel(wall: &Wall, a_tr: f64, u_tr: f64, r1: f64, p_c: f64) -> Result<(f64, f64), f64> {
    let w1 = u_tr + 4.0 * wall.wave_speed(a_tr);
    let k = wall.k;
    let inv_r1 = 1.0 / r1;
    let scale = a_tr * wall.c0() * 1e-3 + (wall.pressure(a_tr) - p_c).abs() * inv_r1;
    let (a, _) = newton_area(a_tr, scale, |a| {
        let sa = a.sqrt();
        let c = k * sa.sqrt();
        let p = wall.p_ext + wall.beta * (sa - wall.sqrt_a0);
        (
            a * (w1 - 4.0 * c) - (p - p_c) * inv_r1,
            w1 - 5.0 * c - wall.beta * 0.5 / sa * inv_r1,
        )
    })?;
    Ok((a, w1 - 4.0 * wall.wave_speed(a)))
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
}
