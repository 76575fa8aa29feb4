//! The names of a study and of its failed points: the leaf that the events, the statistics and
//! the runner share (it imports no other module of `study`).
//!
//! A study's id is the FNV-1a 64-bit hash (Fowler, Noll & Vo; IETF draft-eastlake-fnv) of the
//! case preset text followed by `\nlevel=L`:
//!
//! ```text
//! h_0 = 0xcbf29ce484222325 (offset basis);  h_k = (h_{k-1} xor b_k) * 0x100000001b3  mod 2^64
//! ```
//!
//! so it is the same in every process, on every platform, and for every version that reads the
//! same case text.

use serde::Serialize;
use std::fmt;

/// Identity of a study: a stable 64-bit hash (FNV-1a) of the case preset text and the target
/// level. Two runs of the same case to the same level have the same id, in any process.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
pub struct StudyId(pub u64);

impl fmt::Display for StudyId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{:016x}", self.0)
    }
}

/// A point whose run failed, and why.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FailedPoint {
    /// Index in the grid (level-by-level order).
    pub index: usize,
    /// Stable key of the point (Gauss-Patterson node indices joined by `-`).
    pub key: String,
    /// Level at which the point first appears.
    pub level: usize,
    /// Physical input values, in the units of [`super::event::InputInfo::unit`].
    pub inputs: Vec<f64>,
    pub reason: String,
}
