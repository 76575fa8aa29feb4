//! Sections C-E of PAPER_FINDINGS.md: the reference case's PP along the network, its
//! sensitivities, its amplification, PP against heart rate and the PP correlations (F16-F31).

use super::check::{max, min, Scored, SubPoint};
use super::criteria::{ge, gt, largest_over, le, lt, pp_against_hr, spearman_path, sub, within};
use super::data::Tag;
use super::groups::short;
use super::scope::{Scope, X};
use super::sets::{self, Group};
use crate::analysis::Qoi;

const PP: Qoi = Qoi::Pp;

/// F16: a potent PP gradient along the aorta.
pub fn f16(s: &Scope) -> Vec<SubPoint> {
    let r = s.view(Tag::Ref);
    vec![
        sub("a", "E(PP,41) ≥ (4/3) E(PP,1)", || {
            let r = r.clone()?;
            Ok(vec![ge(
                "E(PP,41) / E(PP,1)",
                r.mean(PP, 41)? / r.mean(PP, 1)?,
                4.0 / 3.0,
            )])
        }),
        sub(
            "b",
            "over the 10 aortic segments, ρ_s(path distance, E(PP)) ≥ 0.7",
            || {
                let r = r.clone()?;
                let ids = r.group(Group::Aorta)?;
                Ok(vec![ge(
                    "ρ_s(path, E(PP)), aorta",
                    spearman_path(&r, &ids, |a| r.mean(PP, a))?,
                    0.7,
                )])
            },
        ),
    ]
}

/// F17: heart rate drives PP in the upper limbs and part of head & shoulders.
pub fn f17(s: &Scope) -> Vec<SubPoint> {
    let r = s.view(Tag::Ref);
    vec![
        sub(
            "a",
            "in each upper-limb group, ⟨S_T(PP)⟩ ≥ 0.5 and the largest of the set-mean indices",
            || {
                let r = r.clone()?;
                let mut c = Vec::new();
                for g in Group::UPPER_LIMBS {
                    let ids = r.group(g)?;
                    c.push(ge(
                        format!("⟨S_T(PP)⟩ {}", short(g)),
                        r.set_mean(&ids, |a| r.s(X::T, PP, a))?,
                        0.5,
                    ));
                    c.push(largest_over(&r, PP, &ids, X::T, short(g))?);
                }
                Ok(c)
            },
        ),
        sub(
            "b",
            "over 3, 4, 6, 19, 20: ⟨S_T(PP)⟩ ≥ 0.5 and the largest",
            || {
                let r = r.clone()?;
                Ok(vec![
                    ge(
                        "⟨S_T(PP)⟩ over 3, 4, 6, 19, 20",
                        r.set_mean(sets::L482, |a| r.s(X::T, PP, a))?,
                        0.5,
                    ),
                    largest_over(&r, PP, sets::L482, X::T, "3, 4, 6, 19, 20")?,
                ])
            },
        ),
        sub("c", "ρ_T(PP) ≥ 0.5 at each of 3, 4, 6, 19, 20", || {
            let r = r.clone()?;
            sets::L482
                .iter()
                .map(|&a| Ok(ge(format!("ρ_T(PP,{a})"), r.rho(X::T, PP, a)?, 0.5)))
                .collect()
        }),
        sub(
            "d",
            "ρ_T(PP) at 5 and at 15 each below the smallest value in (c)",
            || {
                let r = r.clone()?;
                let least = min(&sets::L482
                    .iter()
                    .map(|&a| r.rho(X::T, PP, a))
                    .collect::<Scored<Vec<_>>>()?);
                sets::COMMON_CAROTIDS
                    .iter()
                    .map(|&a| {
                        Ok(lt(
                            format!("ρ_T(PP,{a}) < least ρ_T(PP) of (c)"),
                            r.rho(X::T, PP, a)?,
                            least,
                        ))
                    })
                    .collect()
            },
        ),
    ]
}

/// F18: Qmax drives PP in the organs and the lower limbs.
pub fn f18(s: &Scope) -> Vec<SubPoint> {
    let r = s.view(Tag::Ref);
    let groups = [Group::Organs, Group::LeftLowerLimb, Group::RightLowerLimb];
    vec![
        sub(
            "a",
            "in the organs, LLL and RLL: ⟨S_Qmax(PP)⟩ the largest of the set-mean indices",
            || {
                let r = r.clone()?;
                groups
                    .iter()
                    .map(|&g| largest_over(&r, PP, &r.group(g)?, X::Qmax, short(g)))
                    .collect()
            },
        ),
        sub(
            "b",
            "in each: ⟨|ρ_Qmax(PP)|⟩ ≥ 1.5 ⟨|ρ_T(PP)|⟩",
            || {
                let r = r.clone()?;
                let mut c = Vec::new();
                for g in groups {
                    let ids = r.group(g)?;
                    let qmax = r.set_mean(&ids, |a| Ok(r.rho(X::Qmax, PP, a)?.abs()))?;
                    let t = r.set_mean(&ids, |a| Ok(r.rho(X::T, PP, a)?.abs()))?;
                    c.push(ge(
                        format!("⟨|ρ_Qmax(PP)|⟩ {} ≥ 1.5 ⟨|ρ_T(PP)|⟩", short(g)),
                        qmax,
                        1.5 * t,
                    ));
                }
                Ok(c)
            },
        ),
    ]
}

/// F19: Qmean has a small effect on PP and a moderate one on RM.
pub fn f19(s: &Scope) -> Vec<SubPoint> {
    let r = s.view(Tag::Ref);
    let net = |qoi: Qoi| -> Scored<f64> {
        let r = r.clone()?;
        r.set_mean(&r.all(), |a| r.s(X::Qmean, qoi, a))
    };
    vec![
        sub("a", "network ⟨S_Qmean(PP)⟩ < 0.10", || {
            Ok(vec![lt("network ⟨S_Qmean(PP)⟩", net(PP)?, 0.10)])
        }),
        sub("b", "network ⟨S_Qmean(RM)⟩ in [0.05, 0.25]", || {
            Ok(vec![within(
                "network ⟨S_Qmean(RM)⟩",
                net(Qoi::Rm)?,
                0.05,
                0.25,
            )])
        }),
        sub("c", "the value in (b) > the value in (a)", || {
            Ok(vec![gt(
                "network ⟨S_Qmean(RM)⟩ > ⟨S_Qmean(PP)⟩",
                net(Qoi::Rm)?,
                net(PP)?,
            )])
        }),
    ]
}

/// ⟨S_X(PP)⟩ over `ids` within `[lo, hi]` (or `< hi` when `lo` is `None`).
fn window(
    s: &Scope,
    id: &'static str,
    criterion: &'static str,
    set: (&str, &[u32]),
    x: X,
    lo: Option<f64>,
    hi: f64,
) -> SubPoint {
    sub(id, criterion, || {
        let r = s.view(Tag::Ref)?;
        let v = r.set_mean(set.1, |a| r.s(x, PP, a))?;
        let what = format!("⟨S_{}(PP)⟩ {}", x.label(), set.0);
        Ok(vec![match lo {
            Some(lo) => within(what, v, lo, hi),
            None => lt(what, v, hi),
        }])
    })
}

/// F20: upper-aortic PP: ~70 % T, < 25 % Qmax, Qmean negligible.
pub fn f20(s: &Scope) -> Vec<SubPoint> {
    let ua = ("UA", sets::UA);
    vec![
        window(
            s,
            "a",
            "⟨S_T(PP)⟩_UA in [0.60, 0.80]",
            ua,
            X::T,
            Some(0.6),
            0.8,
        ),
        window(s, "b", "⟨S_Qmax(PP)⟩_UA < 0.25", ua, X::Qmax, None, 0.25),
        window(s, "c", "⟨S_Qmean(PP)⟩_UA < 0.05", ua, X::Qmean, None, 0.05),
    ]
}

/// F21: lower-aortic PP: ~60 % Qmax, ~25 % T, Qmean moderate ~15 %.
pub fn f21(s: &Scope) -> Vec<SubPoint> {
    let la = ("LA", sets::LA);
    vec![
        window(
            s,
            "a",
            "⟨S_Qmax(PP)⟩_LA in [0.50, 0.70]",
            la,
            X::Qmax,
            Some(0.5),
            0.7,
        ),
        window(
            s,
            "b",
            "⟨S_T(PP)⟩_LA in [0.15, 0.35]",
            la,
            X::T,
            Some(0.15),
            0.35,
        ),
        window(
            s,
            "c",
            "⟨S_Qmean(PP)⟩_LA in [0.05, 0.25]",
            la,
            X::Qmean,
            Some(0.05),
            0.25,
        ),
    ]
}

/// F22: aortic PP effects are mainly additive.
pub fn f22(s: &Scope) -> Vec<SubPoint> {
    vec![sub(
        "",
        "I(PP,a) ≤ 0.10 at each of the 10 aortic segments",
        || {
            let r = s.view(Tag::Ref)?;
            r.group(Group::Aorta)?
                .iter()
                .map(|&a| Ok(le(format!("I(PP,{a})"), r.interaction(PP, a)?, 0.10)))
                .collect()
        },
    )]
}

/// F23: the PP spread is very stable along the aorta.
pub fn f23(s: &Scope) -> Vec<SubPoint> {
    vec![sub(
        "",
        "over the 10 aortic segments, max sd(PP) ≤ 1.25 × min sd(PP)",
        || {
            let r = s.view(Tag::Ref)?;
            let sd = r
                .group(Group::Aorta)?
                .iter()
                .map(|&a| r.sd(PP, a))
                .collect::<Scored<Vec<_>>>()?;
            Ok(vec![le(
                "max / min sd(PP), aorta",
                max(&sd) / min(&sd),
                1.25,
            )])
        },
    )]
}

/// F24: nominal AF over-predicts the upper limbs and under-predicts the aorta and lower limbs.
pub fn f24(s: &Scope) -> Vec<SubPoint> {
    let af = Qoi::Af;
    let gap = |ids: &[u32]| -> Scored<(f64, f64)> {
        let r = s.view(Tag::Ref)?;
        let g = r.set_mean(ids, |a| Ok(r.nominal(af, a)? - r.mean(af, a)?))?;
        Ok((g, r.set_mean(ids, |a| r.mean(af, a))?))
    };
    let aorta = || -> Scored<Vec<u32>> { s.view(Tag::Ref)?.group(Group::Aorta) };
    vec![
        sub(
            "a",
            "⟨gap⟩ over the upper limbs > 0 (gap = AF_nom − E(AF))",
            || {
                Ok(vec![gt(
                    "⟨gap⟩ upper limbs",
                    gap(sets::UPPER_LIMBS)?.0,
                    0.0,
                )])
            },
        ),
        sub("b", "⟨gap⟩ over the aorta group < 0", || {
            Ok(vec![lt("⟨gap⟩ aorta", gap(&aorta()?)?.0, 0.0)])
        }),
        sub("c", "⟨gap⟩ over the lower limbs < 0", || {
            Ok(vec![lt(
                "⟨gap⟩ lower limbs",
                gap(sets::LOWER_LIMBS)?.0,
                0.0,
            )])
        }),
        sub(
            "d",
            "potent: the largest of the three |⟨gap⟩| / ⟨E(AF)⟩ ≥ 0.05",
            || {
                let mut best = (f64::NEG_INFINITY, "");
                for (name, ids) in [
                    ("upper limbs", sets::UPPER_LIMBS.to_vec()),
                    ("aorta", aorta()?),
                    ("lower limbs", sets::LOWER_LIMBS.to_vec()),
                ] {
                    let (g, e) = gap(&ids)?;
                    if (g / e).abs() > best.0 {
                        best = ((g / e).abs(), name);
                    }
                }
                Ok(vec![ge(
                    format!("largest |⟨gap⟩| / ⟨E(AF)⟩ ({})", best.1),
                    best.0,
                    0.05,
                )])
            },
        ),
    ]
}

/// F25: brachial PP amplification is about +35 %.
pub fn f25(s: &Scope) -> Vec<SubPoint> {
    vec![sub(
        "",
        "½ (E(AF,7) + E(AF,21)) − 1 in [0.25, 0.45]",
        || {
            let r = s.view(Tag::Ref)?;
            let v = 0.5 * (r.mean(Qoi::Af, 7)? + r.mean(Qoi::Af, 21)?) - 1.0;
            Ok(vec![within("½ (E(AF,7) + E(AF,21)) − 1", v, 0.25, 0.45)])
        },
    )]
}

/// F26: amplification grows toward the periphery and is larger at the limb extremities.
pub fn f26(s: &Scope) -> Vec<SubPoint> {
    let af = Qoi::Af;
    let versus_brachial = |set: &'static [u32], name: &'static str| {
        move || -> Scored<Vec<super::check::Check>> {
            let r = s.view(Tag::Ref)?;
            Ok(vec![gt(
                format!("⟨E(AF)⟩ {name} > ⟨E(AF)⟩ over 7, 21"),
                r.set_mean(set, |a| r.mean(af, a))?,
                r.set_mean(sets::BRACHIAL, |a| r.mean(af, a))?,
            )])
        }
    };
    vec![
        sub(
            "a",
            "over the 55 arteries, ρ_s(path distance, E(AF)) ≥ 0.3",
            || {
                let r = s.view(Tag::Ref)?;
                Ok(vec![ge(
                    "ρ_s(path, E(AF)), 55 arteries",
                    spearman_path(&r, &r.all(), |a| r.mean(af, a))?,
                    0.3,
                )])
            },
        ),
        sub(
            "b",
            "⟨E(AF)⟩ over the forearm terminals 8, 10, 11, 22, 24, 25 > over 7, 21",
            versus_brachial(sets::FOREARM_TERMINALS, "forearm terminals"),
        ),
        sub(
            "c",
            "⟨E(AF)⟩ over the tibials 48, 49, 54, 55 > over 7, 21",
            versus_brachial(sets::TIBIALS, "tibials"),
        ),
    ]
}

/// F27: the AF spread is large along the limbs and grows away from the root.
pub fn f27(s: &Scope) -> Vec<SubPoint> {
    let af = Qoi::Af;
    vec![
        sub(
            "a",
            "every artery of the four limb groups has sd(AF) > the aorta group's std of AF",
            || {
                let r = s.view(Tag::Ref)?;
                let aorta = r.group_std(af, Group::Aorta)?;
                let mut c = Vec::new();
                for g in Group::LIMBS {
                    for a in r.group(g)? {
                        c.push(gt(
                            format!("sd(AF,{a}) > ⟨sd(AF)⟩ aorta"),
                            r.sd(af, a)?,
                            aorta,
                        ));
                    }
                }
                Ok(c)
            },
        ),
        sub(
            "b",
            "over the 55 arteries, ρ_s(path distance, sd(AF)) ≥ 0.3",
            || {
                let r = s.view(Tag::Ref)?;
                Ok(vec![ge(
                    "ρ_s(path, sd(AF)), 55 arteries",
                    spearman_path(&r, &r.all(), |a| r.sd(af, a))?,
                    0.3,
                )])
            },
        ),
    ]
}

/// F28: upper-aortic PP decreases nonlinearly with heart rate.
pub fn f28(s: &Scope) -> Vec<SubPoint> {
    let curve = |a: u32| -> Scored<Vec<(f64, f64)>> { pp_against_hr(&s.view(Tag::Ref)?, PP, a) };
    vec![
        sub(
            "a",
            "at 1 and 18: the maximum of E(PP | HR) at the lowest HR, the minimum at the highest",
            || {
                let mut c = Vec::new();
                for a in [1, 18] {
                    let f: Vec<f64> = curve(a)?.iter().map(|p| p.1).collect();
                    let n = f.len() - 1;
                    c.push(ge(
                        format!("E(PP,{a} | lowest HR) ≥ max over the other HRs"),
                        f[0],
                        max(&f[1..]),
                    ));
                    c.push(le(
                        format!("E(PP,{a} | highest HR) ≤ min over the other HRs"),
                        f[n],
                        min(&f[..n]),
                    ));
                }
                Ok(c)
            },
        ),
        sub(
            "b",
            "nonlinear: the largest deviation from the chord (in HR) ≥ 0.10 × |end-to-end change|",
            || {
                let mut c = Vec::new();
                for a in [1, 18] {
                    let p = curve(a)?;
                    let (h0, f0) = p[0];
                    let (h1, f1) = p[p.len() - 1];
                    let dev = p
                        .iter()
                        .map(|&(h, f)| (f - (f0 + (f1 - f0) * (h - h0) / (h1 - h0))).abs())
                        .fold(0.0, f64::max);
                    c.push(ge(
                        format!("largest deviation from the chord, A{a} [mmHg]"),
                        dev,
                        0.10 * (f1 - f0).abs(),
                    ));
                }
                Ok(c)
            },
        ),
    ]
}

/// F29: lower-aortic PP has a minimum at about 65-70 bpm.
pub fn f29(s: &Scope) -> Vec<SubPoint> {
    vec![sub(
        "",
        "at 37 and 41: the argmin of E(PP | HR) is an interior grid point in [63, 72] bpm",
        || {
            let r = s.view(Tag::Ref)?;
            let mut c = Vec::new();
            for a in [37, 41] {
                let p = pp_against_hr(&r, PP, a)?;
                let k = (0..p.len())
                    .min_by(|&i, &j| p[i].1.total_cmp(&p[j].1))
                    .unwrap_or(0);
                c.push(within(
                    format!("grid index of the argmin, A{a} (0..{})", p.len() - 1),
                    k as f64,
                    1.0,
                    (p.len() - 2) as f64,
                ));
                c.push(within(
                    format!("HR at the argmin, A{a} [bpm]"),
                    p[k].0,
                    63.0,
                    72.0,
                ));
            }
            Ok(c)
        },
    )]
}

/// F30: the PP-T correlation is good in the upper aorta and drops further down; Qmax goes the
/// other way.
pub fn f30(s: &Scope) -> Vec<SubPoint> {
    let m = |x: X, set: &[u32]| -> Scored<f64> {
        let r = s.view(Tag::Ref)?;
        r.set_mean(set, |a| r.rho(x, PP, a))
    };
    vec![
        sub("a", "⟨ρ_T(PP)⟩_UA ≥ 0.5", || {
            Ok(vec![ge("⟨ρ_T(PP)⟩_UA", m(X::T, sets::UA)?, 0.5)])
        }),
        sub("b", "⟨ρ_T(PP)⟩_LA ≤ (2/3) ⟨ρ_T(PP)⟩_UA", || {
            Ok(vec![le(
                "⟨ρ_T(PP)⟩_LA ≤ (2/3) ⟨ρ_T(PP)⟩_UA",
                m(X::T, sets::LA)?,
                2.0 / 3.0 * m(X::T, sets::UA)?,
            )])
        }),
        sub("c", "⟨ρ_Qmax(PP)⟩_LA > ⟨ρ_Qmax(PP)⟩_UA", || {
            Ok(vec![gt(
                "⟨ρ_Qmax(PP)⟩_LA > ⟨ρ_Qmax(PP)⟩_UA",
                m(X::Qmax, sets::LA)?,
                m(X::Qmax, sets::UA)?,
            )])
        }),
    ]
}

/// F31: internal and external carotid PP is anticorrelated with T.
pub fn f31(s: &Scope) -> Vec<SubPoint> {
    vec![sub("", "ρ_T(PP) < 0 at each of 12, 13, 16, 17", || {
        let r = s.view(Tag::Ref)?;
        sets::INTERNAL_EXTERNAL_CAROTIDS
            .iter()
            .map(|&a| Ok(lt(format!("ρ_T(PP,{a})"), r.rho(X::T, PP, a)?, 0.0)))
            .collect()
    })]
}
