//! Benchmark reference data embedded in the binary (Boileau et al. 2015 supplement).

/// How the `dr_m` column of a reference file is defined.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DrReference {
    /// `r - min over the cycle of r` (the 3D results).
    CycleMinimum,
    /// `r - r0`, r0 the radius at the reference pressure p0 (the 1D FV results).
    ReferenceRadius,
}

/// One reference waveform of a benchmark, embedded in the binary.
///
/// The CSV has one header row; its first four columns are always
/// `time_s, p_Pa, Q_m3_per_s, dr_m` (s, Pa, m^3/s, m), one periodic cycle starting at the
/// inflow's phase 0 (except as `time_shift_s` says). Some files carry more columns
/// (`dP_in_minus_out_Pa`, `time_original_s`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BenchmarkReference {
    /// The built-in preset the reference belongs to.
    pub case: &'static str,
    /// `aorta_mid`, `aorta_junction`, `iliac_mid`, or `mid`.
    pub location: &'static str,
    /// `3D` (Xiao et al., 3D FSI) or `FV1D` (the 1D finite-volume scheme of Boileau et al.).
    pub source: &'static str,
    /// Artery id and fraction of its length where the reference was recorded.
    pub artery_id: u32,
    pub fraction: f64,
    pub dr: DrReference,
    /// The sample at time t corresponds to inflow phase `t + time_shift_s` (mod T).
    pub time_shift_s: f64,
    /// File name inside the case's folder under `presets/benchmarks/`.
    pub file: &'static str,
    /// The CSV text.
    pub csv: &'static str,
}

macro_rules! bench_ref {
    ($case:expr, $dir:literal, $loc:expr, $src:expr, $id:expr, $frac:expr, $dr:expr, $shift:expr, $file:literal) => {
        BenchmarkReference {
            case: $case,
            location: $loc,
            source: $src,
            artery_id: $id,
            fraction: $frac,
            dr: $dr,
            time_shift_s: $shift,
            file: $file,
            csv: include_str!(concat!("../../presets/benchmarks/", $dir, "/", $file)),
        }
    };
}

/// Every embedded reference waveform (Boileau et al. 2015 supplement; see the READMEs in
/// `presets/benchmarks/*/`).
pub const BENCHMARK_REFERENCES: &[BenchmarkReference] = &[
    bench_ref!(
        "boileau-aortic-bifurcation",
        "aortic_bifurcation",
        "aorta_mid",
        "3D",
        1,
        0.5,
        DrReference::CycleMinimum,
        0.0,
        "ref_3D_aorta_mid.csv"
    ),
    bench_ref!(
        "boileau-aortic-bifurcation",
        "aortic_bifurcation",
        "aorta_junction",
        "3D",
        1,
        1.0,
        DrReference::CycleMinimum,
        0.0,
        "ref_3D_aorta_junction.csv"
    ),
    bench_ref!(
        "boileau-aortic-bifurcation",
        "aortic_bifurcation",
        "iliac_mid",
        "3D",
        2,
        0.5,
        DrReference::CycleMinimum,
        0.0,
        "ref_3D_iliac_mid.csv"
    ),
    bench_ref!(
        "boileau-aortic-bifurcation",
        "aortic_bifurcation",
        "aorta_mid",
        "FV1D",
        1,
        0.5,
        DrReference::ReferenceRadius,
        0.0,
        "ref_FV1D_aorta_mid.csv"
    ),
    bench_ref!(
        "boileau-aortic-bifurcation",
        "aortic_bifurcation",
        "aorta_junction",
        "FV1D",
        1,
        1.0,
        DrReference::ReferenceRadius,
        0.0,
        "ref_FV1D_aorta_junction.csv"
    ),
    bench_ref!(
        "boileau-aortic-bifurcation",
        "aortic_bifurcation",
        "iliac_mid",
        "FV1D",
        2,
        0.5,
        DrReference::ReferenceRadius,
        0.0,
        "ref_FV1D_iliac_mid.csv"
    ),
    bench_ref!(
        "boileau-common-carotid",
        "common_carotid",
        "mid",
        "3D",
        1,
        0.5,
        DrReference::CycleMinimum,
        0.055,
        "ref_3D_mid.csv"
    ),
    bench_ref!(
        "boileau-common-carotid",
        "common_carotid",
        "mid",
        "FV1D",
        1,
        0.5,
        DrReference::ReferenceRadius,
        0.0,
        "ref_FV1D_mid.csv"
    ),
    bench_ref!(
        "boileau-upper-thoracic-aorta",
        "upper_thoracic_aorta",
        "mid",
        "3D",
        1,
        0.5,
        DrReference::CycleMinimum,
        0.0,
        "ref_3D_mid.csv"
    ),
    bench_ref!(
        "boileau-upper-thoracic-aorta",
        "upper_thoracic_aorta",
        "mid",
        "FV1D",
        1,
        0.5,
        DrReference::ReferenceRadius,
        0.0,
        "ref_FV1D_mid.csv"
    ),
];

/// The CSV text of one reference waveform: `case` a built-in preset name, `location` as in
/// [`BenchmarkReference::location`], `source` `3D` or `FV1D`.
/// Columns: `time_s, p_Pa, Q_m3_per_s, dr_m` (then possibly more).
pub fn benchmark_reference(case: &str, location: &str, source: &str) -> Option<&'static str> {
    BENCHMARK_REFERENCES
        .iter()
        .find(|r| r.case == case && r.location == location && r.source == source)
        .map(|r| r.csv)
}

/// The inflow of a Fourier benchmark sampled every 1 ms by the data's authors
/// (`time_s, Q_m3_per_s`), for tests of the embedded series.
pub fn benchmark_inflow_samples(case: &str) -> Option<&'static str> {
    match case {
        "boileau-aortic-bifurcation" => Some(include_str!(
            "../../presets/benchmarks/aortic_bifurcation/inflow_fourier_sampled_1ms.csv"
        )),
        "boileau-common-carotid" => Some(include_str!(
            "../../presets/benchmarks/common_carotid/inflow_fourier_sampled_1ms.csv"
        )),
        "boileau-upper-thoracic-aorta" => Some(include_str!(
            "../../presets/benchmarks/upper_thoracic_aorta/inflow_fourier_sampled_1ms.csv"
        )),
        _ => None,
    }
}
