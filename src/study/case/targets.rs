//! The target of a setting input (`artery`, `group` or `all`), resolved on the case's network
//! and checked: every artery or group named exists, an outlet setting names terminals whose
//! outlet model has the quantity, a network setting names no target.

use super::raw::RawInput;
use super::setting::{group_names, terminal_ids, OutletFactor, Scope, Setting, Target};
use super::{Res, V};
use crate::inflow::Inflow;
use crate::network::{End, Network};
use crate::preset::Scenario;

/// The key a scope is written with.
pub(super) fn target_key(s: &Scope) -> &'static str {
    match s {
        Scope::Artery(_) => "artery",
        Scope::Group(_) => "group",
        Scope::All => "all",
    }
}

/// Exactly one of `artery`, `group`, `all = true`.
fn scope(v: &V<'_>, i: usize, r: &RawInput, what: &str) -> Res<Scope> {
    let at = |f: &str| format!("input[{i}].{f}");
    match (r.artery, &r.group, r.all) {
        (Some(id), None, None) => Ok(Scope::Artery(id)),
        (None, Some(g), None) => Ok(Scope::Group(g.clone())),
        (None, None, Some(true)) => Ok(Scope::All),
        (None, None, Some(false)) => Err(v.invalid(
            &at("all"),
            "false",
            format!("all = true, or artery = ID or group = \"NAME\" instead ({what})"),
        )),
        (None, None, None) => Err(v.missing(
            &at("artery"),
            &format!("one of artery = ID, group = \"NAME\" or all = true ({what})"),
        )),
        _ => Err(v.invalid(
            &at("artery"),
            "more than one of artery, group, all",
            format!("exactly one of artery = ID, group = \"NAME\" or all = true ({what})"),
        )),
    }
}

/// The vessels of a scope.
fn members(v: &V<'_>, i: usize, s: &Scope, net: &Network) -> Res<Vec<usize>> {
    let at = |f: &str| format!("input[{i}].{f}");
    match s {
        Scope::Artery(id) => net.index_of(*id).map(|k| vec![k]).ok_or_else(|| {
            v.invalid(
                &at("artery"),
                id.to_string(),
                format!("an artery id of network `{}`", net.name),
            )
        }),
        Scope::Group(g) => net.group_vessels(g).ok_or_else(|| {
            v.invalid(
                &at("group"),
                format!("\"{g}\""),
                format!("a group of network `{}`: {}", net.name, group_names(net)),
            )
        }),
        Scope::All => Ok((0..net.vessels.len()).collect()),
    }
}

/// The arteries a vessel factor scales.
pub(super) fn vessels(v: &V<'_>, i: usize, r: &RawInput, net: &Network) -> Res<Target> {
    let scope = scope(v, i, r, "the arteries it scales")?;
    let members = members(v, i, &scope, net)?;
    Ok(Target { scope, members })
}

/// The outlets an outlet factor scales (indices into [`Network::outlets`]); every one must
/// have the quantity (no R1 on a pure resistance, nothing on a reflection outlet).
pub(super) fn outlets(
    v: &V<'_>,
    i: usize,
    r: &RawInput,
    factor: OutletFactor,
    net: &Network,
) -> Res<Target> {
    let at = |f: &str| format!("input[{i}].{f}");
    let scope = scope(v, i, r, "the terminal arteries whose outlets it scales")?;
    let vessels = members(v, i, &scope, net)?;
    let outlets: Vec<usize> = vessels
        .iter()
        .filter_map(|&k| match net.vessels[k].end {
            End::Outlet(o) => Some(o),
            End::Junction(_) => None,
        })
        .collect();
    if outlets.is_empty() {
        return Err(v.invalid(
            &at(target_key(&scope)),
            scope.written(),
            format!(
                "terminal arteries (with an outlet) of network `{}`: {}",
                net.name,
                terminal_ids(net)
            ),
        ));
    }
    for &o in &outlets {
        let (vessel, outlet) = &net.outlets[o];
        if let Some(why) = factor.refuses(outlet) {
            return Err(v.invalid(
                &at(target_key(&scope)),
                scope.written(),
                format!(
                    "outlets that have the quantity {} scales: artery {}'s has not ({why})",
                    factor.name(),
                    net.vessels[*vessel].id
                ),
            ));
        }
    }
    Ok(Target {
        scope,
        members: outlets,
    })
}

/// A network setting takes no target, and needs what it sets to exist.
pub(super) fn none(v: &V<'_>, i: usize, r: &RawInput, setting: &Setting, sc: &Scenario) -> Res<()> {
    let at = |f: &str| format!("input[{i}].{f}");
    let given = [
        ("artery", r.artery.map(|a| a.to_string())),
        ("group", r.group.as_ref().map(|g| format!("\"{g}\""))),
        ("all", r.all.map(|a| a.to_string())),
    ];
    if let Some((k, Some(val))) = given.iter().find(|(_, x)| x.is_some()) {
        return Err(v.invalid(
            &at(k),
            val.clone(),
            format!("no target: {} applies to the whole network", setting.name()),
        ));
    }
    let net = &sc.network;
    let missing = match setting {
        Setting::PeripheralCompliance => (net.peripheral_compliance() <= 0.0)
            .then_some("a network whose outlets have compliance (sum C > 0)"),
        Setting::VenousPressure => net
            .outlets
            .iter()
            .all(|(_, o)| o.venous_pressure().is_none())
            .then_some("a network with an outlet that drains to a venous pressure"),
        Setting::InflowShift => match sc.inflow {
            Inflow::Table(_) | Inflow::Fourier(_) => None,
            Inflow::Stevens(_) => Some(
                "a network preset whose inflow is a table or a Fourier series (the Stevens \
                 inflow has no free phase)",
            ),
        },
        Setting::Vessel { .. }
        | Setting::Outlet { .. }
        | Setting::BloodViscosity
        | Setting::BloodDensity
        | Setting::InflowScale => None,
    };
    match missing {
        Some(allowed) => {
            Err(v.invalid(&at("parameter"), format!("\"{}\"", setting.name()), allowed))
        }
        None => Ok(()),
    }
}
