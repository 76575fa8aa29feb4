//! Separation of pressure into forward and backward travelling waves (Parker & Jones 1990).
//!
//! Along the characteristics of the 1D equations the pressure and velocity increments of a
//! simple (one-way) wave satisfy `dP = +- rho c dU` (the water-hammer relation), with `c` the
//! *local* wave speed. Splitting each increment of a measured pair `(p(t), u(t))` into the two
//! directions gives
//!
//! ```text
//! dP_f = (dP + rho c dU) / 2,         dP_b = (dP - rho c dU) / 2,
//! c    = c(A(t)) = sqrt(beta sqrt(A(t)) / (2 rho))     (tube law at each instant)
//! ```
//!
//! Discretely, over a sample interval `[t_{k-1}, t_k]`, `dP = p_k - p_{k-1}`,
//! `dU = u_k - u_{k-1}` and `c` is the interval mean `(c_{k-1} + c_k)/2` (the trapezoid rule of
//! the Stieltjes integral `int rho c dU`). The increments are summed from the first sample,
//! and the integration constants are chosen so that each separated wave has a cycle mean (time
//! average, trapezoid rule) equal to half the cycle-mean pressure:
//!
//! ```text
//! P_f(t) = pbar/2 + S_f(t) - mean(S_f),    S_f(t_k) = sum_{j<=k} dP_f,j     (same for P_b)
//! ```
//!
//! With this choice `P_f + P_b = p` at every sample (both sides differ from `p(t_0)` by the
//! same sums, and their means agree). The amplitudes reported are `P_f = max - min` of the
//! forward wave and `P_b = max - min` of the backward wave over the cycle; the reflection
//! magnitude is `RM = P_b / P_f` (Brault et al. 2017, eq. for RM). The amplitudes do not
//! depend on the integration constants.
//!
//! ## A smooth reading of RM
//!
//! `max - min` is not a smooth function of the model's parameters: where a wave has two peaks
//! of about equal height, the argmax jumps from one to the other as a parameter moves, and
//! the amplitude has a kink there (the maximum of two smooth functions). A polynomial chaos
//! converges only algebraically on a kink (`examples/rm_kinks.rs`). The ratio of the waves'
//! RMS amplitudes about their cycle means has no max in it:
//!
//! ```text
//! RM_rms = sqrt(< (P_b - <P_b>)^2 >) / sqrt(< (P_f - <P_f>)^2 >),   <.> time mean (trapezoid)
//! ```
//!
//! It equals RM whenever the backward wave is a scaled, delayed copy of the forward one
//! (`P_b(t) = k P_f(t - tau) + const` on the periodic cycle: both ratios are `k`), and differs
//! where the shapes differ ([`Separation::rms_reflection_magnitude`]; an option, not the
//! paper's definition).
//!
//! ## Reference
//! K. H. Parker and C. J. H. Jones, "Forward and backward running waves in the arteries:
//! analysis using the method of characteristics", J. Biomech. Eng. 112:322-326 (1990).

use super::{max_min, time_mean};
use serde::Serialize;

/// The separated forward and backward pressure waves of one cycle.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Separation {
    /// Forward wave P_f(t) [Pa], one value per input sample.
    pub forward: Vec<f64>,
    /// Backward wave P_b(t) [Pa].
    pub backward: Vec<f64>,
    /// Amplitude max - min of the forward wave [Pa].
    pub forward_amplitude: f64,
    /// Amplitude max - min of the backward wave [Pa].
    pub backward_amplitude: f64,
}

impl Separation {
    /// Reflection magnitude RM = P_b / P_f (NaN when there is no forward wave).
    pub fn reflection_magnitude(&self) -> f64 {
        if self.forward_amplitude > 0.0 {
            self.backward_amplitude / self.forward_amplitude
        } else {
            f64::NAN
        }
    }

    /// The smooth reading `RM_rms` (module docs) for the sample times `t` [s] of the
    /// separation (NaN when the forward wave is constant).
    pub fn rms_reflection_magnitude(&self, t: &[f64]) -> f64 {
        let rms = |w: &[f64]| {
            let m = time_mean(t, w);
            let dev: Vec<f64> = w.iter().map(|v| (v - m) * (v - m)).collect();
            time_mean(t, &dev).sqrt()
        };
        let f = rms(&self.forward);
        if f > 0.0 {
            rms(&self.backward) / f
        } else {
            f64::NAN
        }
    }
}

/// Separates one cycle of pressure `p` [Pa] and velocity `u` [m/s] sampled at times `t` [s],
/// with the local wave speed `c` [m/s] at each sample and the blood density `rho` [kg/m^3].
/// All slices must have the same length (extra samples of longer slices are ignored).
pub fn separate(t: &[f64], p: &[f64], u: &[f64], c: &[f64], rho: f64) -> Separation {
    let n = t.len().min(p.len()).min(u.len()).min(c.len());
    let mut forward = Vec::with_capacity(n);
    let mut backward = Vec::with_capacity(n);
    if n == 0 {
        return Separation {
            forward,
            backward,
            forward_amplitude: 0.0,
            backward_amplitude: 0.0,
        };
    }
    let (mut sf, mut sb) = (0.0, 0.0);
    forward.push(0.0);
    backward.push(0.0);
    for k in 1..n {
        let dp = p[k] - p[k - 1];
        let rcdu = rho * 0.5 * (c[k] + c[k - 1]) * (u[k] - u[k - 1]);
        sf += 0.5 * (dp + rcdu);
        sb += 0.5 * (dp - rcdu);
        forward.push(sf);
        backward.push(sb);
    }
    let half_mean = 0.5 * time_mean(&t[..n], &p[..n]);
    let (mf, mb) = (time_mean(&t[..n], &forward), time_mean(&t[..n], &backward));
    forward.iter_mut().for_each(|v| *v += half_mean - mf);
    backward.iter_mut().for_each(|v| *v += half_mean - mb);
    let (fmax, fmin) = max_min(&forward);
    let (bmax, bmin) = max_min(&backward);
    Separation {
        forward,
        backward,
        forward_amplitude: fmax - fmin,
        backward_amplitude: bmax - bmin,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    const RHO: f64 = 1050.0;
    const C: f64 = 6.0;

    fn grid(n: usize, period: f64) -> Vec<f64> {
        (0..=n).map(|k| period * k as f64 / n as f64).collect()
    }

    /// Reference: a simple forward wave obeys the water-hammer relation p - p0 = rho c u
    /// (Parker & Jones 1990), so all of dP is forward: P_b = 0 and P_f = PP.
    #[test]
    fn pure_forward_wave_has_no_backward_part() {
        let t = grid(400, 0.8);
        let p: Vec<f64> = t
            .iter()
            .map(|&s| 1.2e4 + 2.0e3 * (2.0 * PI * s / 0.8).sin().powi(3))
            .collect();
        let u: Vec<f64> = p.iter().map(|&v| (v - 1.2e4) / (RHO * C)).collect();
        let c = vec![C; t.len()];
        let s = separate(&t, &p, &u, &c, RHO);
        let (mx, mn) = max_min(&p);
        assert!(
            s.backward_amplitude < 1e-9 * (mx - mn),
            "{}",
            s.backward_amplitude
        );
        assert!(((s.forward_amplitude - (mx - mn)) / (mx - mn)).abs() < 1e-12);
        // P_f + P_b = p, and each has half the mean pressure as its mean.
        for ((f, b), pk) in s.forward.iter().zip(&s.backward).zip(&p) {
            assert!((f + b - pk).abs() < 1e-9 * pk);
        }
        let pm = time_mean(&t, &p);
        assert!((time_mean(&t, &s.forward) - 0.5 * pm).abs() < 1e-9 * pm);
        assert!((time_mean(&t, &s.backward) - 0.5 * pm).abs() < 1e-9 * pm);
    }

    /// Reference: the two readings of RM agree when the backward wave is a scaled, delayed copy
    /// of the forward one (`P_b(t) = k P_f(t - tau)`, periodic): both are k, here 0.35 with a
    /// skewed two-harmonic pulse and tau = 0.3 T on a uniform grid of one period (the
    /// trapezoid rule is exact for its trigonometric polynomials). Tolerance 1e-9: max - min
    /// is sampled, the two waves' extrema falling on the same grid offsets.
    #[test]
    fn readings_agree_for_a_delayed_copy() {
        let (period, n, k) = (1.0, 1000, 0.35);
        let t = grid(n, period);
        let w = 2.0 * PI / period;
        let pulse = |s: f64| 1.0e3 * ((w * s).sin() + 0.4 * (2.0 * w * s + 0.7).sin());
        let fw: Vec<f64> = t.iter().map(|&s| pulse(s)).collect();
        let bw: Vec<f64> = t.iter().map(|&s| k * pulse(s - 0.3 * period)).collect();
        let p: Vec<f64> = fw.iter().zip(&bw).map(|(f, b)| 1.0e4 + f + b).collect();
        let u: Vec<f64> = fw
            .iter()
            .zip(&bw)
            .map(|(f, b)| (f - b) / (RHO * C))
            .collect();
        let s = separate(&t, &p, &u, &vec![C; t.len()], RHO);
        assert!(
            (s.reflection_magnitude() - k).abs() < 1e-9,
            "{}",
            s.reflection_magnitude()
        );
        assert!((s.rms_reflection_magnitude(&t) - k).abs() < 1e-9);
    }

    /// Reference: a simple backward wave obeys p - p0 = -rho c u: P_f = 0 and P_b = PP.
    #[test]
    fn pure_backward_wave_has_no_forward_part() {
        let t = grid(300, 1.0);
        let p: Vec<f64> = t
            .iter()
            .map(|&s| 9.0e3 + 1.5e3 * (-((s - 0.4) / 0.08).powi(2)).exp())
            .collect();
        let u: Vec<f64> = p.iter().map(|&v| -(v - 9.0e3) / (RHO * C)).collect();
        let c = vec![C; t.len()];
        let s = separate(&t, &p, &u, &c, RHO);
        let (mx, mn) = max_min(&p);
        assert!(s.forward_amplitude < 1e-9 * (mx - mn));
        assert!(((s.backward_amplitude - (mx - mn)) / (mx - mn)).abs() < 1e-12);
        assert!(s.reflection_magnitude() > 1e6 || s.forward_amplitude == 0.0);
    }

    /// Reference: linear superposition. With p = p0 + F sin(wt) + B sin(2wt + 1) and
    /// u = (F sin(wt) - B sin(2wt + 1)) / (rho c), the separated waves are exactly the two
    /// sinusoids (amplitudes max - min = 2F and 2B) when c is constant. The discrete
    /// separation is exact for this linear signal up to round-off; the sample grid contains
    /// the extrema of both sinusoids so that max - min is exact too. Tolerance 1e-9 relative
    /// (a wrong sign or factor of the rho c dU term gives errors of order B/F = 0.4).
    #[test]
    fn superposition_recovers_both_amplitudes() {
        let period = 0.9;
        let w = 2.0 * PI / period;
        // Peaks of sin(wt) at t = T/4, of sin(2wt + 1) at 2wt + 1 = pi/2 (mod 2 pi): include
        // those instants exactly so that max - min is exact.
        let mut t = grid(2000, period);
        for tk in [
            0.25 * period,
            0.75 * period,
            (PI / 2.0 - 1.0 + 2.0 * PI) / (2.0 * w),
            (PI / 2.0 - 1.0 + 3.0 * PI) / (2.0 * w),
            (PI / 2.0 - 1.0 + 4.0 * PI) / (2.0 * w),
            (PI / 2.0 - 1.0 + 5.0 * PI) / (2.0 * w),
        ] {
            t.push(tk.rem_euclid(period));
        }
        t.sort_by(f64::total_cmp);
        t.dedup();
        let (f_amp, b_amp) = (2.4e3, 0.9e3);
        let fw = |s: f64| f_amp * (w * s).sin();
        let bw = |s: f64| b_amp * (2.0 * w * s + 1.0).sin();
        let p: Vec<f64> = t.iter().map(|&s| 1.1e4 + fw(s) + bw(s)).collect();
        let u: Vec<f64> = t.iter().map(|&s| (fw(s) - bw(s)) / (RHO * C)).collect();
        let c = vec![C; t.len()];
        let s = separate(&t, &p, &u, &c, RHO);
        let ef = (s.forward_amplitude - 2.0 * f_amp).abs() / (2.0 * f_amp);
        let eb = (s.backward_amplitude - 2.0 * b_amp).abs() / (2.0 * b_amp);
        assert!(
            ef < 1e-9 && eb < 1e-9,
            "forward error {ef:.2e}, backward {eb:.2e}"
        );
        assert!((s.reflection_magnitude() - b_amp / f_amp).abs() < 1e-9);
        // Two sinusoids: both RMS values are amplitude / sqrt(2), the ratio B/F (the added
        // extremum instants make the grid non-uniform; the trapezoid rule is then exact to
        // about (dt w)^2 / 12 ~ 1e-6 relative).
        let rms_rm = s.rms_reflection_magnitude(&t);
        assert!((rms_rm / (b_amp / f_amp) - 1.0).abs() < 1e-5, "{rms_rm}");
        // The waveforms themselves, not only their amplitudes.
        for (k, &tk) in t.iter().enumerate() {
            let pm = 1.1e4 / 2.0;
            assert!((s.forward[k] - pm - fw(tk)).abs() < 1e-6 * f_amp);
            assert!((s.backward[k] - pm - bw(tk)).abs() < 1e-6 * f_amp);
        }
    }
}
