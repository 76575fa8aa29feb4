//! Warm starts (issue 10): a study run starts from the linear prediction of the stored periodic
//! states of the nearest points of a lower level. Checked here: the warm-started samples agree with cold-started ones
//! within a bound derived from the periodic tolerance; the donors, hence the bits, do not
//! depend on the thread count, on a resume from the store, or (for a sharded run) on the order
//! the shards run in; a damaged or mismatched donor state starts the run cold with a reason.
//! Coarse meshes (5 elements/m), release mode.

mod common;

use pulsescope::solver::simulate::simulate_from;
use pulsescope::solver::{PeriodicState, SolverError};
use pulsescope::study::case;
use pulsescope::study::store::{NullSink, SampleSink, Store};
use pulsescope::study::{run_shard, Qoi, SampleRecord, Shard, Study, StudyEvent};
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;
use std::sync::mpsc;

/// The periodic tolerance of the cases here.
const TOL: f64 = 1e-3;

fn solver_table() -> String {
    format!("\n[solver]\nelements_per_m = 5.0\nperiodic_tolerance = {TOL}\nmax_cycles = 30\n")
}

/// The inflow case (3 inputs, paper ranges) at `level`, coarse mesh, tolerance [`TOL`].
fn inflow(level: usize) -> case::Case {
    let text = common::small_inflow_case("warm-inflow", level, 5, 1, r#""pp", "ad", "rm""#, 8);
    let text = text.replace(
        "periodic_tolerance = 1e-2\nmax_cycles = 8",
        &format!("periodic_tolerance = {TOL}\nmax_cycles = 30"),
    );
    case::parse(&text, "warm-inflow.toml", None).expect("case")
}

/// The built-in proximal-distal case (inflow + 3 KL modes of the aortic c0 field) with a
/// coarse mesh and tolerance [`TOL`].
fn proximal_distal() -> case::Case {
    let text = case::builtin("proximal-distal")
        .expect("built-in")
        .to_string()
        + &solver_table();
    case::parse(&text, "proximal-distal-coarse.toml", None).expect("case")
}

fn tmp(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("warm_start");
    std::fs::create_dir_all(&dir).expect("temp dir");
    let p = dir.join(name);
    let _ = std::fs::remove_dir_all(&p);
    p
}

/// Runs `study` (optionally one shard) into `sink` on `threads` threads; the fresh records,
/// sorted by key.
fn run_into(
    study: &Study,
    sink: &mut dyn SampleSink,
    threads: usize,
    shard: Option<Shard>,
    prior: Vec<pulsescope::study::stats::PointResult>,
) -> Vec<SampleRecord> {
    let (tx, rx) = mpsc::channel();
    let cancel = AtomicBool::new(false);
    run_shard(study, prior, sink, threads, &tx, &cancel, shard).expect("study runs");
    drop(tx);
    let mut recs: Vec<SampleRecord> = rx
        .iter()
        .filter_map(|e| match e {
            StudyEvent::SampleFinished { sample, .. } => Some(*sample),
            _ => None,
        })
        .collect();
    recs.sort_by(|a, b| a.key.cmp(&b.key));
    recs
}

fn run_mem(study: &Study, threads: usize) -> Vec<SampleRecord> {
    run_into(study, &mut NullSink, threads, None, Vec::new())
}

/// Runs `study` into the store at `dir` (resuming what is there); the fresh records.
fn run_store(study: &Study, dir: &Path, shard: Option<Shard>) -> Vec<SampleRecord> {
    let tag = shard.map(|s| s.file_tag());
    let (mut store, stored, _) = Store::open(
        dir,
        &study.case,
        study.level,
        study.grid.len(),
        tag.as_deref(),
    )
    .expect("store");
    let prior = study.points_from_store(&stored).expect("prior");
    run_into(study, &mut store, 1, shard, prior)
}

fn mean_cycles(recs: &[SampleRecord]) -> f64 {
    let c: usize = recs
        .iter()
        .filter_map(|r| r.output())
        .map(|o| o.cycles)
        .sum();
    c as f64 / recs.len() as f64
}

/// The records without their wall times (the only field that may differ between two runs).
fn timeless(recs: &[SampleRecord]) -> Vec<SampleRecord> {
    let mut v = recs.to_vec();
    for r in &mut v {
        if let pulsescope::study::SampleOutcome::Ok(o) = &mut r.outcome {
            o.elapsed_s = 0.0;
        }
    }
    v
}

/// Warm vs cold, every artery, PP, AD and RM. The bound, from the periodic criterion: a run
/// stops when its midpoint pressures change by less than `TOL * PP_v` from one cycle to the
/// next. The transient decays by a factor r <= 0.3 a cycle (measured: the cycle-to-cycle
/// changes of these runs fall by 0.14-0.3 a cycle), so what remains after the last cycle is at
/// most `r / (1 - r) < 0.43` of the last change, `0.43 TOL PP_v` pointwise. A maximum and a
/// minimum each move by that much: PP by `0.86 TOL PP_v`, for each of the two runs; so
/// `|PP_warm - PP_cold| <= 1.7 TOL PP`, and we allow `2 TOL` relative. AD = (A_max - A_min) /
/// A_min moves with the pressure extremes through the tube law, dA/A = dp / (2 rho c^2)
/// [small against 1] times the same PP bound: `2 TOL` relative as well. RM = |P_b| / |P_f|
/// (backward over forward wave amplitudes, both built from p and q over the cycle): each
/// amplitude moves by at most the PP bound relative, so the ratio by twice that: `4 TOL`
/// relative.
fn assert_agree(warm: &[SampleRecord], cold: &[SampleRecord], what: &str) {
    assert_eq!(warm.len(), cold.len());
    let mut worst = [0.0f64; 3];
    for (w, c) in warm.iter().zip(cold) {
        assert_eq!(w.key, c.key);
        let (ow, oc) = (w.output().expect("ok"), c.output().expect("ok"));
        assert!(ow.converged && oc.converged, "{what} {}: converged", w.key);
        for (i, (q, rel)) in [
            (Qoi::Pp, 2.0 * TOL),
            (Qoi::Ad, 2.0 * TOL),
            (Qoi::Rm, 4.0 * TOL),
        ]
        .into_iter()
        .enumerate()
        {
            let (vw, vc) = (ow.values(q).expect("kept"), oc.values(q).expect("kept"));
            for (a, (x, y)) in vw.iter().zip(vc).enumerate() {
                let d = (x - y).abs() / y.abs();
                worst[i] = worst[i].max(d);
                assert!(
                    d <= rel,
                    "{what} point {} artery {a} {q:?}: warm {x} cold {y} (rel {d:.2e} > {rel:.1e})",
                    w.key
                );
            }
        }
    }
    eprintln!(
        "{what}: worst relative differences PP {:.2e} AD {:.2e} RM {:.2e}",
        worst[0], worst[1], worst[2]
    );
}

#[test]
fn warm_started_runs_agree_with_cold_runs() {
    for (name, case, level) in [
        ("inflow", inflow(3), 3),
        // Level 3: starts interpolated across the KL modes' walls (the pressure blend).
        ("proximal-distal", proximal_distal(), 3),
    ] {
        let mut study = Study::new(case, Some(level)).expect("study");
        let warm = run_mem(&study, 2);
        study.warm_start = false;
        let cold = run_mem(&study, 2);
        let lvl1 = warm.iter().filter(|r| r.level == 1).count();
        let started_warm = warm
            .iter()
            .filter(|r| r.output().is_some_and(|o| o.warm_from.is_some()))
            .count();
        assert_eq!(lvl1, 1);
        assert_eq!(
            started_warm,
            warm.len() - 1,
            "{name}: every point above level 1 warm"
        );
        assert!(cold
            .iter()
            .all(|r| r.output().is_some_and(|o| o.warm_from.is_none())));
        // Above level 2 every start is the sparse-grid interpolant of the level below (no
        // fallback noted) with weights summing to 1 (it reproduces constants).
        for r in warm.iter().filter(|r| r.level > 2) {
            let o = r.output().expect("ok");
            assert_eq!(o.warm_refused, None, "{name} {}", r.key);
            let sum: f64 = o.warm_weights.iter().map(|(_, w)| w).sum();
            assert!(
                (sum - 1.0).abs() < 1e-12,
                "{name} {}: weights sum {sum}",
                r.key
            );
        }
        let (mw, mc) = (mean_cycles(&warm), mean_cycles(&cold));
        eprintln!("{name} level {level}: mean cycles warm {mw:.2}, cold {mc:.2}");
        assert!(
            mw < mc,
            "{name}: warm starts need fewer cycles ({mw} vs {mc})"
        );
        assert_agree(&warm, &cold, name);
    }
}

/// 1 vs 2 threads: the same donors, so the same bits (every field but the wall time); a study
/// run to level 2 and resumed to level 3 from its store (donor states decoded from the record
/// text) gives the very records of a fresh level-3 run.
#[test]
fn warm_starts_are_independent_of_threads_and_resume() {
    let study = Study::new(inflow(3), Some(3)).expect("study");
    let one = run_mem(&study, 1);
    let two = run_mem(&study, 2);
    assert_eq!(timeless(&one), timeless(&two), "1 vs 2 threads");

    let dir = tmp("resume");
    let low = Study::new(inflow(3), Some(2)).expect("study");
    let first = run_store(&low, &dir, None);
    let rest = run_store(&study, &dir, None);
    assert_eq!(first.len() + rest.len(), one.len());
    let mut all = [first, rest].concat();
    all.sort_by(|a, b| a.key.cmp(&b.key));
    // The grid index is that of the target level's grid (informative only).
    for (a, b) in all.iter_mut().zip(&one) {
        a.index = b.index;
    }
    assert_eq!(
        timeless(&all),
        timeless(&one),
        "resumed from the store vs fresh"
    );
}

/// Sharded: a shard's donors are its own lower-level points, so two shards give the same
/// records whichever runs first, and a shard without a donor of its own starts cold.
#[test]
fn sharded_warm_starts_do_not_depend_on_the_shard_order() {
    let study = Study::new(inflow(2), Some(2)).expect("study");
    let (s0, s1) = (
        Shard::new(0, 2).expect("shard"),
        Shard::new(1, 2).expect("shard"),
    );
    let (a, b) = (tmp("shards-a"), tmp("shards-b"));
    let mut ra = [
        run_store(&study, &a, Some(s0)),
        run_store(&study, &a, Some(s1)),
    ]
    .concat();
    let mut rb = [
        run_store(&study, &b, Some(s1)),
        run_store(&study, &b, Some(s0)),
    ]
    .concat();
    ra.sort_by(|x, y| x.key.cmp(&y.key));
    rb.sort_by(|x, y| x.key.cmp(&y.key));
    assert_eq!(ra.len(), 7);
    assert_eq!(
        timeless(&ra),
        timeless(&rb),
        "shard order changed the records"
    );
    for r in &ra {
        let warm = r.output().is_some_and(|o| o.warm_from.is_some());
        // Level 1 is point 0 (shard 0); shard 1's level-2 points have no own donor.
        assert_eq!(
            warm,
            r.level == 2 && r.index % 2 == 0,
            "point {} ({})",
            r.key,
            r.index
        );
    }
}

/// A damaged donor state in the store: the runs that would start from it start cold and say
/// why; nothing panics. The solver itself refuses states that do not fit.
#[test]
fn a_bad_donor_state_is_refused_with_a_reason() {
    let dir = tmp("corrupt");
    let low = Study::new(inflow(2), Some(1)).expect("study");
    let first = run_store(&low, &dir, None);
    assert_eq!(first.len(), 1);
    let path = dir.join("samples.jsonl");
    let text = std::fs::read_to_string(&path).expect("records");
    let mut v: serde_json::Value = serde_json::from_str(text.trim()).expect("record");
    let y = v["state"]["y"].as_str().expect("a state").to_string();
    v["state"]["y"] = serde_json::Value::String(y[..y.len() - 12].to_string() + "====");
    std::fs::write(&path, serde_json::to_string(&v).expect("json") + "\n").expect("write");
    let study = Study::new(inflow(2), Some(2)).expect("study");
    let rest = run_store(&study, &dir, None);
    assert_eq!(rest.len(), 6);
    for r in &rest {
        let o = r.output().expect("ok");
        assert!(o.warm_from.is_none() && o.converged, "{}", r.key);
        let why = o.warm_refused.as_deref().unwrap_or("");
        assert!(
            why.contains("donor") && why.contains("started cold"),
            "{why}"
        );
    }

    // The solver: wrong length, another mesh, NaN, negative area.
    let sc = study.case.scenario.clone();
    let (net, inflow, cfg) = (&sc.network, &sc.inflow, &sc.solver);
    let good = first[0]
        .output()
        .and_then(|o| o.state.clone())
        .expect("state");
    let good: PeriodicState = good.decode().expect("decodes");
    let mut bad = Vec::new();
    let mut s = good.clone();
    s.y.pop();
    bad.push((s, "unknowns"));
    let mut s = good.clone();
    s.layout ^= 1;
    bad.push((s, "fingerprint"));
    let mut s = good.clone();
    s.y[3] = f64::NAN;
    bad.push((s, "NaN"));
    let mut s = good.clone();
    s.y[0] = -1.0;
    bad.push((s, "not positive"));
    for (s, want) in bad {
        match simulate_from(net, inflow, cfg, Some(&s), &|| false) {
            Err(SolverError::StartState(why)) => assert!(why.contains(want), "{why}"),
            other => panic!("{want}: {:?}", other.map(|s| s.cycles)),
        }
    }
}

/// A scan run from the last run's state (one key step of Qmax away) needs fewer cycles and
/// gives the cold run's PP within the bound above; a state of another mesh (the same network
/// at another resolution) is not used: the run starts cold and succeeds.
#[test]
fn scan_runs_start_from_the_last_run() {
    use pulsescope::study::scan::{run_scan_point_from, ScanParam, ScanParams};
    let base = inflow(1).scenario;
    let p0 = ScanParams::nominal(&base);
    let (_, s0) = run_scan_point_from(&base, &p0, None, &|| false).expect("first run");
    let mut p1 = p0;
    p1.nudge(ScanParam::QMax, 1);
    let (cold, _) = run_scan_point_from(&base, &p1, None, &|| false).expect("cold");
    let (warm, _) = run_scan_point_from(&base, &p1, Some(&s0), &|| false).expect("warm");
    eprintln!("scan: cycles warm {} cold {}", warm.cycles, cold.cycles);
    assert!(
        warm.cycles < cold.cycles,
        "{} vs {}",
        warm.cycles,
        cold.cycles
    );
    for v in 0..base.network.vessels.len() {
        let (a, b) = (warm.value(v, Qoi::Pp), cold.value(v, Qoi::Pp));
        let (a, b) = (a.expect("pp"), b.expect("pp"));
        assert!((a - b).abs() <= 2.0 * TOL * b, "artery {v}: {a} vs {b}");
    }
    let mut finer = base.clone();
    finer.solver.elements_per_m = 8.0;
    let (other, _) = run_scan_point_from(&finer, &p1, Some(&s0), &|| false).expect("cold");
    let (other_cold, _) = run_scan_point_from(&finer, &p1, None, &|| false).expect("cold");
    assert_eq!(
        other.cycles, other_cold.cycles,
        "another mesh: a cold start"
    );
    assert_eq!(other.quantities, other_cold.quantities);
}

/// The linear prediction (reference: exactness of a least-squares affine fit for affine data):
/// on a synthetic state whose every unknown, period and pressure estimate are affine in xi,
/// the prediction from seven donors around the point (one of them extrapolating) equals the
/// state at the point to 1e-9 relative (the fit's 1e-12 ridge, times the conditioning); the weights sum to 1 and one donor alone
/// gives no prediction.
#[test]
fn the_linear_prediction_is_exact_for_an_affine_state() {
    use pulsescope::study::sample::{blend_states, prediction_weights};
    let x = [0.43, -0.2, 0.1];
    let xs: Vec<[f64; 3]> = vec![
        [0.77, 0.0, 0.0],
        [0.0, 0.0, 0.0],
        [0.0, -0.77, 0.0],
        [0.0, 0.0, 0.77],
        [0.77, -0.77, 0.0],
        [-0.77, 0.0, 0.0],
        [0.0, 0.77, -0.77],
    ];
    let refs: Vec<&[f64]> = xs.iter().map(|p| &p[..]).collect();
    let w = prediction_weights(&x, &refs).expect("weights");
    let sum: f64 = w.iter().sum();
    assert!((sum - 1.0).abs() < 1e-12, "weights sum to {sum}");
    let state = |p: &[f64]| PeriodicState {
        period_s: 0.86 + 0.17 * p[0],
        p_estimate_pa: 1.1e4 - 800.0 * p[0] + 300.0 * p[1] - 50.0 * p[2],
        layout: 7,
        y: (0..40)
            .map(|i| {
                let i = i as f64;
                1e-4 * (1.0 + 0.01 * i) + 1e-6 * (i * p[0] - 2.0 * p[1] + (3.0 - i) * p[2])
            })
            .collect(),
    };
    let states: Vec<PeriodicState> = refs.iter().map(|p| state(p)).collect();
    let got = blend_states(&states, &w).expect("one layout");
    let want = state(&x);
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b.abs();
    assert!(close(got.period_s, want.period_s), "{got:?}");
    assert!(close(got.p_estimate_pa, want.p_estimate_pa), "{got:?}");
    for (i, (a, b)) in got.y.iter().zip(&want.y).enumerate() {
        assert!(close(*a, *b), "unknown {i}: {a} vs {b}");
    }
    let one = prediction_weights(&x, &refs[..1]);
    assert!(one.is_err_and(|e| e.contains("1 donor")));
    // Far outside the donors: refused as an extrapolation.
    let far = prediction_weights(&[9.0, 9.0, 9.0], &refs);
    assert!(far.is_err_and(|e| e.contains("extrapolation")));
}

/// A prediction the solver refuses (no area: the prediction blends pressures, and with
/// `p - p_ext + beta sqrt(A0) = beta sqrt(A)` the blend 4 s - 3 (2 s) of a state s and its
/// double gives `beta (4 - 3 sqrt 2) sqrt(A) < 0`, below the collapse pressure) or weights that
/// were refused: the run starts from the nearest donor and the record says why.
#[test]
fn a_refused_prediction_falls_back_to_the_nearest_donor() {
    use pulsescope::study::record::StoredState;
    use pulsescope::study::sample::{run_point, Donor, WarmStart};
    let dir = tmp("fallback");
    let low = Study::new(inflow(2), Some(1)).expect("study");
    let first = run_store(&low, &dir, None);
    let good: PeriodicState = first[0]
        .output()
        .and_then(|o| o.state.clone())
        .expect("state")
        .decode()
        .expect("decodes");
    let mut double = good.clone();
    double.y.iter_mut().for_each(|v| *v *= 2.0);
    let (a, b) = (StoredState::encode(&good), StoredState::encode(&double));
    let study = Study::new(inflow(2), Some(2)).expect("study");
    let k = 1;
    let xi = study.grid.point(k);
    let donors = vec![
        Donor {
            key: "a",
            xi: low.grid.point(0),
            state: &a,
        },
        Donor {
            key: "b",
            xi: low.grid.point(0),
            state: &b,
        },
    ];
    for (weights, want) in [
        (Ok(vec![4.0, -3.0]), "not positive"),
        (
            Err("weights refused here".to_string()),
            "weights refused here",
        ),
    ] {
        let warm = WarmStart {
            donors: donors.clone(),
            weights,
        };
        let rec = run_point(&study.case, k, "p".into(), 2, xi, Some(&warm), &|| false)
            .expect("not cancelled");
        let o = rec.output().expect("ok");
        assert_eq!(o.warm_from.as_deref(), Some("a"));
        assert!(o.warm_weights.is_empty());
        let why = o.warm_refused.as_deref().unwrap_or("");
        assert!(
            why.contains("linear prediction") && why.contains(want) && why.contains("nearest"),
            "{why}"
        );
    }
}

/// The prediction blends pressures, not areas (reference: the tube law
/// `A = (sqrt(A0) + (p - p_ext) / beta)^2`, Sherwin et al. 2003 §2). Three donors of the
/// proximal-distal case with different KL modes (different aortic walls), each holding the
/// area of its own wall at the pressure `p*(x) + c_j` (a common field plus a donor offset) and
/// the velocity `u*(x) + c_j / (rho c)`: with weights w summing to 1 the prediction is the
/// target wall's area at `p* + sum w_j c_j`, i.e. equal to the state built that way on the
/// target, to 1e-3 of each element's mean area (the donors' areas are L2 projections of a
/// non-polynomial field where the c0 table varies inside an element, and are read back at the
/// projection's points: measured 2e-4). The plain blend of the areas is off by more than
/// 1e-2 there (measured 2.6e-2) (it reads the donors' areas through the wrong
/// wall), so the check can tell the two apart. The capacitors, period and estimate are the
/// weighted sums.
#[test]
fn the_prediction_blends_pressures_through_each_donors_wall() {
    use pulsescope::solver::dg::Discretization;
    use pulsescope::solver::init::{predict_state, WeightedState};
    use pulsescope::solver::tube_law::Wall;
    use pulsescope::study::sample::{blend_states, scenario_at};
    let case = proximal_distal();
    let at = |xi: [f64; 6]| {
        let x: Vec<f64> = case
            .inputs
            .iter()
            .zip(xi)
            .map(|(i, z)| i.distribution.to_physical(z))
            .collect();
        scenario_at(&case, &x).expect("scenario").network
    };
    let target = at([0.0, 0.0, 0.0, 0.3, -0.4, 0.2]);
    let donors = [
        at([0.0, 0.0, 0.0, 0.9, 0.0, 0.0]),
        at([0.0, 0.0, 0.0, 0.0, -0.9, 0.0]),
        at([0.0, 0.0, 0.0, -0.5, 0.5, 0.9]),
    ];
    let cfg = &case.scenario.solver;
    let disc = Discretization::new(&target, cfg).expect("mesh");
    let rho = target.blood.rho;
    // p* rises along each vessel; u* is a small forward flow.
    let state_of = |net: &pulsescope::network::Network, c: f64| -> PeriodicState {
        let mut y = vec![0.0; disc.n_state];
        for (v, ves) in net.vessels.iter().enumerate() {
            disc.project(v, &mut y, |x| {
                let wall = Wall::new(ves.stiffness.beta_at(x), ves.a0_at(x), ves.p_ext_pa, rho);
                let p = 1.05e4 + 400.0 * x + c;
                (wall.area(p), 0.05 + c / (rho * 5.0))
            });
        }
        let n = y.len();
        y[n - 1] = 9.0e3 + c;
        PeriodicState {
            period_s: 0.86 + 1e-5 * c,
            p_estimate_pa: 1.0e4 + c,
            layout: pulsescope::solver::init::layout_fingerprint(&disc),
            y,
        }
    };
    let offsets = [300.0, -200.0, 50.0];
    let w = [0.5, 0.3, 0.2];
    let states: Vec<PeriodicState> = donors
        .iter()
        .zip(offsets)
        .map(|(n, c)| state_of(n, c))
        .collect();
    let weighted: Vec<WeightedState> = states
        .iter()
        .zip(&donors)
        .zip(w)
        .map(|((state, network), weight)| WeightedState {
            state,
            network,
            weight,
        })
        .collect();
    let got = predict_state(&disc, &target, &weighted).expect("prediction");
    let areas = blend_states(&states, &w).expect("one layout");
    let c: f64 = offsets.iter().zip(w).map(|(c, w)| c * w).sum();
    let want = state_of(&target, c);
    // Area coefficients relative to their element's mean area; velocities and capacitors
    // relative to 1 m/s and 1 Pa.
    let worst = |s: &PeriodicState| {
        let mut w = 0.0f64;
        for el in 0..disc.n_el {
            let (o, nm) = (disc.offset(el), disc.nm_of(el));
            for i in 0..nm {
                w = w.max((s.y[o + i] - want.y[o + i]).abs() / want.y[o]);
                w = w.max((s.y[o + nm + i] - want.y[o + nm + i]).abs());
            }
        }
        let n = s.y.len();
        w.max((s.y[n - 1] - want.y[n - 1]).abs() * 1e-6)
    };
    eprintln!(
        "pressure blend {:.2e}, area blend {:.2e}",
        worst(&got),
        worst(&areas)
    );
    assert!(
        worst(&got) < 1e-3,
        "pressure blend off by {:.2e}",
        worst(&got)
    );
    assert!(
        worst(&areas) > 1e-2,
        "area blend off by only {:.2e}",
        worst(&areas)
    );
    assert!((got.p_estimate_pa - (1.0e4 + c)).abs() < 1e-8);
    assert!((got.period_s - (0.86 + 1e-5 * c)).abs() < 1e-14);
}

/// The first-cycle test of a warm run (`solver::periodic`, on by default since issue 22).
/// Reference: a run started from the periodic end state of a converged cold run starts on its
/// periodic orbit, so it must stop after one cycle with a first-cycle error below the
/// tolerance [`TOL`], and its midpoint pressure peaks and troughs must be the cold run's within
/// 2 x TOL of each vessel's PP (the cold run's last cycle agrees with its previous one within
/// TOL; its end state starts that cycle again). With the test off the same start takes at
/// least two cycles: the cycle-to-cycle test needs two.
#[test]
fn a_warm_run_on_its_orbit_stops_after_one_cycle() {
    let sc = inflow(1).scenario;
    let (net, inflow, cfg) = (&sc.network, &sc.inflow, &sc.solver);
    assert!(cfg.first_cycle_test, "on by default");
    let cold = simulate_from(net, inflow, cfg, None, &|| false).expect("cold run");
    assert!(
        cold.converged && cold.cycles >= 2,
        "cold: {} cycles",
        cold.cycles
    );
    let warm = simulate_from(net, inflow, cfg, Some(&cold.end_state), &|| false).expect("warm");
    assert_eq!(warm.cycles, 1, "history {:?}", warm.periodic_history);
    assert!(
        warm.converged && warm.periodic_error < TOL,
        "{}",
        warm.periodic_error
    );
    for (w, c) in warm.midpoints.iter().zip(&cold.midpoints) {
        let range = |p: &[f64]| {
            let max = p.iter().copied().fold(f64::MIN, f64::max);
            let min = p.iter().copied().fold(f64::MAX, f64::min);
            (max, min)
        };
        let ((wmax, wmin), (cmax, cmin)) = (range(&w.p), range(&c.p));
        let pp = cmax - cmin;
        assert!(
            (wmax - cmax).abs() <= 2.0 * TOL * pp && (wmin - cmin).abs() <= 2.0 * TOL * pp,
            "vessel {}: warm {wmin}..{wmax} Pa, cold {cmin}..{cmax} Pa",
            w.vessel
        );
    }
    let mut off = cfg.clone();
    off.first_cycle_test = false;
    let two = simulate_from(net, inflow, &off, Some(&cold.end_state), &|| false).expect("off");
    assert!(two.cycles >= 2, "{} cycles", two.cycles);
}
