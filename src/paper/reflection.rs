//! Section F of PAPER_FINDINGS.md: the reference case's reflection magnitude (F32-F39).

use super::check::{max, min, percentile, spearman, Check, Scored, SubPoint};
use super::criteria::{arg_extreme, ge, gt, le, lt, spearman_path, sub, within};
use super::data::Tag;
use super::groups::short;
use super::scope::{Scope, View, X};
use super::sets::{self, Group};
use crate::analysis::Qoi;

const RM: Qoi = Qoi::Rm;

/// ⟨f⟩ over `ids` of the reference study.
fn m(s: &Scope, ids: &[u32], f: impl Fn(&View, u32) -> Scored<f64>) -> Scored<f64> {
    let r = s.view(Tag::Ref)?;
    r.set_mean(ids, |a| f(&r, a))
}

/// F32: the RM spread is largest at the root and decreases toward the periphery and along the
/// aorta.
pub fn f32(s: &Scope) -> Vec<SubPoint> {
    vec![
        sub("a", "the artery with the largest sd(RM) of the 55 is in the root region (1, 2, 3)", || {
            let r = s.view(Tag::Ref)?;
            let (ra, root) = arg_extreme(sets::ROOT, |a| r.sd(RM, a), true)?;
            let (oa, other) =
                arg_extreme(&sets::except(&r.all(), sets::ROOT), |a| r.sd(RM, a), true)?;
            Ok(vec![gt(
                format!("largest sd(RM) in the root region (A{ra}) > elsewhere (A{oa})"),
                root,
                other,
            )])
        }),
        sub("b", "each upper-limb group's std of RM ≥ the median of sd(RM) over the 55", || {
            let r = s.view(Tag::Ref)?;
            let all = r.all().iter().map(|&a| r.sd(RM, a)).collect::<Scored<Vec<_>>>()?;
            let median = percentile(&all, 50.0);
            Group::UPPER_LIMBS
                .iter()
                .map(|&g| {
                    Ok(ge(
                        format!("⟨sd(RM)⟩ {} ≥ median sd(RM)", short(g)),
                        r.group_std(RM, g)?,
                        median,
                    ))
                })
                .collect()
        }),
        sub("c", "over the 55 arteries, ρ_s(path distance, sd(RM)) ≤ −0.3", || {
            let r = s.view(Tag::Ref)?;
            Ok(vec![le(
                "ρ_s(path, sd(RM)), 55 arteries",
                spearman_path(&r, &r.all(), |a| r.sd(RM, a))?,
                -0.3,
            )])
        }),
        sub(
            "d",
            "over the 10 aortic segments, ρ_s(path distance, sd(RM)) ≤ −0.7, and sd(RM,41) < sd(RM,1)",
            || {
                let r = s.view(Tag::Ref)?;
                let ids = r.group(Group::Aorta)?;
                Ok(vec![
                    le(
                        "ρ_s(path, sd(RM)), aorta",
                        spearman_path(&r, &ids, |a| r.sd(RM, a))?,
                        -0.7,
                    ),
                    lt("sd(RM,41) < sd(RM,1)", r.sd(RM, 41)?, r.sd(RM, 1)?),
                ])
            },
        ),
    ]
}

/// H, the 14 arteries with the largest sd(RM), and O, the other 41.
fn top_quartile(r: &View) -> Scored<(Vec<u32>, Vec<u32>)> {
    let mut by: Vec<(u32, f64)> = r
        .all()
        .iter()
        .map(|&a| Ok((a, r.sd(RM, a)?)))
        .collect::<Scored<Vec<_>>>()?;
    by.sort_by(|a, b| b.1.total_cmp(&a.1));
    let h: Vec<u32> = by.iter().take(14).map(|p| p.0).collect();
    let o = sets::except(&r.all(), &h);
    Ok((h, o))
}

/// F33: RM sensitivity: T where the spread is large, Qmean and Qmax elsewhere, T to Qmax along
/// the aorta.
pub fn f33(s: &Scope) -> Vec<SubPoint> {
    vec![
        sub(
            "a",
            "S_T(RM) is the largest first-order index at each artery of H (the 14 largest sd(RM))",
            || {
                let r = s.view(Tag::Ref)?;
                let (h, _) = top_quartile(&r)?;
                h.iter()
                    .map(|&a| {
                        super::criteria::largest(&r, &format!("A{a}"), &r.firsts(RM, a)?, X::T)
                    })
                    .collect()
            },
        ),
        sub(
            "b",
            "over O (the other 41): ⟨S_Qmean(RM)⟩ ≥ 0.05 and ⟨S_Qmax(RM)⟩ ≥ 0.05",
            || {
                let r = s.view(Tag::Ref)?;
                let (_, o) = top_quartile(&r)?;
                [X::Qmean, X::Qmax]
                    .iter()
                    .map(|&x| {
                        Ok(ge(
                            format!("⟨S_{}(RM)⟩_O", x.label()),
                            m(s, &o, |r, a| r.s(x, RM, a))?,
                            0.05,
                        ))
                    })
                    .collect()
            },
        ),
        sub(
            "c",
            "⟨S_Qmean(RM) + S_Qmax(RM)⟩_O > ⟨S_T(RM)⟩_O",
            || {
                let r = s.view(Tag::Ref)?;
                let (_, o) = top_quartile(&r)?;
                Ok(vec![gt(
                    "⟨S_Qmean + S_Qmax (RM)⟩_O > ⟨S_T(RM)⟩_O",
                    m(s, &o, |r, a| {
                        Ok(r.s(X::Qmean, RM, a)? + r.s(X::Qmax, RM, a)?)
                    })?,
                    m(s, &o, |r, a| r.s(X::T, RM, a))?,
                )])
            },
        ),
        sub(
            "d",
            "⟨S_T(RM)⟩_UA > ⟨S_T(RM)⟩_LA and ⟨S_Qmax(RM)⟩_LA > ⟨S_Qmax(RM)⟩_UA",
            || {
                let sx = |x: X, set: &[u32]| m(s, set, |r, a| r.s(x, RM, a));
                Ok(vec![
                    gt(
                        "⟨S_T(RM)⟩_UA > ⟨S_T(RM)⟩_LA",
                        sx(X::T, sets::UA)?,
                        sx(X::T, sets::LA)?,
                    ),
                    gt(
                        "⟨S_Qmax(RM)⟩_LA > ⟨S_Qmax(RM)⟩_UA",
                        sx(X::Qmax, sets::LA)?,
                        sx(X::Qmax, sets::UA)?,
                    ),
                ])
            },
        ),
    ]
}

/// F34: RM rises with Qmax and falls with Qmean (merged: one disagreement).
pub fn f34(s: &Scope) -> Vec<SubPoint> {
    let rho = |x: X, set: &[u32]| m(s, set, |r, a| r.rho(x, RM, a));
    vec![
        sub("a", "over LA ∪ organs, 0 < ⟨S_Qmax(RM)⟩ − ⟨S_Qmean(RM)⟩ ≤ 0.10", || {
            let r = s.view(Tag::Ref)?;
            let set = sets::union(sets::LA, &r.group(Group::Organs)?);
            let d = m(s, &set, |r, a| Ok(r.s(X::Qmax, RM, a)? - r.s(X::Qmean, RM, a)?))?;
            Ok(vec![Check::new(
                "⟨S_Qmax(RM)⟩ − ⟨S_Qmean(RM)⟩ over LA ∪ organs",
                d,
                super::check::Op::AboveUpTo(0.0, 0.10),
            )])
        }),
        sub("b", "over LA, ⟨ρ_Qmax(RM)⟩ > 0 and ⟨ρ_Qmean(RM)⟩ < 0, each larger in magnitude than over UA", || {
            let (qx_la, qx_ua) = (rho(X::Qmax, sets::LA)?, rho(X::Qmax, sets::UA)?);
            let (qm_la, qm_ua) = (rho(X::Qmean, sets::LA)?, rho(X::Qmean, sets::UA)?);
            Ok(vec![
                gt("⟨ρ_Qmax(RM)⟩_LA", qx_la, 0.0),
                lt("⟨ρ_Qmean(RM)⟩_LA", qm_la, 0.0),
                gt("|⟨ρ_Qmax(RM)⟩_LA| > |⟨ρ_Qmax(RM)⟩_UA|", qx_la.abs(), qx_ua.abs()),
                gt("|⟨ρ_Qmean(RM)⟩_LA| > |⟨ρ_Qmean(RM)⟩_UA|", qm_la.abs(), qm_ua.abs()),
            ])
        }),
        sub("c", "over RLL, ⟨ρ_Qmax(RM)⟩ > 0 and ⟨ρ_Qmean(RM)⟩ < 0", || {
            let rll = s.view(Tag::Ref)?.group(Group::RightLowerLimb)?;
            Ok(vec![
                gt("⟨ρ_Qmax(RM)⟩_RLL", rho(X::Qmax, &rll)?, 0.0),
                lt("⟨ρ_Qmean(RM)⟩_RLL", rho(X::Qmean, &rll)?, 0.0),
            ])
        }),
    ]
}

/// F35: Qmax has no more than a mild effect on RM distally and in the lower aorta.
pub fn f35(s: &Scope) -> Vec<SubPoint> {
    vec![sub(
        "",
        "⟨S_Qmax(RM)⟩ ≤ 0.15 over LA, the organs and each of the four limb groups",
        || {
            let r = s.view(Tag::Ref)?;
            let mut sets_: Vec<(String, Vec<u32>)> = vec![("LA".into(), sets::LA.to_vec())];
            for g in [Group::Organs].into_iter().chain(Group::LIMBS) {
                sets_.push((short(g).into(), r.group(g)?));
            }
            sets_
                .iter()
                .map(|(n, ids)| {
                    Ok(le(
                        format!("⟨S_Qmax(RM)⟩ {n}"),
                        m(s, ids, |r, a| r.s(X::Qmax, RM, a))?,
                        0.15,
                    ))
                })
                .collect()
        },
    )]
}

/// F36: the mean RM has a marked gradient along the aorta.
pub fn f36(s: &Scope) -> Vec<SubPoint> {
    vec![sub(
        "",
        "over the 10 aortic segments, (max E(RM) − min E(RM)) / min E(RM) ≥ 1/3",
        || {
            let r = s.view(Tag::Ref)?;
            let e = r
                .group(Group::Aorta)?
                .iter()
                .map(|&a| r.mean(RM, a))
                .collect::<Scored<Vec<_>>>()?;
            Ok(vec![ge(
                "(max − min) / min of E(RM), aorta",
                (max(&e) - min(&e)) / min(&e),
                1.0 / 3.0,
            )])
        },
    )]
}

/// F37: RM is strongly correlated with T in the proximal aorta, dropping mildly along it.
pub fn f37(s: &Scope) -> Vec<SubPoint> {
    let rho = |set: &[u32]| m(s, set, |r, a| r.rho(X::T, RM, a));
    vec![
        sub("a", "⟨ρ_T(RM)⟩_UA ≥ 0.7", || {
            Ok(vec![ge("⟨ρ_T(RM)⟩_UA", rho(sets::UA)?, 0.7)])
        }),
        sub(
            "b",
            "Δ = ⟨ρ_T(RM)⟩_UA − ⟨ρ_T(RM)⟩_LA in [0.02, ⟨ρ_T(RM)⟩_UA / 3]",
            || {
                let ua = rho(sets::UA)?;
                Ok(vec![within(
                    "Δ = ⟨ρ_T(RM)⟩_UA − ⟨ρ_T(RM)⟩_LA",
                    ua - rho(sets::LA)?,
                    0.02,
                    ua / 3.0,
                )])
            },
        ),
    ]
}

/// F38: the RM correlation levels are the same in the legs as in the distal aorta.
pub fn f38(s: &Scope) -> Vec<SubPoint> {
    vec![sub(
        "",
        "for X in T, Qmean, Qmax: |⟨ρ_X(RM)⟩_RLL − ⟨ρ_X(RM)⟩_LA| ≤ 0.10",
        || {
            let rll = s.view(Tag::Ref)?.group(Group::RightLowerLimb)?;
            X::INFLOW
                .iter()
                .map(|&x| {
                    let d = m(s, &rll, |r, a| r.rho(x, RM, a))?
                        - m(s, sets::LA, |r, a| r.rho(x, RM, a))?;
                    Ok(le(
                        format!("|⟨ρ_{0}(RM)⟩_RLL − ⟨ρ_{0}(RM)⟩_LA|", x.label()),
                        d.abs(),
                        0.10,
                    ))
                })
                .collect()
        },
    )]
}

/// F39: RM is less sensitive to heart rate in the deeper generations.
pub fn f39(s: &Scope) -> Vec<SubPoint> {
    vec![sub(
        "",
        "over the 55 arteries, ρ_s(generation, S_T(RM)) ≤ −0.3",
        || {
            let r = s.view(Tag::Ref)?;
            let ids = r.all();
            let g = ids
                .iter()
                .map(|&a| Ok(r.generation(a)? as f64))
                .collect::<Scored<Vec<_>>>()?;
            let st = ids
                .iter()
                .map(|&a| r.s(X::T, RM, a))
                .collect::<Scored<Vec<_>>>()?;
            Ok(vec![le(
                "ρ_s(generation, S_T(RM)), 55 arteries",
                spearman(&g, &st),
                -0.3,
            )])
        },
    )]
}
