//! A scan's case inputs ([`CaseKnobs`]): at the network's own values they change nothing;
//! away from them they are written as the case file defines them; the shipped cases' inputs
//! start inside their studies' ranges, so the surrogate answers at the nominal point.

use pulsescope::study::case;
use pulsescope::study::scan::{CaseKnobs, ScanParams, ScanPoint};
use std::sync::Arc;

const LIMBS10: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/presets/cases/limbs10.toml");

fn limbs10() -> CaseKnobs {
    CaseKnobs::of_case(Arc::new(case::resolve(LIMBS10).expect("limbs10 loads")))
}

#[test]
fn at_nominal_nothing_changes_and_a_factor_scales_its_outlets() {
    let k = limbs10();
    let base = k.case.scenario.clone();
    let params = ScanParams::nominal(&base);
    let nominal = ScanPoint {
        params,
        inputs: k.nominal(),
    };
    let at = nominal.apply(&base, Some(&k)).expect("nominal applies");
    assert_eq!(at.network.outlets, base.network.outlets);
    assert_eq!(at.network.blood, base.network.blood);
    // r_total_factor (setting.rs): the steady resistance R1 + R2 of each outlet of the group
    // times x, R1 kept; the other outlets untouched. Tolerance: rounding, 1e-12 relative.
    let lleg = k.find("R_lleg").expect("R_lleg");
    let mut p = nominal.clone();
    p.inputs[lleg] = 1.2;
    let moved = p.apply(&base, Some(&k)).expect("R_lleg = 1.2 applies");
    let group = base
        .network
        .group_vessels("left lower limb")
        .expect("the group");
    let mut scaled = 0;
    for ((v, a), (_, b)) in base.network.outlets.iter().zip(&moved.network.outlets) {
        let (ra, rb) = (a.resistance().expect("R"), b.resistance().expect("R"));
        if group.contains(v) {
            scaled += 1;
            assert!(
                (rb - 1.2 * ra).abs() <= 1e-12 * ra,
                "outlet {v}: {rb} vs 1.2 x {ra}"
            );
        } else {
            assert_eq!(ra, rb, "outlet {v} is not in the left leg");
        }
    }
    assert!(scaled >= 2, "the left leg has outlets ({scaled})");
    // blood_viscosity_mpa_s: mu <- x mPa s.
    let mu = k.find("mu").expect("mu");
    let mut p = nominal.clone();
    p.inputs[mu] = 4.5;
    let sc = p.apply(&base, Some(&k)).expect("mu = 4.5 applies");
    assert!((sc.network.blood.mu - 4.5e-3).abs() <= 1e-15);
    // A value the setting cannot take is refused with the input's name.
    p.inputs[mu] = -1.0;
    let e = p
        .apply(&base, Some(&k))
        .expect_err("mu = -1 refused")
        .to_string();
    assert!(e.contains("mu=-1"), "{e}");
}

#[test]
fn the_shipped_cases_start_inside_their_ranges() {
    let mut specs: Vec<String> = case::BUILTIN.iter().map(|s| s.to_string()).collect();
    specs.push(LIMBS10.to_string());
    for spec in specs {
        let k = CaseKnobs::of_case(Arc::new(case::resolve(&spec).expect("loads")));
        for kn in &k.knobs {
            let d = k.case.inputs[kn.input].distribution;
            let (lo, hi) = d.support();
            assert!(
                (lo..=hi).contains(&kn.nominal),
                "{spec}: {} = {} outside [{lo}, {hi}]",
                kn.name,
                kn.nominal
            );
            assert!(
                kn.step > 0.0 && kn.step < hi - lo,
                "{spec}: {} step",
                kn.name
            );
        }
    }
}
