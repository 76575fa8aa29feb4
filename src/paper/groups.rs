//! Section B of PAPER_FINDINGS.md: the reference case's group statistics (Fig. 8), F7-F15.

use super::check::{percentile, spearman, Check, Scored, SubPoint};
use super::criteria::{ge, gt, lt, never, q, sub};
use super::data::Tag;
use super::scope::{Scope, View};
use super::sets::{self, Group};
use crate::analysis::Qoi;

/// Short group labels for tables.
pub fn short(g: Group) -> &'static str {
    match g {
        Group::Aorta => "aorta",
        Group::HeadShoulders => "H&S",
        Group::RightUpperLimb => "RUL",
        Group::LeftUpperLimb => "LUL",
        Group::Organs => "organs",
        Group::LeftLowerLimb => "LLL",
        Group::RightLowerLimb => "RLL",
    }
}

/// F7: the nominal run departs from the mean (≥ 2 % in at least 4 of 7 groups, each of PP,
/// AD, RM).
pub fn f7(s: &Scope) -> Vec<SubPoint> {
    let r = s.view(Tag::Ref);
    vec![sub(
        "",
        "for PP, AD, RM: |⟨v_nom⟩_g − ⟨E⟩_g| ≥ 0.02 ⟨E⟩_g in ≥ 4 of the 7 groups",
        || {
            let r = r.clone()?;
            let mut checks = Vec::new();
            for qoi in [Qoi::Pp, Qoi::Ad, Qoi::Rm] {
                let mut n = 0;
                let mut parts = Vec::new();
                for g in Group::ALL {
                    let ids = r.group(g)?;
                    let nom = r.nominal_mean(qoi, &ids)?;
                    let e = r.group_mean(qoi, g)?;
                    let dep = (nom - e).abs();
                    if dep >= 0.02 * e {
                        n += 1;
                    }
                    parts.push(format!("{} {:.1} %", short(g), 100.0 * dep / e));
                }
                checks.push(ge(
                    format!("groups departing ≥ 2 %, {} ({})", q(qoi), parts.join(", ")),
                    n as f64,
                    4.0,
                ));
            }
            Ok(checks)
        },
    )]
}

/// F8: PP is higher in the periphery than centrally, and large at the limb extremities.
pub fn f8(s: &Scope) -> Vec<SubPoint> {
    let r = s.view(Tag::Ref);
    let pp = Qoi::Pp;
    vec![
        sub(
            "a",
            "each limb group's mean PP > the aorta group's and the head & shoulders group's",
            || {
                let r = r.clone()?;
                let mut c = Vec::new();
                for g in Group::LIMBS {
                    let v = r.group_mean(pp, g)?;
                    for h in [Group::Aorta, Group::HeadShoulders] {
                        c.push(gt(
                            format!("⟨E(PP)⟩ {} > {}", short(g), short(h)),
                            v,
                            r.group_mean(pp, h)?,
                        ));
                    }
                }
                Ok(c)
            },
        ),
        sub(
            "b",
            "E(PP,7) and E(PP,21) each > the aorta group's mean PP, E(PP,5), E(PP,15)",
            || {
                let r = r.clone()?;
                let mut c = Vec::new();
                for a in sets::BRACHIAL {
                    let v = r.mean(pp, *a)?;
                    c.push(gt(
                        format!("E(PP,{a}) > aorta"),
                        v,
                        r.group_mean(pp, Group::Aorta)?,
                    ));
                    for b in sets::COMMON_CAROTIDS {
                        c.push(gt(format!("E(PP,{a}) > E(PP,{b})"), v, r.mean(pp, *b)?));
                    }
                }
                Ok(c)
            },
        ),
        sub(
            "c",
            "⟨E(PP)⟩ over the limb extremities ≥ the 75th percentile of E(PP) over the 55",
            || {
                let r = r.clone()?;
                let all = r
                    .all()
                    .iter()
                    .map(|&a| r.mean(pp, a))
                    .collect::<Scored<Vec<_>>>()?;
                let ext = r.set_mean(sets::LIMB_EXTREMITIES, |a| r.mean(pp, a))?;
                Ok(vec![ge(
                    "⟨E(PP)⟩ limb extremities ≥ P75 of E(PP)",
                    ext,
                    percentile(&all, 75.0),
                )])
            },
        ),
    ]
}

/// Group std of `qoi` in each limb group against groups `others`.
fn limbs_above(r: &View, qoi: Qoi, others: &[Group]) -> Scored<Vec<Check>> {
    let mut c = Vec::new();
    for g in Group::LIMBS {
        let v = r.group_std(qoi, g)?;
        for &h in others {
            c.push(gt(
                format!("⟨sd({})⟩ {} > {}", q(qoi), short(g), short(h)),
                v,
                r.group_std(qoi, h)?,
            ));
        }
    }
    Ok(c)
}

/// F9: the PP spread is larger distally, low along the aorta and organs.
pub fn f9(s: &Scope) -> Vec<SubPoint> {
    let r = s.view(Tag::Ref);
    vec![
        sub(
            "a",
            "each limb group's std of PP > the aorta group's and the organs group's",
            || limbs_above(&r.clone()?, Qoi::Pp, &[Group::Aorta, Group::Organs]),
        ),
        sub(
            "b",
            "each limb group's std of PP > the head & shoulders group's",
            || limbs_above(&r.clone()?, Qoi::Pp, &[Group::HeadShoulders]),
        ),
    ]
}

/// `smaller / larger ≥ 0.85` ("similar": within 15 %).
pub fn similar(what: String, a: f64, b: f64) -> Check {
    ge(what, a.min(b) / a.max(b), 0.85)
}

/// F10: PP statistics are similar in the aorta and head & shoulders.
pub fn f10(s: &Scope) -> Vec<SubPoint> {
    let r = s.view(Tag::Ref);
    let (a, h) = (Group::Aorta, Group::HeadShoulders);
    vec![
        sub(
            "a",
            "the aorta's and head & shoulders' mean PP within 15 % (smaller ≥ 0.85 × larger)",
            || {
                let r = r.clone()?;
                Ok(vec![similar(
                    "smaller / larger of ⟨E(PP)⟩ aorta, H&S".into(),
                    r.group_mean(Qoi::Pp, a)?,
                    r.group_mean(Qoi::Pp, h)?,
                )])
            },
        ),
        sub("b", "their group stds of PP within 15 %", || {
            let r = r.clone()?;
            Ok(vec![similar(
                "smaller / larger of ⟨sd(PP)⟩ aorta, H&S".into(),
                r.group_std(Qoi::Pp, a)?,
                r.group_std(Qoi::Pp, h)?,
            )])
        }),
    ]
}

/// `g`'s value of `f` against the largest (`max`) or smallest of the other groups.
fn extreme_group(
    what: &str,
    g: Group,
    f: impl Fn(Group) -> Scored<f64>,
    max: bool,
) -> Scored<Check> {
    let v = f(g)?;
    let mut best: Option<(Group, f64)> = None;
    for h in Group::ALL.into_iter().filter(|&h| h != g) {
        let x = f(h)?;
        if best.is_none_or(|(_, b)| (max && x > b) || (!max && x < b)) {
            best = Some((h, x));
        }
    }
    let (h, x) = best.unwrap_or((g, f64::NAN));
    Ok(if max {
        gt(
            format!("{what} {} > the next largest ({})", short(g), short(h)),
            v,
            x,
        )
    } else {
        lt(
            format!("{what} {} < the next smallest ({})", short(g), short(h)),
            v,
            x,
        )
    })
}

/// F11: the aorta is the most compliant group, with the largest AD variability.
pub fn f11(s: &Scope) -> Vec<SubPoint> {
    let r = s.view(Tag::Ref);
    vec![
        sub(
            "a",
            "the aorta group has the largest mean AD of the 7 groups",
            || {
                let r = r.clone()?;
                Ok(vec![extreme_group(
                    "⟨E(AD)⟩",
                    Group::Aorta,
                    |g| r.group_mean(Qoi::Ad, g),
                    true,
                )?])
            },
        ),
        sub("b", "it has the largest pooled group std of AD", || {
            let r = r.clone()?;
            Ok(vec![extreme_group(
                "pooled std of AD",
                Group::Aorta,
                |g| r.pooled_std(Qoi::Ad, g),
                true,
            )?])
        }),
    ]
}

/// F12: the other groups are less and less compliant toward the periphery.
pub fn f12(s: &Scope) -> Vec<SubPoint> {
    let r = s.view(Tag::Ref);
    vec![sub(
        "",
        "across the 7 groups, ρ_s(⟨path distance⟩_g, mean AD_g) ≤ −0.7",
        || {
            let r = r.clone()?;
            let mut d = Vec::new();
            let mut ad = Vec::new();
            for g in Group::ALL {
                d.push(r.set_mean(&r.group(g)?, |a| r.path(a))?);
                ad.push(r.group_mean(Qoi::Ad, g)?);
            }
            Ok(vec![super::criteria::le(
                "ρ_s(⟨path⟩_g, ⟨E(AD)⟩_g)",
                spearman(&d, &ad),
                -0.7,
            )])
        },
    )]
}

/// F13: AD varies slightly less in the organs.
pub fn f13(s: &Scope) -> Vec<SubPoint> {
    let r = s.view(Tag::Ref);
    vec![sub(
        "",
        "the organs group has the smallest group std of AD of the 7 groups",
        || {
            let r = r.clone()?;
            Ok(vec![extreme_group(
                "⟨sd(AD)⟩",
                Group::Organs,
                |g| r.group_std(Qoi::Ad, g),
                false,
            )?])
        },
    )]
}

/// F14: RM near the heart matches Baksi et al. (not scorable from the seed).
pub fn f14(_: &Scope) -> Vec<SubPoint> {
    vec![never(
        "",
        "⟨E(RM)⟩ over UA within ±0.10 of Baksi et al.'s proximal-aortic Pb/Pf",
        "the paper's source prints no measured value",
    )]
}

/// F15: RM is lower in the lower limbs than in the aorta.
pub fn f15(s: &Scope) -> Vec<SubPoint> {
    let r = s.view(Tag::Ref);
    vec![sub(
        "",
        "both lower-limb groups' mean RM < the aorta group's",
        || {
            let r = r.clone()?;
            let aorta = r.group_mean(Qoi::Rm, Group::Aorta)?;
            Group::LOWER_LIMBS
                .iter()
                .map(|&g| {
                    Ok(lt(
                        format!("⟨E(RM)⟩ {} < aorta", short(g)),
                        r.group_mean(Qoi::Rm, g)?,
                        aorta,
                    ))
                })
                .collect()
        },
    )]
}
