//! The benchmark presets against the Boileau et al. (2015) reference data (3D and 1D FV),
//! with the thresholds of `pulsescope::validation::thresholds` (stated and justified there):
//! pressure within 1 % mean relative error of FV-1D and 3 % of 3D, flow and radius change
//! within the between-scheme spread.

use pulsescope::preset;
use pulsescope::validation::{cases, validate_case, validate_scenario};

#[test]
fn every_benchmark_meets_its_thresholds() {
    let all = cases();
    assert_eq!(all.len(), 3, "{all:?}");
    for case in all {
        let r = validate_case(case).expect("benchmark run");
        assert!(r.converged, "{case} did not reach its periodic state");
        for l in &r.locations {
            assert!(
                l.passes(),
                "{case} {} {}: p {:?} q {:?} dr {:?}",
                l.location,
                l.source,
                l.pressure,
                l.flow,
                l.radius
            );
            if l.source == "FV1D" {
                // The same 1D model with another scheme: much tighter than the threshold.
                assert!(
                    l.pressure.mean_rel < 0.002,
                    "{case} {}: {:?}",
                    l.location,
                    l.pressure
                );
            }
        }
    }
}

/// The comparison can fail: the aortic bifurcation with every wall 20 % stiffer moves the
/// pressure far outside the FV-1D threshold.
#[test]
fn a_stiffer_network_fails_the_comparison() {
    let case = "boileau-aortic-bifurcation";
    let mut sc = preset::load_builtin(case).expect("preset");
    for v in &mut sc.network.vessels {
        if let pulsescope::network::Stiffness::Uniform(b) = &mut v.stiffness {
            *b *= 1.2;
        }
    }
    let r = validate_scenario(case, &sc).expect("run");
    let fv: Vec<_> = r.locations.iter().filter(|l| l.source == "FV1D").collect();
    assert!(fv.iter().all(|l| !l.passes()), "{:?}", fv);
}
