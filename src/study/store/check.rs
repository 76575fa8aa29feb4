//! What a record must be to be used: checked against the study it is read for, and against
//! its own checksum.
//!
//! ```text
//! case       the case hash it was written for (if it says) is the manifest's
//! key        a point key of the study's grid (at the manifest's level); a key outside the
//!            grid is counted apart, not used
//! level      the level at which that point first appears
//! xi         the point's reference coordinates (to 1e-12)
//! inputs     one per input, the case's physical values at xi (to 1e-12 relative)
//! status     "ok" with cycles, converged and every kept quantity once, one value per artery,
//!            each finite (or null: not defined, e.g. AF without artery 5) and plausible; or
//!            "failed" with a reason
//! waveforms  (full records) the case's phases per cycle, one series per artery, finite
//! checksum   FNV-1a 64 of the line before it (see [`seal`]); a record without one (written
//!            before checksums) is used and counted as unchecked
//! ```
//!
//! Plausible is not physiological: the bounds ([`plausible`]) hold for any run of any network
//! the solver accepts and catch what only damage produces (a digit run of 1e308, a negative
//! pulse pressure). A flipped digit inside the bounds is what the checksum is for.

use crate::analysis::Qoi;
use crate::study::case::{fnv1a64, Case};
use crate::study::record::{QoiValues, Waveforms};
use crate::uq::quadrature::gp_node;
use crate::uq::SparseGrid;
use std::collections::HashMap;

/// The key of the checksum, the last field of every record line this program writes:
/// `...,"checksum":"<16 hex digits>"}`.
const CHECKSUM_KEY: &[u8] = b",\"checksum\":\"";
/// Bytes of the checksum suffix: the key, 16 hex digits, `"}`.
const SUFFIX_LEN: usize = CHECKSUM_KEY.len() + 16 + 2;

/// Appends the checksum field to a record's JSON object (`json` ends with its closing `}`):
/// FNV-1a 64 ([`fnv1a64`]) of every byte before the field. Any one changed byte of the line
/// changes the sum (each FNV-1a step is a bijection of the state); more changes go unseen
/// with probability about 2^-64.
pub(super) fn seal(json: &mut Vec<u8>) {
    debug_assert_eq!(json.last(), Some(&b'}'));
    json.pop();
    let sum = fnv1a64(json);
    json.extend_from_slice(CHECKSUM_KEY);
    json.extend_from_slice(format!("{sum:016x}\"}}").as_bytes());
}

/// What a line's checksum says.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(super) enum Sum {
    /// It has one, and it matches.
    Valid,
    /// It has none (written before checksums).
    Absent,
    /// It has one that does not match its content.
    Mismatch { stored: String, computed: String },
}

/// The checksum of a line (without its newline).
pub(super) fn verify(line: &[u8]) -> Sum {
    let n = line.len();
    if n < SUFFIX_LEN + 1 || !line.ends_with(b"\"}") {
        return Sum::Absent;
    }
    let body = &line[..n - SUFFIX_LEN];
    if &line[n - SUFFIX_LEN..n - 18] != CHECKSUM_KEY {
        return Sum::Absent;
    }
    let stored = String::from_utf8_lossy(&line[n - 18..n - 2]).into_owned();
    let computed = format!("{:016x}", fnv1a64(body));
    if stored == computed {
        Sum::Valid
    } else {
        Sum::Mismatch { stored, computed }
    }
}

/// The range a stored value of `q` must lie in [SI units], with the unit (`Qoi::si_unit`).
/// Wide on purpose: only damage crosses them.
pub fn plausible(q: Qoi) -> (f64, f64, &'static str) {
    let (lo, hi) = match q {
        // -75 .. 7500 mmHg.
        Qoi::PMean | Qoi::PSys | Qoi::PDia => (-1e4, 1e6),
        Qoi::Pp => (0.0, 1e6),
        Qoi::Ad => (0.0, 100.0),
        Qoi::Rm | Qoi::Af | Qoi::RmRms => (0.0, 1e3),
    };
    (lo, hi, q.si_unit())
}

/// A record as the checks see it (either reading: without or with waveforms).
pub(super) struct View<'a> {
    pub key: &'a str,
    pub level: usize,
    pub xi: &'a [f64],
    pub inputs: &'a [f64],
    /// The case hash the record was written for (absent in records written before it was).
    pub case: Option<&'a str>,
    pub outcome: Outcome<'a>,
}

/// A record's outcome as the checks see it.
pub(super) enum Outcome<'a> {
    Ok {
        cycles: Option<usize>,
        converged: Option<bool>,
        quantities: Option<&'a [QoiValues]>,
        /// `None` when not read (statistics skip the waveforms undecoded).
        waveforms: Option<&'a Waveforms>,
    },
    Failed {
        reason: Option<&'a str>,
    },
    /// A status that is neither `ok` nor `failed`.
    Other(&'a str),
}

impl View<'_> {
    /// A fingerprint of what statistics use of the record (key, point, inputs, status and
    /// quantities; not its run time, waveforms or warm-start details): two records of a key
    /// with different fingerprints disagree.
    pub fn fingerprint(&self) -> u64 {
        let (status, reason, quantities) = match &self.outcome {
            Outcome::Ok { quantities, .. } => ("ok", None, *quantities),
            Outcome::Failed { reason } => ("failed", *reason, None),
            Outcome::Other(s) => (*s, None, None),
        };
        let text = serde_json::to_vec(&(
            self.key,
            self.level,
            self.xi,
            self.inputs,
            status,
            reason,
            quantities,
        ))
        .unwrap_or_default();
        fnv1a64(&text)
    }
}

/// What the checks make of a record.
#[derive(Clone, Debug, PartialEq)]
pub(super) enum Verdict {
    /// Point `k` of the grid.
    Use(usize),
    /// A well-formed record of a point the study's grid does not have.
    OutsideGrid,
    /// Not usable: why.
    Bad(String),
}

/// The checks of the records of one study: its case and its grid at the manifest's level.
#[derive(Clone, Debug)]
pub struct RecordCheck {
    case_hash: String,
    quantities: Vec<Qoi>,
    arteries: usize,
    waveform_samples: usize,
    /// Grid index and first level of every key.
    keys: HashMap<String, (usize, usize)>,
    grid: SparseGrid,
    case: Case,
    /// An adaptive study's check before its grid is known ([`RecordCheck::any_point`]).
    any_point: bool,
}

/// `a` and `b` agree to `rel` of the larger magnitude (exactly when both are 0).
fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * a.abs().max(b.abs())
}

impl RecordCheck {
    /// The checks of records of `case` (hash `case_hash`, as the manifest holds it) on `grid`.
    pub fn new(case: &Case, grid: &SparseGrid, case_hash: &str) -> RecordCheck {
        let keys = grid
            .keys()
            .iter()
            .zip(grid.first_levels())
            .enumerate()
            .map(|(k, (key, &l))| (key.to_string(), (k, l)))
            .collect();
        RecordCheck {
            case_hash: case_hash.to_string(),
            quantities: case.quantities.clone(),
            arteries: case.scenario.network.vessels.len(),
            waveform_samples: case.waveform_samples,
            keys,
            grid: grid.clone(),
            case: case.clone(),
            any_point: false,
        }
    }

    /// The checks of an adaptive study's records before its grid is known (the grid is what
    /// replaying them gives, [`crate::study::adaptive_run::replay`]): any well-formed key of
    /// the case's dimension, its xi and inputs those of the key, any level; every other check
    /// as [`RecordCheck::new`]. The replayed grid's own check then applies in full.
    pub fn any_point(case: &Case, case_hash: &str) -> RecordCheck {
        let root = SparseGrid::new(case.dim(), 1, crate::uq::Rule::GaussPatterson)
            .expect("a case has 1..=MAX_DIM inputs");
        RecordCheck {
            any_point: true,
            ..RecordCheck::new(case, &root, case_hash)
        }
    }

    /// The case hash records must carry.
    pub fn case_hash(&self) -> &str {
        &self.case_hash
    }

    /// Checks one record.
    pub(super) fn check(&self, v: &View<'_>) -> Verdict {
        if let Some(h) = v.case {
            if h != self.case_hash {
                return Verdict::Bad(format!(
                    "written for the case with hash {h}, not this study's case (hash {})",
                    self.case_hash
                ));
            }
        }
        let (k, xi, first) = match self.keys.get(v.key) {
            Some(&(k, first)) => (k, self.grid.point(k).to_vec(), Some(first)),
            None => match v.key.parse::<crate::uq::PointKey>() {
                Ok(key) if self.any_point && key.as_slice().len() == self.case.dim() => {
                    let xi = key.as_slice().iter().filter_map(|&i| gp_node(i)).collect();
                    (0, xi, None)
                }
                Ok(_) => return Verdict::OutsideGrid,
                Err(_) => return Verdict::Bad(format!("key `{}` is not a grid point key", v.key)),
            },
        };
        match self
            .point(v, &xi, first)
            .and_then(|()| self.outcome(&v.outcome))
        {
            Ok(()) => Verdict::Use(k),
            Err(why) => Verdict::Bad(why),
        }
    }

    /// The level (`None`: any), reference point and inputs of a point.
    fn point(&self, v: &View<'_>, xi: &[f64], first: Option<usize>) -> Result<(), String> {
        if let Some(first) = first.filter(|&f| v.level != f) {
            return Err(format!(
                "level {} is not the level {first} at which this point first appears",
                v.level
            ));
        }
        if v.xi.len() != xi.len() || v.xi.iter().zip(xi).any(|(a, b)| !((a - b).abs() <= 1e-12)) {
            return Err(format!("xi {:?} is not the point {xi:?} of this key", v.xi));
        }
        let x = self.case.physical(xi);
        if v.inputs.len() != x.len() {
            return Err(format!(
                "{} inputs, the case has {} ({})",
                v.inputs.len(),
                x.len(),
                self.case.input_names().join(", ")
            ));
        }
        for ((got, want), input) in v.inputs.iter().zip(&x).zip(&self.case.inputs) {
            if !close(*got, *want, 1e-12) {
                return Err(format!(
                    "input {} = {got} is not the case's value {want} {} at this point",
                    input.name,
                    input.parameter.unit()
                ));
            }
        }
        Ok(())
    }

    fn outcome(&self, o: &Outcome<'_>) -> Result<(), String> {
        match o {
            Outcome::Other(s) => Err(format!("status `{s}` is neither `ok` nor `failed`")),
            Outcome::Failed { reason: Some(_) } => Ok(()),
            Outcome::Failed { reason: None } => Err("a failed record without a reason".into()),
            Outcome::Ok {
                cycles,
                converged,
                quantities,
                waveforms,
            } => {
                if cycles.is_none() || converged.is_none() {
                    return Err("an ok record without `cycles` or `converged`".into());
                }
                self.quantities(quantities.unwrap_or(&[]))?;
                waveforms.map_or(Ok(()), |w| self.waveforms(w))
            }
        }
    }

    /// Every kept quantity once, one plausible value (or null) per artery, nothing else.
    fn quantities(&self, q: &[QoiValues]) -> Result<(), String> {
        for v in q {
            if !self.quantities.contains(&v.qoi) {
                return Err(format!(
                    "quantity {} is not one the case keeps",
                    v.qoi.name()
                ));
            }
        }
        for &qoi in &self.quantities {
            let mut of = q.iter().filter(|v| v.qoi == qoi);
            let (Some(v), None) = (of.next(), of.next()) else {
                return Err(format!("quantity {} is not there exactly once", qoi.name()));
            };
            if v.values.len() != self.arteries {
                return Err(format!(
                    "{} values of {}, the network has {} arteries",
                    v.values.len(),
                    qoi.name(),
                    self.arteries
                ));
            }
            let (lo, hi, unit) = plausible(qoi);
            let vessels = &self.case.scenario.network.vessels;
            for (x, vessel) in v.values.iter().zip(vessels) {
                // NaN is a value the run did not define (null on disk).
                if !x.is_nan() && !(lo..=hi).contains(x) {
                    return Err(format!(
                        "{} at artery {} = {x:e} {unit} is outside the plausible range \
                         [{lo:e}, {hi:e}] {unit}",
                        qoi.name(),
                        vessel.id
                    ));
                }
            }
        }
        Ok(())
    }

    fn waveforms(&self, w: &Waveforms) -> Result<(), String> {
        let n = self.waveform_samples;
        if w.samples_per_cycle != n {
            return Err(format!(
                "waveforms of {} phases per cycle, the case keeps {n}",
                w.samples_per_cycle
            ));
        }
        if !(w.period_s.is_finite() && w.period_s > 0.0) {
            return Err(format!("waveform period {} s", w.period_s));
        }
        let len = self.arteries * n;
        for (name, s) in [("pressure", &w.p), ("flow", &w.q), ("area", &w.a)] {
            if !(s.is_empty() || s.len() == len) {
                return Err(format!(
                    "{} {name} waveform values, expected {len} ({} arteries x {n})",
                    s.len(),
                    self.arteries
                ));
            }
            if let Some(x) = s.iter().find(|x| !x.is_finite()) {
                return Err(format!("a {name} waveform value is {x}"));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A sealed line verifies; any changed byte before the sum, or of the sum, is a mismatch;
    /// a line without the field is absent.
    #[test]
    fn a_changed_byte_breaks_the_checksum() {
        let mut line = br#"{"key":"1-1","pp":[16.47]}"#.to_vec();
        seal(&mut line);
        assert!(line.ends_with(b"\"}"));
        assert_eq!(verify(&line), Sum::Valid);
        assert!(serde_json::from_slice::<serde_json::Value>(&line).is_ok());
        for i in 0..line.len() - 2 {
            let mut bad = line.clone();
            bad[i] ^= 0x04;
            assert_ne!(verify(&bad), Sum::Valid, "byte {i} changed");
        }
        assert_eq!(verify(br#"{"key":"1-1","pp":[16.47]}"#), Sum::Absent);
        // FNV-1a 64 of "a" (published vector), as 16 hex digits.
        let mut a = b"a}".to_vec();
        seal(&mut a);
        assert_eq!(a, br#"a,"checksum":"af63dc4c8601ec8c"}"#.to_vec());
    }
}
