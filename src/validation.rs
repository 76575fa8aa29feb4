//! Comparison of runs with the benchmark reference waveforms (Boileau et al. 2015).
//!
//! For each reference location and variable the error norms of Boileau et al. (2015, §2.4)
//! over the cycle, with the simulated waveform interpolated at the reference sample times:
//!
//! ```text
//! pressure:       E_avg = 1/N sum_i |P_i - P_ref,i| / P_ref,i      E_max = max_i |P_i - P_ref,i| / P_ref,i
//! flow, dr:       E_avg = 1/N sum_i |Q_i - Q_ref,i| / max_j Q_ref,j   E_max = max_i |Q_i - Q_ref,i| / max_j Q_ref,j
//! ```
//! (flow and radius change cross or touch zero, so they are normalised by the reference's
//! peak). The radius change is compared as the reference defines it: `r - min_cycle r` for
//! the 3D data, `r - r0` (r0 at the reference pressure) for the 1D finite-volume data.
//!
//! Pure: the reference CSVs are embedded strings; no file is read here.

use crate::preset::{self, BenchmarkReference, DrReference, PresetError, Scenario};
use crate::solver::{simulate, Probe, Simulation, SolverError};
use serde::Serialize;

/// Why a benchmark comparison could not be made. Reference-file variants name the embedded
/// file (`presets/benchmarks/<case>/<file>`), the 1-based row and column.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ValidationError {
    /// `case` has no reference data; `known` lists the cases that have.
    #[error("no reference data for case `{case}`; cases with data: {known}")]
    UnknownCase { case: String, known: String },
    /// A reference location names an artery id the case's preset does not have.
    #[error("{case}: reference artery {artery_id} not in the preset")]
    MissingArtery { case: String, artery_id: u32 },
    /// The run of the case failed.
    #[error("{case}: {error}")]
    Run { case: String, error: SolverError },
    /// A row of a reference CSV is not a record.
    #[error("{file}: row {row}: {message}")]
    Csv {
        file: String,
        row: usize,
        message: String,
    },
    /// A reference CSV field is not a number.
    #[error("{file}: row {row}, column {column}: not a number")]
    NotANumber {
        file: String,
        row: usize,
        column: usize,
    },
    /// A reference CSV has fewer than the two samples interpolation needs.
    #[error("{file}: fewer than two samples")]
    TooFewSamples { file: String },
    /// The built-in preset of the case did not load.
    #[error(transparent)]
    Preset(#[from] PresetError),
}

/// Error norms of one variable at one location.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Norms {
    pub mean_rel: f64,
    pub max_rel: f64,
}

/// Thresholds a benchmark comparison must meet, per variable, as (mean, max) relative errors.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Thresholds {
    pub pressure: (f64, f64),
    pub flow: (f64, f64),
    pub radius: (f64, f64),
}

/// The thresholds `validate` applies, by reference source.
///
/// - Against the 1D finite-volume reference (the same 1D model, another scheme): pressure
///   within 1 % on average and 3 % at worst; flow and radius change within 5 % / 15 % of their
///   peaks. Boileau et al. (2015) report differences of this order between the six 1D schemes
///   of their comparison for these cases.
/// - Against the 3D fluid-structure results (another model): pressure within 3 % / 6 %; flow
///   within 10 % / 25 %; radius change within 15 % / 30 % of its peak. The 1D schemes of
///   Boileau et al. all differ from 3D by amounts of this size (largest for flow near the
///   back-flow and for the wall motion, which the 1D elastic law does not model viscoelastically).
pub fn thresholds(source: &str) -> Thresholds {
    if source == "3D" {
        Thresholds {
            pressure: (0.03, 0.06),
            flow: (0.10, 0.25),
            radius: (0.15, 0.30),
        }
    } else {
        Thresholds {
            pressure: (0.01, 0.03),
            flow: (0.05, 0.15),
            radius: (0.05, 0.15),
        }
    }
}

/// The comparison at one reference location, for the three variables.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LocationReport {
    pub case: String,
    pub location: String,
    pub source: String,
    pub pressure: Norms,
    pub flow: Norms,
    pub radius: Norms,
    pub thresholds: Thresholds,
}

impl LocationReport {
    /// Whether every norm is within its threshold.
    pub fn passes(&self) -> bool {
        let t = &self.thresholds;
        let ok = |n: &Norms, (m, x): (f64, f64)| n.mean_rel <= m && n.max_rel <= x;
        ok(&self.pressure, t.pressure) && ok(&self.flow, t.flow) && ok(&self.radius, t.radius)
    }
}

/// Everything `validate` reports for one case.
#[derive(Clone, Debug)]
pub struct CaseReport {
    pub case: String,
    pub cycles: usize,
    pub converged: bool,
    pub locations: Vec<LocationReport>,
}

/// The built-in cases that have reference data.
pub fn cases() -> Vec<&'static str> {
    let mut v: Vec<&'static str> = preset::BENCHMARK_REFERENCES
        .iter()
        .map(|r| r.case)
        .collect();
    v.dedup();
    v
}

struct RefCurve {
    t: Vec<f64>,
    p: Vec<f64>,
    q: Vec<f64>,
    dr: Vec<f64>,
}

fn parse_reference(r: &BenchmarkReference) -> Result<RefCurve, ValidationError> {
    let mut rd = csv::Reader::from_reader(r.csv.as_bytes());
    let mut c = RefCurve {
        t: Vec::new(),
        p: Vec::new(),
        q: Vec::new(),
        dr: Vec::new(),
    };
    for (i, rec) in rd.records().enumerate() {
        let rec = rec.map_err(|e| ValidationError::Csv {
            file: r.file.to_string(),
            row: i + 2,
            message: e.to_string(),
        })?;
        let num = |k: usize| -> Result<f64, ValidationError> {
            rec.get(k)
                .and_then(|s| s.trim().parse::<f64>().ok())
                .ok_or_else(|| ValidationError::NotANumber {
                    file: r.file.to_string(),
                    row: i + 2,
                    column: k + 1,
                })
        };
        c.t.push(num(0)?);
        c.p.push(num(1)?);
        c.q.push(num(2)?);
        c.dr.push(num(3)?);
    }
    if c.t.len() < 2 {
        return Err(ValidationError::TooFewSamples {
            file: r.file.to_string(),
        });
    }
    Ok(c)
}

/// Periodic linear interpolation of `(t, v)` (t from 0 to T) at phase `s`.
fn interp_periodic(t: &[f64], v: &[f64], period: f64, s: f64) -> f64 {
    let s = s.rem_euclid(period);
    crate::network::interp_linear(t, v, s)
}

fn norms(sim: &[f64], reference: &[f64], relative_to_peak: bool) -> Norms {
    let peak = reference.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let (mut sum, mut max) = (0.0, 0.0_f64);
    for (s, r) in sim.iter().zip(reference) {
        let e = (s - r).abs() / if relative_to_peak { peak } else { r.abs() };
        sum += e;
        max = max.max(e);
    }
    Norms {
        mean_rel: sum / sim.len() as f64,
        max_rel: max,
    }
}

/// Runs `scenario` with probes at every reference location of `case` and compares.
pub fn validate_scenario(case: &str, scenario: &Scenario) -> Result<CaseReport, ValidationError> {
    let refs: Vec<&BenchmarkReference> = preset::BENCHMARK_REFERENCES
        .iter()
        .filter(|r| r.case == case)
        .collect();
    if refs.is_empty() {
        return Err(ValidationError::UnknownCase {
            case: case.to_string(),
            known: cases().join(", "),
        });
    }
    let net = &scenario.network;
    let mut cfg = scenario.solver.clone();
    let mut probe_of = Vec::new();
    for r in &refs {
        let v = net
            .index_of(r.artery_id)
            .ok_or_else(|| ValidationError::MissingArtery {
                case: case.to_string(),
                artery_id: r.artery_id,
            })?;
        probe_of.push(cfg.probes.len());
        cfg.probes.push(Probe {
            vessel: v,
            fraction: r.fraction,
        });
    }
    let sim: Simulation =
        simulate(net, &scenario.inflow, &cfg).map_err(|error| ValidationError::Run {
            case: case.to_string(),
            error,
        })?;
    let period = sim.period_s;
    let mut locations = Vec::new();
    for (r, &pi) in refs.iter().zip(&probe_of) {
        let rc = parse_reference(r)?;
        let s = &sim.probes[pi];
        let radius: Vec<f64> =
            s.a.iter()
                .map(|a| (a / std::f64::consts::PI).sqrt())
                .collect();
        let r_ref = match r.dr {
            DrReference::CycleMinimum => radius.iter().cloned().fold(f64::INFINITY, f64::min),
            DrReference::ReferenceRadius => s.wall.sqrt_a0 / std::f64::consts::PI.sqrt(),
        };
        let dr: Vec<f64> = radius.iter().map(|x| x - r_ref).collect();
        let at = |v: &[f64]| -> Vec<f64> {
            rc.t.iter()
                .map(|&t| interp_periodic(&sim.t, v, period, t + r.time_shift_s))
                .collect()
        };
        let q = s.q();
        locations.push(LocationReport {
            case: case.to_string(),
            location: r.location.to_string(),
            source: r.source.to_string(),
            pressure: norms(&at(&s.p), &rc.p, false),
            flow: norms(&at(&q), &rc.q, true),
            radius: norms(&at(&dr), &rc.dr, true),
            thresholds: thresholds(r.source),
        });
    }
    Ok(CaseReport {
        case: case.to_string(),
        cycles: sim.cycles,
        converged: sim.converged,
        locations,
    })
}

/// Loads the built-in preset of `case` and validates it.
pub fn validate_case(case: &str) -> Result<CaseReport, ValidationError> {
    let sc = preset::load_builtin(case)?;
    validate_scenario(case, &sc)
}

/// Peak pressure and its time at each probe of the `stent` preset (P at 1/6 of the length, M
/// in the stent, D after it), for the vessel with its stent and for the same vessel with a
/// uniform beta0 (Brault et al. 2017, §3.1.2, after Formaggia et al. 2003: "a pressure
/// build-up at the proximal point (P)").
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StentPeaks {
    /// `(peak pressure [Pa], its time [s])` per probe, with the stent.
    pub stent: Vec<(f64, f64)>,
    /// The same without the stent (uniform beta0).
    pub plain: Vec<(f64, f64)>,
}

/// Runs the `stent` preset with and without its stiffened section; see [`StentPeaks`].
pub fn stent_peaks() -> Result<StentPeaks, ValidationError> {
    let run = |with_stent: bool| -> Result<Vec<(f64, f64)>, ValidationError> {
        let mut sc = preset::load_builtin("stent")?;
        if !with_stent {
            use crate::network::Stiffness;
            for v in &mut sc.network.vessels {
                v.stiffness = match &v.stiffness {
                    Stiffness::Logistic { beta0, .. } => Stiffness::Uniform(*beta0),
                    same @ (Stiffness::Uniform(_) | Stiffness::Table { .. }) => same.clone(),
                };
            }
        }
        let sim = simulate(&sc.network, &sc.inflow, &sc.solver).map_err(|error| {
            ValidationError::Run {
                case: "stent".into(),
                error,
            }
        })?;
        Ok(sim
            .probes
            .iter()
            .map(|s| {
                let (k, p) =
                    s.p.iter()
                        .enumerate()
                        .fold((0, f64::MIN), |b, (k, &p)| if p > b.1 { (k, p) } else { b });
                (p, sim.t[k])
            })
            .collect())
    };
    Ok(StentPeaks {
        stent: run(true)?,
        plain: run(false)?,
    })
}
