//! The workbench's keys: one table ([`BINDINGS`]) that the key handler reads
//! ([`action`]) and the help is written from ([`help`]), with the case keys and the quantity
//! keys generated from the case list and from [`quantity_key`], so the help cannot drift from
//! what the keys do.
//!
//! Everything else about a quantity (its label, unit, precision) is [`Qoi`]'s own.

use super::data::Qoi;
use crossterm::event::KeyCode;

/// What a key does.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Action {
    Quit,
    Help,
    NextCase,
    PrevCase,
    /// Show case `i` (0-based).
    Case(usize),
    Quantity(Qoi),
    Pause,
    Detach,
    ScanMode,
    /// Leave scan mode (Esc; nothing in study mode).
    LeaveScan,
    Move(Move),
    Fold(Fold),
    View(ViewKey),
    Scan(ScanKey),
}

/// The tree's cursor keys.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Move {
    Down,
    Up,
    PageDown,
    PageUp,
    Home,
    End,
}

/// Folding the group under the cursor.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fold {
    Toggle,
    Close,
    Open,
}

/// The views' keys ([`super::views::Views::act`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ViewKey {
    /// `v`: waveforms / path view.
    Path,
    /// `n`: tree / network map.
    Network,
    /// `c`: the network's colour statistic.
    Colour,
}

/// Scan mode's keys ([`super::scan_mode::ScanState::act`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ScanKey {
    PrevParam,
    NextParam,
    NudgeUp,
    NudgeDown,
    /// Stiffness of the aorta / of the selected artery.
    Target,
    /// Back to the nominal parameters.
    Reset,
}

/// Where a binding applies.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scope {
    Any,
    /// Study mode only (scan mode gives these keys to its parameters).
    Study,
    /// Scan mode only (its help line is indented under `s`).
    Scan,
}

/// One line of the help: how it names its keys, what they do, and the keys themselves.
#[derive(Clone, Copy, Debug)]
pub struct Binding {
    pub label: &'static str,
    pub what: &'static str,
    pub scope: Scope,
    pub keys: &'static [(KeyCode, Action)],
}

const fn b(
    label: &'static str,
    what: &'static str,
    scope: Scope,
    keys: &'static [(KeyCode, Action)],
) -> Binding {
    Binding {
        label,
        what,
        scope,
        keys,
    }
}

use KeyCode::Char as C;

/// The bindings before the quantity line of the help (after the generated case line).
pub const MOVE: &[Binding] = &[
    b(
        "↑↓ j k",
        "move in the artery tree (PgUp PgDn Home End)",
        Scope::Any,
        &[
            (KeyCode::Down, Action::Move(Move::Down)),
            (C('j'), Action::Move(Move::Down)),
            (KeyCode::Up, Action::Move(Move::Up)),
            (C('k'), Action::Move(Move::Up)),
            (KeyCode::PageDown, Action::Move(Move::PageDown)),
            (KeyCode::PageUp, Action::Move(Move::PageUp)),
            (KeyCode::Home, Action::Move(Move::Home)),
            (KeyCode::End, Action::Move(Move::End)),
            (C('G'), Action::Move(Move::End)),
        ],
    ),
    b(
        "⏎ h l ←→",
        "fold / unfold the group",
        Scope::Study,
        &[
            (KeyCode::Enter, Action::Fold(Fold::Toggle)),
            (KeyCode::Left, Action::Fold(Fold::Close)),
            (C('h'), Action::Fold(Fold::Close)),
            (KeyCode::Right, Action::Fold(Fold::Open)),
            (C('l'), Action::Fold(Fold::Open)),
        ],
    ),
];

/// The bindings after the quantity line, in the help's order.
pub const BINDINGS: &[Binding] = &[
    b(
        "space",
        "pause or resume the visible study",
        Scope::Any,
        &[(C(' '), Action::Pause)],
    ),
    b(
        "D",
        "detach: run on in the background and follow it",
        Scope::Any,
        &[(C('D'), Action::Detach)],
    ),
    b(
        "v",
        "waveforms / the quantity along the path from the root",
        Scope::Any,
        &[(C('v'), Action::View(ViewKey::Path))],
    ),
    b(
        "n",
        "artery tree / network map (click an artery to select it)",
        Scope::Any,
        &[(C('n'), Action::View(ViewKey::Network))],
    ),
    b(
        "c",
        "network colour: mean, std, S1 of each input",
        Scope::Any,
        &[(C('c'), Action::View(ViewKey::Colour))],
    ),
    b(
        "s",
        "scan mode: re-run the model with nudged parameters",
        Scope::Any,
        &[
            (C('s'), Action::ScanMode),
            (KeyCode::Esc, Action::LeaveScan),
        ],
    ),
    b(
        "←→ h l",
        "pick T, Qmean, Qmax, the stiffness or an input of the case",
        Scope::Scan,
        &[
            (KeyCode::Left, Action::Scan(ScanKey::PrevParam)),
            (C('h'), Action::Scan(ScanKey::PrevParam)),
            (KeyCode::Right, Action::Scan(ScanKey::NextParam)),
            (C('l'), Action::Scan(ScanKey::NextParam)),
        ],
    ),
    b(
        "+ -",
        "nudge it: the surrogate answers at once, then the run",
        Scope::Scan,
        &[
            (C('+'), Action::Scan(ScanKey::NudgeUp)),
            (C('='), Action::Scan(ScanKey::NudgeUp)),
            (C(']'), Action::Scan(ScanKey::NudgeUp)),
            (C('-'), Action::Scan(ScanKey::NudgeDown)),
            (C('_'), Action::Scan(ScanKey::NudgeDown)),
            (C('['), Action::Scan(ScanKey::NudgeDown)),
        ],
    ),
    b(
        "g",
        "stiffness of the aorta / of the selected artery",
        Scope::Scan,
        &[(C('g'), Action::Scan(ScanKey::Target))],
    ),
    b(
        "0",
        "back to the nominal parameters",
        Scope::Scan,
        &[(C('0'), Action::Scan(ScanKey::Reset))],
    ),
    b(
        "?",
        "this help (↑↓ scroll it, any other key closes it)",
        Scope::Any,
        &[(C('?'), Action::Help)],
    ),
    b(
        "q Ctrl-C",
        "quit (studies keep what they have)",
        Scope::Any,
        &[(C('q'), Action::Quit)],
    ),
];

/// The key that selects `q` in the workbench, `None` for a quantity it does not show
/// (a display choice per quantity; the match is exhaustive, so a new quantity must decide).
pub const fn quantity_key(q: Qoi) -> Option<char> {
    match q {
        Qoi::Pp => Some('p'),
        Qoi::Ad => Some('a'),
        Qoi::Rm => Some('r'),
        Qoi::PSys => Some('y'),
        Qoi::PDia => Some('d'),
        // Not shown: the mean pressure varies little along the tree, and AF is PP relative
        // to one artery (PP itself is shown).
        Qoi::PMean | Qoi::Af => None,
        Qoi::RmRms => None,
    }
}

/// The quantities the workbench shows, in [`Qoi::ALL`]'s order.
pub fn shown() -> impl Iterator<Item = Qoi> + Clone {
    Qoi::ALL.into_iter().filter(|q| quantity_key(*q).is_some())
}

/// The quantity selected by key `c`, if any.
pub fn quantity_for_key(c: char) -> Option<Qoi> {
    shown().find(|q| quantity_key(*q) == Some(c))
}

/// The action of key `code` in scan mode (`scan`) or study mode, with `cases` cases (the
/// digits 1..=9 pick one of them).
pub fn action(code: KeyCode, scan: bool, cases: usize) -> Option<Action> {
    match code {
        KeyCode::Tab => return Some(Action::NextCase),
        KeyCode::BackTab => return Some(Action::PrevCase),
        KeyCode::Char(c @ '1'..='9') => {
            let i = c as usize - '1' as usize;
            return (i < cases).then_some(Action::Case(i));
        }
        KeyCode::Char(c) => {
            if let Some(q) = quantity_for_key(c) {
                return Some(Action::Quantity(q));
            }
        }
        _ => {}
    }
    MOVE.iter()
        .chain(BINDINGS)
        .filter(|b| match b.scope {
            Scope::Any => true,
            Scope::Study => !scan,
            Scope::Scan => scan,
        })
        .flat_map(|b| b.keys.iter())
        .find(|(k, _)| *k == code)
        .map(|&(_, a)| a)
}

/// The help line of the quantity keys: the keys (`p a r y d`) and the quantities they select
/// by label (`quantity: PP, AD, RM, Psys, Pdia`; short, so the line fits the help box).
pub fn quantity_help() -> (String, String) {
    let keys: Vec<String> = shown()
        .filter_map(quantity_key)
        .map(|c| c.to_string())
        .collect();
    let labels: Vec<&str> = shown().map(Qoi::label).collect();
    (keys.join(" "), format!("quantity: {}", labels.join(", ")))
}

/// The help line of the case keys for these case names: `Tab 1 2 3`, `inflow / proximal /
/// proximal-distal case`.
pub fn case_help(names: &[&str]) -> (String, String) {
    let digits: Vec<String> = (1..=names.len().min(9)).map(|i| i.to_string()).collect();
    (
        format!("Tab {}", digits.join(" ")),
        format!("{} case", names.join(" / ")),
    )
}

/// The help: key, what it does, one line per binding, from the case list, [`MOVE`], the
/// quantity keys and [`BINDINGS`] (scan-mode lines indented by two spaces).
pub fn help(cases: &[&str]) -> Vec<(String, String)> {
    let line = |b: &Binding| match b.scope {
        Scope::Scan => (format!("  {}", b.label), format!("  {}", b.what)),
        Scope::Any | Scope::Study => (b.label.to_string(), b.what.to_string()),
    };
    let mut lines = vec![case_help(cases)];
    lines.extend(MOVE.iter().map(line));
    lines.push(quantity_help());
    lines.extend(BINDINGS.iter().map(line));
    lines
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every shown quantity has its own key, and the key selects it.
    #[test]
    fn keys_are_distinct_and_select_their_quantity() {
        let keys: Vec<char> = shown().filter_map(quantity_key).collect();
        let mut unique = keys.clone();
        unique.sort_unstable();
        unique.dedup();
        assert_eq!(unique.len(), keys.len(), "{keys:?}");
        for q in shown() {
            let k = quantity_key(q).expect("a shown quantity has a key");
            assert_eq!(quantity_for_key(k), Some(q));
        }
    }

    /// No key means two things in one mode, and no binding's key is shadowed by a case or a
    /// quantity key (it would be listed in the help but never act).
    #[test]
    fn every_bound_key_acts_as_its_help_line_says() {
        for scan in [false, true] {
            let mut seen = Vec::new();
            for b in MOVE.iter().chain(BINDINGS) {
                let active = match b.scope {
                    Scope::Any => true,
                    Scope::Study => !scan,
                    Scope::Scan => scan,
                };
                if !active {
                    continue;
                }
                for &(k, a) in b.keys {
                    assert!(!seen.contains(&k), "{k:?} bound twice (scan {scan})");
                    seen.push(k);
                    assert_eq!(action(k, scan, 3), Some(a), "{k:?} (scan {scan})");
                }
            }
        }
    }

    #[test]
    fn the_case_line_follows_the_case_list() {
        let h = help(&["inflow", "proximal"]);
        assert_eq!(h[0], ("Tab 1 2".into(), "inflow / proximal case".into()));
        assert_eq!(action(KeyCode::Char('3'), false, 2), None);
        assert_eq!(action(KeyCode::Char('2'), false, 2), Some(Action::Case(1)));
    }
}
