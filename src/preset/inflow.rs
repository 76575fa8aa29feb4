//! The `[inflow.*]` tables.

use super::raw::{RawFourier, RawInflow, RawStevens, RawTable};
use super::validate::{Res, Validator};
use super::PresetError;
use crate::inflow::{Fourier, Inflow, InflowError, Stevens, Table};
use crate::units::mls_to_m3s;

impl Validator<'_> {
    pub(super) fn inflow(&self, raw: Option<RawInflow>) -> Res<Inflow> {
        let raw = self.req(
            raw,
            "inflow",
            "one of [inflow.stevens], [inflow.fourier], [inflow.table]",
        )?;
        match raw {
            RawInflow::Stevens(s) => self.stevens(s),
            RawInflow::Fourier(f) => self.fourier(f),
            RawInflow::Table(t) => self.table(t),
        }
    }

    pub(super) fn stevens(&self, s: RawStevens) -> Res<Inflow> {
        let p = "inflow.stevens";
        let period = self.req(s.period_s, &format!("{p}.period_s"), "the period in s")?;
        let qmean = self.req(
            s.q_mean_ml_s,
            &format!("{p}.q_mean_ml_s"),
            "the mean flow in ml/s",
        )?;
        let qmax = self.req(
            s.q_max_ml_s,
            &format!("{p}.q_max_ml_s"),
            "the peak flow in ml/s",
        )?;
        let n = s.n.unwrap_or(Stevens::DEFAULT_N);
        match Stevens::new(period, mls_to_m3s(qmean), mls_to_m3s(qmax), n) {
            Ok(st) => Ok(Inflow::Stevens(st)),
            Err(InflowError::OutOfRange {
                field,
                value,
                allowed,
            }) => Err(self.invalid(format!("{p}.{field}"), value, allowed)),
            Err(e) => Err(PresetError::Inflow {
                origin: self.origin.to_string(),
                field: format!("{p}.q_max_ml_s = {qmax} (q_mean_ml_s = {qmean}, n = {n})"),
                source: e,
            }),
        }
    }

    pub(super) fn fourier(&self, f: RawFourier) -> Res<Inflow> {
        let p = "inflow.fourier";
        let period = self.positive(
            f.period_s,
            &format!("{p}.period_s"),
            "a positive period in s",
        )?;
        let sets = [
            (f.mean_m3_s, f.amplitude_m3_s, "m3_s"),
            (f.mean_ml_s, f.amplitude_ml_s, "ml_s"),
            (
                f.mean_velocity_m_s,
                f.amplitude_velocity_m_s,
                "velocity_m_s",
            ),
        ];
        let given: Vec<_> = sets
            .into_iter()
            .filter(|(m, a, _)| m.is_some() || a.is_some())
            .collect();
        let expected = "the coefficients in one unit: mean_m3_s + amplitude_m3_s, \
                        mean_ml_s + amplitude_ml_s, or mean_velocity_m_s + amplitude_velocity_m_s";
        let (mean, amp, unit) = match given.len() {
            0 => return Err(self.missing(format!("{p}.mean_m3_s"), expected)),
            1 => given
                .into_iter()
                .next()
                .ok_or_else(|| self.missing(p, expected))?,
            _ => {
                let units: Vec<&str> = given.iter().map(|g| g.2).collect();
                return Err(self.invalid(format!("{p}.mean_*"), units.join(" and "), expected));
            }
        };
        let mean = self.req(mean, &format!("{p}.mean_{unit}"), "the mean term a0")?;
        let amp = self.req(amp, &format!("{p}.amplitude_{unit}"), "the amplitudes a_k")?;
        let phase = self.req(
            f.phase_rad,
            &format!("{p}.phase_rad"),
            "the phases phi_k in rad",
        )?;
        if phase.len() != amp.len() {
            return Err(self.invalid(
                format!("{p}.phase_rad"),
                format!("{} phases", phase.len()),
                format!("one phase per amplitude ({} amplitudes)", amp.len()),
            ));
        }
        for (k, v) in amp.iter().chain(phase.iter()).enumerate() {
            if !v.is_finite() {
                return Err(self.invalid(format!("{p} coefficient #{k}"), *v, "finite numbers"));
            }
        }
        let scale = match unit {
            "m3_s" => 1.0,
            "ml_s" => mls_to_m3s(1.0),
            _ => match (f.inlet_area_m2, f.inlet_radius_m) {
                (Some(a), None) => {
                    self.check_positive(a, &format!("{p}.inlet_area_m2"), "a positive area in m^2")?
                }
                (None, Some(r)) => {
                    let r = self.check_positive(
                        r,
                        &format!("{p}.inlet_radius_m"),
                        "a positive radius in m",
                    )?;
                    std::f64::consts::PI * r * r
                }
                (None, None) => {
                    return Err(self.missing(
                        format!("{p}.inlet_area_m2"),
                        "the inlet area (inlet_area_m2 or inlet_radius_m) for a velocity series",
                    ))
                }
                (Some(a), Some(_)) => {
                    return Err(self.invalid(
                        format!("{p}.inlet_area_m2"),
                        a,
                        "either inlet_area_m2 or inlet_radius_m, not both",
                    ))
                }
            },
        };
        if unit != "velocity_m_s" && (f.inlet_area_m2.is_some() || f.inlet_radius_m.is_some()) {
            return Err(self.invalid(
                format!("{p}.inlet_area_m2"),
                "given",
                "an inlet area only with a velocity series (mean_velocity_m_s)",
            ));
        }
        Ok(Inflow::Fourier(Fourier {
            period_s: period,
            mean: mean * scale,
            harmonics: amp
                .iter()
                .zip(phase.iter())
                .map(|(a, ph)| (a * scale, *ph))
                .collect(),
        }))
    }

    pub(super) fn table(&self, t: RawTable) -> Res<Inflow> {
        let p = "inflow.table";
        let ts = self.req(t.t_s, &format!("{p}.t_s"), "the sample times in s")?;
        let q = match (t.q_m3_s, t.q_ml_s) {
            (Some(q), None) => q,
            (None, Some(q)) => q.into_iter().map(mls_to_m3s).collect(),
            (None, None) => {
                return Err(
                    self.missing(format!("{p}.q_m3_s"), "the flow samples (q_m3_s or q_ml_s)")
                )
            }
            (Some(_), Some(_)) => {
                return Err(self.invalid(
                    format!("{p}.q_ml_s"),
                    "given with q_m3_s",
                    "either q_m3_s or q_ml_s",
                ))
            }
        };
        Table::new(ts, q, t.period_s)
            .map(Inflow::Table)
            .map_err(|e| PresetError::Inflow {
                origin: self.origin.to_string(),
                field: p.to_string(),
                source: e,
            })
    }
}
