//! The scorer on synthetic report data with verdicts and margins computed by hand (each
//! criterion type: set means, percentile with linear interpolation, Spearman with ties, the
//! pooled std, the HR grid's conditional means, the level-change convergence, the CV band).

use super::check::{Status, Verdict};
use super::data::{
    Artery, Change, CycleRun, Input, Level, NominalRuns, Predictor, Runs, Stat, Studies, Study, Tag,
};
use super::scope::Scope;
use super::sets::Group;
use super::{score, FindingResult, Scorecard};
use crate::analysis::Qoi;
use crate::study::case::Parameter;

fn close(a: f64, b: f64, tol: f64) {
    assert!((a - b).abs() <= tol, "{a} vs {b} (tolerance {tol})");
}

/// The spec's groups by id.
fn group_of(id: u32) -> Group {
    match id {
        1 | 2 | 14 | 18 | 27 | 28 | 35 | 37 | 39 | 41 => Group::Aorta,
        3..=6 | 12 | 13 | 15..=17 | 19 | 20 => Group::HeadShoulders,
        7..=11 => Group::RightUpperLimb,
        21..=25 => Group::LeftUpperLimb,
        42 | 44..=49 => Group::LeftLowerLimb,
        43 | 50..=55 => Group::RightLowerLimb,
        _ => Group::Organs,
    }
}

/// Path distance constant per group [m] (ties between the lower limbs on purpose).
fn path_of(g: Group) -> f64 {
    match g {
        Group::Aorta => 0.3,
        Group::HeadShoulders => 0.2,
        Group::RightUpperLimb => 0.5,
        Group::LeftUpperLimb => 0.55,
        Group::Organs => 0.4,
        Group::LeftLowerLimb | Group::RightLowerLimb => 0.9,
    }
}

/// Default statistics of quantity q at artery a (inputs T, Qmean, Qmax).
fn base(id: u32, q: Qoi) -> Stat {
    let g = group_of(id);
    let mean = match q {
        // E(PP, a) = a: the percentile test of F8 (c).
        Qoi::Pp => id as f64,
        // Group-constant AD, alternating along the aorta (pooled std of F11 (b)).
        Qoi::Ad => match g {
            Group::Aorta => {
                if [1, 14, 27, 35, 39].contains(&id) {
                    0.1
                } else {
                    0.3
                }
            }
            Group::HeadShoulders => 0.10,
            Group::RightUpperLimb | Group::LeftUpperLimb => 0.09,
            Group::Organs => 0.15,
            Group::LeftLowerLimb | Group::RightLowerLimb => 0.08,
        },
        Qoi::PMean => 95.0,
        Qoi::PSys => 110.0,
        Qoi::PDia => 80.0,
        Qoi::Rm | Qoi::Af | Qoi::RmRms => 0.5 + 0.01 * id as f64,
    };
    let std = match (q, g) {
        (Qoi::Ad, Group::Aorta) => 0.02,
        (Qoi::Ad, _) => 0.05,
        _ => 0.1 * mean,
    };
    Stat {
        mean,
        std,
        first: vec![0.5, 0.2, 0.25],
        total: vec![0.52, 0.22, 0.27],
        correlation: vec![0.6, 0.2, 0.4],
        change: Some(Change {
            mean: 0.001 * mean,
            std: 0.01 * std,
            first: 0.01,
            total: 0.01,
        }),
        holdout: Some(0.01),
    }
}

fn level(l: usize, stat: impl Fn(u32, Qoi) -> Stat) -> Level {
    Level {
        level: l,
        points: 351,
        order: 3,
        previous: Some((l - 1, 3)),
        arteries: (1..=55)
            .map(|id| Artery {
                id,
                name: format!("A{id}"),
                group: group_of(id).name().into(),
                path_distance_m: path_of(group_of(id)),
                generation: match id {
                    7 => 3,
                    21 => 4,
                    _ => (id % 5) as usize,
                },
                stats: [Qoi::PMean, Qoi::Pp, Qoi::Ad, Qoi::Rm, Qoi::Af]
                    .into_iter()
                    .map(|q| (q, stat(id, q)))
                    .collect(),
            })
            .collect(),
    }
}

/// PP as a function of the heart rate 60/T at four arteries (F28, F29), plus a Qmax term at
/// 37 whose corner average is 0.001 (65/√3)² = 1.408333 mmHg; other values at their means.
struct Synthetic;

impl Predictor for Synthetic {
    fn predict(&self, x: &[f64]) -> Result<Vec<(Qoi, Vec<f64>)>, String> {
        let hr = 60.0 / x[0];
        let d = hr - 58.14;
        let pp = (1..=55)
            .map(|id| match id {
                1 | 18 => 40.0 - 0.2 * d - 0.005 * d * d,
                37 => 30.0 + 0.05 * (hr - 66.0).powi(2) + 0.001 * (x[2] - 650.0).powi(2),
                41 => 30.0 + 0.05 * (hr - 75.0).powi(2),
                _ => id as f64,
            })
            .collect();
        let at_mean = |q| (1..=55).map(|id| base(id, q).mean).collect();
        Ok(vec![
            (Qoi::PMean, at_mean(Qoi::PMean)),
            (Qoi::Pp, pp),
            (Qoi::Ad, at_mean(Qoi::Ad)),
            (Qoi::Rm, at_mean(Qoi::Rm)),
            (Qoi::Af, at_mean(Qoi::Af)),
        ])
    }
}

fn inflow_inputs() -> Vec<Input> {
    let u = |name: &str, parameter, mean: f64, half: f64| Input {
        name: name.into(),
        parameter,
        low: mean * (1.0 - half),
        high: mean * (1.0 + half),
        mean,
    };
    vec![
        u("T", Parameter::Period, 0.86, 0.2),
        u("Qmean", Parameter::QMean, 100.0, 0.1),
        u("Qmax", Parameter::QMax, 650.0, 0.1),
    ]
}

fn reference(stat: impl Fn(u32, Qoi) -> Stat) -> Study {
    Study {
        tag: Tag::Ref,
        case_name: "inflow".into(),
        network: "synthetic".into(),
        inputs: inflow_inputs(),
        field_cv: None,
        levels: vec![level(5, stat)],
        predictor: Some(Box::new(Synthetic)),
        runs: Runs {
            cold_cycles: vec![3],
            records: 351,
        },
    }
}

fn studies(stat: impl Fn(u32, Qoi) -> Stat) -> Studies {
    Studies {
        reference: Some(reference(stat)),
        ..Studies::default()
    }
}

fn finding(card: &Scorecard, n: u8) -> &FindingResult {
    &card.findings[usize::from(n) - 1]
}

/// The deciding margin of sub-point `id` of finding `n`.
fn margin(card: &Scorecard, n: u8, id: &str) -> f64 {
    finding(card, n)
        .subpoint(id)
        .and_then(|s| s.deciding())
        .map(|c| c.margin)
        .expect("a scored sub-point")
}

/// Set means (F20): S_T(PP) over UA = mean(0.5, 0.7, 0.8, 0.6) = 0.65, in [0.6, 0.8] by
/// 0.05; S_Qmax = 0.30, not < 0.25 (margin -0.05); S_Qmean = 0.02 < 0.05 (margin 0.03).
#[test]
fn set_means_score_the_upper_aortic_shares() {
    let card = score(&studies(|id, q| {
        let mut s = base(id, q);
        if q == Qoi::Pp {
            let st = match id {
                1 => 0.5,
                2 => 0.7,
                14 => 0.8,
                18 => 0.6,
                _ => 0.5,
            };
            s.first = vec![st, 0.02, 0.30];
        }
        s
    }));
    let f = finding(&card, 20);
    assert_eq!(f.statuses(), vec![Status::Pass, Status::Fail, Status::Pass]);
    assert_eq!(f.verdict, Verdict::NotReproduced);
    close(margin(&card, 20, "a"), 0.05, 1e-12);
    close(margin(&card, 20, "b"), -0.05, 1e-12);
    close(margin(&card, 20, "c"), 0.03, 1e-12);
    // The convergence column reads exactly the four UA rows of PP.
    let a = f.convergence.scoring.as_ref().expect("assessed");
    assert_eq!(a.rows, 4);
    assert_eq!(a.converged, Some(true));
}

/// Percentile with linear interpolation (F8 (c)): E(PP, a) = a, so the 75th percentile of the
/// 55 values is x[40] + 0.5 (x[41] - x[40]) = 41.5 (h = 54 * 0.75 = 40.5); the limb
/// extremities' mean is (8+10+11+22+24+25+48+49+54+55)/10 = 30.6: fails by 10.9.
#[test]
fn percentile_decides_the_limb_extremities() {
    let card = score(&studies(base));
    assert_eq!(
        finding(&card, 8).subpoint("c").map(|s| s.status()),
        Some(Status::Fail)
    );
    close(margin(&card, 8, "c"), 30.6 - 41.5, 1e-12);
}

/// Spearman with ties (F12): group paths (aorta, H&S, RUL, LUL, organs, LLL, RLL) = (0.3,
/// 0.2, 0.5, 0.55, 0.4, 0.9, 0.9) m, group means of AD (0.2, 0.1, 0.09, 0.09, 0.15, 0.08,
/// 0.08). Ranks (2, 1, 4, 5, 3, 6.5, 6.5) and (7, 5, 3.5, 3.5, 6, 1.5, 1.5); by hand
/// ρ_s = -24 / sqrt(27.5 * 27) = -0.880771, ≤ -0.7 by 0.180771.
#[test]
fn spearman_with_ties_scores_the_compliance_trend() {
    let card = score(&studies(base));
    let rho = -24.0 / (27.5f64 * 27.0).sqrt();
    let c = finding(&card, 12)
        .subpoint("")
        .and_then(|s| s.deciding())
        .cloned();
    close(c.expect("scored").value, rho, 1e-12);
    close(margin(&card, 12, ""), -0.7 - rho, 1e-12);
    assert_eq!(finding(&card, 12).verdict, Verdict::Reproduced);
}

/// Pooled std (F11 (b)): along the aorta AD is 0.1 or 0.3 (five each, population variance
/// 0.01) with sd 0.02, so the pooled std is sqrt(0.02² + 0.01) = 0.101980; every other group
/// has a constant mean and sd 0.05: pooled 0.05. The aorta is largest by 0.051980, although
/// its arteries' own stds are the smallest.
#[test]
fn pooled_std_counts_the_spread_along_the_aorta() {
    let card = score(&studies(base));
    close(
        margin(&card, 11, "b"),
        (0.0004f64 + 0.01).sqrt() - 0.05,
        1e-12,
    );
    // (a): the aorta's mean AD 0.2 against the organs' 0.15.
    close(margin(&card, 11, "a"), 0.05, 1e-12);
    // F13: the organs' group std 0.05 is not below the aorta's 0.02.
    assert_eq!(finding(&card, 13).verdict, Verdict::NotReproduced);
    close(margin(&card, 13, ""), 0.02 - 0.05, 1e-12);
}

/// The HR grid's conditional means (F28, F29).
/// - At 37, E(PP | T) = 30 + 0.05 (HR - 66)² + 0.001 (65/√3)²: at T = 60/66 s exactly
///   30 + 0.001 * 37.527767² = 31.408333 mmHg (the corner average of the Qmax term).
/// - Its argmin on the grid (HR_k = 58.14 + 0.4845 k) is k = 16, 65.892 bpm: in [63, 72] by
///   2.892. At 41 the parabola is centred at 75 bpm: argmin k = 35, 75.0975 bpm, outside by
///   3.0975 (F29 fails).
/// - At 1 and 18, PP = 40 - 0.2 d - 0.005 d², d = HR - 58.14: decreasing (F28 (a)); the
///   largest deviation from the chord is at the midpoint, 0.005 * 14.535² = 1.056331,
///   against 0.1 * (0.2 * 29.07 + 0.005 * 29.07²) = 1.003932: margin 0.052399 (F28 (b)).
#[test]
fn hr_grid_conditional_means_decide_f28_f29() {
    let st = studies(base);
    let scope = Scope::new(&st);
    let v = scope.view(Tag::Ref).expect("ref");
    let e = v
        .conditional_on_t(Qoi::Pp, 37, &[60.0 / 66.0])
        .expect("conditional");
    close(e[0], 30.0 + 0.001 * (65.0f64 / 3f64.sqrt()).powi(2), 1e-9);
    let card = score(&st);
    let f29 = finding(&card, 29);
    assert_eq!(f29.verdict, Verdict::NotReproduced);
    let checks = f29.subpoints[0].outcome.as_ref().expect("scored");
    close(checks[1].value, 58.14 + 0.4845 * 16.0, 1e-9);
    close(checks[1].margin, 58.14 + 0.4845 * 16.0 - 63.0, 1e-9);
    close(checks[3].value, 58.14 + 0.4845 * 35.0, 1e-9);
    close(checks[3].margin, 72.0 - (58.14 + 0.4845 * 35.0), 1e-9);
    let f28 = finding(&card, 28);
    assert_eq!(f28.verdict, Verdict::Reproduced);
    // The last grid point's T is clipped from 0.687990 to 0.688 s: 2e-4 mmHg at most.
    close(
        margin(&card, 28, "b"),
        0.005 * 14.535f64.powi(2) - 0.1 * (0.2 * 29.07 + 0.005 * 29.07f64.powi(2)),
        1e-3,
    );
}

/// The convergence assessment of finding `n` at the scoring levels.
fn scoring(card: &Scorecard, n: u8) -> &super::convergence::Assessment {
    finding(card, n)
        .convergence
        .scoring
        .as_ref()
        .expect("assessed")
}

/// The level-change criterion (F4): a change_first of 0.08 at RM of artery 14 fails by 0.03;
/// the convergence column of a finding reading RM at 14 then says "no".
#[test]
fn level_change_decides_convergence() {
    let card = score(&studies(|id, q| {
        let mut s = base(id, q);
        if id == 14 && q == Qoi::Rm {
            s.change.as_mut().expect("change").first = 0.08;
        }
        s
    }));
    let f4 = finding(&card, 4);
    assert_eq!(f4.verdict, Verdict::NotReproduced);
    close(margin(&card, 4, ""), 0.05 - 0.08, 1e-12);
    // F33 (d) reads RM at UA, which holds 14.
    let conv = scoring(&card, 33);
    assert_eq!(conv.converged, Some(false));
    // F20 reads only PP: converged.
    let conv = scoring(&card, 20);
    assert_eq!(conv.converged, Some(true));
}

/// The hold-out criterion: a hold-out error of 0.23 (> 0.10, `Thresholds::DEFAULT`) at RM of
/// artery 14 fails by 0.13 while every level change passes; a finding reading it is then not
/// converged, one reading only PP is; a level without hold-out errors (the first complete
/// one) cannot be assessed by it.
#[test]
fn holdout_decides_convergence() {
    use super::convergence::Criterion;
    let card = score(&studies(|id, q| {
        let mut s = base(id, q);
        if id == 14 && q == Qoi::Rm {
            s.holdout = Some(0.23);
        }
        s
    }));
    let conv = scoring(&card, 33);
    assert_eq!(conv.converged, Some(false));
    let h = conv
        .criteria
        .iter()
        .find(|c| c.criterion == Criterion::Holdout)
        .expect("hold-out criterion");
    assert_eq!(h.pass, Some(false));
    close(h.worst[0].value, 0.23, 1e-12);
    close(h.worst[0].margin, 0.10 - 0.23, 1e-12);
    let lc = conv
        .criteria
        .iter()
        .find(|c| c.criterion == Criterion::LevelChange)
        .expect("level-change criterion");
    assert_eq!(lc.pass, Some(true));
    let pp_only = scoring(&card, 20);
    assert_eq!(pp_only.converged, Some(true));
    let card = score(&studies(|id, q| Stat {
        holdout: None,
        ..base(id, q)
    }));
    let conv = scoring(&card, 20);
    assert_eq!(conv.converged, None);
}

/// The CV band (F52): the inflow inputs' std / mean are 0.2/√3 = 11.547 % and 0.1/√3 =
/// 5.7735 %, so the band is [1.8257 %, 36.515 %]. PP, RM have CV = 0.1 everywhere; AD's
/// largest CV is 0.05 / 0.08 = 0.625 in the lower limbs: fails by 0.36515 - 0.625.
#[test]
fn cv_band_of_the_inflow_inputs() {
    let st = studies(base);
    let scope = Scope::new(&st);
    let v = scope.view(Tag::Ref).expect("ref");
    let (lo, hi) = super::discussion::cv_band(&v).expect("band");
    close(lo, 0.1 / 3f64.sqrt() / 10f64.sqrt(), 1e-12);
    close(hi, 0.2 / 3f64.sqrt() * 10f64.sqrt(), 1e-12);
    let card = score(&st);
    assert_eq!(finding(&card, 52).verdict, Verdict::NotReproduced);
    close(margin(&card, 52, ""), hi - 0.625, 1e-12);
    let checks = finding(&card, 52).subpoints[0]
        .outcome
        .as_ref()
        .expect("scored");
    let failing: Vec<&str> = checks
        .iter()
        .filter(|c| !c.pass)
        .map(|c| c.what.as_str())
        .collect();
    assert_eq!(failing.len(), 1, "{failing:?}");
    assert!(failing[0].starts_with("largest CV(AD)"), "{failing:?}");
}

/// With every source but a C2 level 5 given, 53 findings are scorable (F14 never is, F6 needs
/// the level 5 and says so) and F3 is scored on (b).
#[test]
fn counts_and_missing_studies() {
    let mut st = studies(base);
    let c = |tag: Tag, extra: Vec<Input>, field_cv| {
        let mut inputs = inflow_inputs();
        inputs.extend(extra);
        let n = inputs.len();
        Study {
            tag,
            case_name: tag.case().into(),
            network: "synthetic".into(),
            inputs,
            field_cv,
            levels: vec![level(tag.paper_level(), |id, q| {
                let mut s = base(id, q);
                s.first = vec![0.1; n];
                s.total = vec![0.12; n];
                s.correlation = vec![0.3; n];
                s
            })],
            predictor: Some(Box::new(Synthetic)),
            runs: Runs::default(),
        }
    };
    let xi = |k: usize| Input {
        name: format!("xi{}", k + 1),
        parameter: Parameter::KlMode { mode: k },
        low: -3f64.sqrt(),
        high: 3f64.sqrt(),
        mean: 0.0,
    };
    st.c1 = Some(c(
        Tag::C1,
        vec![Input {
            name: "c0_1".into(),
            parameter: Parameter::C0 { vessel: 0, id: 1 },
            low: 3.0,
            high: 4.0,
            mean: 3.5,
        }],
        None,
    ));
    st.c2 = Some(c(Tag::C2, (0..3).map(xi).collect(), Some((0.15, 0.05))));
    st.nominal_runs = Some(NominalRuns {
        network: "synthetic".into(),
        default_init: "windkessel".into(),
        default: CycleRun {
            cycles: 3,
            converged: true,
            max_cycles: 40,
            failure: None,
        },
        plain: CycleRun {
            cycles: 9,
            converged: true,
            max_cycles: 40,
            failure: None,
        },
    });
    let norms = |e: f64| crate::validation::Norms {
        mean_rel: e,
        max_rel: 2.0 * e,
    };
    st.validation = Some(vec![crate::validation::LocationReport {
        case: "boileau-aortic-bifurcation".into(),
        location: "aorta mid".into(),
        source: "1D".into(),
        pressure: norms(0.004),
        flow: norms(0.02),
        radius: norms(0.02),
        thresholds: crate::validation::thresholds("1D"),
    }]);
    st.stent = Some(crate::validation::StentPeaks {
        stent: vec![(1.5, 0.1)],
        plain: vec![(1.0, 0.1)],
    });
    let card = score(&st);
    assert_eq!(card.counts.findings, 55);
    // F6 needs a C2 store at level 5; F14 is never scorable.
    assert_eq!(card.counts.not_scorable, vec![6, 14], "{:?}", card.counts);
    assert_eq!(card.counts.scorable, 53);
    assert_eq!(finding(&card, 3).verdict, Verdict::Reproduced);
    // F2: errors (mean, max) pressure 0.4 / 0.8 %, flow and radius 2 / 4 % against 1 / 3 %
    // and 5 / 15 %: the smallest margin is the mean pressure's 0.01 - 0.004 = 0.006.
    assert_eq!(finding(&card, 2).verdict, Verdict::Reproduced);
    close(margin(&card, 2, ""), 0.006, 1e-12);
    close(margin(&card, 1, "c"), 9.0 - 4.5, 1e-12);
    // F6 needs a C2 level 5: not scorable, saying so.
    let why = match &finding(&card, 6).subpoints[0].outcome {
        Err(e) => e.0.clone(),
        Ok(_) => String::new(),
    };
    assert!(why.contains("level 5"), "{why}");
}

/// Only a level-4 reference: F4-F6 and the case comparisons are not scorable, and F4 says it
/// is read at level 4.
#[test]
fn level_four_reference_alone() {
    let mut ref_only = studies(base);
    ref_only.reference.as_mut().expect("ref").levels[0] = level(4, base);
    let card = score(&ref_only);
    for n in [4, 5, 6, 40, 41, 46] {
        assert_eq!(finding(&card, n).verdict, Verdict::NotScorable, "F{n}");
    }
    let why = match &finding(&card, 4).subpoints[0].outcome {
        Err(e) => e.0.clone(),
        Ok(_) => String::new(),
    };
    assert!(why.contains("level 4"), "{why}");
}
