//! What one finished sample is: the record a study writes to its store and sends in its
//! events.
//!
//! On disk each record is one JSON line (see [`super::store`]). Waveforms are the last cycle's
//! midpoint pressure, flow and area of every artery, resampled on `samples_per_cycle` uniform
//! phases and stored as little-endian f32, base64-encoded (standard alphabet, padded): about
//! 55 x 3 x 64 x 4 x 4/3 = 56 kB a sample at 64 phases, so a 2561-sample store is ~150 MB.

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

mod f32_base64 {
    use super::*;

    pub fn serialize<S: Serializer>(v: &[f32], s: S) -> Result<S::Ok, S::Error> {
        let bytes: Vec<u8> = v.iter().flat_map(|x| x.to_le_bytes()).collect();
        s.serialize_str(&super::base64::encode(&bytes))
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<f32>, D::Error> {
        let text: std::borrow::Cow<'de, str> = serde::Deserialize::deserialize(d)?;
        let bytes = super::base64::decode(&text).map_err(serde::de::Error::custom)?;
        if bytes.len() % 4 != 0 {
            return Err(serde::de::Error::custom(
                "waveform byte count is not a multiple of 4",
            ));
        }
        Ok(bytes
            .chunks_exact(4)
            .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
            .collect())
    }
}

/// Standard base64 (RFC 4648, padded).
pub mod base64 {
    const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

    /// Encodes bytes.
    pub fn encode(bytes: &[u8]) -> String {
        let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
        for chunk in bytes.chunks(3) {
            let b = [
                chunk[0],
                chunk.get(1).copied().unwrap_or(0),
                chunk.get(2).copied().unwrap_or(0),
            ];
            let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
            for k in 0..4 {
                if k <= chunk.len() {
                    out.push(ALPHABET[((n >> (18 - 6 * k)) & 63) as usize] as char);
                } else {
                    out.push('=');
                }
            }
        }
        out
    }

    fn value(c: u8) -> Option<u32> {
        match c {
            b'A'..=b'Z' => Some(u32::from(c - b'A')),
            b'a'..=b'z' => Some(u32::from(c - b'a') + 26),
            b'0'..=b'9' => Some(u32::from(c - b'0') + 52),
            b'+' => Some(62),
            b'/' => Some(63),
            _ => None,
        }
    }

    /// Decodes padded base64.
    pub fn decode(text: &str) -> Result<Vec<u8>, String> {
        let t = text.as_bytes();
        if !t.len().is_multiple_of(4) {
            return Err(format!("base64 length {} is not a multiple of 4", t.len()));
        }
        let mut out = Vec::with_capacity(t.len() / 4 * 3);
        for chunk in t.chunks(4) {
            let pad = chunk.iter().rev().take_while(|&&c| c == b'=').count();
            if pad > 2 {
                return Err("bad base64 padding".into());
            }
            let mut n = 0u32;
            for (k, &c) in chunk.iter().enumerate() {
                let v = if k >= 4 - pad {
                    0
                } else {
                    value(c).ok_or_else(|| format!("bad base64 character {:?}", c as char))?
                };
                n = (n << 6) | v;
            }
            let b = [(n >> 16) as u8, (n >> 8) as u8, n as u8];
            out.extend_from_slice(&b[..3 - pad]);
        }
        Ok(out)
    }

    #[cfg(test)]
    mod tests {
        use super::*;

        /// RFC 4648 §10 test vectors.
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
                assert_eq!(encode(plain.as_bytes()), enc);
                assert_eq!(decode(enc).as_deref(), Ok(plain.as_bytes()));
            }
        }
    }
}
