//! `pulsescope tui` (the workbench, also what `pulsescope` alone opens) and `pulsescope scan`
//! (sweeps of the deterministic model over one parameter or a grid of two).

use super::{CliError, Format};
use crate::preset;
use crate::tui::scan::{run_point, ScanParam, ScanParams, ScanResult, StiffnessTarget};
use crate::units::pa_to_mmhg;
use clap::Args;
use rayon::prelude::*;
use serde::Serialize;
use std::io::Write;
use std::path::PathBuf;

/// The terminal workbench: the artery tree, waveforms, Sobol' indices and live studies.
#[derive(Args, Debug)]
pub struct TuiArgs {
    /// Follow a study directory that another process fills (read only; no runs here).
    #[arg(long, value_name = "DIR")]
    pub watch: Option<PathBuf>,
    /// Where the cases' study directories are (`<DIR>/<case>`).
    #[arg(long, value_name = "DIR", default_value = "studies")]
    pub studies: PathBuf,
    /// Worker threads of the visible study (default: available cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Target level of every case (default: each case's own; for quick checks and tests).
    #[arg(long, hide = true)]
    pub level: Option<usize>,
}

impl Default for TuiArgs {
    /// What `pulsescope` alone opens: the default cases in `studies/<case>`.
    fn default() -> Self {
        TuiArgs {
            watch: None,
            studies: PathBuf::from("studies"),
            threads: None,
            level: None,
        }
    }
}

/// Sweeps one parameter (or a grid of two) of the deterministic model on the thread pool and
/// prints the quantities of every artery for each value.
///
/// Parameters: period-s (T, s), q-mean-ml-s (Qmean, ml/s), q-max-ml-s (Qmax, ml/s) and
/// stiffness (factor on beta of the aorta, or of the artery --stiffness-of names). Values:
/// `LO:HI:N` (N equally spaced, ends included), `A,B,C`, or one value.
#[derive(Args, Debug)]
pub struct ScanArgs {
    /// NAME=LO:HI:N, NAME=A,B,C or NAME=V; once for a sweep, twice for a grid.
    #[arg(long = "param", value_name = "NAME=VALUES", required = true)]
    pub params: Vec<String>,
    /// What the stiffness factor applies to: `aorta` or an artery id (1..55).
    #[arg(long, value_name = "aorta|ID", default_value = "aorta")]
    pub stiffness_of: String,
    /// Only these artery ids (comma-separated); all by default.
    #[arg(long, value_name = "IDS", value_delimiter = ',')]
    pub artery: Vec<u32>,
    /// Preset: a built-in name or a TOML file (needs a Stevens inflow).
    #[arg(long, default_value = "network55")]
    pub preset: String,
    #[arg(long, value_enum, default_value = "table")]
    pub format: Format,
}

/// The workbench (`pulsescope` with no command opens it with the defaults).
pub fn tui(a: &TuiArgs) -> Result<(), CliError> {
    crate::tui::engine::launch(a).map_err(CliError::failed)
}

/// Most points one scan may have.
pub const MAX_POINTS: usize = 10_000;

/// Parses `NAME=LO:HI:N`, `NAME=A,B,C` or `NAME=V` into the parameter and its values.
pub fn parse_sweep(s: &str) -> Result<(ScanParam, Vec<f64>), String> {
    let names = || {
        ScanParam::ALL
            .iter()
            .map(|p| p.cli_name())
            .collect::<Vec<_>>()
            .join(", ")
    };
    let Some((name, spec)) = s.split_once('=') else {
        return Err(format!(
            "--param `{s}`: expected NAME=LO:HI:N, NAME=A,B,C or NAME=V with NAME one of {}",
            names()
        ));
    };
    let p = ScanParam::parse(name.trim()).ok_or_else(|| {
        format!(
            "--param `{s}`: unknown parameter `{name}`; allowed: {}",
            names()
        )
    })?;
    let num = |t: &str| -> Result<f64, String> {
        t.trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| format!("--param `{s}`: `{t}` is not a number"))
    };
    let values = if spec.contains(':') {
        let parts: Vec<&str> = spec.split(':').collect();
        let [lo, hi, n] = parts[..] else {
            return Err(format!(
                "--param `{s}`: a range is LO:HI:N (three fields), got {} fields",
                parts.len()
            ));
        };
        let (lo, hi) = (num(lo)?, num(hi)?);
        let n: usize = n.trim().parse().map_err(|_| {
            format!("--param `{s}`: the count `{n}` must be a whole number from 1 to {MAX_POINTS}")
        })?;
        if n == 0 || n > MAX_POINTS {
            return Err(format!(
                "--param `{s}`: the count {n} must be from 1 to {MAX_POINTS}"
            ));
        }
        if n == 1 {
            vec![lo]
        } else {
            (0..n)
                .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
                .collect()
        }
    } else {
        spec.split(',').map(num).collect::<Result<Vec<_>, _>>()?
    };
    let (min, max) = p.range();
    if let Some(v) = values.iter().find(|v| !(**v > 0.0)) {
        return Err(format!(
            "--param `{s}`: {} = {v} must be positive (a useful range is {min} to {max})",
            p.cli_name()
        ));
    }
    Ok((p, values))
}

#[derive(Serialize)]
struct ScanRow {
    #[serde(flatten)]
    params: std::collections::BTreeMap<String, f64>,
    id: u32,
    name: String,
    group: String,
    p_mean_mmhg: f64,
    pp_mmhg: f64,
    ad_percent: f64,
    rm: f64,
    af_pp: Option<f64>,
}

/// `pulsescope scan`.
pub fn scan(a: &ScanArgs) -> Result<(), CliError> {
    if a.params.len() > 2 {
        return Err(CliError::input(format!(
            "--param given {} times: a scan sweeps one parameter or a grid of two",
            a.params.len()
        )));
    }
    let sweeps = a
        .params
        .iter()
        .map(|s| parse_sweep(s))
        .collect::<Result<Vec<_>, _>>()
        .map_err(CliError::input)?;
    if sweeps.len() == 2 && sweeps[0].0 == sweeps[1].0 {
        return Err(CliError::input(format!(
            "--param {} given twice: a grid needs two different parameters",
            sweeps[0].0.cli_name()
        )));
    }
    let sc = preset::resolve(&a.preset).map_err(|e| CliError::input(e.to_string()))?;
    let mut base = ScanParams::nominal(&sc);
    base.target = match a.stiffness_of.trim() {
        "aorta" => StiffnessTarget::Aorta,
        id => {
            let n: u32 = id.parse().map_err(|_| {
                CliError::input(format!(
                    "--stiffness-of `{id}`: expected `aorta` or an artery id"
                ))
            })?;
            let v = sc.network.index_of(n).ok_or_else(|| {
                CliError::input(format!(
                    "--stiffness-of {n}: preset `{}` has no artery with that id",
                    sc.name
                ))
            })?;
            StiffnessTarget::Artery(v)
        }
    };
    for id in &a.artery {
        if sc.network.index_of(*id).is_none() {
            return Err(CliError::input(format!(
                "--artery {id}: preset `{}` has no artery with that id",
                sc.name
            )));
        }
    }
    // The grid, first parameter slowest.
    let mut points: Vec<ScanParams> = vec![base];
    for (p, values) in &sweeps {
        points = points
            .iter()
            .flat_map(|pt| {
                values.iter().map(move |v| {
                    let mut q = *pt;
                    q.set(*p, *v);
                    q
                })
            })
            .collect();
    }
    if points.len() > MAX_POINTS {
        return Err(CliError::input(format!(
            "the grid has {} points; at most {MAX_POINTS}",
            points.len()
        )));
    }
    // Check every point before running any.
    for pt in &points {
        pt.apply(&sc)
            .map_err(|e| CliError::input(format!("{}: {e}", describe(pt, &sweeps))))?;
    }
    eprintln!(
        "scan: {} runs of `{}` on {} threads",
        points.len(),
        sc.name,
        rayon::current_num_threads()
    );
    let t0 = std::time::Instant::now();
    let results: Vec<Result<ScanResult, String>> = points
        .par_iter()
        .map(|pt| run_point(&sc, pt, &|| false).map_err(|e| e.to_string()))
        .collect();
    eprintln!("scan: done in {:.1} s", t0.elapsed().as_secs_f64());
    let mut rows = Vec::new();
    let mut failed = 0;
    for (pt, r) in points.iter().zip(&results) {
        let r = match r {
            Ok(r) => r,
            Err(e) => {
                failed += 1;
                eprintln!("scan: {} failed: {e}", describe(pt, &sweeps));
                continue;
            }
        };
        if !r.converged {
            eprintln!(
                "warning: {}: not periodic after {} cycles",
                describe(pt, &sweeps),
                r.cycles
            );
        }
        for q in &r.quantities {
            if !a.artery.is_empty() && !a.artery.contains(&q.id) {
                continue;
            }
            rows.push(ScanRow {
                params: sweeps
                    .iter()
                    .map(|(p, _)| (p.cli_name().replace('-', "_"), pt.get(*p)))
                    .collect(),
                id: q.id,
                name: q.name.clone(),
                group: q.group.clone(),
                p_mean_mmhg: pa_to_mmhg(q.midpoint.p_mean),
                pp_mmhg: pa_to_mmhg(q.midpoint.pp),
                ad_percent: 100.0 * q.midpoint.ad,
                rm: q.midpoint.rm,
                af_pp: q.af_pp,
            });
        }
    }
    let out = std::io::stdout();
    let mut w = out.lock();
    let res = match a.format {
        Format::Json => serde_json::to_writer_pretty(&mut w, &rows)
            .map_err(|e| e.to_string())
            .and_then(|_| writeln!(w).map_err(|e| e.to_string())),
        Format::Csv => write_csv(&mut w, &sweeps, &rows).map_err(|e| e.to_string()),
        Format::Table => write_table(&mut w, &sweeps, &rows).map_err(|e| e.to_string()),
    };
    res.map_err(|e| CliError::failed(format!("writing the output: {e}")))?;
    if failed > 0 {
        return Err(CliError::failed(format!(
            "{failed} of {} runs failed",
            points.len()
        )));
    }
    Ok(())
}

fn describe(pt: &ScanParams, sweeps: &[(ScanParam, Vec<f64>)]) -> String {
    sweeps
        .iter()
        .map(|(p, _)| format!("{}={}", p.cli_name(), pt.get(*p)))
        .collect::<Vec<_>>()
        .join(" ")
}

fn write_csv(
    w: &mut impl Write,
    sweeps: &[(ScanParam, Vec<f64>)],
    rows: &[ScanRow],
) -> Result<(), csv::Error> {
    // The flattened map does not serialize to CSV: write the records by hand.
    let mut c = csv::Writer::from_writer(w);
    let mut head: Vec<String> = sweeps
        .iter()
        .map(|(p, _)| p.cli_name().replace('-', "_"))
        .collect();
    head.extend(
        [
            "id",
            "name",
            "group",
            "p_mean_mmhg",
            "pp_mmhg",
            "ad_percent",
            "rm",
            "af_pp",
        ]
        .map(String::from),
    );
    c.write_record(&head)?;
    for r in rows {
        // In the sweep order (the map's own order is alphabetical).
        let mut rec = Vec::with_capacity(head.len());
        for (p, _) in sweeps {
            rec.push(
                r.params
                    .get(&p.cli_name().replace('-', "_"))
                    .map_or(String::new(), |v| v.to_string()),
            );
        }
        rec.extend([
            r.id.to_string(),
            r.name.clone(),
            r.group.clone(),
            format!("{:.4}", r.p_mean_mmhg),
            format!("{:.4}", r.pp_mmhg),
            format!("{:.4}", r.ad_percent),
            format!("{:.5}", r.rm),
            r.af_pp.map_or(String::new(), |v| format!("{v:.5}")),
        ]);
        c.write_record(&rec)?;
    }
    c.flush()?;
    Ok(())
}

fn write_table(
    w: &mut impl Write,
    sweeps: &[(ScanParam, Vec<f64>)],
    rows: &[ScanRow],
) -> std::io::Result<()> {
    for (p, _) in sweeps {
        write!(w, "{:>12} ", p.cli_name())?;
    }
    writeln!(
        w,
        "{:>3}  {:<22} {:>8} {:>7} {:>6} {:>6} {:>6}",
        "id", "artery", "p mmHg", "PP mmHg", "AD %", "RM", "AF"
    )?;
    for r in rows {
        for (p, _) in sweeps {
            let v = r
                .params
                .get(&p.cli_name().replace('-', "_"))
                .copied()
                .unwrap_or(f64::NAN);
            write!(w, "{v:>12.4} ")?;
        }
        let af = r
            .af_pp
            .map(|v| format!("{v:6.3}"))
            .unwrap_or_else(|| "     -".into());
        writeln!(
            w,
            "{:>3}  {:<22} {:>8.1} {:>7.2} {:>6.2} {:>6.3} {}",
            r.id,
            crate::tui::widgets::truncate(&r.name, 22),
            r.p_mean_mmhg,
            r.pp_mmhg,
            r.ad_percent,
            r.rm,
            af
        )?;
    }
    Ok(())
}
