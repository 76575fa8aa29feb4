//! What one finished sample is: the record a study writes to its store and sends in its
//! events.
//!
//! On disk each record is one JSON line (see [`super::store`]). Waveforms are the last cycle's
//! midpoint pressure, flow and area of every artery, resampled on `samples_per_cycle` uniform
//! phases and stored as little-endian f32, base64-encoded (RFC 4648 standard alphabet, padded;
//! the `base64` crate): about 55 x 3 x 64 x 4 x 4/3 = 56 kB a sample at 64 phases, so a
//! 2561-sample store is ~150 MB.
//!
//! A record also keeps the run's state at the end of its last cycle ([`StoredState`]: every
//! unknown as an exact little-endian f64, base64), the warm start of the points of higher
//! levels (see [`super::runner`]): 8 x 4/3 bytes an unknown, 8.8 kB a sample for the
//! 55-artery network's 816 unknowns (a record is then ~71 kB at 64 phases, ~181 MB for 2561). Records written before warm starts have no state
//! (their points are never donors) and still load.

use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::analysis::Qoi;
use crate::solver::PeriodicState;

/// One finished sample (ok or failed).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SampleRecord {
    /// Index in the grid of the level the study ran to (informative: points are matched by
    /// `key`, which does not depend on the level).
    pub index: usize,
    /// Stable key of the grid point.
    pub key: String,
    /// Level at which the point first appears.
    pub level: usize,
    /// Reference coordinates in [-1, 1]^d.
    pub xi: Vec<f64>,
    /// Physical input values (units of the case's inputs: s, ml/s, m/s, 1).
    pub inputs: Vec<f64>,
    #[serde(flatten)]
    pub outcome: SampleOutcome,
}

impl SampleRecord {
    /// The output, if the sample did not fail.
    pub fn output(&self) -> Option<&SampleOutput> {
        match &self.outcome {
            SampleOutcome::Ok(o) => Some(o),
            SampleOutcome::Failed { .. } => None,
        }
    }

    /// The failure reason, if it failed.
    pub fn failure(&self) -> Option<&str> {
        match &self.outcome {
            SampleOutcome::Ok(_) => None,
            SampleOutcome::Failed { reason } => Some(reason),
        }
    }
}

/// Result of a sample.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "status", rename_all = "snake_case")]
pub enum SampleOutcome {
    Ok(SampleOutput),
    Failed { reason: String },
}

/// The outputs of a successful sample.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SampleOutput {
    /// Cycles computed.
    pub cycles: usize,
    /// Whether the periodic tolerance was met (else the cycle cap was reached; the sample is
    /// still used, and counted in reports).
    pub converged: bool,
    /// Last cycle-to-cycle change relative to pulse pressure.
    pub periodic_error: f64,
    /// Wall time of the run [s] (not part of any statistic).
    pub elapsed_s: f64,
    /// Quantities per artery (network order), one entry per kept quantity, SI units.
    pub quantities: Vec<QoiValues>,
    /// Last-cycle midpoint waveforms.
    pub waveforms: Waveforms,
    /// The state at the end of the last cycle (absent in records written before warm starts).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub state: Option<Box<StoredState>>,
    /// Key of the point whose stored state this run started from (`None`: a cold start).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub warm_from: Option<String>,
    /// Why the nearest donor's state was not used (the run then started cold), why the
    /// prediction from several donors was not (it then started from the nearest one), or why
    /// the sparse-grid interpolant was not (the linear prediction was used instead).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub warm_refused: Option<String>,
    /// The donors and weights of the prediction this run started from: the sparse-grid
    /// interpolant of the level below (its points with a nonzero weight, and the nearest one),
    /// or, when `warm_refused` says why not, the linear prediction from the d + 1 nearest
    /// (empty: the nearest donor alone, or a cold start).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub warm_weights: Vec<(String, f64)>,
}

/// The `warm_refused` of a run of level > 1 of a study started with `study --cold`: it marks
/// the study's start mode in its records (a resume keeps it, see `store::check_start_mode`).
pub const COLD_BY_REQUEST: &str = "cold start asked for (`study --cold`)";

/// A run's end-of-cycle state as a record keeps it: [`PeriodicState`] with the unknowns as
/// base64 text of their little-endian f64 bytes (exact), decoded only when a run starts from
/// it ([`StoredState::decode`]), so that a damaged state spoils that warm start only, not the
/// record.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StoredState {
    pub period_s: f64,
    pub p_estimate_pa: f64,
    /// The discretisation's fingerprint, 16 hex digits.
    pub layout: String,
    /// The unknowns: RFC 4648 standard base64 of little-endian f64.
    pub y: String,
}

impl StoredState {
    /// The stored form of `s` (exact: decoding gives `s` back bit for bit).
    pub fn encode(s: &PeriodicState) -> StoredState {
        use base64::engine::general_purpose::STANDARD;
        use base64::Engine;
        let bytes: Vec<u8> = s.y.iter().flat_map(|x| x.to_le_bytes()).collect();
        StoredState {
            period_s: s.period_s,
            p_estimate_pa: s.p_estimate_pa,
            layout: format!("{:016x}", s.layout),
            y: STANDARD.encode(&bytes),
        }
    }

    /// The state, or why the text is not one.
    pub fn decode(&self) -> Result<PeriodicState, String> {
        use base64::engine::general_purpose::STANDARD;
        use base64::Engine;
        let layout = u64::from_str_radix(&self.layout, 16)
            .map_err(|e| format!("state layout `{}` is not 16 hex digits: {e}", self.layout))?;
        let bytes = STANDARD
            .decode(self.y.as_bytes())
            .map_err(|e| format!("state is not padded standard base64 (RFC 4648): {e}"))?;
        if bytes.len() % 8 != 0 {
            return Err(format!(
                "state has {} bytes, not a multiple of 8 (one little-endian f64 each)",
                bytes.len()
            ));
        }
        let y = bytes
            .chunks_exact(8)
            .map(|c| f64::from_le_bytes([c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]]))
            .collect();
        Ok(PeriodicState {
            period_s: self.period_s,
            p_estimate_pa: self.p_estimate_pa,
            layout,
            y,
        })
    }
}

impl SampleOutput {
    /// Values of quantity `q` (network order), if kept.
    pub fn values(&self, q: Qoi) -> Option<&[f64]> {
        self.quantities
            .iter()
            .find(|v| v.qoi == q)
            .map(|v| v.values.as_slice())
    }
}

/// One quantity at every artery. A missing value (e.g. AF without a reference artery) is NaN
/// in memory and `null` on disk.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct QoiValues {
    pub qoi: Qoi,
    #[serde(with = "nan_as_null")]
    pub values: Vec<f64>,
}

/// Last-cycle midpoint waveforms of every artery, `samples_per_cycle` uniform phases from
/// the cycle start, artery-major (`p[a * n + k]`): pressure [Pa], flow [m^3/s], area [m^2].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Waveforms {
    pub samples_per_cycle: usize,
    /// Cardiac period of the sample [s].
    pub period_s: f64,
    #[serde(with = "f32_base64")]
    pub p: Vec<f32>,
    #[serde(with = "f32_base64")]
    pub q: Vec<f32>,
    #[serde(with = "f32_base64")]
    pub a: Vec<f32>,
}

impl Waveforms {
    /// The pressure waveform of artery (vessel index) `a`.
    pub fn pressure(&self, a: usize) -> &[f32] {
        let n = self.samples_per_cycle;
        self.p.get(a * n..(a + 1) * n).unwrap_or(&[])
    }

    /// The flow waveform of artery `a`.
    pub fn flow(&self, a: usize) -> &[f32] {
        let n = self.samples_per_cycle;
        self.q.get(a * n..(a + 1) * n).unwrap_or(&[])
    }

    /// The area waveform of artery `a`.
    pub fn area(&self, a: usize) -> &[f32] {
        let n = self.samples_per_cycle;
        self.a.get(a * n..(a + 1) * n).unwrap_or(&[])
    }
}

mod nan_as_null {
    use super::*;

    pub fn serialize<S: Serializer>(v: &[f64], s: S) -> Result<S::Ok, S::Error> {
        let o: Vec<Option<f64>> = v.iter().map(|x| x.is_finite().then_some(*x)).collect();
        o.serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<f64>, D::Error> {
        let o: Vec<Option<f64>> = Vec::deserialize(d)?;
        Ok(o.into_iter().map(|x| x.unwrap_or(f64::NAN)).collect())
    }
}

/// `Vec<f32>` as base64 text (RFC 4648 §4: standard alphabet, `=` padding) of the values'
/// little-endian bytes, through the `base64` crate. Reading requires canonical padding, which
/// is what every writer of store format 1 produced.
mod f32_base64 {
    use super::*;
    use base64::engine::general_purpose::STANDARD;
    use base64::Engine;

    pub fn serialize<S: Serializer>(v: &[f32], s: S) -> Result<S::Ok, S::Error> {
        let bytes: Vec<u8> = v.iter().flat_map(|x| x.to_le_bytes()).collect();
        s.serialize_str(&STANDARD.encode(&bytes))
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<f32>, D::Error> {
        let text: std::borrow::Cow<'de, str> = serde::Deserialize::deserialize(d)?;
        let bytes = STANDARD.decode(text.as_bytes()).map_err(|e| {
            serde::de::Error::custom(format_args!(
                "waveform is not padded standard base64 (RFC 4648): {e}"
            ))
        })?;
        if bytes.len() % 4 != 0 {
            return Err(serde::de::Error::custom(format_args!(
                "waveform has {} bytes, not a multiple of 4 (one little-endian f32 each)",
                bytes.len()
            )));
        }
        Ok(bytes
            .chunks_exact(4)
            .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
            .collect())
    }

    #[cfg(test)]
    mod tests {
        use super::*;

        #[derive(Debug, PartialEq, Serialize, Deserialize)]
        struct W {
            #[serde(with = "super")]
            v: Vec<f32>,
        }

        /// RFC 4648 §10 test vectors, through the encoding the store uses.
        #[test]
        fn rfc4648_vectors() {
            let cases = [
                ("", ""),
                ("f", "Zg=="),
                ("fo", "Zm8="),
                ("foo", "Zm9v"),
                ("foob", "Zm9vYg=="),
                ("fooba", "Zm9vYmE="),
                ("foobar", "Zm9vYmFy"),
            ];
            for (plain, enc) in cases {
                assert_eq!(STANDARD.encode(plain.as_bytes()), enc);
                assert_eq!(STANDARD.decode(enc).ok().as_deref(), Some(plain.as_bytes()));
            }
        }

        /// A state survives its text bit for bit (NaN payloads and signed zeros included);
        /// damaged text is an error naming what is wrong.
        #[test]
        fn states_round_trip_exactly() {
            use crate::study::record::StoredState;
            let s = crate::solver::PeriodicState {
                period_s: 0.86,
                p_estimate_pa: 1.2e4,
                layout: 0xdead_beef_0123_4567,
                y: vec![
                    1.0e-4,
                    -0.0,
                    f64::MIN_POSITIVE,
                    1.0 / 3.0,
                    f64::from_bits(0x7ff8_0000_0000_0001),
                ],
            };
            let enc = StoredState::encode(&s);
            assert_eq!(enc.layout, "deadbeef01234567");
            let back = enc.decode().expect("a state");
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&back.y), bits(&s.y));
            assert_eq!((back.period_s, back.layout), (s.period_s, s.layout));
            let mut bad = enc.clone();
            bad.y.truncate(8);
            assert!(bad.decode().is_err_and(|e| e.contains("multiple of 8")));
            bad.y = "AA*A".into();
            assert!(bad.decode().is_err_and(|e| e.contains("RFC 4648")));
            bad = enc;
            bad.layout = "xyz".into();
            assert!(bad.decode().is_err_and(|e| e.contains("16 hex digits")));
        }

        /// f32 values as little-endian bytes: 1.0 = 00 00 80 3f, -2.5 = 00 00 20 c0.
        #[test]
        fn waveforms_round_trip_in_the_format_1_text() {
            let w = W { v: vec![1.0, -2.5] };
            let json = serde_json::to_string(&w).ok();
            assert_eq!(json.as_deref(), Some(r#"{"v":"AACAPwAAIMA="}"#));
            let back: Option<W> = serde_json::from_str(r#"{"v":"AACAPwAAIMA="}"#).ok();
            assert_eq!(back, Some(w));
            let bad = serde_json::from_str::<W>(r#"{"v":"AACA"}"#);
            assert!(bad.is_err_and(|e| e.to_string().contains("multiple of 4")));
            let bad = serde_json::from_str::<W>(r#"{"v":"AAC*PwAAIMA="}"#);
            assert!(bad.is_err_and(|e| e.to_string().contains("RFC 4648")));
        }
    }
}
