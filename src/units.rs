//! Unit conversions at the edges (presets, reports). Inside, everything is SI.

/// Pascals per millimetre of mercury (133.322 387 415 Pa, the conventional value).
pub const PA_PER_MMHG: f64 = 133.322_387_415;
/// m^3/s per ml/s.
pub const M3S_PER_MLS: f64 = 1e-6;

/// mmHg -> Pa.
pub fn mmhg_to_pa(p: f64) -> f64 {
    p * PA_PER_MMHG
}

/// Pa -> mmHg.
pub fn pa_to_mmhg(p: f64) -> f64 {
    p / PA_PER_MMHG
}

/// ml/s -> m^3/s.
pub fn mls_to_m3s(q: f64) -> f64 {
    q * M3S_PER_MLS
}

/// m^3/s -> ml/s.
pub fn m3s_to_mls(q: f64) -> f64 {
    q / M3S_PER_MLS
}
