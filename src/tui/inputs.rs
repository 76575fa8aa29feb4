//! A case's inputs as the workbench shows them (`?`, the scan pane): the name, what the input
//! sets (its `parameter` and target as a case file writes them), its unit and distribution.

use crate::study::case::{Case, Parameter, Setting};
use crate::uq::Distribution;

/// One input of a case.
#[derive(Clone, Debug, PartialEq)]
pub struct InputInfo {
    pub name: String,
    /// The `parameter` and its target as written in a case file (`r_total_factor group =
    /// "left lower limb"`).
    pub parameter: String,
    /// The unit of its values (`1` for factors).
    pub unit: String,
    pub distribution: Distribution,
}

impl InputInfo {
    /// Every input of `case`, in the case's order (the grid's dimensions).
    pub fn of_case(case: &Case) -> Vec<InputInfo> {
        case.inputs
            .iter()
            .map(|i| InputInfo {
                name: i.name.clone(),
                parameter: parameter_text(&i.parameter),
                unit: i.parameter.unit().to_string(),
                distribution: i.distribution,
            })
            .collect()
    }

    /// The distribution and its parameters, then the range of the grid's points, in the
    /// input's unit: `uniform [0.688, 1.032] s`, `lognormal mean 1, std 0.2 · grid [0.41,
    /// 2.3]`.
    pub fn describe(&self) -> String {
        let u = if self.unit == "1" {
            String::new()
        } else {
            format!(" {}", self.unit)
        };
        let d = &self.distribution;
        let body = match *d {
            Distribution::Uniform { a, b } => format!("uniform [{}, {}]{u}", sig(a), sig(b)),
            Distribution::Normal { mean, std } => {
                format!("normal mean {}, std {}{u}", sig(mean), sig(std))
            }
            Distribution::TruncatedNormal { mean, std, a, b } => format!(
                "truncated normal mean {}, std {} on [{}, {}]{u}",
                sig(mean),
                sig(std),
                sig(a),
                sig(b)
            ),
            Distribution::Lognormal { .. } => {
                format!("lognormal mean {}, std {}{u}", sig(d.mean()), sig(d.std()))
            }
            Distribution::Beta { p, q, a, b } => {
                format!(
                    "beta({}, {}) on [{}, {}]{u}",
                    sig(p),
                    sig(q),
                    sig(a),
                    sig(b)
                )
            }
        };
        match d {
            Distribution::Normal { .. } | Distribution::Lognormal { .. } => {
                let (lo, hi) = d.support();
                format!("{body} · grid [{}, {}]", sig(lo), sig(hi))
            }
            Distribution::Uniform { .. }
            | Distribution::TruncatedNormal { .. }
            | Distribution::Beta { .. } => body,
        }
    }
}

/// `x` to 4 significant digits, without trailing zeros (`0.688`, `650`, `1.2e-5`).
pub fn sig(x: f64) -> String {
    if !x.is_finite() {
        return format!("{x}");
    }
    if x == 0.0 {
        return "0".into();
    }
    let e = x.abs().log10().floor() as i32;
    if !(-4..5).contains(&e) {
        let s = format!("{x:.3e}");
        return match s.split_once('e') {
            Some((m, exp)) if m.contains('.') => {
                format!("{}e{exp}", m.trim_end_matches('0').trim_end_matches('.'))
            }
            _ => s,
        };
    }
    let decimals = (3 - e).max(0) as usize;
    let s = format!("{x:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// What an input sets, as a case file writes it.
fn parameter_text(p: &Parameter) -> String {
    match p {
        Parameter::Period => "period_s".into(),
        Parameter::QMean => "q_mean_ml_s".into(),
        Parameter::QMax => "q_max_ml_s".into(),
        Parameter::C0 { id, .. } => format!("c0_m_s artery = {id}"),
        Parameter::KlMode { mode } => format!("kl_mode {}", mode + 1),
        Parameter::Setting(s) => match s {
            Setting::Vessel { target, .. } | Setting::Outlet { target, .. } => {
                format!("{} {}", s.name(), target.scope.written())
            }
            Setting::PeripheralCompliance
            | Setting::VenousPressure
            | Setting::BloodViscosity
            | Setting::BloodDensity
            | Setting::InflowScale
            | Setting::InflowShift => s.name().to_string(),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sig_keeps_four_significant_digits() {
        // Reference: the decimal expansions written by hand.
        assert_eq!(sig(0.688_000_000_000_000_1), "0.688");
        assert_eq!(sig(650.0), "650");
        assert_eq!(sig(0.412_345), "0.4123");
        assert_eq!(sig(1.2e-5), "1.2e-5");
        assert_eq!(sig(-2.5), "-2.5");
        assert_eq!(sig(123_456.0), "1.235e5");
    }
}
