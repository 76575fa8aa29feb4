//! Post-processing of a run: wave separation and the per-artery quantities of interest
//! (SPEC §5; Brault, Dumas & Lucor 2017, §3.3 and eq. for PP, AD, RM).
//!
//! Everything here works on the last computed cycle of a [`crate::solver::Simulation`], in SI
//! units (Pa, m^2, m/s, m^3/s). Time samples need not be uniform (the solver's step is
//! stretched to end every cycle on a step), so every cycle mean is a trapezoid-rule time
//! average.

pub mod physiology;
pub mod qoi;
pub mod wave_separation;

pub use physiology::{physiology, Physiology};
pub use qoi::{
    network_quantities, point_quantities, ArteryQuantities, Qoi, Quantities, AF_REFERENCE_ID,
};
pub use wave_separation::{separate, Separation};

/// Time average of `v` over `[t_0, t_n]` by the trapezoid rule; the plain mean when the time
/// span is zero.
pub fn time_mean(t: &[f64], v: &[f64]) -> f64 {
    let n = t.len().min(v.len());
    if n == 0 {
        return f64::NAN;
    }
    let span = t[n - 1] - t[0];
    if n < 2 || span <= 0.0 {
        return v[..n].iter().sum::<f64>() / n as f64;
    }
    let integral: f64 = (1..n)
        .map(|k| 0.5 * (v[k] + v[k - 1]) * (t[k] - t[k - 1]))
        .sum();
    integral / span
}

/// `(max, min)` of a series (NaN-free input assumed; `(-inf, inf)` for an empty one).
pub fn max_min(v: &[f64]) -> (f64, f64) {
    v.iter()
        .fold((f64::NEG_INFINITY, f64::INFINITY), |(mx, mn), &x| {
            (mx.max(x), mn.min(x))
        })
}
