//! Writes `docs/paper_comparison.md`: the full-size studies of the three cases against the
//! findings of Brault, Dumas & Lucor (2017) listed in SPEC §7.
//!
//! ```text
//! pulsescope study --case inflow --threads 2            # studies/inflow
//! pulsescope study --case proximal --threads 2          # studies/proximal
//! pulsescope study --case proximal-distal --threads 2   # studies/proximal-distal
//! cargo run --release --example paper_comparison -- studies > docs/paper_comparison.md
//! ```
//!
//! Optional: `--wall inflow=95.1,proximal=210,proximal-distal=150` adds measured wall times
//! [s] to the performance table (otherwise they are read from DIR/runs.jsonl when present).

use pulsescope::study::case;
use pulsescope::study::stats::{LevelFit, PointResult, StudyStatistics};
use pulsescope::study::store;
use pulsescope::study::{Qoi, Study};
use pulsescope::units::PA_PER_MMHG;
use std::collections::HashMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

struct Loaded {
    study: Study,
    st: StudyStatistics,
    fit: Option<LevelFit>,
    bytes: u64,
    cpu_s: f64,
    records: usize,
    not_converged: usize,
    cycles_mean: f64,
    /// Sum of the wall times in DIR/runs.jsonl (every `study` invocation), if any.
    wall_s: Option<f64>,
}

fn load(dir: &Path) -> Result<Loaded, String> {
    let m = store::read_manifest(dir).map_err(|e| e.to_string())?;
    let c = case::parse(
        &m.case_text,
        &m.case_origin,
        m.case_dir.as_deref().map(Path::new),
    )
    .map_err(|e| e.to_string())?;
    let study = Study::new(c, Some(m.level)).map_err(|e| e.to_string())?;
    let (stored, rep) = store::read_samples(dir).map_err(|e| e.to_string())?;
    let points = study
        .points_from_store(&stored)
        .map_err(|e| e.to_string())?;
    let st = study.statistics(&points).map_err(|e| e.to_string())?;
    let fit = match st.statistics.as_ref() {
        Some(s) => {
            let rows: Vec<&[f64]> = points[..s.points]
                .iter()
                .filter_map(|p| match p {
                    PointResult::Ok(v) => Some(v.as_slice()),
                    _ => None,
                })
                .collect();
            Some(study.ctx.fit(s.level, &rows).map_err(|e| e.to_string())?)
        }
        None => None,
    };
    // CPU seconds of the runs, from the full records.
    let (full, _) = store::read_records(dir).map_err(|e| e.to_string())?;
    let cpu_s = full
        .iter()
        .filter_map(|r| r.output().map(|o| o.elapsed_s))
        .sum();
    let wall_s = std::fs::read_to_string(dir.join("runs.jsonl"))
        .ok()
        .map(|t| {
            t.lines()
                .filter_map(|l| serde_json::from_str::<serde_json::Value>(l).ok())
                .filter_map(|v| v["wall_s"].as_f64())
                .sum()
        });
    let cycles: Vec<usize> = stored.iter().filter_map(|s| s.cycles).collect();
    Ok(Loaded {
        study,
        st,
        fit,
        bytes: rep.bytes,
        cpu_s,
        records: stored.len(),
        not_converged: stored.iter().filter(|s| s.converged == Some(false)).count(),
        wall_s,
        cycles_mean: cycles.iter().sum::<usize>() as f64 / cycles.len().max(1) as f64,
    })
}

impl Loaded {
    fn q(&self, qoi: Qoi) -> usize {
        self.study
            .case
            .quantities
            .iter()
            .position(|&q| q == qoi)
            .unwrap_or(0)
    }
    fn vessel(&self, id: u32) -> usize {
        self.study.case.scenario.network.index_of(id).unwrap_or(0)
    }
    /// (mean, std, first, total) of a quantity at an artery, in report units.
    fn at(&self, qoi: Qoi, id: u32) -> (f64, f64, Vec<f64>, Vec<f64>) {
        let s = self.st.statistics.as_ref().expect("statistics");
        let a = &s.arteries[self.vessel(id)];
        let e = &a.quantities[self.q(qoi)];
        let f = qoi.report_unit().1;
        (
            e.stats.mean * f,
            e.stats.std * f,
            e.stats.first.clone(),
            e.stats.total.clone(),
        )
    }
    fn group(&self, qoi: Qoi, name: &str) -> (f64, f64, Vec<f64>) {
        let s = self.st.statistics.as_ref().expect("statistics");
        let g = s.groups.iter().find(|g| g.name == name).expect("group");
        let e = &g.quantities[self.q(qoi)];
        let f = qoi.report_unit().1;
        (e.stats.mean * f, e.stats.std * f, e.stats.first.clone())
    }
    fn second_sum(&self, qoi: Qoi, id: u32) -> f64 {
        let s = self.st.statistics.as_ref().expect("statistics");
        let e = &s.arteries[self.vessel(id)].quantities[self.q(qoi)];
        let d = e.stats.second.len();
        let mut t = 0.0;
        for i in 0..d {
            for j in i + 1..d {
                t += e.stats.second[i][j];
            }
        }
        t
    }
    /// E[q | T] at reference points ts, in report units.
    fn cond_t(&self, qoi: Qoi, id: u32, ts: &[f64]) -> Vec<f64> {
        let fit = self.fit.as_ref().expect("fit");
        let col = self.study.ctx.artery_column(self.q(qoi), self.vessel(id));
        let f = qoi.report_unit().1;
        fit.pce
            .conditional_mean(col, 0, ts)
            .into_iter()
            .map(|v| v * f)
            .collect()
    }
    fn name(&self, id: u32) -> String {
        self.study.case.scenario.network.vessels[self.vessel(id)]
            .name
            .clone()
    }
}

fn fmt_v(v: &[f64]) -> String {
    v.iter()
        .map(|x| format!("{x:.2}"))
        .collect::<Vec<_>>()
        .join(" / ")
}

fn verdict(ok: bool) -> &'static str {
    if ok {
        "**reproduced**"
    } else {
        "**not reproduced**"
    }
}

fn main() {
    let mut args = std::env::args().skip(1);
    let mut root = PathBuf::from("studies");
    let mut walls: HashMap<String, f64> = HashMap::new();
    while let Some(a) = args.next() {
        if a == "--wall" {
            for kv in args.next().unwrap_or_default().split(',') {
                if let Some((k, v)) = kv.split_once('=') {
                    if let Ok(x) = v.parse() {
                        walls.insert(k.to_string(), x);
                    }
                }
            }
        } else {
            root = PathBuf::from(a);
        }
    }
    let names = ["inflow", "proximal", "proximal-distal"];
    let mut studies = Vec::new();
    for n in names {
        match load(&root.join(n)) {
            Ok(l) if l.st.statistics.is_some() => studies.push(l),
            Ok(_) => {
                eprintln!("{}: no complete level yet", root.join(n).display());
                std::process::exit(1);
            }
            Err(e) => {
                eprintln!("{e}");
                std::process::exit(1);
            }
        }
    }
    let (inf, prox, pd) = (&studies[0], &studies[1], &studies[2]);
    let mut o = String::new();
    let w = &mut o;
    let _ = writeln!(w, "# pulsescope against Brault, Dumas & Lucor (2017)\n");
    let _ = writeln!(w, "GENERATED by `cargo run --release --example paper_comparison -- studies > docs/paper_comparison.md` \
from the stores of `pulsescope study --case inflow|proximal|proximal-distal --threads 2`. Do not edit by hand.\n");
    let _ = writeln!(w, "Each finding of SPEC §7 (the paper's qualitative results) with the numbers of our full-size studies. \
Statistics are polynomial-chaos (Legendre, total order 3) projections on nested Gauss-Patterson sparse grids; \
PP in mmHg at the midpoint of each artery over the last computed cycle; Sobol' indices S (first order) and ST (total) in the input order given.\n");
    let _ = writeln!(w, "## The studies\n");
    let _ = writeln!(w, "| case | inputs | level | runs | order | failed | at cycle cap | mean cycles | store | sum of the runs' own times | wall time (2 threads) | change of aortic-root PP mean / std from the previous level |");
    let _ = writeln!(w, "|---|---|---|---|---|---|---|---|---|---|---|---|");
    for l in &studies {
        let s = l.st.statistics.as_ref().expect("stats");
        let e = &s.arteries[l.vessel(1)].quantities[l.q(Qoi::Pp)];
        let ch = e.change.as_ref().map_or("-".into(), |c| {
            format!(
                "{:.2e} / {:.2e} mmHg",
                c.mean / PA_PER_MMHG,
                c.std / PA_PER_MMHG
            )
        });
        let wall = walls
            .get(&l.study.case.name)
            .copied()
            .or(l.wall_s)
            .map_or("not recorded".to_string(), |x| format!("{x:.0} s"));
        let _ = writeln!(
            w,
            "| {} | {} | {} | {} | {} | {} | {} | {:.2} | {:.1} MB | {:.0} s | {} | {} |",
            l.study.case.name,
            l.study.case.input_names().join(", "),
            s.level,
            l.records,
            s.order,
            l.st.failures.len(),
            l.not_converged,
            l.cycles_mean,
            l.bytes as f64 / 1e6,
            l.cpu_s,
            wall,
            ch
        );
    }
    let _ = writeln!(w, "\nWall times are those measured (`--wall`, or DIR/runs.jsonl); they depend on what else the machine runs. \
The runs' own times are the sums of each sample's solver time as recorded in the store (with 2 threads, about twice the wall time). \
The last column is the level-to-level convergence indicator of SPEC §4 (difference between the last two complete levels).");
    if let Some(f) = pd.study.case.field.as_ref() {
        let _ = writeln!(w, "\nKL field of the proximal-distal case: aorta {:?}, l = {:.3} m, Cl = l/3 = {:.3} m, Gaussian kernel, \
{} modes keeping **{:.2} %** of the field's variance; mu_c0 piecewise linear through the nominal segment c0 \
({:.2} m/s at the root, {:.2} m/s at the distal end), sigma_c0 linear from {:.3} m/s (15 %) to {:.3} m/s (5 %).",
            f.arteries, f.length_m, f.corr_length_m, f.modes, 100.0 * f.variance_fraction(),
            f.mu(0.0), f.mu(f.length_m), f.sigma_start_m_s, f.sigma_end_m_s);
    }
    if let Some(i) = prox.study.case.inputs.get(3) {
        let (a, b) = i.distribution.support();
        let _ = writeln!(w, "\nProximal case: c0 of segment 1 ~ U({a:.3}, {b:.3}) m/s (mean {:.3}, std {:.3}): the field's mean and pointwise std averaged over segment 1.",
            i.distribution.mean(), i.distribution.std());
    }

    // ---- Finding 1
    let _ = writeln!(w, "\n## 1. Mean PP grows from the aortic root to the periphery; brachial PP amplification about +35 %\n");
    let _ = writeln!(w, "| artery | path from root [m] | generation | PP mean ± std (inflow) | AF mean ± std (inflow) |");
    let _ = writeln!(w, "|---|---|---|---|---|");
    let infos = &inf.st.statistics.as_ref().expect("s").arteries;
    for id in [1u32, 2, 14, 18, 28, 37, 41, 5, 7, 8, 21, 22, 44, 46, 49] {
        let a = &infos[inf.vessel(id)].info;
        let (m, s, _, _) = inf.at(Qoi::Pp, id);
        let (am, asd, _, _) = inf.at(Qoi::Af, id);
        let _ = writeln!(
            w,
            "| {} {} | {:.3} | {} | {:.2} ± {:.2} | {:.3} ± {:.3} |",
            id, a.name, a.path_distance_m, a.generation, m, s, am, asd
        );
    }
    let (pp1, _, _, _) = inf.at(Qoi::Pp, 1);
    let limbs = [
        "right upper limb",
        "left upper limb",
        "left lower limb",
        "right lower limb",
    ];
    let grows = limbs.iter().all(|g| inf.group(Qoi::Pp, g).0 > pp1);
    let (af7, _, _, _) = inf.at(Qoi::Af, 7);
    let (af21, _, _, _) = inf.at(Qoi::Af, 21);
    let af_b = 0.5 * (af7 + af21);
    let _ = writeln!(
        w,
        "\nGroup means of PP: {}.",
        limbs
            .iter()
            .map(|g| format!("{g} {:.2}", inf.group(Qoi::Pp, g).0))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let _ = writeln!(w, "\nGrowth toward the periphery: {} (every limb group's mean PP above the aortic root's {:.2} mmHg). \
Brachial amplification (AF = PP / PP of the right carotid, as the paper's Fig. 10): right (7) {:+.0} %, left (21) {:+.0} %, average {:+.0} % against the paper's ~+35 %: {}.",
        verdict(grows), pp1, 100.0 * (af7 - 1.0), 100.0 * (af21 - 1.0), 100.0 * (af_b - 1.0), verdict((af_b - 1.35).abs() <= 0.10));

    // ---- Finding 2
    let _ = writeln!(
        w,
        "\n## 2. Sobol' indices of PP along the aorta (inflow case)\n"
    );
    let _ = writeln!(w, "Paper: upper aorta about 70 % T, under 25 % Qmax, Qmean negligible; lower aorta about 60 % Qmax, 25 % T, 15 % Qmean; effects mostly additive.\n");
    let _ = writeln!(
        w,
        "| artery | S_T / S_Qmean / S_Qmax | sum of 2nd-order indices |"
    );
    let _ = writeln!(w, "|---|---|---|");
    let upper = [1u32, 2, 14];
    let lower = [35u32, 37, 39, 41];
    for id in upper.iter().chain(&lower) {
        let (_, _, f, _) = inf.at(Qoi::Pp, *id);
        let _ = writeln!(
            w,
            "| {} {} | {} | {:.3} |",
            id,
            inf.name(*id),
            fmt_v(&f),
            inf.second_sum(Qoi::Pp, *id)
        );
    }
    let avg = |ids: &[u32]| {
        let mut s = vec![0.0; 3];
        for id in ids {
            let (_, _, f, _) = inf.at(Qoi::Pp, *id);
            for k in 0..3 {
                s[k] += f[k] / ids.len() as f64;
            }
        }
        s
    };
    let (su, sl) = (avg(&upper), avg(&lower));
    let up_ok = su[0] >= 0.5 && su[2] <= 0.35 && su[1] <= 0.1;
    let lo_ok = sl[2] > sl[0] && sl[2] > sl[1] && (0.4..=0.8).contains(&sl[2]);
    let max2 = upper
        .iter()
        .chain(&lower)
        .map(|id| inf.second_sum(Qoi::Pp, *id))
        .fold(0.0, f64::max);
    let _ = writeln!(w, "\nUpper aorta (1, 2, 14) average S = {}: {}. Lower aorta (35-41) average S = {}: {} (criterion: Qmax dominant, 0.4-0.8). \
Additivity: largest sum of second-order indices {:.3}: {}.",
        fmt_v(&su), verdict(up_ok), fmt_v(&sl), verdict(lo_ok), max2, verdict(max2 < 0.1));

    // ---- Finding 3
    let _ = writeln!(
        w,
        "\n## 3. PP against heart rate (conditional mean E[PP | T], inflow case)\n"
    );
    let n = 41;
    let ts: Vec<f64> = (0..n)
        .map(|k| -1.0 + 2.0 * k as f64 / (n - 1) as f64)
        .collect();
    let tdist = inf.study.case.inputs[0].distribution;
    let hr: Vec<f64> = ts.iter().map(|&t| 60.0 / tdist.to_physical(t)).collect();
    let _ = writeln!(
        w,
        "| HR [bpm] | {} |",
        [0, 10, 20, 30, 40]
            .iter()
            .map(|&k| format!("{:.1}", hr[k]))
            .collect::<Vec<_>>()
            .join(" | ")
    );
    let _ = writeln!(w, "|---|---|---|---|---|---|");
    let mut up_dec = true;
    for id in upper {
        let c = inf.cond_t(Qoi::Pp, id, &ts);
        // HR grows as T falls: PP must fall with HR, i.e. rise with T.
        up_dec &= c.windows(2).all(|p| p[1] >= p[0] - 1e-9);
        let _ = writeln!(
            w,
            "| PP {} {} | {} |",
            id,
            inf.name(id),
            [0, 10, 20, 30, 40]
                .iter()
                .map(|&k| format!("{:.2}", c[k]))
                .collect::<Vec<_>>()
                .join(" | ")
        );
    }
    let mut minima = Vec::new();
    for id in lower {
        let c = inf.cond_t(Qoi::Pp, id, &ts);
        let k = (0..n).min_by(|&a, &b| c[a].total_cmp(&c[b])).unwrap_or(0);
        minima.push((id, hr[k], k > 0 && k < n - 1));
        let _ = writeln!(
            w,
            "| PP {} {} | {} |",
            id,
            inf.name(id),
            [0, 10, 20, 30, 40]
                .iter()
                .map(|&k| format!("{:.2}", c[k]))
                .collect::<Vec<_>>()
                .join(" | ")
        );
    }
    let interior = minima.iter().filter(|m| m.2).count();
    let in_band = minima
        .iter()
        .filter(|m| m.2 && (60.0..=75.0).contains(&m.1))
        .count();
    let _ = writeln!(
        w,
        "\nUpper aorta PP decreases monotonically with heart rate over {:.0}-{:.0} bpm: {}. \
Lower aorta minima of E[PP | HR]: {} ({} of {} interior, {} within 60-75 bpm): {}.",
        hr[n - 1],
        hr[0],
        verdict(up_dec),
        minima
            .iter()
            .map(|m| format!("{} at {:.1} bpm", m.0, m.1))
            .collect::<Vec<_>>()
            .join(", "),
        interior,
        minima.len(),
        in_band,
        verdict(in_band * 2 >= minima.len())
    );

    // ---- Finding 4
    let _ = writeln!(w, "\n## 4. Reflection magnitude RM: std largest near the root; with the KL field, Sobol' mass moves to the modes\n");
    let s_inf = inf.st.statistics.as_ref().expect("s");
    let qrm = inf.q(Qoi::Rm);
    let mut by_std: Vec<(u32, f64, f64)> = s_inf
        .arteries
        .iter()
        .map(|a| {
            (
                a.info.id,
                a.quantities[qrm].stats.std,
                a.info.path_distance_m,
            )
        })
        .collect();
    by_std.sort_by(|a, b| b.1.total_cmp(&a.1));
    let _ = writeln!(
        w,
        "Largest RM std (inflow case): {}.",
        by_std
            .iter()
            .take(5)
            .map(|(id, s, d)| format!("{} {} ({:.3} at {:.2} m)", id, inf.name(*id), s, d))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let (_, rm1_std, _, _) = inf.at(Qoi::Rm, 1);
    let rank1 = by_std.iter().position(|x| x.0 == 1).unwrap_or(99) + 1;
    let _ = writeln!(
        w,
        "\nRM std at the aortic root {:.3}, rank {} of {}: {}.",
        rm1_std,
        rank1,
        by_std.len(),
        verdict(by_std.iter().take(5).any(|x| x.2 < 0.15))
    );
    let _ = writeln!(
        w,
        "\nProximal-distal case, total Sobol' indices of RM (T, Qmean, Qmax, xi1, xi2, xi3):\n"
    );
    let _ = writeln!(w, "| artery / group | ST (proximal-distal) | ST (inflow) |");
    let _ = writeln!(w, "|---|---|---|");
    for id in [1u32, 2, 14, 18, 28, 37, 39, 41, 5, 7, 8, 22, 44, 46, 49] {
        let (_, _, _, t) = pd.at(Qoi::Rm, id);
        let (_, _, _, ti) = inf.at(Qoi::Rm, id);
        let _ = writeln!(
            w,
            "| {} {} | {} | {} |",
            id,
            pd.name(id),
            fmt_v(&t),
            fmt_v(&ti)
        );
    }
    let mean_st = |ids: &[u32], k: usize| {
        ids.iter().map(|id| pd.at(Qoi::Rm, *id).3[k]).sum::<f64>() / ids.len() as f64
    };
    let periph = [8u32, 22, 44, 46, 49];
    let (m1p, m1a) = (mean_st(&periph, 3), mean_st(&[1, 2, 14, 18], 3));
    let (m2l, m2p) = (mean_st(&lower, 4), mean_st(&periph, 4));
    let m3 = pd
        .st
        .statistics
        .as_ref()
        .expect("s")
        .arteries
        .iter()
        .map(|a| a.quantities[pd.q(Qoi::Rm)].stats.total[5])
        .fold(0.0, f64::max);
    let _ = writeln!(w, "\nMode 1 in the periphery (8, 22, 44, 46, 49): mean ST_xi1 {:.3} vs {:.3} in the upper aorta: {}. \
Mode 2 in the lower aorta (35-41): mean ST_xi2 {:.3} vs {:.3} in the periphery: {}. Mode 3 negligible: largest ST_xi3 over all arteries {:.3}: {}.",
        m1p, m1a, verdict(m1p > m1a && m1p > 0.1), m2l, m2p, verdict(m2l > m2p && m2l > 0.1), m3, verdict(m3 < 0.05));
    let _ = writeln!(w, "\nGroup std of PP (mmHg), inflow / proximal / proximal-distal (the paper: aortic uncertainty adds variability):\n");
    let _ = writeln!(w, "| group | inflow | proximal | proximal-distal |");
    let _ = writeln!(w, "|---|---|---|---|");
    for g in &inf.st.statistics.as_ref().expect("s").groups {
        let _ = writeln!(
            w,
            "| {} | {:.2} ± {:.2} | {:.2} ± {:.2} | {:.2} ± {:.2} |",
            g.name,
            inf.group(Qoi::Pp, &g.name).0,
            inf.group(Qoi::Pp, &g.name).1,
            prox.group(Qoi::Pp, &g.name).0,
            prox.group(Qoi::Pp, &g.name).1,
            pd.group(Qoi::Pp, &g.name).0,
            pd.group(Qoi::Pp, &g.name).1
        );
    }

    // ---- Finding 5
    let _ = writeln!(
        w,
        "\n## 5. Left/right arm asymmetry (4 vs 3 bifurcations from the heart)\n"
    );
    let gen = |id: u32| infos[inf.vessel(id)].info.generation;
    let _ = writeln!(w, "| | right | left |\n|---|---|---|");
    for (r, l) in [(7u32, 21u32), (8, 22), (9, 23)] {
        let (mr, sr, fr, _) = inf.at(Qoi::Pp, r);
        let (ml, sl2, fl, _) = inf.at(Qoi::Pp, l);
        let _ = writeln!(
            w,
            "| {} / {}: generation | {} | {} |",
            inf.name(r),
            inf.name(l),
            gen(r),
            gen(l)
        );
        let _ = writeln!(
            w,
            "| PP mean ± std | {:.2} ± {:.2} | {:.2} ± {:.2} |",
            mr, sr, ml, sl2
        );
        let _ = writeln!(
            w,
            "| S_T / S_Qmean / S_Qmax | {} | {} |",
            fmt_v(&fr),
            fmt_v(&fl)
        );
    }
    let (m7, ..) = inf.at(Qoi::Pp, 7);
    let (m21, ..) = inf.at(Qoi::Pp, 21);
    let _ = writeln!(w, "\nGenerations 3 (right) vs 4 (left) and different PP statistics ({:.2} vs {:.2} mmHg): {}.", m7, m21, verdict(gen(7) == 3 && gen(21) == 4 && (m7 - m21).abs() > 0.2));

    let _ = writeln!(w, "\n## Modelling choices that differ from the paper\n");
    let (pp_root, ..) = inf.at(Qoi::Pp, 1);
    let _ = writeln!(w, "- Network: the `network55` preset (Sherwin et al. 2003 table, beta as printed). Its beta is soft (c0 = 3.41 m/s in the ascending aorta), \
so the nominal aortic-root PP is low: ~16 mmHg at nominal inflow (mean over the inflow study {:.1} mmHg), against 40-50 mmHg in the paper's figures. \
Absolute PP values are therefore not comparable; the comparison is about trends, ratios and sensitivities.", pp_root);
    let _ = writeln!(w, "- Outlets: RCR windkessels derived from the table's reflection coefficients, resistances scaled to a nominal mean pressure of 95 mmHg, 0.25 ml/mmHg peripheral compliance (see presets/network55.toml).");
    let _ = writeln!(
        w,
        "- Inflow: Stevens with the mean-preserving constant (SPEC §2), n = 13."
    );
    let _ = writeln!(w, "- KL field: mean through the nominal c0 at segment midpoints, sigma 15 % -> 5 % linearly, Gaussian kernel Cl = l/3, 3 modes (presets/cases/proximal-distal.toml); the paper's exact profiles are not printed.");
    let _ = writeln!(w, "- Upper aorta = segments 1, 2, 14; lower aorta = 35, 37, 39, 41; periphery = radial/ulnar/tibial arteries 8, 22, 44, 46, 49; brachial = subclavian II (7 right, 21 left) in the 55-artery naming.");
    let _ = writeln!(w, "- Group statistics are those of the group-averaged quantity (`artery_std_mean` in the JSON report gives the mean of the arteries' stds).");
    let _ = writeln!(w, "- Verdicts use the stated numeric criteria; they are ours, the paper's statements are qualitative.");
    print!("{o}");
}
