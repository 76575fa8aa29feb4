//! The pre-registered findings of Brault, Dumas & Lucor (2017), scored on the project's
//! studies by the criteria fixed in `PAPER_FINDINGS.md` (55 findings; F14 and F3 (a), (c) not
//! scorable by the specification, so 54 are scored).
//!
//! ```text
//! load::studies(ref, C1, C2 [, C2 level 5])  ->  data::Studies   (report rows R, surrogate P,
//!                                                                  stored cycles, X runs)
//! score(&Studies)                            ->  Scorecard       (per finding, per sub-point:
//!                                                                  checks value / threshold /
//!                                                                  margin / pass; convergence)
//! markdown::document(...)                    ->  docs/paper_comparison.md
//! notes::check(notes, verdicts)              ->  the hand-written notes' citations, resolved
//! ```
//!
//! The scorer reads the library's statistics directly (the numbers `pulsescope report --format
//! json` and `pulsescope predict --format json` print, before their unit conversion): PP and
//! p_mean in mmHg, AD a fraction, S the first-order index (`first`). A finding is reproduced
//! when every scorable sub-point holds; a sub-point is not scorable when the studies given do
//! not keep what it needs (it then says what is missing).
//!
//! Each finding records the (study, quantity, artery) triples it reads; its convergence column
//! ([`convergence`]) applies the convergence criteria to exactly those rows, at the scoring
//! levels (the paper's: ref and C1 at 5, C2 at 4) and at the highest level each store holds.

pub mod cases;
pub mod check;
pub mod convergence;
pub mod criteria;
pub mod data;
pub mod discussion;
pub mod groups;
pub mod load;
pub mod markdown;
pub mod notes;
pub mod numerics;
pub mod pressure;
pub mod reflection;
pub mod scope;
pub mod sets;
#[cfg(test)]
mod tests;

use check::{Status, SubPoint, Verdict};
use convergence::Convergence;
use data::{Studies, Tag};
use scope::Scope;
use serde::{Serialize, Serializer};

/// One finding of PAPER_FINDINGS.md and how it is scored.
pub struct Definition {
    pub number: u8,
    pub title: &'static str,
    /// The studies it reads (`ref`, `C1, C2 vs ref`, ...), as the specification writes them.
    pub cases: &'static str,
    pub score: fn(&Scope) -> Vec<SubPoint>,
}

macro_rules! findings {
    ($($n:literal $f:path, $cases:literal, $title:literal;)*) => {
        /// Every finding, in the specification's order.
        pub const FINDINGS: &[Definition] = &[
            $(Definition { number: $n, title: $title, cases: $cases, score: $f },)*
        ];
    };
}

findings! {
    1 numerics::f1, "all", "The Windkessel initialisation gives a periodic state in about 3 cycles";
    2 numerics::f2, "benchmark", "Aortic-bifurcation benchmark reproduced";
    3 numerics::f3, "benchmark", "Stent (prosthesis) benchmark";
    4 numerics::f4, "ref", "Inflow study converged at level 5, order 3";
    5 numerics::f5, "C1", "Case 1 converged at level 5, order 3";
    6 numerics::f6, "C2", "Case 2: level 5 does not change the level-4 results";
    7 groups::f7, "ref", "The nominal run departs from the mean";
    8 groups::f8, "ref", "PP is higher in the periphery than centrally, and large at the limb extremities";
    9 groups::f9, "ref", "PP spread is larger distally, low along the aorta and organs";
    10 groups::f10, "ref", "PP statistics are similar in the aorta and head & shoulders";
    11 groups::f11, "ref", "The aorta is the most compliant group, with the largest AD variability";
    12 groups::f12, "ref", "The other groups are less and less compliant toward the periphery";
    13 groups::f13, "ref", "AD varies slightly less in the organs";
    14 groups::f14, "ref", "RM near the heart matches Baksi et al.'s invasive measurements";
    15 groups::f15, "ref", "RM is lower in the lower limbs than in the aorta";
    16 pressure::f16, "ref", "There is a potent PP gradient along the aorta";
    17 pressure::f17, "ref", "Heart rate drives PP in the upper limbs and part of head & shoulders";
    18 pressure::f18, "ref", "Qmax drives PP in the organs and the lower limbs";
    19 pressure::f19, "ref", "Qmean has a small effect on PP and a moderate one on RM";
    20 pressure::f20, "ref", "Upper-aortic PP: ~70 % T, < 25 % Qmax, Qmean negligible";
    21 pressure::f21, "ref", "Lower-aortic PP: ~60 % Qmax, ~25 % T, Qmean moderate ~15 %";
    22 pressure::f22, "ref", "Aortic PP effects are mainly additive";
    23 pressure::f23, "ref", "The PP spread is very stable along the aorta";
    24 pressure::f24, "ref", "Nominal AF over-predicts the upper limbs and under-predicts the aorta and lower limbs";
    25 pressure::f25, "ref", "Brachial PP amplification is about +35 %";
    26 pressure::f26, "ref", "Amplification grows toward the periphery and is larger at the limb extremities";
    27 pressure::f27, "ref", "The AF spread is large along the limbs and grows away from the root";
    28 pressure::f28, "ref", "Upper-aortic PP decreases nonlinearly with heart rate";
    29 pressure::f29, "ref", "Lower-aortic PP has a minimum at about 65-70 bpm";
    30 pressure::f30, "ref", "The PP-T correlation is good in the upper aorta and drops further down; Qmax goes the other way";
    31 pressure::f31, "ref", "Internal and external carotid PP is anticorrelated with T";
    32 reflection::f32, "ref", "The RM spread is largest at the root and decreases toward the periphery and along the aorta";
    33 reflection::f33, "ref", "RM sensitivity pattern: T where the spread is large, Qmean and Qmax elsewhere, T to Qmax along the aorta";
    34 reflection::f34, "ref", "RM rises with Qmax and falls with Qmean (merged: one disagreement)";
    35 reflection::f35, "ref", "Qmax has no more than a mild effect on RM distally and in the lower aorta";
    36 reflection::f36, "ref", "The mean RM has a marked gradient along the aorta";
    37 reflection::f37, "ref", "RM is strongly correlated with T in the proximal aorta, dropping mildly along it";
    38 reflection::f38, "ref", "RM correlation levels are the same in the legs as in the distal aorta";
    39 reflection::f39, "ref", "RM is less sensitive to heart rate in the deeper generations";
    40 cases::f40, "C1, C2 vs ref", "The main trends are conserved, yet both cases depart from the reference in every group";
    41 cases::f41, "C2 vs ref", "Case 2 widens the spread: PP and AD noticeably, RM too";
    42 cases::f42, "C2 vs ref", "The wider spread is most marked in the periphery";
    43 cases::f43, "C2 vs ref", "Case 2 raises the mean PP and AD";
    44 cases::f44, "C2 vs ref", "Case 2 lowers the mean RM";
    45 cases::f45, "C2 vs ref", "Qmean and Qmax sensitivity is flushed out to the KL modes, and the cardiac influence decreases";
    46 cases::f46, "C2", "KL mode 1 (the longest wavelength) acts on the periphery, not on the aorta";
    47 cases::f47, "C2", "KL mode 2 is predominant and local in the lower aorta";
    48 cases::f48, "C2", "RM is insensitive to KL mode 3";
    49 cases::f49, "C2 (vs ref for (d))", "Only heart rate stays dominant, in the proximal aorta, the right upper limb and the right shoulder";
    50 cases::f50, "C2 vs ref", "Case 2 keeps the pattern of the RM correlations but strongly attenuates them";
    51 discussion::f51, "ref, C1, C2", "The mean values are physiological";
    52 discussion::f52, "ref, C1, C2", "The output spreads are of the same order as the input spreads";
    53 discussion::f53, "ref, C1, C2", "The effects are mainly additive for every observable";
    54 discussion::f54, "ref", "The left and right arms differ (4 against 3 bifurcations)";
    55 discussion::f55, "ref", "The two lower limbs have very similar statistics";
}

/// One finding scored.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FindingResult {
    pub number: u8,
    pub title: &'static str,
    pub cases: &'static str,
    pub verdict: Verdict,
    pub subpoints: Vec<SubPoint>,
    pub convergence: Convergence,
}

/// What a study was read at.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StudySummary {
    pub tag: Tag,
    pub case: String,
    pub network: String,
    /// `(level, points, order, previous level)` of every level read; the scoring one first.
    pub levels: Vec<(usize, usize, usize, Option<usize>)>,
}

/// The counts of a scorecard.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Counts {
    pub findings: usize,
    pub scorable: usize,
    pub reproduced: usize,
    pub not_reproduced: Vec<u8>,
    pub not_scorable: Vec<u8>,
}

/// Every finding scored on one set of studies.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Scorecard {
    pub studies: Vec<StudySummary>,
    pub counts: Counts,
    pub findings: Vec<FindingResult>,
}

/// Scores every finding of [`FINDINGS`] on `studies`.
pub fn score(studies: &Studies) -> Scorecard {
    let scope = Scope::new(studies);
    let findings: Vec<FindingResult> = FINDINGS
        .iter()
        .map(|d| {
            scope.take_used();
            let subpoints = (d.score)(&scope);
            let used = scope.take_used();
            FindingResult {
                number: d.number,
                title: d.title,
                cases: d.cases,
                verdict: Verdict::of(&subpoints),
                subpoints,
                convergence: convergence::of_finding(studies, &used),
            }
        })
        .collect();
    let with = |v: Verdict| -> Vec<u8> {
        findings
            .iter()
            .filter(|f| f.verdict == v)
            .map(|f| f.number)
            .collect()
    };
    let counts = Counts {
        findings: findings.len(),
        scorable: findings.len() - with(Verdict::NotScorable).len(),
        reproduced: with(Verdict::Reproduced).len(),
        not_reproduced: with(Verdict::NotReproduced),
        not_scorable: with(Verdict::NotScorable),
    };
    let studies = Tag::ALL
        .iter()
        .filter_map(|&t| studies.get(t))
        .map(|s| StudySummary {
            tag: s.tag,
            case: s.case_name.clone(),
            network: s.network.clone(),
            levels: s
                .levels
                .iter()
                .map(|l| (l.level, l.points, l.order, l.previous.map(|p| p.0)))
                .collect(),
        })
        .collect();
    Scorecard {
        studies,
        counts,
        findings,
    }
}

impl Serialize for SubPoint {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let mut st = s.serialize_struct("SubPoint", 6)?;
        st.serialize_field("id", self.id)?;
        st.serialize_field("criterion", self.criterion)?;
        st.serialize_field("status", &self.status())?;
        match &self.outcome {
            Ok(checks) => {
                let d = self.deciding();
                st.serialize_field("margin", &d.map(|c| c.margin).filter(|m| m.is_finite()))?;
                st.serialize_field("deciding", &d.map(|c| c.what.as_str()))?;
                st.serialize_field("checks", checks)?;
            }
            Err(why) => {
                st.serialize_field("reason", &why.0)?;
                st.serialize_field("checks", &Vec::<check::Check>::new())?;
            }
        }
        st.end()
    }
}

impl FindingResult {
    /// The sub-point `id` (`""` for a finding with one criterion).
    pub fn subpoint(&self, id: &str) -> Option<&SubPoint> {
        self.subpoints.iter().find(|s| s.id == id)
    }

    /// `Status` of every sub-point, in order.
    pub fn statuses(&self) -> Vec<Status> {
        self.subpoints.iter().map(SubPoint::status).collect()
    }
}
