//! Sections G and H of PAPER_FINDINGS.md: Cases 1 and 2 against the reference (F40-F50).
//! Ratios "C2 ≥ k × ref" are compared as C2 / ref ≥ k.

use super::check::{spearman, Check, Scored, SubPoint};
use super::criteria::{ge, gt, largest_over, le, lt, sub};
use super::data::Tag;
use super::groups::short;
use super::scope::{GroupStat, Scope, X};
use super::sets::{self, Group};
use crate::analysis::Qoi;

const RM: Qoi = Qoi::Rm;
const PP_AD_RM: [Qoi; 3] = [Qoi::Pp, Qoi::Ad, Qoi::Rm];

fn name(q: Qoi) -> &'static str {
    super::criteria::q(q)
}

/// F40: the main trends are conserved, yet both cases depart from the reference in every group.
pub fn f40(s: &Scope) -> Vec<SubPoint> {
    vec![
        sub("a", "for C1 and C2, for PP, AD, RM: ρ_s(case's 7 group means, ref's) ≥ 0.9", || {
            let r = s.view(Tag::Ref)?;
            let mut c = Vec::new();
            for t in [Tag::C1, Tag::C2] {
                let v = s.view(t)?;
                for q in PP_AD_RM {
                    let a = Group::ALL.iter().map(|&g| v.group_mean(q, g)).collect::<Scored<Vec<_>>>()?;
                    let b = Group::ALL.iter().map(|&g| r.group_mean(q, g)).collect::<Scored<Vec<_>>>()?;
                    c.push(ge(format!("ρ_s of the group means of {}, {} vs ref", name(q), t.name()), spearman(&a, &b), 0.9));
                }
            }
            Ok(c)
        }),
        sub("b", "for C1 and C2, in every group, one of the six group statistics differs from ref by ≥ 2 %", || {
            let r = s.view(Tag::Ref)?;
            let mut c = Vec::new();
            for t in [Tag::C1, Tag::C2] {
                let v = s.view(t)?;
                for g in Group::ALL {
                    let mut best = (f64::NEG_INFINITY, String::new());
                    for q in PP_AD_RM {
                        for stat in [GroupStat::Mean, GroupStat::Std] {
                            let d = (stat.of(&v, q, g)? / stat.of(&r, q, g)? - 1.0).abs();
                            if d > best.0 {
                                best = (d, format!("{} of {}", stat.label(), name(q)));
                            }
                        }
                    }
                    c.push(ge(format!("largest |case / ref − 1|, {} {} ({})", t.name(), short(g), best.1), best.0, 0.02));
                }
            }
            Ok(c)
        }),
    ]
}

/// `f(C2) / f(ref)` for group `g`.
fn ratio(s: &Scope, q: Qoi, g: Group, f: GroupStat) -> Scored<f64> {
    Ok(f.of(&s.view(Tag::C2)?, q, g)? / f.of(&s.view(Tag::Ref)?, q, g)?)
}

/// In every group, `f(C2) / f(ref)` compared by `op`.
fn every_group(
    s: &Scope,
    q: Qoi,
    f: GroupStat,
    check: fn(String, f64) -> Check,
) -> Scored<Vec<Check>> {
    Group::ALL
        .iter()
        .map(|&g| {
            Ok(check(
                format!("{} of {}, C2 / ref, {}", f.label(), name(q), short(g)),
                ratio(s, q, g, f)?,
            ))
        })
        .collect()
}

fn at_least_105(what: String, v: f64) -> Check {
    ge(what, v, 1.05)
}
fn above_1(what: String, v: f64) -> Check {
    gt(what, v, 1.0)
}
fn below_1(what: String, v: f64) -> Check {
    lt(what, v, 1.0)
}

/// F41: Case 2 widens the spread: PP and AD noticeably, RM too.
pub fn f41(s: &Scope) -> Vec<SubPoint> {
    vec![
        sub(
            "a",
            "in every group, group std of PP, C2 ≥ 1.05 × ref",
            || every_group(s, Qoi::Pp, GroupStat::Std, at_least_105),
        ),
        sub(
            "b",
            "in every group, group std of AD, C2 ≥ 1.05 × ref",
            || every_group(s, Qoi::Ad, GroupStat::Std, at_least_105),
        ),
        sub("c", "in every group, group std of RM, C2 > ref", || {
            every_group(s, RM, GroupStat::Std, above_1)
        }),
    ]
}

/// F42: the wider spread is most marked in the periphery.
pub fn f42(s: &Scope) -> Vec<SubPoint> {
    vec![sub("", "for PP and AD: the mean over the four limb groups of (group std C2 / ref) > the aorta's ratio", || {
        let mut c = Vec::new();
        for q in [Qoi::Pp, Qoi::Ad] {
            let limbs = Group::LIMBS.iter().map(|&g| ratio(s, q, g, GroupStat::Std)).collect::<Scored<Vec<_>>>()?;
            c.push(gt(
                format!("mean limb ratio of ⟨sd({})⟩ C2 / ref > the aorta's", name(q)),
                super::check::mean(&limbs),
                ratio(s, q, Group::Aorta, GroupStat::Std)?,
            ));
        }
        Ok(c)
    })]
}

/// F43: Case 2 raises the mean PP and AD.
pub fn f43(s: &Scope) -> Vec<SubPoint> {
    vec![sub(
        "",
        "in every group, the group mean of PP and of AD in C2 ≥ 1.05 × ref",
        || {
            let mut c = every_group(s, Qoi::Pp, GroupStat::Mean, at_least_105)?;
            c.extend(every_group(s, Qoi::Ad, GroupStat::Mean, at_least_105)?);
            Ok(c)
        },
    )]
}

/// F44: Case 2 lowers the mean RM.
pub fn f44(s: &Scope) -> Vec<SubPoint> {
    vec![sub(
        "",
        "in every group, the group mean of RM in C2 < ref",
        || every_group(s, RM, GroupStat::Mean, below_1),
    )]
}

/// ⟨Σ_{x in xs} S_x(RM)⟩ over `ids` in study `t`.
fn sum_s(s: &Scope, t: Tag, xs: &[X], ids: Option<&[u32]>) -> Scored<f64> {
    let v = s.view(t)?;
    let all = v.all();
    v.set_mean(ids.unwrap_or(&all), |a| {
        xs.iter().map(|&x| v.s(x, RM, a)).sum::<Scored<f64>>()
    })
}

/// F45: Qmean and Qmax sensitivity is flushed out to the KL modes; the cardiac influence
/// decreases.
pub fn f45(s: &Scope) -> Vec<SubPoint> {
    let q2 = [X::Qmean, X::Qmax];
    let halved = |ids: Scored<Vec<u32>>, set: &'static str| {
        move || -> Scored<Vec<Check>> {
            let ids = ids?;
            Ok(vec![le(
                format!("⟨S_Qmean + S_Qmax (RM)⟩ {set}, C2 / ref"),
                sum_s(s, Tag::C2, &q2, Some(&ids))? / sum_s(s, Tag::Ref, &q2, Some(&ids))?,
                0.5,
            )])
        }
    };
    let aorta = s.view(Tag::Ref).and_then(|r| r.group(Group::Aorta));
    let non_aortic = s
        .view(Tag::Ref)
        .and_then(|r| Ok(sets::except(&r.all(), &r.group(Group::Aorta)?)));
    vec![
        sub(
            "a",
            "over the aorta group, ⟨S_Qmean + S_Qmax⟩ in C2 ≤ 0.5 × ref",
            halved(aorta, "aorta"),
        ),
        sub(
            "b",
            "over the 45 non-aortic arteries, the same",
            halved(non_aortic, "non-aortic"),
        ),
        sub(
            "c",
            "network ⟨S_xi1 + S_xi2 + S_xi3⟩ in C2 ≥ the network reduction of ⟨S_Qmean + S_Qmax⟩",
            || {
                Ok(vec![ge(
                    "network ⟨S_xi1 + S_xi2 + S_xi3 (RM)⟩ C2 ≥ ref − C2 of ⟨S_Qmean + S_Qmax⟩",
                    sum_s(s, Tag::C2, &X::MODES, None)?,
                    sum_s(s, Tag::Ref, &q2, None)? - sum_s(s, Tag::C2, &q2, None)?,
                )])
            },
        ),
        sub(
            "d",
            "network ⟨S_T + S_Qmean + S_Qmax⟩ in C2 ≤ 0.95 × ref",
            || {
                Ok(vec![le(
                    "network ⟨S_T + S_Qmean + S_Qmax (RM)⟩, C2 / ref",
                    sum_s(s, Tag::C2, &X::INFLOW, None)? / sum_s(s, Tag::Ref, &X::INFLOW, None)?,
                    0.95,
                )])
            },
        ),
    ]
}

/// ⟨S_x(RM)⟩ over `ids` in C2.
fn c2_mean(s: &Scope, x: X, ids: &[u32]) -> Scored<f64> {
    sum_s(s, Tag::C2, &[x], Some(ids))
}

/// F46: KL mode 1 acts on the periphery, not on the aorta.
pub fn f46(s: &Scope) -> Vec<SubPoint> {
    let xi1 = X::Xi(1);
    let one = |id, criterion, set: &'static [u32], label: &'static str, lo: f64| {
        sub(id, criterion, move || {
            Ok(vec![ge(
                format!("⟨S_xi1(RM)⟩ {label}, C2"),
                c2_mean(s, xi1, set)?,
                lo,
            )])
        })
    };
    let aorta = || -> Scored<Vec<u32>> { s.view(Tag::C2)?.group(Group::Aorta) };
    let non_aortic =
        || -> Scored<Vec<u32>> { Ok(sets::except(&s.view(Tag::C2)?.all(), &aorta()?)) };
    vec![
        one(
            "a",
            "mean S_xi1(RM) over the forearms ≥ 0.10",
            sets::FOREARMS,
            "forearms",
            0.10,
        ),
        one(
            "b",
            "mean over the lower limbs ≥ 0.10",
            sets::LOWER_LIMBS,
            "lower limbs",
            0.10,
        ),
        one(
            "c",
            "mean over the carotids 5, 12, 13, 15, 16, 17 ≥ 0.05",
            sets::CAROTIDS,
            "carotids",
            0.05,
        ),
        sub("d", "mean over the aorta group < 0.05", || {
            Ok(vec![lt(
                "⟨S_xi1(RM)⟩ aorta, C2",
                c2_mean(s, xi1, &aorta()?)?,
                0.05,
            )])
        }),
        sub("e", "mean over the 45 non-aortic arteries ≥ 0.10", || {
            Ok(vec![ge(
                "⟨S_xi1(RM)⟩ non-aortic, C2",
                c2_mean(s, xi1, &non_aortic()?)?,
                0.10,
            )])
        }),
        sub(
            "f",
            "⟨S_xi1⟩ over the body extremities > the mean over the other non-aortic arteries",
            || {
                let rest = sets::except(&non_aortic()?, sets::BODY_EXTREMITIES);
                Ok(vec![gt(
                    "⟨S_xi1(RM)⟩ body extremities > other non-aortic, C2",
                    c2_mean(s, xi1, sets::BODY_EXTREMITIES)?,
                    c2_mean(s, xi1, &rest)?,
                )])
            },
        ),
    ]
}

/// F47: KL mode 2 is predominant and local in the lower aorta.
pub fn f47(s: &Scope) -> Vec<SubPoint> {
    let xi2 = X::Xi(2);
    vec![
        sub(
            "a",
            "over LA, ⟨S_xi2(RM)⟩ is the largest of the six set-mean indices",
            || {
                Ok(vec![largest_over(
                    &s.view(Tag::C2)?,
                    RM,
                    sets::LA,
                    xi2,
                    "LA",
                )?])
            },
        ),
        sub(
            "b",
            "mean S_xi2(RM) over the 51 arteries outside LA < 0.05",
            || {
                let rest = sets::except(&s.view(Tag::C2)?.all(), sets::LA);
                Ok(vec![lt(
                    "⟨S_xi2(RM)⟩ outside LA, C2",
                    c2_mean(s, xi2, &rest)?,
                    0.05,
                )])
            },
        ),
        sub("c", "mean S_xi2(RM) over the lower limbs < 0.05", || {
            Ok(vec![lt(
                "⟨S_xi2(RM)⟩ lower limbs, C2",
                c2_mean(s, xi2, sets::LOWER_LIMBS)?,
                0.05,
            )])
        }),
    ]
}

/// F48: RM is insensitive to KL mode 3.
pub fn f48(s: &Scope) -> Vec<SubPoint> {
    vec![sub("", "network ⟨S_xi3(RM)⟩ in C2 < 0.05", || {
        Ok(vec![lt(
            "network ⟨S_xi3(RM)⟩, C2",
            sum_s(s, Tag::C2, &[X::Xi(3)], None)?,
            0.05,
        )])
    })]
}

/// F49: only heart rate stays dominant, in the proximal aorta, the right upper limb and the
/// right shoulder.
pub fn f49(s: &Scope) -> Vec<SubPoint> {
    let rul = || -> Scored<Vec<u32>> { s.view(Tag::C2)?.group(Group::RightUpperLimb) };
    vec![
        sub(
            "a",
            "in C2, ⟨S_T(RM)⟩ the largest set-mean index over UA, over 7-11 and over 3, 4",
            || {
                let v = s.view(Tag::C2)?;
                Ok(vec![
                    largest_over(&v, RM, sets::UA, X::T, "UA")?,
                    largest_over(&v, RM, &rul()?, X::T, "7-11")?,
                    largest_over(&v, RM, sets::RIGHT_SHOULDER, X::T, "3, 4")?,
                ])
            },
        ),
        sub("b", "⟨S_T(RM)⟩_UA ≥ 0.5 in C2", || {
            Ok(vec![ge(
                "⟨S_T(RM)⟩_UA, C2",
                c2_mean(s, X::T, sets::UA)?,
                0.5,
            )])
        }),
        sub(
            "c",
            "in C2, at no artery is S_Qmean or S_Qmax the largest first-order index",
            || {
                let v = s.view(Tag::C2)?;
                let (iq, ix) = (v.input(X::Qmean)?, v.input(X::Qmax)?);
                v.all()
                    .iter()
                    .map(|&a| {
                        let f = v.firsts(RM, a)?;
                        let q = f[iq].1.max(f[ix].1);
                        let other = f
                            .iter()
                            .enumerate()
                            .filter(|(k, _)| *k != iq && *k != ix)
                            .map(|(_, p)| p.1)
                            .fold(f64::NEG_INFINITY, f64::max);
                        Ok(lt(
                            format!("max(S_Qmean, S_Qmax)(RM,{a}) < the largest other index"),
                            q,
                            other,
                        ))
                    })
                    .collect()
            },
        ),
        sub(
            "d",
            "⟨S_T(RM)⟩ over UA and over 7-11, C2 ≥ 0.95 × ref",
            || {
                let mut c = Vec::new();
                for (n, ids) in [("UA", sets::UA.to_vec()), ("7-11", rul()?)] {
                    c.push(ge(
                        format!("⟨S_T(RM)⟩ {n}, C2 / ref"),
                        c2_mean(s, X::T, &ids)? / sum_s(s, Tag::Ref, &[X::T], Some(&ids))?,
                        0.95,
                    ));
                }
                Ok(c)
            },
        ),
    ]
}

/// F50: Case 2 keeps the pattern of the RM correlations but strongly attenuates them.
pub fn f50(s: &Scope) -> Vec<SubPoint> {
    let a_set = || -> Scored<Vec<u32>> {
        let r = s.view(Tag::Ref)?;
        Ok(sets::union(
            &r.group(Group::Aorta)?,
            &r.group(Group::RightLowerLimb)?,
        ))
    };
    let delta = |t: Tag| -> Scored<f64> {
        let v = s.view(t)?;
        Ok(v.set_mean(sets::UA, |a| v.rho(X::T, RM, a))?
            - v.set_mean(sets::LA, |a| v.rho(X::T, RM, a))?)
    };
    vec![
        sub("a", "over aorta ∪ RLL and X in T, Qmean, Qmax: where |ρ_X(RM)| ≥ 0.2 in ref, C2 has the same sign", || {
            let (r, c2) = (s.view(Tag::Ref)?, s.view(Tag::C2)?);
            let mut c = Vec::new();
            for a in a_set()? {
                for x in X::INFLOW {
                    let p = r.rho(x, RM, a)?;
                    if p.abs() >= 0.2 {
                        c.push(gt(format!("sign(ρ_ref) × ρ_C2 of ρ_{}(RM,{a})", x.label()), p.signum() * c2.rho(x, RM, a)?, 0.0));
                    }
                }
            }
            Ok(c)
        }),
        sub("b", "for each X, ⟨|ρ_X(RM)|⟩ over aorta ∪ RLL in C2 ≤ (2/3) × ref", || {
            let ids = a_set()?;
            X::INFLOW
                .iter()
                .map(|&x| {
                    let m = |t: Tag| -> Scored<f64> {
                        let v = s.view(t)?;
                        v.set_mean(&ids, |a| Ok(v.rho(x, RM, a)?.abs()))
                    };
                    Ok(le(format!("⟨|ρ_{}(RM)|⟩ aorta ∪ RLL, C2 / ref", x.label()), m(Tag::C2)? / m(Tag::Ref)?, 2.0 / 3.0))
                })
                .collect()
        }),
        sub("c", "Δ_T = ⟨ρ_T(RM)⟩_UA − ⟨ρ_T(RM)⟩_LA: Δ_T(C2) > 0 and Δ_T(C2) ≥ 1.5 Δ_T(ref)", || {
            let d2 = delta(Tag::C2)?;
            Ok(vec![gt("Δ_T(C2)", d2, 0.0), ge("Δ_T(C2) ≥ 1.5 Δ_T(ref)", d2, 1.5 * delta(Tag::Ref)?)])
        }),
    ]
}
