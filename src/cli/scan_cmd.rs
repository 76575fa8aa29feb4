//! `pulsescope scan`: sweeps of the deterministic model over one parameter or a grid of two
//! (the science is in [`crate::study::scan`]; this file parses the arguments and prints).

use super::output::ellipsize;
use super::{CliError, Format};
use crate::preset::{self, Scenario};
use crate::study::scan::{
    linspace, run_sweep, sweep_grid, ScanError, ScanParam, ScanParams, ScanResult, StiffnessTarget,
    Sweep, MAX_POINTS,
};
use crate::units::pa_to_mmhg;
use clap::Args;
use serde::Serialize;
use std::io::Write;

/// Sweeps one parameter (or a grid of two) of the deterministic model on the thread pool and
/// prints the quantities of every artery for each value.
///
/// Parameters: period-s (T, s), q-mean-ml-s (Qmean, ml/s), q-max-ml-s (Qmax, ml/s) and
/// stiffness (factor on beta of the aorta, or of the artery --stiffness-of names); the short
/// names (T, Qmean, Qmax, as `predict` takes them) work too. Values: `LO:HI:N` (N >= 2 equally
/// spaced, ends included), `A,B,C`, or one value. Values outside the physiological ranges are
/// refused unless --force.
#[derive(Args, Debug)]
pub struct ScanArgs {
    #[arg(long = "param", value_name = "NAME=VALUES", required = true, help = param_help())]
    pub params: Vec<String>,
    /// Run values outside the physiological ranges (listed under --param).
    #[arg(long)]
    pub force: bool,
    /// What the stiffness factor applies to: `aorta` or an artery id (1..55).
    #[arg(long, value_name = "aorta|ID", default_value = "aorta")]
    pub stiffness_of: String,
    /// Only these artery ids (comma-separated); all by default.
    #[arg(long, value_name = "IDS", value_delimiter = ',')]
    pub artery: Vec<u32>,
    /// Preset: a built-in name or a TOML file (needs a Stevens inflow).
    #[arg(long, visible_alias = "network", default_value = crate::preset::DEFAULT_NETWORK)]
    pub preset: String,
    #[arg(long, value_enum, default_value = "table")]
    pub format: Format,
}

/// The help of `--param`: the forms and every parameter with its short name, unit and range.
fn param_help() -> String {
    let names: Vec<String> = ScanParam::ALL
        .iter()
        .map(|&p| {
            let (lo, hi) = p.range();
            format!(
                "{} ({}, {lo}-{hi}{})",
                p.cli_name(),
                p.label(),
                unit_suffix(p)
            )
        })
        .collect();
    format!(
        "NAME=LO:HI:N (N >= 2), NAME=A,B,C or NAME=V; once for a sweep, twice for a grid. NAME: {}",
        names.join(", ")
    )
}

/// The unit of a parameter's values in help texts.
fn unit_suffix(p: ScanParam) -> &'static str {
    match p {
        ScanParam::Period => " s",
        ScanParam::QMean | ScanParam::QMax => " ml/s",
        ScanParam::Stiffness => " x beta",
    }
}

/// The parameter a `--param` name means: its command-line name (`period-s`) or its short
/// name (`T`, `Qmean`, `Qmax`, `stiff`, the names `predict` and the workbench use), either
/// case-insensitive.
fn param_named(name: &str) -> Option<ScanParam> {
    ScanParam::parse(name).or_else(|| {
        ScanParam::ALL.into_iter().find(|p| {
            p.cli_name().eq_ignore_ascii_case(name) || p.label().eq_ignore_ascii_case(name)
        })
    })
}

/// Parses `NAME=LO:HI:N`, `NAME=A,B,C` or `NAME=V` into the parameter and its values.
pub fn parse_sweep(s: &str) -> Result<Sweep, CliError> {
    let bad = |m: String| CliError::input(format!("--param `{s}`: {m}"));
    let Some((name, spec)) = s.split_once('=') else {
        return Err(bad(format!(
            "expected NAME=LO:HI:N, NAME=A,B,C or NAME=V with NAME one of {}",
            ScanParam::names()
        )));
    };
    let param = param_named(name.trim()).ok_or_else(|| {
        let short: Vec<&str> = ScanParam::ALL.iter().map(|p| p.label()).collect();
        bad(format!(
            "unknown parameter `{name}`; allowed: {} (or {})",
            ScanParam::names(),
            short.join(", ")
        ))
    })?;
    let num = |t: &str| -> Result<f64, CliError> {
        t.trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| bad(format!("`{t}` is not a number: expected a finite number")))
    };
    let values = if spec.contains(':') {
        let parts: Vec<&str> = spec.split(':').collect();
        let [lo, hi, n] = parts[..] else {
            return Err(bad(format!(
                "expected a range LO:HI:N (three fields) or values V1,V2,..., got {} fields",
                parts.len()
            )));
        };
        let (lo, hi) = (num(lo)?, num(hi)?);
        let n: usize = n.trim().parse().map_err(|_| {
            bad(format!(
                "the count `{n}` must be a whole number from 1 to {MAX_POINTS}"
            ))
        })?;
        if n == 0 || n > MAX_POINTS {
            return Err(bad(format!("the count {n} must be from 1 to {MAX_POINTS}")));
        }
        if n == 1 && lo != hi {
            return Err(bad(format!(
                "the count 1 would run {lo} alone: a range LO:HI:N must have N >= 2 (ends \
                 included), or give the one value as {}={lo}",
                name.trim()
            )));
        }
        linspace(lo, hi, n)
    } else {
        spec.split(',').map(num).collect::<Result<Vec<_>, _>>()?
    };
    let (min, max) = param.range();
    if let Some(v) = values.iter().find(|v| !(**v > 0.0)) {
        return Err(bad(format!(
            "{} = {v} must be positive (a useful range is {min} to {max})",
            param.cli_name()
        )));
    }
    Ok(Sweep { param, values })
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

/// The column name of a swept parameter.
fn column(p: ScanParam) -> String {
    p.cli_name().replace('-', "_")
}

/// The stiffness target of `--stiffness-of`.
fn stiffness_target(sc: &Scenario, of: &str) -> Result<StiffnessTarget, CliError> {
    match of.trim() {
        "aorta" => Ok(StiffnessTarget::Aorta),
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
            Ok(StiffnessTarget::Artery(v))
        }
    }
}

/// The scenario, the swept parameters and the checked grid of a command line.
fn plan(a: &ScanArgs) -> Result<(Scenario, Vec<ScanParam>, Vec<ScanParams>), CliError> {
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
        .collect::<Result<Vec<_>, _>>()?;
    if let [x, y] = &sweeps[..] {
        if x.param == y.param {
            return Err(CliError::input(format!(
                "--param {} given twice: a grid needs two different parameters",
                x.param.cli_name()
            )));
        }
    }
    let sc = preset::resolve(&a.preset).map_err(|e| CliError::input(e.to_string()))?;
    let mut base = ScanParams::nominal(&sc);
    base.target = stiffness_target(&sc, &a.stiffness_of)?;
    for id in &a.artery {
        if sc.network.index_of(*id).is_none() {
            return Err(CliError::input(format!(
                "--artery {id}: preset `{}` has no artery with that id",
                sc.name
            )));
        }
    }
    let points =
        sweep_grid(base, &sweeps).map_err(|e: ScanError| CliError::input(e.to_string()))?;
    let swept: Vec<ScanParam> = sweeps.iter().map(|s| s.param).collect();
    // Check every point before running any.
    for pt in &points {
        pt.apply(&sc)
            .map_err(|e| CliError::input(format!("{}: {e}", pt.describe(&swept))))?;
    }
    // The solver's bounds first (they hold with --force too), then the physiological ranges.
    if !a.force {
        for (text, sw) in a.params.iter().zip(&sweeps) {
            if let Some((v, m)) = sw
                .values
                .iter()
                .find_map(|&v| super::plausible::problem(sw.param, v).map(|m| (v, m)))
            {
                return Err(CliError::input(format!(
                    "--param `{text}`: {} = {v}: {m}",
                    sw.param.cli_name()
                )));
            }
        }
    }
    Ok((sc, swept, points))
}

/// `pulsescope scan`.
pub fn scan(a: &ScanArgs) -> Result<(), CliError> {
    let (sc, swept, points) = plan(a)?;
    eprintln!(
        "scan: {} runs of `{}` on {} threads",
        points.len(),
        sc.name,
        rayon::current_num_threads()
    );
    let t0 = std::time::Instant::now();
    let results = run_sweep(&sc, &points);
    eprintln!("scan: done in {:.1} s", t0.elapsed().as_secs_f64());
    let mut rows = Vec::new();
    let mut failed = 0;
    for (pt, r) in points.iter().zip(&results) {
        match r {
            Ok(r) => push_rows(&mut rows, pt, r, &swept, &a.artery),
            Err(e) => {
                failed += 1;
                eprintln!("scan: {} failed: {e}", pt.describe(&swept));
            }
        }
    }
    let out = std::io::stdout();
    let mut w = out.lock();
    let res = match a.format {
        Format::Json => serde_json::to_writer_pretty(&mut w, &rows)
            .map_err(|e| e.to_string())
            .and_then(|_| writeln!(w).map_err(|e| e.to_string())),
        Format::Csv => write_csv(&mut w, &swept, &rows).map_err(|e| e.to_string()),
        Format::Table => write_table(&mut w, &swept, &rows).map_err(|e| e.to_string()),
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

/// The rows of one finished point (the selected arteries only, all when none is selected).
fn push_rows(
    rows: &mut Vec<ScanRow>,
    pt: &ScanParams,
    r: &ScanResult,
    swept: &[ScanParam],
    arteries: &[u32],
) {
    if !r.converged {
        eprintln!(
            "warning: {}: not periodic after {} cycles",
            pt.describe(swept),
            r.cycles
        );
    }
    for q in &r.quantities {
        if !arteries.is_empty() && !arteries.contains(&q.id) {
            continue;
        }
        rows.push(ScanRow {
            params: swept.iter().map(|p| (column(*p), pt.get(*p))).collect(),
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

fn write_csv(w: &mut impl Write, swept: &[ScanParam], rows: &[ScanRow]) -> Result<(), csv::Error> {
    // The flattened map does not serialize to CSV: write the records by hand.
    let mut c = csv::Writer::from_writer(w);
    let mut head: Vec<String> = swept.iter().map(|p| column(*p)).collect();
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
        for p in swept {
            rec.push(
                r.params
                    .get(&column(*p))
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

fn write_table(w: &mut impl Write, swept: &[ScanParam], rows: &[ScanRow]) -> std::io::Result<()> {
    for p in swept {
        write!(w, "{:>12} ", p.cli_name())?;
    }
    writeln!(
        w,
        "{:>3}  {:<22} {:>8} {:>7} {:>6} {:>6} {:>6}",
        "id", "artery", "p mmHg", "PP mmHg", "AD %", "RM", "AF"
    )?;
    for r in rows {
        for p in swept {
            let v = r.params.get(&column(*p)).copied().unwrap_or(f64::NAN);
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
            ellipsize(&r.name, 22),
            r.p_mean_mmhg,
            r.pp_mmhg,
            r.ad_percent,
            r.rm,
            af
        )?;
    }
    Ok(())
}
