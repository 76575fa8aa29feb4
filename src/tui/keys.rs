//! The workbench's quantity keys: which quantities it shows and the key that selects each,
//! one table that the key handler ([`quantity_for_key`]), the scan pane ([`shown`]) and the
//! help text ([`quantity_help`]) all read, so they cannot drift apart.
//!
//! Everything else about a quantity (its label, unit, precision) is [`Qoi`]'s own.

use super::data::Qoi;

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
}
