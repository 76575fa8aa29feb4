//! Every built-in preset loads, and the 55-artery network has the structure of Sherwin et al.
//! (2003) as grouped by Brault et al. (2017).

use pulsescope::network::{End, Network, Outlet, Start, Stiffness};
use pulsescope::preset::{self, Scenario};
use pulsescope::units::PA_PER_MMHG;

fn load(name: &str) -> Scenario {
    match preset::load_builtin(name) {
        Ok(s) => s,
        Err(e) => panic!("built-in preset {name} does not load: {e}"),
    }
}

/// Structural invariants every loaded network must satisfy.
fn check_invariants(net: &Network) {
    let n = net.vessels.len();
    assert!(n > 0);
    // Exactly one vessel at the inlet, and it is the root.
    let at_inlet: Vec<usize> = (0..n)
        .filter(|&i| net.vessels[i].start == Start::Inlet)
        .collect();
    assert_eq!(at_inlet, vec![net.root]);
    // Topological order: every vessel comes after the vessels feeding it.
    for (j, junc) in net.junctions.iter().enumerate() {
        assert!(
            !junc.incoming.is_empty() && !junc.outgoing.is_empty(),
            "junction {j}"
        );
        for &a in &junc.incoming {
            assert_eq!(net.vessels[a].end, End::Junction(j));
            for &b in &junc.outgoing {
                assert!(a < b, "vessel {a} feeds {b} but comes after it");
            }
        }
        for &b in &junc.outgoing {
            assert_eq!(net.vessels[b].start, Start::Junction(j));
        }
    }
    for (k, (v, _)) in net.outlets.iter().enumerate() {
        assert_eq!(net.vessels[*v].end, End::Outlet(k));
    }
    for v in &net.vessels {
        assert!(v.group < net.groups.len());
        assert!(v.length_m > 0.0 && v.a0_in_m2 > 0.0 && v.a0_out_m2 > 0.0);
        for t in 0..=10 {
            let x = v.length_m * t as f64 / 10.0;
            assert!(v.stiffness.beta_at(x) > 0.0);
            assert!(v.c0_at(x, net.blood.rho) > 0.0);
        }
    }
}

#[test]
fn every_builtin_preset_loads() {
    assert_eq!(preset::BUILTIN.len(), 7);
    for name in preset::BUILTIN {
        let s = load(name);
        assert_eq!(&s.name, name);
        assert!(!s.description.is_empty(), "{name}: description");
        assert!(!s.sources.is_empty(), "{name}: sources");
        check_invariants(&s.network);
    }
    assert!(preset::builtin("no-such-preset").is_none());
    assert!(matches!(
        preset::load_builtin("no-such-preset"),
        Err(preset::PresetError::UnknownBuiltin { .. })
    ));
}

/// Independent series/parallel reduction over the tree (segments' Poiseuille resistances
/// R_f = 2 (zeta + 2) pi mu L / A0^2, terminals' R1 + R2, or R2 of a four-element
/// windkessel, or R).
fn tree_resistance(net: &Network, v: usize) -> f64 {
    let b = &net.blood;
    let ves = &net.vessels[v];
    let rf = 2.0 * (b.zeta + 2.0) * std::f64::consts::PI * b.mu * ves.length_m
        / (ves.a0_in_m2 * ves.a0_in_m2);
    match ves.end {
        End::Outlet(k) => match net.outlets[k].1 {
            Outlet::Windkessel { r1, r2, .. } => rf + r1 + r2,
            Outlet::Windkessel4 { r2, .. } => rf + r2,
            Outlet::Resistance { r, .. } => rf + r,
            Outlet::Reflection { .. } => panic!("reflection outlet"),
        },
        End::Junction(j) => {
            let g: f64 = net.junctions[j]
                .outgoing
                .iter()
                .map(|&d| 1.0 / tree_resistance(net, d))
                .sum();
            rf + 1.0 / g
        }
    }
}

#[test]
fn network55_structure() {
    let s = load("network55");
    let net = &s.network;
    assert_eq!(net.vessels.len(), 55);
    assert_eq!(net.junctions.len(), 27);
    for j in &net.junctions {
        assert_eq!((j.incoming.len(), j.outgoing.len()), (1, 2));
    }
    assert_eq!(net.outlets.len(), 28);
    assert_eq!(net.vessels[net.root].id, 1);
    // Ids in order 1..55 happen to be topological: Kahn with file-order ties keeps them.
    let ids: Vec<u32> = net.vessels.iter().map(|v| v.id).collect();
    assert_eq!(ids, (1..=55).collect::<Vec<u32>>());

    let groups: &[(&str, &[u32])] = &[
        ("aorta", &[1, 2, 14, 18, 27, 28, 35, 37, 39, 41]),
        (
            "head & shoulders",
            &[3, 4, 5, 6, 12, 13, 15, 16, 17, 19, 20],
        ),
        ("right upper limb", &[7, 8, 9, 10, 11]),
        ("left upper limb", &[21, 22, 23, 24, 25]),
        ("organs", &[26, 29, 30, 31, 32, 33, 34, 36, 38, 40]),
        ("left lower limb", &[42, 44, 45, 46, 47, 48, 49]),
        ("right lower limb", &[43, 50, 51, 52, 53, 54, 55]),
    ];
    assert_eq!(net.groups.len(), groups.len());
    for (g, (name, members)) in groups.iter().enumerate() {
        assert_eq!(net.groups[g].name, *name);
        let mut got: Vec<u32> = net
            .vessels
            .iter()
            .filter(|v| v.group == g)
            .map(|v| v.id)
            .collect();
        got.sort_unstable();
        assert_eq!(got, members.to_vec(), "group {name}");
    }

    // Corrected left/right labels (arteries.csv name_note).
    let name = |id: u32| {
        net.index_of(id)
            .map(|i| net.vessels[i].name.clone())
            .unwrap_or_default()
    };
    assert_eq!(name(42), "L. Common Iliac");
    assert_eq!(name(43), "R. Common Iliac");
    assert_eq!(name(54), "R. Posterior Tibial");
    assert_eq!(name(20), "L. Vertebral");
    // 42 feeds the left leg (44, 45), 43 the right (50, 51).
    let daughters = |id: u32| -> Vec<u32> {
        let i = net.index_of(id).unwrap_or(usize::MAX);
        match net.vessels[i].end {
            End::Junction(j) => net.junctions[j]
                .outgoing
                .iter()
                .map(|&d| net.vessels[d].id)
                .collect(),
            End::Outlet(_) => vec![],
        }
    };
    assert_eq!(daughters(42), vec![44, 45]);
    assert_eq!(daughters(43), vec![50, 51]);
    assert_eq!(daughters(1), vec![2, 3]);

    // Table values arrive in SI: ascending aorta L = 4.0 cm, A0 = 5.983 cm^2, beta = 97 kg s^-2 cm^-2.
    let aa = &net.vessels[0];
    assert_eq!(aa.length_m, 0.04);
    assert_eq!(aa.a0_in_m2, 5.983e-4);
    assert_eq!(aa.stiffness, Stiffness::Uniform(970000.0));
    // c0 = sqrt(beta sqrt(A0) / (2 rho)) = 3.41 m/s (data README section 4).
    assert!((aa.c0_at(0.0, net.blood.rho) - 3.41).abs() < 0.005);
    assert_eq!(
        (net.blood.rho, net.blood.mu, net.blood.zeta),
        (1021.0, 4.0e-3, 9.0)
    );
}

#[test]
fn network55_derived_windkessels() {
    let s = load("network55");
    let net = &s.network;
    let rule = s
        .outlet_rule
        .clone()
        .unwrap_or_else(|| panic!("network55 has an [outlets] rule"));
    let rho = net.blood.rho;
    // R1 = Z0 of the terminal segment; R1 + R2 = s R_T with R_T = Z0 (1 + Rt)/(1 - Rt).
    // Reference: the data's extra_derived_terminal_impedance.csv, row 6 (R. Vertebral):
    // Z0 = 5.5363e8 Pa s/m^3, R_T = 1.1226e10 Pa s/m^3 (rho = 1021), to its 5 digits.
    let i6 = net.index_of(6).unwrap_or(usize::MAX);
    let Some(Outlet::Windkessel {
        r1,
        r2,
        c,
        p_venous,
    }) = net.outlet_of(i6).cloned()
    else {
        panic!("artery 6 has a windkessel")
    };
    assert!((r1 / 5.5363e8 - 1.0).abs() < 1e-4, "R1 = {r1}");
    assert!(((r1 + r2) / rule.resistance_scale / 1.1226e10 - 1.0).abs() < 1e-4);
    assert!(c > 0.0);
    assert_eq!(p_venous, 0.0);
    // Every terminal: R1 = Z0 at the outlet, R2 > 0; compliances add up to the total and
    // are in proportion to 1/(R1 + R2).
    let mut csum = 0.0;
    for (v, o) in &net.outlets {
        let Outlet::Windkessel { r1, r2, c, .. } = *o else {
            panic!("network55 outlets are windkessels")
        };
        let ves = &net.vessels[*v];
        assert!((r1 / ves.impedance_at(ves.length_m, rho) - 1.0).abs() < 1e-12);
        assert!(r2 > 0.0);
        csum += c;
        let ratio = c * (r1 + r2);
        let Outlet::Windkessel {
            r1: a,
            r2: b,
            c: c0,
            ..
        } = net.outlets[0].1
        else {
            unreachable!()
        };
        assert!((ratio / (c0 * (a + b)) - 1.0).abs() < 1e-12);
    }
    assert!((csum / rule.peripheral_compliance_m3_per_pa - 1.0).abs() < 1e-12);
    // 0.5 ml/mmHg as the preset says (the README rule's reading; it was 0.25 before the scan).
    assert!((rule.peripheral_compliance_m3_per_pa * PA_PER_MMHG * 1e6 - 0.5).abs() < 1e-12);
}

#[test]
fn network55_nominal_mean_pressure_is_physiological() {
    let s = load("network55");
    let net = &s.network;
    let r_total = tree_resistance(net, net.root);
    let q_mean = s.inflow.mean();
    assert!((q_mean - 100e-6).abs() < 1e-18);
    let p_mmhg = r_total * q_mean / PA_PER_MMHG;
    assert!(
        (90.0..=100.0).contains(&p_mmhg),
        "mean pressure {p_mmhg} mmHg"
    );
    // The generator tuned the scale for 95 mmHg (to its 6 printed digits).
    assert!((p_mmhg - 95.0).abs() < 1e-3, "mean pressure {p_mmhg} mmHg");
    // The library's nodal-analysis resistance agrees with the tree reduction.
    let lib = net.total_resistance().unwrap_or(f64::NAN);
    assert!((lib / r_total - 1.0).abs() < 1e-9, "{lib} vs {r_total}");
    let p_lib = s.nominal_mean_pressure_pa().unwrap_or(f64::NAN);
    assert!((p_lib / (r_total * q_mean) - 1.0).abs() < 1e-9);
    // The network's own volume compliance, printed in the TOML comments: 2.174 ml/mmHg.
    let c_ml = net.volume_compliance() * PA_PER_MMHG * 1e6;
    assert!(
        (c_ml - 2.1737).abs() < 1e-3,
        "network compliance {c_ml} ml/mmHg"
    );
}

/// network55-paper-beta: beta = sqrt(pi) h0 E / ((1 - nu^2) A0), nu = 1/2, is 8/3 of the
/// table's beta up to the table's rounding (2.649-2.681, data README §4); the nominal mean
/// pressure is 95 mmHg (generator, 6 digits); the total arterial compliance at the operating
/// pressure (1D part sum L 2 sqrt(A(p))/beta, sqrt(A(p)) = sqrt(A0) + p/beta, plus the
/// peripheral 0.5 ml/mmHg) is 1.463 ml/mmHg, inside the adult 1-2 ml/mmHg (presets/README.md).
#[test]
fn paper_beta_network_is_the_table_wall_with_the_paper_formula() {
    let t = load("network55");
    let p = load("network55-paper-beta");
    check_invariants(&p.network);
    let x = |v: &pulsescope::network::Vessel| 0.5 * v.length_m;
    for (a, b) in t.network.vessels.iter().zip(&p.network.vessels) {
        assert_eq!((a.id, &a.name), (b.id, &b.name));
        let r = b.stiffness.beta_at(x(b)) / a.stiffness.beta_at(x(a));
        assert!(
            (2.64..=2.69).contains(&r),
            "artery {}: beta ratio {r}",
            a.id
        );
    }
    let rho = p.network.blood.rho;
    let c0 = p.network.vessels[p.network.root].c0_at(0.0, rho);
    assert!((c0 - 5.554).abs() < 1e-3, "root c0 {c0}");
    let r_total = tree_resistance(&p.network, p.network.root);
    let p_mean = r_total * p.inflow.mean() / PA_PER_MMHG;
    assert!((p_mean - 95.0).abs() < 1e-3, "mean pressure {p_mean} mmHg");
    let p_op = p_mean * PA_PER_MMHG;
    let c_1d: f64 = p
        .network
        .vessels
        .iter()
        .map(|v| {
            let beta = v.stiffness.beta_at(x(v));
            v.length_m * 2.0 * (v.a0_at(x(v)).sqrt() + p_op / beta) / beta
        })
        .sum();
    let ml = PA_PER_MMHG * 1e6;
    let total = (c_1d + p.network.peripheral_compliance()) * ml;
    assert!(
        (c_1d * ml - 0.963).abs() < 1e-3,
        "1D compliance {}",
        c_1d * ml
    );
    assert!(
        (total - 1.463).abs() < 1e-3,
        "total compliance {total} ml/mmHg"
    );
    assert!((1.0..=2.0).contains(&total));
}

#[test]
fn benchmark_presets() {
    // Aortic bifurcation: beta/A0 of parameters.csv (5.2483e6, 1.05315e7 Pa/m), p_ext = p0.
    let s = load("boileau-aortic-bifurcation");
    let net = &s.network;
    assert_eq!(net.vessels.len(), 3);
    assert_eq!(net.junctions.len(), 1);
    assert_eq!(net.outlets.len(), 2);
    let beta = |i: usize| net.vessels[i].stiffness.beta_at(0.0);
    assert!((beta(0) / 5248275.196 - 1.0).abs() < 1e-9);
    assert!((beta(1) / 10531538.89 - 1.0).abs() < 1e-9);
    assert_eq!(net.vessels[0].p_ext_pa, 9466.667);
    assert_eq!(
        net.outlets[0].1,
        Outlet::Windkessel {
            r1: 6.8123e7,
            c: 3.6664e-10,
            r2: 3.1013e9,
            p_venous: 0.0
        }
    );
    // The FV reference mean pressure is Q_mean (R1 + R2) / 2 ... plus the small viscous drop:
    // 12659 Pa at the aorta midpoint (ref_summary.csv); ours from the resistances:
    let p = s.nominal_mean_pressure_pa().unwrap_or(f64::NAN);
    assert!((p - 12659.0).abs() < 20.0, "{p}");

    let s = load("boileau-common-carotid");
    assert!((s.network.vessels[0].stiffness.beta_at(0.0) / 17552564.82 - 1.0).abs() < 1e-9);
    assert_eq!(s.network.blood.zeta, 2.0);
    let s = load("boileau-upper-thoracic-aorta");
    assert!((s.network.vessels[0].stiffness.beta_at(0.0) / 2507509.26 - 1.0).abs() < 1e-9);
    // UTA mean flow 1.0283e-4 m^3/s (README).
    assert!((s.inflow.mean() / 1.0283e-4 - 1.0).abs() < 1e-3);

    // Every embedded reference file has the documented header and a cycle of samples.
    for r in preset::BENCHMARK_REFERENCES {
        let header = r.csv.lines().next().unwrap_or_default();
        assert!(
            header.starts_with("time_s,p_Pa,Q_m3_per_s,dr_m"),
            "{}: {header}",
            r.file
        );
        assert!(r.csv.lines().count() > 900, "{}", r.file);
        let sc = load(r.case);
        assert!(sc.network.index_of(r.artery_id).is_some());
        assert_eq!(
            preset::benchmark_reference(r.case, r.location, r.source),
            Some(r.csv)
        );
    }
    assert!(
        preset::benchmark_reference("boileau-aortic-bifurcation", "iliac_mid", "FV1D").is_some()
    );
    assert!(preset::benchmark_reference("network55", "mid", "3D").is_none());
}

#[test]
fn adan56_preset() {
    let s = load("adan56");
    let net = &s.network;
    assert_eq!(net.vessels.len(), 77);
    assert_eq!(net.outlets.len(), 31);
    assert_eq!(net.vessels[net.root].name, "aortic_arch_I");
    // Node 1 -> 2: the aortic arch tapers from Rp = 1.595 cm to Rd = 1.29524399 cm.
    let v = &net.vessels[net.root];
    assert!((v.a0_in_m2 / (std::f64::consts::PI * 0.01595f64.powi(2)) - 1.0).abs() < 1e-12);
    assert!(v.a0_out_m2 < v.a0_in_m2);
    // beta(x) = sqrt(pi) h0 E / ((1 - nu^2) A0) with openBF's empirical h0(R0):
    let h0 = |r: f64| r * (0.2802 * (-505.3 * r).exp() + 0.1324 * (-11.14 * r).exp());
    let beta = |r: f64| {
        std::f64::consts::PI.sqrt() * h0(r) * 225e3 / (0.75 * std::f64::consts::PI * r * r)
    };
    assert!((v.stiffness.beta_at(0.0) / beta(0.01595) - 1.0).abs() < 1e-12);
    assert!((v.stiffness.beta_at(v.length_m) / beta(0.0129524399) - 1.0).abs() < 1e-12);
    // Table interpolation error at an interior point stays tiny.
    let xm = 0.3 * v.length_m;
    let rm = 0.01595 + (0.0129524399 - 0.01595) * 0.3;
    assert!((v.stiffness.beta_at(xm) / beta(rm) - 1.0).abs() < 1e-3);
    assert!(net.vessels.iter().all(|v| v.p_ext_pa == 10000.0));
    // Series junctions (one vessel in, one out) are kept as two-vessel junctions.
    assert!(net
        .junctions
        .iter()
        .any(|j| j.incoming.len() + j.outgoing.len() == 2));
    assert!(matches!(s.inflow, pulsescope::inflow::Inflow::Table(_)));
    assert!(net.total_resistance().is_some());
}

#[test]
fn stent_preset() {
    let s = load("stent");
    let net = &s.network;
    assert_eq!(net.vessels.len(), 1);
    let v = &net.vessels[0];
    assert_eq!(v.length_m, 0.15);
    let Stiffness::Logistic { beta0, factor, .. } = v.stiffness else {
        panic!("logistic stiffness")
    };
    assert_eq!(factor, 100.0);
    // beta = beta0 well outside, about 100 beta0 in the middle third: with k = 200 /m the
    // logistic tails at 2.5 cm from a transition are exp(-10) = 4.5e-5.
    assert!((v.stiffness.beta_at(0.0) / beta0 - 1.0).abs() < 1e-6);
    assert!((v.stiffness.beta_at(0.075) / (100.0 * beta0) - 1.0).abs() < 1e-4);
    assert!((v.stiffness.beta_at(0.15) / beta0 - 1.0).abs() < 1e-6);
    assert_eq!(net.outlets[0].1, Outlet::Reflection { rt: 0.0 });
    assert_eq!(s.solver.probes.len(), 3);
    assert!(s.nominal_mean_pressure_pa().is_none());
}

#[test]
fn files_on_disk_equal_the_embedded_presets() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("presets");
    for (name, file) in [
        ("network55", "network55.toml"),
        ("stent", "stent.toml"),
        ("adan56", "benchmarks/adan56/preset.toml"),
    ] {
        let from_file = preset::load(&dir.join(file)).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(from_file, load(name));
        assert_eq!(
            preset::resolve(name).unwrap_or_else(|e| panic!("{e}")),
            from_file
        );
    }
}
