//! Section A of PAPER_FINDINGS.md: initialisation, validation, convergence (F1-F6).

use super::check::{mean, Check, Scored, SubPoint, Unscorable};
use super::convergence::whole_level;
use super::criteria::{ge, le, never, sub};
use super::data::{Level, Tag};
use super::scope::Scope;

/// F1: the windkessel initialisation gives a periodic state in about 3 cycles.
pub fn f1(s: &Scope) -> Vec<SubPoint> {
    let runs = s
        .studies
        .nominal_runs
        .as_ref()
        .ok_or_else(|| Unscorable::new("no nominal runs of the network given"));
    vec![
        sub("a", "the nominal run needs ≤ 4 cycles", || {
            let r = runs.clone()?;
            Ok(vec![le(
                format!(
                    "cycles of `run --network {}` (init {}){}",
                    r.network,
                    r.default_init,
                    r.default.note()
                ),
                r.default.cycles as f64,
                4.0,
            )])
        }),
        sub(
            "b",
            "every cold-started stored record needs ≤ 4 cycles (and a --cold study's mean ≤ 4)",
            || cold_records(s),
        ),
        sub(
            "c",
            "`--init plain` needs ≥ 1.5 × the cycles of (a)",
            || {
                let r = runs.clone()?;
                Ok(vec![ge(
                    format!(
                        "cycles with --init plain (max_cycles if stopped there){}",
                        r.plain.note()
                    ),
                    r.plain.cycles as f64,
                    1.5 * r.default.cycles as f64,
                )])
            },
        ),
    ]
}

fn cold_records(s: &Scope) -> Scored<Vec<Check>> {
    let mut checks = Vec::new();
    for t in Tag::ALL {
        let Some(st) = s.studies.get(t) else { continue };
        let c = &st.runs.cold_cycles;
        if c.is_empty() {
            continue;
        }
        let worst = c.iter().copied().max().unwrap_or(0);
        checks.push(le(
            format!(
                "most cycles of the {} cold-started records of {}",
                c.len(),
                t.name()
            ),
            worst as f64,
            4.0,
        ));
        if c.len() == st.runs.records && c.len() > 1 {
            let m = mean(&c.iter().map(|&x| x as f64).collect::<Vec<_>>());
            checks.push(le(
                format!("mean cycles of the --cold study {}", t.name()),
                m,
                4.0,
            ));
        }
    }
    if checks.is_empty() {
        return Err(Unscorable::new("no stored record without a warm start"));
    }
    Ok(checks)
}

/// F2: the aortic-bifurcation benchmark (`validate --case boileau-aortic-bifurcation`).
pub fn f2(s: &Scope) -> Vec<SubPoint> {
    vec![sub(
        "",
        "pressure, flow and radius-change errors within `validate`'s thresholds at every location",
        || {
            let locs = s.studies.validation.as_ref().ok_or_else(|| {
                Unscorable::new("no `validate --case boileau-aortic-bifurcation` result given")
            })?;
            if locs.is_empty() {
                return Err(Unscorable::new("`validate` reported no location"));
            }
            let mut checks = Vec::new();
            for l in locs {
                let t = &l.thresholds;
                for (var, n, (tm, tx)) in [
                    ("pressure", &l.pressure, t.pressure),
                    ("flow", &l.flow, t.flow),
                    ("radius change", &l.radius, t.radius),
                ] {
                    let at = format!("{} vs {}", l.location, l.source);
                    checks.push(le(format!("mean {var} error, {at}"), n.mean_rel, tm));
                    checks.push(le(format!("max {var} error, {at}"), n.max_rel, tx));
                }
            }
            Ok(checks)
        },
    )]
}

/// F3: the stent benchmark, scored on the pressure build-up (b).
pub fn f3(s: &Scope) -> Vec<SubPoint> {
    vec![
        never(
            "a",
            "curves reproduced",
            "the Formaggia et al. data are not available; the `stent` preset is a stand-in",
        ),
        sub(
            "b",
            "peak pressure at P with the stent ≥ 1.10 × without (uniform beta0)",
            || {
                let p = s
                    .studies
                    .stent
                    .as_ref()
                    .ok_or_else(|| Unscorable::new("no stent probe result given"))?;
                let (with, without) = match (p.stent.first(), p.plain.first()) {
                    (Some(a), Some(b)) => (a.0, b.0),
                    _ => return Err(Unscorable::new("the stent preset has no probe P")),
                };
                Ok(vec![ge(
                    "peak p at P, stent / uniform beta0",
                    with / without,
                    1.10,
                )])
            },
        ),
        never("c", "discontinuities in the slope", "qualitative"),
    ]
}

/// The level `want` of study `t` with its change from level `want - 1`.
fn level_pair<'a>(s: &'a Scope, t: Tag, want: usize) -> Scored<&'a Level> {
    let st = s
        .studies
        .get(t)
        .ok_or_else(|| Unscorable::new(format!("no {} study given", t.name())))?;
    let l = st.at(want).ok_or_else(|| {
        Unscorable::new(format!(
            "the {} study is read at level {} (highest {}): the criterion compares level {want} with level {}",
            t.name(),
            st.scoring().level,
            st.highest().level,
            want - 1
        ))
    })?;
    match l.previous {
        Some((p, _)) if p == want - 1 => Ok(l),
        other => Err(Unscorable::new(format!(
            "the {} study's level {want} is compared with {}, not level {}",
            t.name(),
            other.map_or("nothing".into(), |p| format!("level {}", p.0)),
            want - 1
        ))),
    }
}

fn converged(s: &Scope, t: Tag, criterion: &'static str) -> Vec<SubPoint> {
    vec![sub("", criterion, || {
        let l = level_pair(s, t, 5)?;
        whole_level(t, l)
    })]
}

/// F4: the inflow study is converged at level 5, order 3.
pub fn f4(s: &Scope) -> Vec<SubPoint> {
    converged(
        s,
        Tag::Ref,
        "ref, level 5 vs 4: converged at all 55 arteries for PP, AD, RM",
    )
}

/// F5: Case 1 is converged at level 5.
pub fn f5(s: &Scope) -> Vec<SubPoint> {
    converged(
        s,
        Tag::C1,
        "C1, level 5 vs 4: converged at all 55 arteries for PP, AD, RM",
    )
}

/// F6: Case 2's level 5 does not change its level-4 results.
pub fn f6(s: &Scope) -> Vec<SubPoint> {
    converged(
        s,
        Tag::C2,
        "C2, level 5 (2561 runs) vs 4: not modified significantly at all 55 arteries for PP, AD, RM",
    )
}
