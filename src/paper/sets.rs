//! The artery sets of PAPER_FINDINGS.md ("Artery sets"), by the user ids of the 55-artery
//! network, and the paper's seven groups (its Fig. 1), which are the network preset's groups.
//!
//! Group members are read from the study (each artery row names its group), so the groups are
//! the preset's; a test checks them against the ids listed in PAPER_FINDINGS.md.

/// The seven groups of Brault et al. (2017), Fig. 1, by the preset's group names.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Group {
    Aorta,
    HeadShoulders,
    RightUpperLimb,
    LeftUpperLimb,
    Organs,
    LeftLowerLimb,
    RightLowerLimb,
}

impl Group {
    pub const ALL: [Group; 7] = [
        Group::Aorta,
        Group::HeadShoulders,
        Group::RightUpperLimb,
        Group::LeftUpperLimb,
        Group::Organs,
        Group::LeftLowerLimb,
        Group::RightLowerLimb,
    ];
    /// The four limb groups.
    pub const LIMBS: [Group; 4] = [
        Group::RightUpperLimb,
        Group::LeftUpperLimb,
        Group::LeftLowerLimb,
        Group::RightLowerLimb,
    ];
    pub const UPPER_LIMBS: [Group; 2] = [Group::RightUpperLimb, Group::LeftUpperLimb];
    pub const LOWER_LIMBS: [Group; 2] = [Group::LeftLowerLimb, Group::RightLowerLimb];

    /// The group's name in the network presets (`network55`, `network55-paper-beta`).
    pub fn name(self) -> &'static str {
        match self {
            Group::Aorta => "aorta",
            Group::HeadShoulders => "head & shoulders",
            Group::RightUpperLimb => "right upper limb",
            Group::LeftUpperLimb => "left upper limb",
            Group::Organs => "organs",
            Group::LeftLowerLimb => "left lower limb",
            Group::RightLowerLimb => "right lower limb",
        }
    }
}

/// UA, the upper aorta (upstream of the first organ branch); also "proximal aorta / region".
pub const UA: &[u32] = &[1, 2, 14, 18];
/// LA, the lower aorta (below the celiac and superior mesenteric branches); "distal aorta".
pub const LA: &[u32] = &[35, 37, 39, 41];
/// The root region: midpoints within 0.06 m of the root.
pub const ROOT: &[u32] = &[1, 2, 3];
/// The brachial segments (Sherwin's "Subclavian II").
pub const BRACHIAL: &[u32] = &[7, 21];
/// Both upper limbs.
pub const UPPER_LIMBS: &[u32] = &[7, 8, 9, 10, 11, 21, 22, 23, 24, 25];
/// The forearms.
pub const FOREARMS: &[u32] = &[8, 9, 10, 11, 22, 23, 24, 25];
/// Both lower limbs.
pub const LOWER_LIMBS: &[u32] = &[42, 43, 44, 45, 46, 47, 48, 49, 50, 51, 52, 53, 54, 55];
/// Common, internal and external carotids (F46 (c)).
pub const CAROTIDS: &[u32] = &[5, 12, 13, 15, 16, 17];
/// Common carotids.
pub const COMMON_CAROTIDS: &[u32] = &[5, 15];
/// Internal and external carotids (F31).
pub const INTERNAL_EXTERNAL_CAROTIDS: &[u32] = &[12, 13, 16, 17];
/// Brachiocephalic, subclavian I and vertebral arteries named in L482.
pub const L482: &[u32] = &[3, 4, 6, 19, 20];
/// The right shoulder ("right upper limb and shoulder", L503).
pub const RIGHT_SHOULDER: &[u32] = &[3, 4];
/// Forearm terminals.
pub const FOREARM_TERMINALS: &[u32] = &[8, 10, 11, 22, 24, 25];
/// Tibials.
pub const TIBIALS: &[u32] = &[48, 49, 54, 55];
/// Limb extremities: forearm terminals and tibials.
pub const LIMB_EXTREMITIES: &[u32] = &[8, 10, 11, 22, 24, 25, 48, 49, 54, 55];
/// Body extremities: the limb extremities and the terminal arteries of the head.
pub const BODY_EXTREMITIES: &[u32] =
    &[8, 10, 11, 22, 24, 25, 48, 49, 54, 55, 6, 12, 13, 16, 17, 20];

/// Ids of `all` not in `some` (in the order of `all`).
pub fn except(all: &[u32], some: &[u32]) -> Vec<u32> {
    all.iter().copied().filter(|a| !some.contains(a)).collect()
}

/// `a` followed by the ids of `b` not in `a`.
pub fn union(a: &[u32], b: &[u32]) -> Vec<u32> {
    let mut v = a.to_vec();
    v.extend(b.iter().filter(|x| !a.contains(x)));
    v
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::preset;

    /// The groups of both shipped networks are those PAPER_FINDINGS.md lists ("Artery sets",
    /// the paper's Fig. 1), and the ids of the named sets exist and are distinct.
    #[test]
    fn shipped_networks_have_the_papers_groups() {
        let listed: [(Group, Vec<u32>); 7] = [
            (Group::Aorta, vec![1, 2, 14, 18, 27, 28, 35, 37, 39, 41]),
            (
                Group::HeadShoulders,
                vec![3, 4, 5, 6, 12, 13, 15, 16, 17, 19, 20],
            ),
            (Group::RightUpperLimb, (7..=11).collect()),
            (Group::LeftUpperLimb, (21..=25).collect()),
            (Group::Organs, vec![26, 29, 30, 31, 32, 33, 34, 36, 38, 40]),
            (Group::LeftLowerLimb, vec![42, 44, 45, 46, 47, 48, 49]),
            (Group::RightLowerLimb, vec![43, 50, 51, 52, 53, 54, 55]),
        ];
        for name in ["network55", "network55-paper-beta"] {
            let sc = preset::load_builtin(name).expect("preset");
            let net = &sc.network;
            for (g, ids) in &listed {
                let mut found: Vec<u32> = (0..net.vessels.len())
                    .filter(|&i| net.group_name(i) == g.name())
                    .map(|i| net.vessels[i].id)
                    .collect();
                found.sort_unstable();
                let mut want = ids.clone();
                want.sort_unstable();
                assert_eq!(found, want, "{name}: group {}", g.name());
            }
        }
        for set in [
            UA,
            LA,
            ROOT,
            UPPER_LIMBS,
            LOWER_LIMBS,
            BODY_EXTREMITIES,
            L482,
        ] {
            let mut s = set.to_vec();
            s.sort_unstable();
            s.dedup();
            assert_eq!(s.len(), set.len());
            assert!(s.iter().all(|&i| (1..=55).contains(&i)));
        }
    }
}
