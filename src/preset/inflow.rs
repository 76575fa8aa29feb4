//! The `[inflow.*]` tables.

use super::raw::{RawFourier, RawInflow, RawStevens, RawTable};
use super::validate::{list, Res, Shown, Validator};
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
                format!(
                    "one phase per amplitude ({} amplitudes in {p}.amplitude_{unit})",
                    amp.len()
                ),
            ));
        }
        if !mean.is_finite() {
            return Err(self.invalid(format!("{p}.mean_{unit}"), mean, "a finite number"));
        }
        let named = [
            (format!("amplitude_{unit}"), &amp),
            ("phase_rad".into(), &phase),
        ];
        for (key, xs) in named {
            if let Some(k) = xs.iter().position(|v| !v.is_finite()) {
                return Err(self.invalid(format!("{p}.{key}[{k}]"), xs[k], "finite numbers"));
            }
        }
        let scale = self.fourier_scale((f.inlet_area_m2, f.inlet_radius_m), p, unit)?;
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

    /// The factor from a Fourier series' unit to m^3/s: 1, ml/s -> m^3/s, or the inlet area
    /// (`inlet_area_m2` or `inlet_radius_m`) for a velocity series.
    fn fourier_scale(&self, inlet: (Option<f64>, Option<f64>), p: &str, unit: &str) -> Res<f64> {
        Ok(match unit {
            "m3_s" => 1.0,
            "ml_s" => mls_to_m3s(1.0),
            _ => match inlet {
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
        })
    }

    pub(super) fn table(&self, t: RawTable) -> Res<Inflow> {
        let p = "inflow.table";
        let ts = self.req(t.t_s, &format!("{p}.t_s"), "the sample times in s")?;
        let (q, qkey) = match (t.q_m3_s, t.q_ml_s) {
            (Some(q), None) => (q, "q_m3_s"),
            (None, Some(q)) => (q.into_iter().map(mls_to_m3s).collect(), "q_ml_s"),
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
        self.check_table(&ts, &q, qkey, t.period_s)?;
        // The model checks the same again (its own messages name no keys).
        Table::new(ts, q, t.period_s)
            .map(Inflow::Table)
            .map_err(|e| PresetError::Inflow {
                origin: self.origin.to_string(),
                field: p.to_string(),
                source: e,
            })
    }

    /// The table's arrays and period, each refusal naming its key (`inflow.table.t_s[3]`).
    fn check_table(&self, ts: &[f64], q: &[f64], qkey: &str, period: Option<f64>) -> Res<()> {
        let p = "inflow.table";
        if ts.len() < 2 {
            return Err(self.invalid(format!("{p}.t_s"), list(ts), "at least two sample times"));
        }
        if ts.len() != q.len() {
            return Err(self.invalid(
                format!("{p}.t_s"),
                format!("{} times", ts.len()),
                format!(
                    "one time per flow sample ({} values in {p}.{qkey})",
                    q.len()
                ),
            ));
        }
        if let Some(i) = ts.iter().position(|x| !x.is_finite()) {
            return Err(self.invalid(format!("{p}.t_s[{i}]"), ts[i], "finite times in s"));
        }
        if let Some(i) = ts.windows(2).position(|w| !(w[1] > w[0])) {
            return Err(self.invalid(
                format!("{p}.t_s[{}]", i + 1),
                ts[i + 1],
                format!(
                    "times increasing strictly (after t_s[{i}] = {})",
                    ts[i].shown()
                ),
            ));
        }
        if let Some(i) = q.iter().position(|x| !x.is_finite()) {
            return Err(self.invalid(format!("{p}.{qkey}[{i}]"), q[i], "finite flows"));
        }
        let (first, last) = (ts[0], ts[ts.len() - 1]);
        if let Some(t) = period {
            if !(t.is_finite() && t > first && t >= last) {
                return Err(self.invalid(
                    format!("{p}.period_s"),
                    t,
                    format!(
                        "a period in s after t_s[0] and at least the last sample time {} s",
                        last.shown()
                    ),
                ));
            }
        }
        Ok(())
    }
}
