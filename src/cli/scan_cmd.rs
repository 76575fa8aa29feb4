//! `pulsescope scan`: sweeps of the deterministic model over one parameter or a grid of two
//! (the science is in [`crate::study::scan`]; this file parses the arguments and prints).

use super::output::ellipsize;
use super::{CliError, Format};
use crate::preset::{self, Scenario};
use crate::study::scan::{
    knob_name, linspace, run_sweep, sweep_grid, CaseKnobs, Knob, ScanError, ScanParam, ScanParams,
    ScanPoint, ScanResult, StiffnessTarget, Sweep, MAX_POINTS,
};
use crate::units::pa_to_mmhg;
use clap::Args;
use serde::Serialize;
use std::io::Write;
use std::sync::Arc;

/// Sweeps one parameter (or a grid of two) of the deterministic model on the thread pool and
/// prints the quantities of every artery for each value.
///
/// Parameters: period-s (T, s), q-mean-ml-s (Qmean, ml/s), q-max-ml-s (Qmax, ml/s) and
/// stiffness (factor on beta of the aorta, or of the artery --stiffness-of names); the short
/// names (T, Qmean, Qmax, as `predict` takes them) work too. With --case, every input of the
/// case is a parameter too, by its name in the case file (`--case limbs10.toml --param
/// R_lleg=0.8:1.2:5`), in the case's unit. Values: `LO:HI:N` (N >= 2 equally spaced, ends
/// included), `A,B,C`, or one value; printed as written. Values of T, Qmean, Qmax and the
/// stiffness outside the physiological ranges are refused unless --force.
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
    /// Preset: a built-in name or a TOML file (needs a Stevens inflow); default: the case's own
    /// network with --case, else network55.
    #[arg(long, visible_alias = "network")]
    pub preset: Option<String>,
    /// A case (built-in name or case file) whose inputs --param may name; the scan runs on
    /// its network (its scenario), the inputs not swept at the network's own values.
    #[arg(long, value_name = "NAME|FILE")]
    pub case: Option<String>,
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
        "NAME=LO:HI:N (N >= 2), NAME=A,B,C or NAME=V; once for a sweep, twice for a grid. NAME: {}; \
         with --case, any input of the case by its name (in the case's unit)",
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

/// The dimension a `--param` name means: a case input by its name first (T, Qmean, Qmax of
/// the case are the parameters of that name), then a parameter's name.
fn knob_named(knobs: Option<&CaseKnobs>, name: &str) -> Option<Knob> {
    knobs
        .and_then(|k| k.find(name))
        .map(Knob::Input)
        .or_else(|| param_named(name).map(Knob::Param))
}

/// Every allowed `--param` name, for messages.
fn allowed_names(knobs: Option<&CaseKnobs>) -> String {
    let short: Vec<&str> = ScanParam::ALL.iter().map(|p| p.label()).collect();
    let mut s = format!("{} (or {})", ScanParam::names(), short.join(", "));
    match knobs {
        Some(k) if !k.knobs.is_empty() => {
            let names: Vec<&str> = k.knobs.iter().map(|k| k.name.as_str()).collect();
            s.push_str(&format!(
                ", or an input of case `{}`: {}",
                k.case.name,
                names.join(", ")
            ));
        }
        Some(_) => {}
        None => s.push_str("; --case NAME|FILE adds the inputs of a case"),
    }
    s
}

/// Parses `NAME=LO:HI:N`, `NAME=A,B,C` or `NAME=V` into the parameter and its values.
pub fn parse_sweep(s: &str) -> Result<Sweep, CliError> {
    parse_sweep_of(None, s)
}

/// [`parse_sweep`] with the inputs of a case as parameters too.
pub fn parse_sweep_of(knobs: Option<&CaseKnobs>, s: &str) -> Result<Sweep, CliError> {
    let bad = |m: String| CliError::input(format!("--param `{s}`: {m}"));
    let Some((name, spec)) = s.split_once('=') else {
        return Err(bad(format!(
            "expected NAME=LO:HI:N, NAME=A,B,C or NAME=V with NAME one of {}",
            allowed_names(knobs)
        )));
    };
    let knob = knob_named(knobs, name.trim()).ok_or_else(|| {
        bad(format!(
            "unknown parameter `{name}`; allowed: {}",
            allowed_names(knobs)
        ))
    })?;
    let values = parse_values(spec, name.trim(), &bad)?;
    if let Knob::Param(param) = knob {
        let (min, max) = param.range();
        if let Some(v) = values.iter().find(|v| !(**v > 0.0)) {
            return Err(bad(format!(
                "{} = {v} must be positive (a useful range is {min} to {max})",
                param.cli_name()
            )));
        }
    }
    Ok(Sweep { knob, values })
}

/// The values of `LO:HI:N`, `A,B,C` or `V`.
fn parse_values(
    spec: &str,
    name: &str,
    bad: &dyn Fn(String) -> CliError,
) -> Result<Vec<f64>, CliError> {
    let num = |t: &str| -> Result<f64, CliError> {
        t.trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| bad(format!("`{t}` is not a number: expected a finite number")))
    };
    if !spec.contains(':') {
        return spec.split(',').map(num).collect();
    }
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
             included), or give the one value as {name}={lo}"
        )));
    }
    Ok(linspace(lo, hi, n))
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

/// The column name of a swept dimension: the parameter's command-line name with `_`, or the
/// case input's name.
fn column(knobs: Option<&CaseKnobs>, k: Knob) -> String {
    knob_name(knobs, k).replace('-', "_")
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

/// What a command line runs: the scenario, the case's knobs, the swept dimensions and the
/// checked grid.
struct Plan {
    sc: Scenario,
    knobs: Option<CaseKnobs>,
    swept: Vec<Knob>,
    points: Vec<ScanPoint>,
}

/// The scenario (the case's, or the preset's) and the case's knobs of `--case`/`--preset`.
fn base(a: &ScanArgs) -> Result<(Scenario, Option<CaseKnobs>), CliError> {
    match &a.case {
        Some(c) => {
            let case = crate::study::case::resolve_on(c, a.preset.as_deref())
                .map_err(|e| CliError::input(format!("--case {c}: {e}")))?;
            let sc = case.scenario.clone();
            Ok((sc, Some(CaseKnobs::of_case(Arc::new(case)))))
        }
        None => {
            let name = a.preset.as_deref().unwrap_or(preset::DEFAULT_NETWORK);
            let sc = preset::resolve(name).map_err(|e| CliError::input(e.to_string()))?;
            Ok((sc, None))
        }
    }
}

/// The plan of a command line; every point is checked before any runs.
fn plan(a: &ScanArgs) -> Result<Plan, CliError> {
    if a.params.len() > 2 {
        return Err(CliError::input(format!(
            "--param given {} times: a scan sweeps one parameter or a grid of two",
            a.params.len()
        )));
    }
    let (sc, knobs) = base(a)?;
    let sweeps = a
        .params
        .iter()
        .map(|s| parse_sweep_of(knobs.as_ref(), s))
        .collect::<Result<Vec<_>, _>>()?;
    if let [x, y] = &sweeps[..] {
        if x.knob == y.knob {
            return Err(CliError::input(format!(
                "--param {} given twice: a grid needs two different parameters",
                knob_name(knobs.as_ref(), x.knob)
            )));
        }
    }
    let mut params = ScanParams::nominal(&sc);
    params.target = stiffness_target(&sc, &a.stiffness_of)?;
    for id in &a.artery {
        if sc.network.index_of(*id).is_none() {
            return Err(CliError::input(format!(
                "--artery {id}: preset `{}` has no artery with that id",
                sc.name
            )));
        }
    }
    let centre = ScanPoint {
        params,
        inputs: knobs.as_ref().map_or_else(Vec::new, CaseKnobs::nominal),
    };
    let points =
        sweep_grid(&centre, &sweeps).map_err(|e: ScanError| CliError::input(e.to_string()))?;
    let swept: Vec<Knob> = sweeps.iter().map(|s| s.knob).collect();
    let k = knobs.as_ref();
    for pt in &points {
        pt.apply(&sc, k)
            .map_err(|e| CliError::input(format!("{}: {e}", pt.describe(k, &swept))))?;
    }
    // The solver's bounds first (they hold with --force too), then the physiological ranges.
    if !a.force {
        for (text, sw) in a.params.iter().zip(&sweeps) {
            let Knob::Param(param) = sw.knob else {
                continue;
            };
            if let Some((v, m)) = sw
                .values
                .iter()
                .find_map(|&v| super::plausible::problem(param, v).map(|m| (v, m)))
            {
                return Err(CliError::input(format!(
                    "--param `{text}`: {} = {v}: {m}",
                    param.cli_name()
                )));
            }
        }
    }
    Ok(Plan {
        sc,
        knobs,
        swept,
        points,
    })
}

/// `pulsescope scan`.
pub fn scan(a: &ScanArgs) -> Result<(), CliError> {
    let p = plan(a)?;
    let k = p.knobs.as_ref();
    eprintln!(
        "scan: {} runs of `{}` on {} threads",
        p.points.len(),
        p.sc.name,
        rayon::current_num_threads()
    );
    let t0 = std::time::Instant::now();
    let results = run_sweep(&p.sc, k, &p.points);
    eprintln!("scan: done in {:.1} s", t0.elapsed().as_secs_f64());
    let columns: Vec<String> = p.swept.iter().map(|s| column(k, *s)).collect();
    let mut rows = Vec::new();
    let mut failed = 0;
    for (pt, r) in p.points.iter().zip(&results) {
        match r {
            Ok(r) => push_rows(&mut rows, pt, r, (k, &p.swept), &a.artery),
            Err(e) => {
                failed += 1;
                eprintln!("scan: {} failed: {e}", pt.describe(k, &p.swept));
            }
        }
    }
    let out = std::io::stdout();
    let mut w = out.lock();
    let res = match a.format {
        Format::Json => serde_json::to_writer_pretty(&mut w, &rows)
            .map_err(|e| e.to_string())
            .and_then(|_| writeln!(w).map_err(|e| e.to_string())),
        Format::Csv => write_csv(&mut w, &columns, &rows).map_err(|e| e.to_string()),
        Format::Table => write_table(&mut w, &columns, &rows).map_err(|e| e.to_string()),
    };
    res.map_err(|e| CliError::failed(format!("writing the output: {e}")))?;
    if failed > 0 {
        return Err(CliError::failed(format!(
            "{failed} of {} runs failed",
            p.points.len()
        )));
    }
    Ok(())
}

/// The rows of one finished point (the selected arteries only, all when none is selected).
fn push_rows(
    rows: &mut Vec<ScanRow>,
    pt: &ScanPoint,
    r: &ScanResult,
    (knobs, swept): (Option<&CaseKnobs>, &[Knob]),
    arteries: &[u32],
) {
    if !r.converged {
        eprintln!(
            "warning: {}: not periodic after {} cycles",
            pt.describe(knobs, swept),
            r.cycles
        );
    }
    for q in &r.quantities {
        if !arteries.is_empty() && !arteries.contains(&q.id) {
            continue;
        }
        rows.push(ScanRow {
            params: swept
                .iter()
                .map(|k| (column(knobs, *k), pt.get(*k)))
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

fn write_csv(w: &mut impl Write, columns: &[String], rows: &[ScanRow]) -> Result<(), csv::Error> {
    // The flattened map does not serialize to CSV: write the records by hand.
    let mut c = csv::Writer::from_writer(w);
    let mut head: Vec<String> = columns.to_vec();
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
        // In the sweep order (the map's own order is alphabetical); values as written.
        let mut rec = Vec::with_capacity(head.len());
        for col in columns {
            rec.push(r.params.get(col).map_or(String::new(), |v| v.to_string()));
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

fn write_table(w: &mut impl Write, columns: &[String], rows: &[ScanRow]) -> std::io::Result<()> {
    for col in columns {
        write!(w, "{col:>12} ")?;
    }
    writeln!(
        w,
        "{:>3}  {:<22} {:>8} {:>7} {:>6} {:>6} {:>6}",
        "id", "artery", "p mmHg", "PP mmHg", "AD %", "RM", "AF"
    )?;
    for r in rows {
        for col in columns {
            // As written: the shortest text that reads back as the value.
            let v = r
                .params
                .get(col)
                .map_or_else(|| "-".to_string(), |v| v.to_string());
            write!(w, "{v:>12} ")?;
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
