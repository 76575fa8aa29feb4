//! What one finished sample is: the record a study writes to its store and sends in its
//! events.
//!
//! On disk each record is one JSON line (see [`super::store`]). Waveforms are the last cycle's
//! midpoint pressure, flow and area of every artery, resampled on `samples_per_cycle` uniform
//! phases and stored as little-endian f32, base64-encoded (RFC 4648 standard alphabet, padded;
//! the `base64` crate): about 55 x 3 x 64 x 4 x 4/3 = 56 kB a sample at 64 phases, so a
//! 2561-sample store is ~150 MB.

use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::analysis::Qoi;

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
