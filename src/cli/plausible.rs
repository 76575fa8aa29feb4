//! Physiologically plausible values of the model's inflow and stiffness options (`run
//! --period-s`, `--q-mean-ml-s`, `--q-max-ml-s`; `scan --param`): a value outside its range is
//! refused before anything runs, naming the value, the range and, when the value would be in
//! range in another common unit, that unit (`--period-s 860` is 0.86 s typed in ms). `--force`
//! runs it anyway; the solver's own bounds (`preset::budget`) still apply.
//!
//! The ranges are those of the scan's parameters ([`ScanParam::range`], one place for them):
//!
//! ```text
//! T      0.3 - 2 s       heart rate 30 - 200 beats/min
//! Qmean  20 - 300 ml/s   cardiac output 1.2 - 18 l/min
//! Qmax   100 - 2000 ml/s peak aortic flow
//! factor 0.2 - 5         stiffness factor on beta (c0 times 0.45 - 2.2)
//! ```

use crate::study::scan::ScanParam;

/// The unit a value of `p` is written in, as the options take it.
fn unit(p: ScanParam) -> &'static str {
    match p {
        ScanParam::Period => "s",
        ScanParam::QMean | ScanParam::QMax => "ml/s",
        ScanParam::Stiffness => "(factor)",
    }
}

/// Another unit the value may have been typed in, when the value converted from it is in
/// range: `(the unit, the value in the option's unit)`.
fn slip(p: ScanParam, v: f64) -> Option<(&'static str, f64)> {
    let (lo, hi) = p.range();
    let candidates: &[(&'static str, f64)] = match p {
        ScanParam::Period => &[("milliseconds", 1e-3)],
        ScanParam::QMean | ScanParam::QMax => &[("l/min", 1e3 / 60.0), ("m^3/s", 1e6)],
        ScanParam::Stiffness => &[],
    };
    candidates
        .iter()
        .map(|&(u, f)| (u, v * f))
        .find(|(_, x)| (lo..=hi).contains(x))
}

/// Why `v` is not a plausible value of `p`, as the end of a message that starts with the
/// option and the value (`--period-s 860: ...`); `None` when it is in range.
pub fn problem(p: ScanParam, v: f64) -> Option<String> {
    let (lo, hi) = p.range();
    if (lo..=hi).contains(&v) {
        return None;
    }
    let what = match p {
        ScanParam::Period => format!("a heart period of {v} s ({} beats/min)", round(60.0 / v)),
        ScanParam::QMean => format!("a mean cardiac output of {v} ml/s"),
        ScanParam::QMax => format!("a peak inflow of {v} ml/s"),
        ScanParam::Stiffness => format!("a stiffness factor of {v}"),
    };
    let range = match p {
        ScanParam::Period => format!(
            "{lo} to {hi} s (heart rate {} to {} beats/min)",
            round(60.0 / hi),
            round(60.0 / lo)
        ),
        ScanParam::QMean | ScanParam::QMax | ScanParam::Stiffness => {
            format!("{lo} to {hi} {}", unit(p))
        }
    };
    let hint = slip(p, v).map_or(String::new(), |(u, x)| {
        format!("; if it was in {u}, that is {} {}", round(x), unit(p))
    });
    Some(format!(
        "{what} is not physiological: allowed without --force: {range}{hint}; --force runs it \
         anyway"
    ))
}

/// `x` to 4 significant digits, as a plain number.
fn round(x: f64) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    let scale = 10f64.powi(3 - x.abs().log10().floor() as i32);
    (x * scale).round() / scale
}
