//! Upwind interface states from the characteristic variables.
//!
//! At an interface between a left state `(A_l, u_l)` and a right state `(A_r, u_r)` of the same
//! wall (beta and A0 continuous), in subcritical flow the forward invariant comes from the left
//! and the backward invariant from the right:
//!
//! ```text
//! W1 = u_l + 4 c(A_l),   W2 = u_r - 4 c(A_r)
//! u* = (W1 + W2) / 2,    c* = (W1 - W2) / 8,    A* = A(c*)
//! ```
//! This is the exact solution of the Riemann problem when both waves are rarefactions and a
//! second-order-accurate approximation otherwise (Sherwin et al., J. Eng. Math. 2003, §3.3;
//! Brault et al. 2017 report no difference between it, the exact and the Roe solvers under
//! physiological conditions). The flux is `F(A*, u*) = (A* u*, u*^2/2 + p(A*)/rho)`.

use super::tube_law::Wall;

/// Upwind state `(A*, u*)` at an interior interface.
#[inline]
pub fn upwind(wall: &Wall, al: f64, ul: f64, ar: f64, ur: f64) -> (f64, f64) {
    let w1 = ul + 4.0 * wall.wave_speed(al);
    let w2 = ur - 4.0 * wall.wave_speed(ar);
    let u = 0.5 * (w1 + w2);
    let c = 0.125 * (w1 - w2);
    (wall.area_from_wave_speed(c), u)
}

/// The physical flux at the area whose wave speed is `c` (the upwind state's), without the
/// square root of the pressure: `sqrt(A) = c^2 / k^2`.
#[inline]
pub fn flux_at_wave_speed(wall: &Wall, inv_rho: f64, c: f64, u: f64) -> (f64, f64) {
    let s = c * c / (wall.k * wall.k);
    let p = wall.p_ext + wall.beta * (s - wall.sqrt_a0);
    (s * s * u, 0.5 * u * u + p * inv_rho)
}

/// The physical flux `(A u, u^2/2 + p/rho)` at `(a, u)`.
#[inline]
pub fn flux(wall: &Wall, inv_rho: f64, a: f64, u: f64) -> (f64, f64) {
    (a * u, 0.5 * u * u + wall.pressure(a) * inv_rho)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Reference: consistency, F*(U, U) = F(U), and invariance of W1 (from the left) and W2
    /// (from the right) through the upwind state.
    #[test]
    fn upwind_state_is_consistent_and_keeps_the_invariants() {
        let w = Wall::new(1.0e6, 5e-4, 0.0, 1050.0);
        let (a, u) = upwind(&w, 6e-4, 0.3, 6e-4, 0.3);
        assert!((a - 6e-4).abs() < 1e-16 && (u - 0.3).abs() < 1e-14);
        let (al, ul, ar, ur) = (6.1e-4, 0.2, 5.7e-4, -0.1);
        let (a, u) = upwind(&w, al, ul, ar, ur);
        let w1 = ul + 4.0 * w.wave_speed(al);
        let w2 = ur - 4.0 * w.wave_speed(ar);
        assert!((u + 4.0 * w.wave_speed(a) - w1).abs() < 1e-12);
        assert!((u - 4.0 * w.wave_speed(a) - w2).abs() < 1e-12);
    }
}
