//! Why the reflection magnitude's indices converge slowly (issue 19 §1): fine one-input scans
//! of the model at the arteries whose RM indices move most between two levels of a
//! proximal-distal store, with the instants of the separated waves' extrema along the scan,
//! and the gain of the smooth reading RM_rms on the same store.
//!
//! ```text
//! cargo run --release --example rm_kinks -- STORE OUT.csv [--steps 200] [--level 5]
//!     [--scan T,xi1] [--base 0,0,0,0,0,0] [--arteries 45,51] [--no-gain]
//! ```
//!
//! - STORE: a study directory of the proximal-distal case (or any case) complete to `--level`
//!   (default 5); the worst arteries are the 4 with the largest RM index change from level
//!   `level - 1` to `level` (`study::convergence`), or the user ids of `--arteries`.
//! - Scans: each input of `--scan` (default T and the first KL mode xi1) over its whole range,
//!   `--steps` points (default 200), the other inputs at the reference coordinates of `--base`
//!   (default 0, their means), run through the study's own map from inputs to a model
//!   (`study::sample::scenario_at`), each run warm-started from the previous one (sequential:
//!   the same answer for any thread count).
//! - Along each scan, per worst artery: RM = (max - min P_b) / (max - min P_f) from the
//!   solver's full-resolution cycle (every time step; the solver's own RM), RM_rms (the RMS
//!   reading, `analysis::wave_separation`), and the phases t/T of the argmax and argmin of
//!   P_f and P_b. A switch is a step where one of those phases moves by more than 0.05 of a
//!   cycle; the table prints RM's one-sided slopes (3 steps each side) there, and RM_rms's.
//!   The CSV also has PP and the phases of the pressure's argmax and argmin (the same
//!   mechanism for PP: a systolic peak and a late reflected one of about equal height).
//! - Gain (unless `--no-gain`): RM and RM_rms recomputed from the stored 64-point waveforms of every sample
//!   (u = Q/A, c(A) from the sample's own walls), and the solver's stored RM, each through the
//!   study's chaos at every complete level: hold-out error and largest index change per step.
//!
//! The CSV (one row per scan step and worst artery) holds every number of the evidence.

use pulsescope::analysis::wave_separation::{separate, Separation};
use pulsescope::solver::simulate::{simulate_from, Simulation};
use pulsescope::solver::PeriodicState;
use pulsescope::study::convergence::{fits, steps, study_steps, Fit, Step, Thresholds};
use pulsescope::study::record::SampleRecord;
use pulsescope::study::sample::scenario_at;
use pulsescope::study::stats::PointResult;
use pulsescope::study::{case, store, Qoi, Study};
use pulsescope::units::PA_PER_MMHG;
use std::fmt::Write as _;
use std::io::BufRead;
use std::path::Path;

type Res<T> = Result<T, Box<dyn std::error::Error>>;

/// Arteries scanned.
const WORST: usize = 4;
/// A phase change (fraction of the cycle) between two scan steps that counts as a switch.
const SWITCH: f64 = 0.05;

fn open(dir: &Path) -> Res<(Study, Vec<PointResult>)> {
    let m = store::read_manifest(dir)?;
    let c = case::parse(
        &m.case_text,
        &m.case_origin,
        m.case_dir.as_deref().map(Path::new),
    )?;
    let study = Study::new(c, Some(m.level))?;
    let (stored, _) = store::read_samples(dir)?;
    let points = study.points_from_store(&stored)?;
    Ok((study, points))
}

/// The RM column's step into `level`, and the vessels of its largest index changes.
fn worst_arteries(study: &Study, points: &[PointResult], level: usize) -> Res<Vec<usize>> {
    let q = rm_index(study)?;
    let st = study_steps(&study.ctx, points)?;
    let step = st.iter().find(|s| s.level == level).ok_or_else(|| {
        format!(
            "the store has no complete level {level} after level {}",
            level - 1
        )
    })?;
    let n = study.ctx.arteries.len();
    let mut v: Vec<(f64, usize)> = (0..n)
        .map(|a| {
            let o = &step.outputs[study.ctx.artery_column(q, a)];
            (o.change.first.max(o.change.total), a)
        })
        .collect();
    v.sort_by(|x, y| y.0.total_cmp(&x.0));
    Ok(v.iter().take(WORST).map(|&(_, a)| a).collect())
}

fn rm_index(study: &Study) -> Res<usize> {
    study
        .ctx
        .quantities
        .iter()
        .position(|&q| q == Qoi::Rm)
        .ok_or_else(|| "the case does not keep RM".into())
}

/// What one scan step records at one artery.
#[derive(Clone, Copy, Default)]
struct Wave {
    rm: f64,
    rm_rms: f64,
    pf: f64,
    pb: f64,
    /// Phases t/T of argmax P_f, argmin P_f, argmax P_b, argmin P_b.
    phases: [f64; 4],
    pp: f64,
    /// Phases t/T of the pressure's argmax and argmin.
    p_phases: [f64; 2],
}

fn arg_phase(t: &[f64], w: &[f64], period: f64, max: bool) -> f64 {
    let k = (0..w.len())
        .max_by(|&i, &j| {
            let o = w[i].total_cmp(&w[j]);
            if max {
                o
            } else {
                o.reverse()
            }
        })
        .unwrap_or(0);
    t[k] / period
}

fn wave_of(sim: &Simulation, vessel: usize, rho: f64) -> Wave {
    let s = &sim.midpoints[vessel];
    let sep: Separation = separate(&sim.t, &s.p, &s.u, &s.c, rho);
    let ph = |w: &[f64], max| arg_phase(&sim.t, w, sim.period_s, max);
    let (pmax, pmin) =
        s.p.iter()
            .fold((f64::NEG_INFINITY, f64::INFINITY), |(h, l), &x| {
                (h.max(x), l.min(x))
            });
    Wave {
        pp: pmax - pmin,
        p_phases: [ph(&s.p, true), ph(&s.p, false)],
        rm: sep.reflection_magnitude(),
        rm_rms: sep.rms_reflection_magnitude(&sim.t),
        pf: sep.forward_amplitude,
        pb: sep.backward_amplitude,
        phases: [
            ph(&sep.forward, true),
            ph(&sep.forward, false),
            ph(&sep.backward, true),
            ph(&sep.backward, false),
        ],
    }
}

/// One scan of input `input` over `steps` reference coordinates in [-1, 1], the others at
/// `base`: the physical value and the wave of every vessel of `vessels` per step.
fn scan(study: &Study, input: usize, steps: usize, base: &[f64], vessels: &[usize]) -> Res<Scan> {
    let case = &study.case;
    let rho = case.scenario.network.blood.rho;
    let mut start: Option<PeriodicState> = None;
    let mut out = Vec::with_capacity(steps);
    for i in 0..steps {
        let mut xi = base.to_vec();
        xi[input] = -1.0 + 2.0 * i as f64 / (steps - 1) as f64;
        let x: Vec<f64> = case
            .inputs
            .iter()
            .zip(&xi)
            .map(|(inp, &z)| inp.distribution.to_physical(z))
            .collect();
        let sc = scenario_at(case, &x)?;
        let sim = simulate_from(&sc.network, &sc.inflow, &sc.solver, start.as_ref(), &|| {
            false
        })?;
        out.push((
            x[input],
            vessels.iter().map(|&v| wave_of(&sim, v, rho)).collect(),
        ));
        start = Some(sim.end_state);
    }
    Ok(out)
}

/// A scan: per step, the input's physical value and the waves of the scanned arteries.
type Scan = Vec<(f64, Vec<Wave>)>;

/// A switch of an extremum's instant between steps `i - 1` and `i`.
struct Switch {
    at: f64,
    which: &'static str,
    from: f64,
    to: f64,
    /// RM's slope over the 3 steps before and after, and RM_rms's [1 / input unit] (NaN at
    /// the scan's first step).
    rm_slopes: (f64, f64),
    rms_slopes: (f64, f64),
    /// |RM change| across the switch over the median |RM change| of a step (a jump if >> 1).
    rm_step_ratio: f64,
}

const PHASE_NAMES: [&str; 4] = ["argmax P_f", "argmin P_f", "argmax P_b", "argmin P_b"];

fn switches(s: &[(f64, Vec<Wave>)], j: usize) -> Vec<Switch> {
    let slope = |i0: usize, i1: usize, f: &dyn Fn(&Wave) -> f64| {
        (f(&s[i1].1[j]) - f(&s[i0].1[j])) / (s[i1].0 - s[i0].0)
    };
    let mut d_rm: Vec<f64> = s
        .windows(2)
        .map(|w| (w[1].1[j].rm - w[0].1[j].rm).abs())
        .collect();
    let d_at = d_rm.clone();
    d_rm.sort_by(f64::total_cmp);
    let median_step = d_rm.get(d_rm.len() / 2).copied().unwrap_or(f64::NAN);
    let mut out = Vec::new();
    for i in 1..s.len() {
        for (k, name) in PHASE_NAMES.iter().enumerate() {
            let (a, b) = (s[i - 1].1[j].phases[k], s[i].1[j].phases[k]);
            // the phase is periodic: a move from 0.99 to 0.01 is 0.02
            let d = (b - a).rem_euclid(1.0).min((a - b).rem_euclid(1.0));
            if d <= SWITCH {
                continue;
            }
            let (l0, r1) = ((i - 1).saturating_sub(3), (i + 3).min(s.len() - 1));
            let (l1, r0) = (i - 1, i);
            out.push(Switch {
                at: 0.5 * (s[i - 1].0 + s[i].0),
                which: name,
                from: a,
                to: b,
                rm_slopes: (slope(l0, l1, &|w| w.rm), slope(r0, r1, &|w| w.rm)),
                rms_slopes: (slope(l0, l1, &|w| w.rm_rms), slope(r0, r1, &|w| w.rm_rms)),
                rm_step_ratio: d_at[i - 1] / median_step,
            });
        }
    }
    out
}

/// Where the pressure's argmax or argmin moves by more than [`SWITCH`] (a kink of PP).
fn pressure_switches(s: &[(f64, Vec<Wave>)], j: usize) -> Vec<f64> {
    s.windows(2)
        .filter(|w| {
            (0..2).any(|k| {
                let (a, b) = (w[0].1[j].p_phases[k], w[1].1[j].p_phases[k]);
                (b - a).rem_euclid(1.0).min((a - b).rem_euclid(1.0)) > SWITCH
            })
        })
        .map(|w| 0.5 * (w[0].0 + w[1].0))
        .collect()
}

fn print_evidence(study: &Study, name: &str, s: &[(f64, Vec<Wave>)], vessels: &[usize]) {
    println!("\n### Scan of {name} ({} steps)\n", s.len());
    println!("| artery | RM range | RM_rms range | PP range [mmHg] | PP switches at | switches | first switches (at, which, phase from -> to, RM slope left / right, RM_rms slope left / right, RM step / median step) |");
    println!("|---|---|---|---|---|---|---|");
    for (j, &v) in vessels.iter().enumerate() {
        let range = |f: &dyn Fn(&Wave) -> f64| {
            let vals: Vec<f64> = s.iter().map(|r| f(&r.1[j])).collect();
            let (lo, hi) = vals
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &x| {
                    (l.min(x), h.max(x))
                });
            format!("{lo:.4} - {hi:.4}")
        };
        let sw = switches(s, j);
        let mut text = String::new();
        for w in sw.iter().take(4) {
            let _ = write!(
                text,
                "{:.4} {} {:.3} -> {:.3}, RM {:+.3} / {:+.3}, RM_rms {:+.3} / {:+.3}, step x{:.1}; ",
                w.at,
                w.which,
                w.from,
                w.to,
                w.rm_slopes.0,
                w.rm_slopes.1,
                w.rms_slopes.0,
                w.rms_slopes.1,
                w.rm_step_ratio
            );
        }
        let a = &study.ctx.arteries[v];
        let psw: Vec<String> = pressure_switches(s, j)
            .iter()
            .map(|x| format!("{x:.4}"))
            .collect();
        println!(
            "| A{} {} | {} | {} | {} | {} | {} | {} |",
            a.id,
            a.name,
            range(&|w| w.rm),
            range(&|w| w.rm_rms),
            range(&|w| w.pp / PA_PER_MMHG),
            psw.join(", "),
            sw.len(),
            text.trim_end_matches("; ")
        );
    }
}

fn write_csv(path: &Path, study: &Study, scans: &[(&str, Scan)], vessels: &[usize]) -> Res<()> {
    let mut text = String::from(
        "scan,step,value,artery_id,rm,rm_rms,p_forward_pa,p_backward_pa,phase_fmax,phase_fmin,\
         phase_bmax,phase_bmin,pp_pa,phase_pmax,phase_pmin\n",
    );
    for (name, s) in scans {
        for (i, (x, waves)) in s.iter().enumerate() {
            for (w, &v) in waves.iter().zip(vessels) {
                let _ = writeln!(
                    text,
                    "{name},{i},{x},{},{},{},{},{},{},{},{},{},{},{},{}",
                    study.ctx.arteries[v].id,
                    w.rm,
                    w.rm_rms,
                    w.pf,
                    w.pb,
                    w.phases[0],
                    w.phases[1],
                    w.phases[2],
                    w.phases[3],
                    w.pp,
                    w.p_phases[0],
                    w.p_phases[1]
                );
            }
        }
    }
    std::fs::write(path, text)?;
    Ok(())
}

/// RM (max - min) and RM_rms of every artery from a record's 64-point waveforms: u = Q/A,
/// c = sqrt(beta sqrt(A) / (2 rho)) with the sample's own walls at the midpoint, the cycle
/// closed by repeating the first sample at t = T.
fn rm_from_waveforms(study: &Study, rec: &SampleRecord) -> Res<Option<(Vec<f64>, Vec<f64>)>> {
    let Some(o) = rec.output() else {
        return Ok(None);
    };
    let sc = scenario_at(&study.case, &rec.inputs)?;
    let net = &sc.network;
    let rho = net.blood.rho;
    let w = &o.waveforms;
    let n = w.samples_per_cycle;
    let t: Vec<f64> = (0..=n).map(|k| w.period_s * k as f64 / n as f64).collect();
    let closed =
        |v: &[f32]| -> Vec<f64> { v.iter().chain(v.first()).map(|&x| f64::from(x)).collect() };
    let (mut amp, mut rms) = (Vec::new(), Vec::new());
    for (v, ves) in net.vessels.iter().enumerate() {
        let beta = ves.stiffness.beta_at(0.5 * ves.length_m);
        let (p, q, a) = (closed(w.pressure(v)), closed(w.flow(v)), closed(w.area(v)));
        let u: Vec<f64> = q.iter().zip(&a).map(|(q, a)| q / a).collect();
        let c: Vec<f64> = a
            .iter()
            .map(|&a| (beta * a.sqrt() / (2.0 * rho)).sqrt())
            .collect();
        let s = separate(&t, &p, &u, &c, rho);
        amp.push(s.reflection_magnitude());
        rms.push(s.rms_reflection_magnitude(&t));
    }
    Ok(Some((amp, rms)))
}

/// Every record of the store (streamed, one line at a time) as rows
/// `[RM stored | RM 64-point | RM_rms 64-point]` in the order of the study's grid.
fn rm_rows(dir: &Path, study: &Study, points: &[PointResult]) -> Res<Vec<Option<Vec<f64>>>> {
    let q = rm_index(study)?;
    let n_art = study.ctx.arteries.len();
    let index = study.grid.key_index();
    let keys: std::collections::HashMap<String, usize> =
        index.iter().map(|(k, &i)| (k.to_string(), i)).collect();
    let mut rows: Vec<Option<Vec<f64>>> = vec![None; study.grid.len()];
    for f in store::record_files(dir)?.0 {
        for line in std::io::BufReader::new(std::fs::File::open(&f)?).lines() {
            let Ok(rec) = serde_json::from_str::<SampleRecord>(&line?) else {
                continue;
            };
            let Some(&k) = keys.get(&rec.key) else {
                continue;
            };
            if rows[k].is_some() {
                continue;
            }
            let (PointResult::Ok(y), Some((amp, rms))) =
                (&points[k], rm_from_waveforms(study, &rec)?)
            else {
                continue;
            };
            let stored = &y[study.ctx.artery_column(q, 0)..study.ctx.artery_column(q, 0) + n_art];
            rows[k] = Some([stored, &amp, &rms].concat());
        }
    }
    Ok(rows)
}

/// Per step and reading: the worst and median hold-out error over the arteries, the largest
/// index change, and the arteries that pass both checks.
fn print_gain(st: &[Step], n_art: usize) {
    let th = Thresholds::DEFAULT;
    println!(
        "\n### The gain: RM readings through the study's chaos, level by level ({} arteries)\n",
        n_art
    );
    println!("| step | reading | hold-out worst | hold-out median | largest index change | median index change | arteries with hold-out <= {} and index change <= {} |", th.holdout, th.total);
    println!("|---|---|---|---|---|---|---|");
    let names = [
        "RM (solver, stored)",
        "RM (64-point waveforms)",
        "RM_rms (64-point waveforms)",
    ];
    for s in st {
        for (r, name) in names.iter().enumerate() {
            let outs = &s.outputs[r * n_art..(r + 1) * n_art];
            let mut h: Vec<f64> = outs.iter().map(|o| o.holdout).collect();
            let mut c: Vec<f64> = outs
                .iter()
                .map(|o| o.change.first.max(o.change.total))
                .collect();
            h.sort_by(f64::total_cmp);
            c.sort_by(f64::total_cmp);
            let pass = outs
                .iter()
                .filter(|o| {
                    o.holdout <= th.holdout && o.change.first.max(o.change.total) <= th.total
                })
                .count();
            println!(
                "| {} -> {} | {name} | {:.3} | {:.3} | {:.3} | {:.3} | {pass} |",
                s.from_level,
                s.level,
                h[n_art - 1],
                h[n_art / 2],
                c[n_art - 1],
                c[n_art / 2]
            );
        }
    }
}

/// The two readings side by side at the last fitted level: mean and total indices of the
/// solver's RM and of RM_rms at the scanned arteries, and over all arteries the spread of the
/// ratio of their means and the largest total-index difference.
fn print_agreement(study: &Study, fit: &Fit, vessels: &[usize], n_art: usize) {
    let st = &fit.statistics;
    let inputs = &study.ctx.inputs;
    println!(
        "\n### The two readings at level {} ({} runs, order {}): mean and total indices S_T\n",
        fit.level, fit.points, fit.order
    );
    println!(
        "| artery | E[RM] | E[RM_rms] | S_T of RM ({}) | S_T of RM_rms |",
        inputs.join(", ")
    );
    println!("|---|---|---|---|---|");
    let fmt = |v: &[f64]| {
        v.iter()
            .map(|x| format!("{x:.2}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    for &v in vessels {
        let (a, b) = (&st[v], &st[2 * n_art + v]);
        let art = &study.ctx.arteries[v];
        println!(
            "| A{} | {:.3} | {:.3} | {} | {} |",
            art.id,
            a.mean,
            b.mean,
            fmt(&a.total),
            fmt(&b.total)
        );
    }
    let mut ratio: Vec<f64> = (0..n_art)
        .map(|v| st[2 * n_art + v].mean / st[v].mean)
        .collect();
    ratio.sort_by(f64::total_cmp);
    let dst = (0..n_art)
        .flat_map(|v| {
            st[v]
                .total
                .iter()
                .zip(&st[2 * n_art + v].total)
                .map(|(x, y)| (x - y).abs())
                .collect::<Vec<_>>()
        })
        .fold(0.0, f64::max);
    let dominant_same = (0..n_art)
        .filter(|&v| {
            let arg = |t: &[f64]| (0..t.len()).max_by(|&i, &j| t[i].total_cmp(&t[j]));
            arg(&st[v].total) == arg(&st[2 * n_art + v].total)
        })
        .count();
    println!(
        "\nOver the {n_art} arteries: E[RM_rms] / E[RM] from {:.3} to {:.3} (median {:.3}); largest |S_T(RM) - S_T(RM_rms)| {:.3}; the same dominant input (largest S_T) at {dominant_same} of {n_art}.",
        ratio[0],
        ratio[n_art - 1],
        ratio[n_art / 2],
        dst
    );
}

/// The command line (module docs).
struct Opts {
    store: String,
    csv: String,
    steps: usize,
    level: usize,
    scan: Vec<String>,
    base: Option<Vec<f64>>,
    arteries: Option<Vec<u32>>,
    gain: bool,
}

fn opts() -> Res<Opts> {
    let usage = "usage: rm_kinks STORE OUT.csv [--steps N] [--level L] [--scan T,xi1] \
                 [--base x1,...] [--arteries ID,...] [--no-gain]";
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut o = Opts {
        store: args.first().ok_or(usage)?.clone(),
        csv: args.get(1).ok_or(usage)?.clone(),
        steps: 200,
        level: 5,
        scan: vec!["T".into(), "xi1".into()],
        base: None,
        arteries: None,
        gain: true,
    };
    let mut it = args[2..].iter();
    while let Some(flag) = it.next() {
        if flag == "--no-gain" {
            o.gain = false;
            continue;
        }
        let v = it.next().ok_or(usage)?;
        let list = || v.split(',').map(str::trim);
        match flag.as_str() {
            "--steps" => o.steps = v.parse()?,
            "--level" => o.level = v.parse()?,
            "--scan" => o.scan = list().map(String::from).collect(),
            "--base" => o.base = Some(list().map(str::parse).collect::<Result<_, _>>()?),
            "--arteries" => o.arteries = Some(list().map(str::parse).collect::<Result<_, _>>()?),
            other => return Err(format!("unknown option {other}; {usage}").into()),
        }
    }
    if o.steps < 8 || o.level < 2 {
        return Err(format!("--steps must be at least 8 and --level at least 2; {usage}").into());
    }
    Ok(o)
}

/// The scanned vessels: the ids of `--arteries`, or the worst ones of the store.
fn vessels_of(o: &Opts, study: &Study, points: &[PointResult]) -> Res<Vec<usize>> {
    let Some(ids) = &o.arteries else {
        return worst_arteries(study, points, o.level);
    };
    ids.iter()
        .map(|&id| {
            study
                .ctx
                .arteries
                .iter()
                .position(|a| a.id == id)
                .ok_or_else(|| format!("--arteries: the network has no artery of id {id}").into())
        })
        .collect()
}

fn main() -> Res<()> {
    let o = opts()?;
    let args: Vec<String> = std::env::args().skip(1).collect();
    println!(
        "`cargo run --release --example rm_kinks -- {}`\n",
        args.join(" ")
    );
    let dir = Path::new(&o.store);
    let (study, points) = open(dir)?;
    let vessels = vessels_of(&o, &study, &points)?;
    let ids: Vec<String> = vessels
        .iter()
        .map(|&v| format!("A{}", study.ctx.arteries[v].id))
        .collect();
    match o.arteries {
        Some(_) => println!("Arteries: {}", ids.join(", ")),
        None => println!(
            "Worst RM arteries by index change {} -> {}: {}",
            o.level - 1,
            o.level,
            ids.join(", ")
        ),
    }
    let base = o
        .base
        .clone()
        .unwrap_or_else(|| vec![0.0; study.case.dim()]);
    if base.len() != study.case.dim() || base.iter().any(|x| x.is_nan() || x.abs() > 1.0) {
        return Err(format!(
            "--base: {} reference coordinates in [-1, 1] expected",
            study.case.dim()
        )
        .into());
    }
    let mut scanned = Vec::new();
    for name in &o.scan {
        let i = study
            .case
            .inputs
            .iter()
            .position(|i| &i.name == name)
            .ok_or_else(|| {
                format!(
                    "--scan: no input `{name}`; the case has {}",
                    study.case.input_names().join(", ")
                )
            })?;
        scanned.push((name.as_str(), i));
    }
    let scans = std::thread::scope(|sc| {
        let hs: Vec<_> = scanned
            .iter()
            .map(|&(name, i)| {
                let (study, vessels, base) = (&study, &vessels, &base);
                let h = sc.spawn(move || {
                    scan(study, i, o.steps, base, vessels).map_err(|e| e.to_string())
                });
                (name, h)
            })
            .collect();
        hs.into_iter()
            .map(|(n, h)| Ok((n, h.join().map_err(|_| "scan thread panicked")??)))
            .collect::<Result<Vec<_>, Box<dyn std::error::Error>>>()
    })?;
    println!("Base point (reference coordinates of the inputs not scanned): {base:?}");
    for (name, s) in &scans {
        print_evidence(&study, name, s, &vessels);
    }
    write_csv(Path::new(&o.csv), &study, &scans, &vessels)?;
    if o.gain {
        let rows = rm_rows(dir, &study, &points)?;
        let rows_ref: Vec<Option<&[f64]>> = rows.iter().map(|r| r.as_deref()).collect();
        let n_art = study.ctx.arteries.len();
        let rule = |l: usize| study.ctx.projector(l).map(Some);
        let f = fits(&study.grid, &rows_ref, 3 * n_art, &rule)?;
        print_gain(&steps(&study.grid, &rows_ref, &f)?, n_art);
        for fit in f.iter().rev().take(2).rev() {
            print_agreement(&study, fit, &vessels, n_art);
        }
    }
    Ok(())
}
