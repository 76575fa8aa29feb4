//! Writing a [`Setting`]'s value into a scenario (pure: no IO).
//!
//! A point's settings are applied in a fixed order of [`Stage`]s, whatever the order of the
//! inputs in the file, so that each value means the same thing in every case:
//!
//! ```text
//! 1 blood      rho, mu                     (c0 = sqrt(beta sqrt(A0) / (2 rho)) follows rho)
//! 2 geometry   A0 / radius, length factors (beta kept: c0 ~ A0^(1/4))
//! 3 stiffness  beta / c0 factors, then c0_m_s inputs and the [field] (they set beta from c0
//!              with the A0 and rho of stages 1-2)
//! 4 outlets    R1, R2, total-resistance, C factors, total compliance, venous pressure
//! 5 inflow     (T, Qmean, Qmax) first, then the scale, then the time shift
//! ```
//!
//! The outlets are not re-derived from the arteries: an outlet whose R1 was matched to its
//! artery's characteristic impedance by the preset's `[outlets]` rule keeps that R1 when the
//! artery's wall or radius changes (as for a `c0_m_s` input).

use super::setting::{OutletFactor, Setting, VesselFactor};
use crate::inflow::{Inflow, InflowError, Table};
use crate::network::{Outlet, Stiffness, Vessel};
use crate::preset::Scenario;
use crate::units::{mmhg_to_pa, PA_PER_MMHG};

/// When a setting is applied (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Stage {
    Blood,
    Geometry,
    Stiffness,
    Outlets,
    Inflow,
}

impl Setting {
    /// The stage at which the setting is applied.
    pub fn stage(&self) -> Stage {
        match self {
            Setting::BloodViscosity | Setting::BloodDensity => Stage::Blood,
            Setting::Vessel { factor, .. } => match factor {
                VesselFactor::A0 | VesselFactor::Radius | VesselFactor::Length => Stage::Geometry,
                VesselFactor::Beta | VesselFactor::C0 => Stage::Stiffness,
            },
            Setting::Outlet { .. } | Setting::PeripheralCompliance | Setting::VenousPressure => {
                Stage::Outlets
            }
            Setting::InflowScale | Setting::InflowShift => Stage::Inflow,
        }
    }
}

/// Why a setting's value could not be written (a failed sample; the loader refuses the ranges
/// that would always fail, so this is the point's own reason).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ApplyError {
    #[error("{name} = {value} is not allowed: {allowed}")]
    Value {
        name: &'static str,
        value: f64,
        allowed: String,
    },
    #[error("inflow_scale: {0}")]
    Inflow(#[source] InflowError),
    #[error("inflow_shift_s needs a table or Fourier inflow; the scenario's is a Stevens inflow")]
    Shift,
}

/// Writes the value `x` (in [`Setting::unit`]) of `s` into `sc`.
pub fn apply(sc: &mut Scenario, s: &Setting, x: f64) -> Result<(), ApplyError> {
    if !s.domain().admits(x) {
        return Err(ApplyError::Value {
            name: s.name(),
            value: x,
            allowed: format!("a value {}", s.domain().describe()),
        });
    }
    let net = &mut sc.network;
    match s {
        Setting::BloodViscosity => net.blood.mu = 1e-3 * x,
        Setting::BloodDensity => net.blood.rho = x,
        Setting::Vessel { factor, target } => {
            for &k in &target.members {
                scale_vessel(&mut net.vessels[k], *factor, x);
            }
        }
        Setting::Outlet { factor, target } => {
            for &k in &target.members {
                scale_outlet(&mut net.outlets[k].1, *factor, x)?;
            }
        }
        Setting::PeripheralCompliance => {
            let total = net.peripheral_compliance();
            let f = x * 1e-6 / PA_PER_MMHG / total;
            for (_, o) in &mut net.outlets {
                scale_outlet(o, OutletFactor::C, f)?;
            }
        }
        Setting::VenousPressure => {
            for (_, o) in &mut net.outlets {
                match o {
                    Outlet::Windkessel { p_venous, .. }
                    | Outlet::Windkessel4 { p_venous, .. }
                    | Outlet::Resistance { p_venous, .. } => *p_venous = mmhg_to_pa(x),
                    Outlet::Reflection { .. } => {}
                }
            }
        }
        Setting::InflowScale => sc.inflow = scaled(&sc.inflow, x)?,
        Setting::InflowShift => sc.inflow = shifted(&sc.inflow, x)?,
    }
    Ok(())
}

/// One artery's wall or geometry times `f`.
fn scale_vessel(v: &mut Vessel, factor: VesselFactor, f: f64) {
    match factor {
        VesselFactor::Beta => v.stiffness.scale(f),
        VesselFactor::C0 => v.stiffness.scale(f * f),
        VesselFactor::A0 => {
            v.a0_in_m2 *= f;
            v.a0_out_m2 *= f;
        }
        VesselFactor::Radius => {
            v.a0_in_m2 *= f * f;
            v.a0_out_m2 *= f * f;
        }
        VesselFactor::Length => {
            v.length_m *= f;
            // The wall profile stretches with the artery: beta at x' = f x is beta(x).
            match &mut v.stiffness {
                Stiffness::Uniform(_) => {}
                Stiffness::Table { x_m, .. } => x_m.iter_mut().for_each(|x| *x *= f),
                Stiffness::Logistic {
                    x1_m,
                    x2_m,
                    k_per_m,
                    ..
                } => {
                    *x1_m *= f;
                    *x2_m *= f;
                    *k_per_m /= f;
                }
            }
        }
    }
}

/// One outlet's R1, R2, total resistance or C times `f` (the loader has checked the model has
/// the quantity; a model without it is refused here too).
fn scale_outlet(o: &mut Outlet, factor: OutletFactor, f: f64) -> Result<(), ApplyError> {
    if let Some(why) = factor.refuses(o) {
        return Err(ApplyError::Value {
            name: factor.name(),
            value: f,
            allowed: why.to_string(),
        });
    }
    let low = factor.lower_limit(o);
    if !(f > low) {
        return Err(ApplyError::Value {
            name: factor.name(),
            value: f,
            allowed: format!("a factor > R1 / (R1 + R2) = {low} (R2 must stay > 0)"),
        });
    }
    match (factor, o) {
        (OutletFactor::R1, Outlet::Windkessel { r1, .. } | Outlet::Windkessel4 { r1, .. }) => {
            *r1 *= f
        }
        (OutletFactor::R2, Outlet::Windkessel { r2, .. } | Outlet::Windkessel4 { r2, .. }) => {
            *r2 *= f
        }
        (OutletFactor::RTotal, Outlet::Windkessel { r1, r2, .. }) => *r2 = f * (*r1 + *r2) - *r1,
        (OutletFactor::RTotal, Outlet::Windkessel4 { r2, .. }) => *r2 *= f,
        (OutletFactor::RTotal, Outlet::Resistance { r, .. }) => *r *= f,
        (OutletFactor::C, Outlet::Windkessel { c, .. } | Outlet::Windkessel4 { c, .. }) => *c *= f,
        (
            OutletFactor::R1 | OutletFactor::R2 | OutletFactor::C,
            Outlet::Resistance { .. } | Outlet::Reflection { .. },
        )
        | (OutletFactor::RTotal, Outlet::Reflection { .. }) => {}
    }
    Ok(())
}

/// The inflow times `f`: the Stevens inflow with Qmean and Qmax times f (the same phase),
/// a table's samples, a Fourier series' mean and amplitudes.
fn scaled(inflow: &Inflow, f: f64) -> Result<Inflow, ApplyError> {
    Ok(match inflow {
        Inflow::Stevens(s) => Inflow::Stevens(
            s.with_values(None, Some(f * s.q_mean), Some(f * s.q_max))
                .map_err(ApplyError::Inflow)?,
        ),
        Inflow::Table(t) => {
            let mut t = t.clone();
            t.q.iter_mut().for_each(|q| *q *= f);
            Inflow::Table(t)
        }
        Inflow::Fourier(s) => {
            let mut s = s.clone();
            s.mean *= f;
            s.harmonics.iter_mut().for_each(|(a, _)| *a *= f);
            Inflow::Fourier(s)
        }
    })
}

/// The inflow delayed by `tau` [s]: `Q'(t) = Q(t - tau)`.
///
/// A table's samples move to `(t_k + tau) mod T`, with one more sample at t = 0 (the value
/// `Q(-tau)`), so that the periodic piecewise-linear function is reproduced exactly; a Fourier
/// series' phases become `phi_k - 2 pi k tau / T`.
fn shifted(inflow: &Inflow, tau: f64) -> Result<Inflow, ApplyError> {
    match inflow {
        Inflow::Stevens(_) => Err(ApplyError::Shift),
        Inflow::Fourier(s) => {
            let mut s = s.clone();
            let w = 2.0 * std::f64::consts::PI * tau / s.period_s;
            for (k, (_, ph)) in s.harmonics.iter_mut().enumerate() {
                *ph -= (k as f64 + 1.0) * w;
            }
            Ok(Inflow::Fourier(s))
        }
        Inflow::Table(t) => {
            let p = t.period_s;
            let mut pts: Vec<(f64, f64)> = t
                .t_s
                .iter()
                .zip(&t.q)
                .map(|(&ti, &qi)| ((ti + tau).rem_euclid(p), qi))
                .filter(|(ti, _)| *ti > 0.0 && *ti < p)
                .collect();
            pts.push((0.0, t.flow(-tau)));
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            pts.dedup_by(|a, b| a.0 == b.0);
            let (ts, qs): (Vec<f64>, Vec<f64>) = pts.into_iter().unzip();
            Table::new(ts, qs, Some(p))
                .map(Inflow::Table)
                .map_err(ApplyError::Inflow)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shifted_table_is_the_delayed_function() {
        // Reference: Q'(t) = Q(t - tau) exactly for a periodic piecewise-linear table (the
        // shifted table holds every breakpoint of the delayed function).
        let t = Table::new(
            vec![0.1, 0.3, 0.5, 0.7],
            vec![1.0, 4.0, -2.0, 3.0],
            Some(1.0),
        )
        .expect("table");
        let orig = Inflow::Table(t);
        for tau in [0.05, 0.25, -0.4, 1.3] {
            let s = shifted(&orig, tau).expect("shift");
            for k in 0..200 {
                let x = k as f64 / 199.0;
                let (a, b) = (s.flow(x), orig.flow(x - tau));
                assert!((a - b).abs() <= 1e-12, "tau {tau}, t {x}: {a} vs {b}");
            }
        }
    }

    #[test]
    fn scaled_stevens_keeps_its_phase() {
        // Reference: Q = K Qmean sin^n cos(theta - phi) is linear in (Qmean, Qmax) at a fixed
        // ratio, so 1.2 Q(t) is the scaled inflow to rounding (1e-12 relative).
        let s = crate::inflow::Stevens::new(0.8, 1e-4, 5e-4, 13).expect("stevens");
        let orig = Inflow::Stevens(s);
        let sc = scaled(&orig, 1.2).expect("scale");
        for k in 0..50 {
            let t = 0.8 * k as f64 / 50.0;
            let (a, b) = (sc.flow(t), 1.2 * orig.flow(t));
            assert!((a - b).abs() <= 1e-12 * 5e-4, "t {t}: {a} vs {b}");
        }
    }
}
