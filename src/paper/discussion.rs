//! Section I of PAPER_FINDINGS.md: whole-network claims and left/right symmetry (F51-F55).

use super::check::{max, min, Check, Scored, SubPoint, Unscorable};
use super::criteria::{ge, le, q, sub, within};
use super::data::Tag;
use super::groups::short;
use super::scope::{Scope, View};
use super::sets::Group;
use crate::analysis::Qoi;
use crate::study::case::Parameter;

const PP_AD_RM: [Qoi; 3] = [Qoi::Pp, Qoi::Ad, Qoi::Rm];

/// The studies given, in order.
fn each<'a>(s: &'a Scope<'a>) -> Scored<Vec<View<'a>>> {
    let v: Vec<View> = Tag::ALL.iter().filter_map(|&t| s.view(t).ok()).collect();
    if v.is_empty() {
        return Err(Unscorable::new("no study given"));
    }
    Ok(v)
}

/// F51: the mean values are physiological.
pub fn f51(s: &Scope) -> Vec<SubPoint> {
    let window = |id, criterion, lo: f64, hi: f64, f: fn(&View) -> Scored<(String, f64)>| {
        sub(id, criterion, move || {
            each(s)?
                .iter()
                .map(|v| {
                    let (what, x) = f(v)?;
                    Ok(within(
                        format!("{what}, {} [mmHg]", v.tag.name()),
                        x,
                        lo,
                        hi,
                    ))
                })
                .collect()
        })
    };
    vec![
        window(
            "a",
            "E(p_mean,1) in [70, 105] mmHg in each study",
            70.0,
            105.0,
            |v| Ok(("E(p_mean,1)".into(), v.mean(Qoi::PMean, 1)?)),
        ),
        window(
            "b",
            "E(PP,1) in [35, 55] mmHg in each study",
            35.0,
            55.0,
            |v| Ok(("E(PP,1)".into(), v.mean(Qoi::Pp, 1)?)),
        ),
        window(
            "c",
            "½ (E(PP,7) + E(PP,21)) in [35, 65] mmHg in each study",
            35.0,
            65.0,
            |v| {
                Ok((
                    "½ (E(PP,7) + E(PP,21))".into(),
                    0.5 * (v.mean(Qoi::Pp, 7)? + v.mean(Qoi::Pp, 21)?),
                ))
            },
        ),
    ]
}

/// The CV band of a study: [CV_min / √10, CV_max √10] over its inputs' std / mean (a KL
/// variable contributes the field's pointwise sigma / mu at the field's two ends).
pub fn cv_band(v: &View) -> Scored<(f64, f64)> {
    let mut cvs = Vec::new();
    for i in &v.study.inputs {
        match i.parameter {
            Parameter::Period
            | Parameter::QMean
            | Parameter::QMax
            | Parameter::C0 { .. }
            | Parameter::Setting(_) => cvs.push(i.cv()),
            Parameter::KlMode { .. } => {
                let (a, b) = v.study.field_cv.ok_or_else(|| {
                    Unscorable::new(format!(
                        "the {} study has KL inputs but no field sigma",
                        v.tag.name()
                    ))
                })?;
                cvs.extend([a, b]);
            }
        }
    }
    let r = 10f64.sqrt();
    Ok((min(&cvs) / r, max(&cvs) * r))
}

/// F52: the output spreads are of the same order as the input spreads.
pub fn f52(s: &Scope) -> Vec<SubPoint> {
    vec![sub(
        "",
        "for PP, AD, RM at all 55 arteries, CV in [CV_min/√10, CV_max·√10] of the study's inputs",
        || {
            let mut c: Vec<Check> = Vec::new();
            for v in each(s)? {
                let (lo, hi) = cv_band(&v)?;
                for qoi in PP_AD_RM {
                    let ids = v.all();
                    let (amin, cmin) = super::criteria::arg_extreme(&ids, |a| v.cv(qoi, a), false)?;
                    let (amax, cmax) = super::criteria::arg_extreme(&ids, |a| v.cv(qoi, a), true)?;
                    let t = v.tag.name();
                    c.push(ge(
                        format!("smallest CV({}) (A{amin}), {t}", q(qoi)),
                        cmin,
                        lo,
                    ));
                    c.push(le(
                        format!("largest CV({}) (A{amax}), {t}", q(qoi)),
                        cmax,
                        hi,
                    ));
                }
            }
            Ok(c)
        },
    )]
}

/// F53: the effects are mainly additive for every observable.
pub fn f53(s: &Scope) -> Vec<SubPoint> {
    vec![sub(
        "",
        "for each study and each of PP, AD, RM: the network ⟨I⟩ ≤ 0.10",
        || {
            let mut c = Vec::new();
            for v in each(s)? {
                for qoi in PP_AD_RM {
                    c.push(le(
                        format!("network ⟨I({})⟩, {}", q(qoi), v.tag.name()),
                        v.set_mean(&v.all(), |a| v.interaction(qoi, a))?,
                        0.10,
                    ));
                }
            }
            Ok(c)
        },
    )]
}

/// F54: the left and right arms differ (4 against 3 bifurcations).
pub fn f54(s: &Scope) -> Vec<SubPoint> {
    let (l, r) = (Group::LeftUpperLimb, Group::RightUpperLimb);
    let differ = |what: &str, a: f64, b: f64| ge(what, (a - b).abs() / a.min(b), 0.05);
    vec![
        sub("a", "generation(21) = generation(7) + 1 = 4", || {
            let v = s.view(Tag::Ref)?;
            let (g7, g21) = (v.generation(7)? as f64, v.generation(21)? as f64);
            Ok(vec![
                within("generation(21) − generation(7)", g21 - g7, 1.0, 1.0),
                within("generation(21)", g21, 4.0, 4.0),
            ])
        }),
        sub(
            "b",
            "the nominal group means of PP of the left and right upper limbs differ by ≥ 5 % of the smaller",
            || {
                let v = s.view(Tag::Ref)?;
                let a = v.nominal_mean(Qoi::Pp, &v.group(l)?)?;
                let b = v.nominal_mean(Qoi::Pp, &v.group(r)?)?;
                Ok(vec![differ("|LUL − RUL| / smaller, nominal ⟨PP⟩", a, b)])
            },
        ),
        sub("c", "their group means of PP differ by ≥ 5 % of the smaller", || {
            let v = s.view(Tag::Ref)?;
            Ok(vec![differ(
                "|LUL − RUL| / smaller, ⟨E(PP)⟩",
                v.group_mean(Qoi::Pp, l)?,
                v.group_mean(Qoi::Pp, r)?,
            )])
        }),
    ]
}

/// F55: the two lower limbs have very similar statistics.
pub fn f55(s: &Scope) -> Vec<SubPoint> {
    vec![sub(
        "",
        "for PP, AD, RM: LLL and RLL group means, group stds and nominal group means within 2 %",
        || {
            let v = s.view(Tag::Ref)?;
            let (gl, gr) = (Group::LeftLowerLimb, Group::RightLowerLimb);
            let mut c = Vec::new();
            for qoi in PP_AD_RM {
                let nominal = |g: Group| v.nominal_mean(qoi, &v.group(g)?);
                let stats: [(&str, Scored<f64>, Scored<f64>); 3] = [
                    ("⟨E⟩", v.group_mean(qoi, gl), v.group_mean(qoi, gr)),
                    ("⟨sd⟩", v.group_std(qoi, gl), v.group_std(qoi, gr)),
                    ("nominal ⟨v⟩", nominal(gl), nominal(gr)),
                ];
                for (stat, a, b) in stats {
                    let (a, b) = (a?, b?);
                    c.push(le(
                        format!(
                            "|{} − {}| / larger, {stat} of {}",
                            short(gl),
                            short(gr),
                            q(qoi)
                        ),
                        (a - b).abs() / a.max(b),
                        0.02,
                    ));
                }
            }
            Ok(c)
        },
    )]
}
