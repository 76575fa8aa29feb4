//! `pulsescope run` and `pulsescope validate`.

use super::output::truncate;
use super::progress::RunProgress;
pub use super::run_args::{InitArg, RunArgs};
use super::run_inputs::RunInputs;
use super::{CliError, Format};
use crate::analysis::physiology::{physiology, SummaryRow};
use crate::analysis::qoi::{network_quantities, ArteryQuantities};
use crate::inflow::InflowError;
use crate::preset::{self, EditError, Scenario, SolverSettings, StevensEdit};
use crate::solver::simulate::simulate_with;
use crate::solver::{InitialState, Simulation};
use crate::study::scan::ScanParam;
use crate::units::{m3s_to_mls, mls_to_m3s, pa_to_mmhg};
use crate::validation;
use clap::Args;
use serde::Serialize;
use std::io::Write;
use std::path::PathBuf;

/// Applies the command-line overrides to a scenario, checking every value: the inflow through
/// [`Scenario::set_stevens`], the solver options through [`SolverSettings::apply`] (the rules
/// preset and case files follow too).
pub fn apply_overrides(sc: &mut Scenario, a: &RunArgs) -> Result<(), CliError> {
    let inflow = StevensEdit {
        period_s: a.period_s,
        q_mean_m3_s: a.q_mean_ml_s.map(mls_to_m3s),
        q_max_m3_s: a.q_max_ml_s.map(mls_to_m3s),
    };
    if !inflow.is_empty() {
        sc.set_stevens(inflow).map_err(|e| match e {
            // Name the option: its name is the inflow field's, and the value is in its unit.
            EditError::Inflow(InflowError::OutOfRange {
                field,
                value,
                allowed,
            }) => CliError::input(format!(
                "--{} {value}: must be {allowed}",
                field.replace('_', "-")
            )),
            EditError::NotStevens { preset } => CliError::input(format!(
                "--period-s, --q-mean-ml-s and --q-max-ml-s apply to Stevens inflows; preset `{preset}` has another inflow"
            )),
            // No phase for the pair (Qmean, Qmax): name the options as given.
            other => {
                let given: Vec<String> = [
                    ("--period-s", a.period_s),
                    ("--q-mean-ml-s", a.q_mean_ml_s),
                    ("--q-max-ml-s", a.q_max_ml_s),
                ]
                .iter()
                .filter_map(|(k, v)| v.map(|v| format!("{k} {v}")))
                .collect();
                CliError::input(format!("{}: {other}", given.join(" ")))
            }
        })?;
    }
    let settings = SolverSettings {
        order: a.order,
        elements_per_m: a.elements_per_m,
        init: a.init.map(|i| match i {
            InitArg::Windkessel => InitialState::Windkessel,
            InitArg::Diastolic => InitialState::Diastolic,
            InitArg::Plain => InitialState::Plain,
        }),
        adapt_order: a.uniform_order.then_some(false),
        ..SolverSettings::default()
    };
    settings
        .apply(&mut sc.solver, &sc.network)
        .map_err(|e| CliError::input(e.as_option()))?;
    // An implausible value is named first; when it is also past the solver's bounds, both.
    let implausible = if a.force { None } else { implausible(a) };
    match (sc.check_size(), implausible) {
        (Ok(_), None) => Ok(()),
        (Ok(_), Some(m)) => Err(CliError::input(m)),
        (Err(e), None) => Err(CliError::input(e.as_option())),
        (Err(e), Some(m)) => Err(CliError::input(format!(
            "{m}. Past that, the solver's bounds refuse it too: {}",
            e.as_option()
        ))),
    }
}

/// The inflow options given, each with its scan parameter (whose name is the option's).
fn inflow_options(a: &RunArgs) -> [(ScanParam, Option<f64>); 3] {
    [
        (ScanParam::Period, a.period_s),
        (ScanParam::QMean, a.q_mean_ml_s),
        (ScanParam::QMax, a.q_max_ml_s),
    ]
}

/// The options given outside their physiological range ([`super::plausible`]), one message.
fn implausible(a: &RunArgs) -> Option<String> {
    let found: Vec<String> = inflow_options(a)
        .iter()
        .filter_map(|&(p, v)| {
            let v = v?;
            super::plausible::problem(p, v).map(|m| format!("--{} {v}: {m}", p.cli_name()))
        })
        .collect();
    (!found.is_empty()).then(|| found.join("; "))
}

#[derive(Serialize)]
struct RunRow {
    id: u32,
    name: String,
    group: String,
    p_mean_mmhg: f64,
    p_sys_mmhg: f64,
    p_dia_mmhg: f64,
    pp_mmhg: f64,
    ad_percent: f64,
    rm: f64,
    af_pp: Option<f64>,
    q_mean_ml_s: f64,
}

fn row(q: &ArteryQuantities) -> RunRow {
    let m = &q.midpoint;
    RunRow {
        id: q.id,
        name: q.name.clone(),
        group: q.group.clone(),
        p_mean_mmhg: pa_to_mmhg(m.p_mean),
        p_sys_mmhg: pa_to_mmhg(m.p_sys),
        p_dia_mmhg: pa_to_mmhg(m.p_dia),
        pp_mmhg: pa_to_mmhg(m.pp),
        ad_percent: 100.0 * m.ad,
        rm: m.rm,
        af_pp: q.af_pp,
        q_mean_ml_s: m3s_to_mls(m.q_mean),
    }
}

#[derive(Serialize)]
struct RunSummary<'a> {
    preset: &'a str,
    cycles: usize,
    converged: bool,
    periodic_error: f64,
    periodic_tolerance: f64,
    elements: usize,
    unknowns: usize,
    steps_last_cycle: usize,
    wall_time_s: f64,
    /// The vessel the summary's root values are taken at: `id name`.
    root: String,
    /// What produced the result: preset (and its text's hash), inflow, mesh, options.
    inputs: RunInputs<'a>,
    /// The network's operating summary beside adult ranges (`analysis::physiology`).
    physiology: Vec<SummaryRow>,
    arteries: Vec<RunRow>,
}

/// `pulsescope run`.
pub fn run(a: &RunArgs) -> Result<(), CliError> {
    let mut sc = preset::resolve(&a.preset).map_err(|e| CliError::input(e.to_string()))?;
    apply_overrides(&mut sc, a)?;
    if a.show_parameters {
        return super::parameters::show(&sc, a.format);
    }
    let inputs = RunInputs::new(a, &sc)?;
    let t0 = std::time::Instant::now();
    let progress = RunProgress::new(format!(
        "`{}` (T = {} s, at most {} cycles)",
        sc.name,
        sc.inflow.period(),
        sc.solver.max_cycles
    ));
    let sim = simulate_with(&sc.network, &sc.inflow, &sc.solver, &|| progress.poll());
    progress.finish();
    let sim = sim.map_err(|e| CliError::failed(format!("run failed: {e}")))?;
    let wall = t0.elapsed().as_secs_f64();
    let rows: Vec<RunRow> = network_quantities(&sim, &sc.network)
        .iter()
        .map(row)
        .collect();
    if let Some(path) = &a.waveforms {
        write_waveforms(path, &sc, &sim)?;
    }
    let phys = physiology(&sc.network, &sim);
    let summary = RunSummary {
        preset: &sc.name,
        cycles: sim.cycles,
        converged: sim.converged,
        periodic_error: sim.periodic_error,
        periodic_tolerance: sc.solver.periodic_tolerance,
        elements: sim.elements,
        unknowns: sim.unknowns,
        steps_last_cycle: sim.steps_last_cycle,
        wall_time_s: wall,
        root: format!("{} {}", phys.root_id, phys.root_name),
        inputs,
        physiology: phys.rows(),
        arteries: rows,
    };
    let out = std::io::stdout();
    let mut w = out.lock();
    let res = match a.format {
        Format::Json => serde_json::to_writer_pretty(&mut w, &summary)
            .map_err(|e| e.to_string())
            .and_then(|_| writeln!(w).map_err(|e| e.to_string())),
        Format::Csv => {
            let mut c = csv::Writer::from_writer(&mut w);
            summary
                .arteries
                .iter()
                .try_for_each(|r| c.serialize(r))
                .and_then(|_| c.flush().map_err(csv::Error::from))
                .map_err(|e| e.to_string())
        }
        Format::Table => print_table(&mut w, &summary).map_err(|e| e.to_string()),
    };
    output_result(res)?;
    if !sim.converged {
        eprintln!(
            "warning: not periodic after {} cycles (change {:.2e} > tolerance {:.0e}); results are from the last cycle",
            sim.cycles, sim.periodic_error, sc.solver.periodic_tolerance
        );
    }
    Ok(())
}

/// A closed pipe (`pulsescope run | head`) is not an error; anything else is.
fn output_result(res: Result<(), String>) -> Result<(), CliError> {
    match res {
        Err(e) if !e.contains("Broken pipe") => {
            Err(CliError::failed(format!("writing the output: {e}")))
        }
        _ => Ok(()),
    }
}

fn print_table(w: &mut impl Write, s: &RunSummary) -> std::io::Result<()> {
    writeln!(
        w,
        "{}: {} cycles, {} (cycle-to-cycle change {:.1e}, tolerance {:.0e}); {} elements, {} unknowns, {} steps per cycle; {:.2} s",
        s.preset,
        s.cycles,
        if s.converged { "periodic" } else { "NOT periodic" },
        s.periodic_error,
        s.periodic_tolerance,
        s.elements,
        s.unknowns,
        s.steps_last_cycle,
        s.wall_time_s
    )?;
    writeln!(w, "{}", s.inputs.line())?;
    print_physiology(w, &s.physiology, &s.root)?;
    writeln!(
        w,
        "{:>3}  {:<22} {:<17} {:>8} {:>7} {:>7} {:>6} {:>6}",
        "id", "artery", "group", "p mmHg", "PP mmHg", "AD %", "RM", "AF"
    )?;
    for r in &s.arteries {
        let af = r
            .af_pp
            .map(|v| format!("{v:6.3}"))
            .unwrap_or_else(|| "     -".into());
        writeln!(
            w,
            "{:>3}  {:<22} {:<17} {:>8.1} {:>7.2} {:>7.2} {:>6.3} {}",
            r.id,
            truncate(&r.name, 22),
            truncate(&r.group, 17),
            r.p_mean_mmhg,
            r.pp_mmhg,
            r.ad_percent,
            r.rm,
            af
        )?;
    }
    Ok(())
}

/// The operating summary block: value, unit, adult range and where the value lies.
fn print_physiology(w: &mut impl Write, rows: &[SummaryRow], root: &str) -> std::io::Result<()> {
    writeln!(
        w,
        "operating summary (root: {root}; the ranges' sources: --format json)"
    )?;
    for r in rows {
        let value = r
            .value
            .map_or_else(|| "n/a".to_string(), |v| format!("{v:.*}", r.digits));
        let adult = r.adult.map_or_else(String::new, |[lo, hi]| {
            format!("adult {lo}-{hi}: {}", r.verdict.unwrap_or("n/a"))
        });
        writeln!(
            w,
            "  {:<32} {:>7} {:<9} {:<22} {}",
            truncate(&r.label, 32),
            value,
            r.unit,
            adult,
            r.note
        )?;
    }
    Ok(())
}

/// Long-format CSV: one row per artery and sample of the last cycle.
fn write_waveforms(path: &PathBuf, sc: &Scenario, sim: &Simulation) -> Result<(), CliError> {
    let err = |e: &dyn std::fmt::Display| {
        CliError::failed(format!("--waveforms {}: {e}", path.display()))
    };
    let mut c = csv::Writer::from_path(path).map_err(|e| err(&e))?;
    c.write_record([
        "artery_id",
        "t_s",
        "p_pa",
        "q_m3_per_s",
        "a_m2",
        "u_m_per_s",
    ])
    .map_err(|e| err(&e))?;
    for s in &sim.midpoints {
        let id = sc.network.vessels[s.vessel].id.to_string();
        for k in 0..sim.t.len() {
            c.write_record([
                id.clone(),
                format!("{:.6e}", sim.t[k]),
                format!("{:.6e}", s.p[k]),
                format!("{:.6e}", s.a[k] * s.u[k]),
                format!("{:.6e}", s.a[k]),
                format!("{:.6e}", s.u[k]),
            ])
            .map_err(|e| err(&e))?;
        }
    }
    c.flush().map_err(|e| err(&e))
}

/// Runs each benchmark preset and compares it with the reference data of Boileau et al.
/// (2015): per location and variable, the mean and maximum relative errors over the cycle
/// against the 3D and the 1D finite-volume results. Exits with status 1 when any error is
/// above its threshold (see the thresholds printed with each row).
#[derive(Args, Debug)]
pub struct ValidateArgs {
    /// A case name, or `all`.
    #[arg(long, default_value = "all")]
    pub case: String,
    /// Output format.
    #[arg(long, value_enum, default_value = "table")]
    pub format: Format,
}

/// `pulsescope validate`.
pub fn validate(a: &ValidateArgs) -> Result<(), CliError> {
    let cases = validation::cases();
    let chosen: Vec<&str> = if a.case == "all" {
        cases.clone()
    } else if cases.contains(&a.case.as_str()) {
        vec![a.case.as_str()]
    } else {
        return Err(CliError::input(format!(
            "--case {}: unknown; allowed: all, {}",
            a.case,
            cases.join(", ")
        )));
    };
    let mut reports = Vec::new();
    for case in chosen {
        let r = validation::validate_case(case).map_err(|e| CliError::failed(e.to_string()))?;
        reports.push(r);
    }
    let all: Vec<&validation::LocationReport> =
        reports.iter().flat_map(|r| r.locations.iter()).collect();
    let out = std::io::stdout();
    let mut w = out.lock();
    let res: Result<(), String> = match a.format {
        Format::Json => serde_json::to_writer_pretty(&mut w, &all)
            .map_err(|e| e.to_string())
            .and_then(|_| writeln!(w).map_err(|e| e.to_string())),
        Format::Csv => {
            (|| -> Result<(), String> {
                writeln!(w, "case,location,source,variable,mean_rel,max_rel,mean_threshold,max_threshold,pass")
                .map_err(|e| e.to_string())?;
                for l in &all {
                    for (var, n, t) in variables(l) {
                        writeln!(
                            w,
                            "{},{},{},{var},{:.6e},{:.6e},{},{},{}",
                            l.case,
                            l.location,
                            l.source,
                            n.mean_rel,
                            n.max_rel,
                            t.0,
                            t.1,
                            n.mean_rel <= t.0 && n.max_rel <= t.1
                        )
                        .map_err(|e| e.to_string())?;
                    }
                }
                Ok(())
            })()
        }
        Format::Table => (|| -> std::io::Result<()> {
            for r in &reports {
                writeln!(
                    w,
                    "{}: {} cycles{}",
                    r.case,
                    r.cycles,
                    if r.converged { "" } else { " (NOT periodic)" }
                )?;
                writeln!(
                    w,
                    "  {:<15} {:<5} {:<14} {:>9} {:>9}   {:>15}  result",
                    "location", "ref", "variable", "mean err", "max err", "thresholds"
                )?;
                for l in &r.locations {
                    for (var, n, t) in variables(l) {
                        let ok = n.mean_rel <= t.0 && n.max_rel <= t.1;
                        writeln!(
                            w,
                            "  {:<15} {:<5} {:<14} {:>8.3}% {:>8.3}%   {:>6.1}% / {:>4.1}%  {}",
                            l.location,
                            l.source,
                            var,
                            100.0 * n.mean_rel,
                            100.0 * n.max_rel,
                            100.0 * t.0,
                            100.0 * t.1,
                            if ok { "ok" } else { "FAIL" }
                        )?;
                    }
                }
            }
            Ok(())
        })()
        .map_err(|e| e.to_string()),
    };
    output_result(res)?;
    let failed = all.iter().filter(|l| !l.passes()).count();
    if failed > 0 {
        return Err(CliError::failed(format!(
            "{failed} of {} reference comparisons exceed their thresholds",
            all.len()
        )));
    }
    Ok(())
}

fn variables(
    l: &validation::LocationReport,
) -> [(&'static str, &validation::Norms, (f64, f64)); 3] {
    [
        ("pressure", &l.pressure, l.thresholds.pressure),
        ("flow", &l.flow, l.thresholds.flow),
        ("radius change", &l.radius, l.thresholds.radius),
    ]
}
