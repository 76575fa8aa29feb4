//! Case presets, the mapping of grid points to scenarios, and the tree metadata of reports.

use pulsescope::network::Stiffness;
use pulsescope::study::case::{self, Parameter};
use pulsescope::study::sample::scenario_at;
use pulsescope::study::stats::artery_info;

/// The three built-in cases load, with the paper's grid sizes (SPEC §3 table: 351, 769, 545
/// runs; 2561 at level 5 for proximal-distal) and PCE orders.
#[test]
fn builtin_cases_have_the_papers_designs() {
    for (name, dim, level, points) in [
        ("inflow", 3, 5, 351),
        ("proximal", 4, 5, 769),
        ("proximal-distal", 6, 4, 545),
    ] {
        let c = case::resolve(name).expect("builtin case");
        assert_eq!((c.dim(), c.level, c.order), (dim, level, 3), "{name}");
        let n = pulsescope::uq::SparseGrid::count(dim, level, pulsescope::uq::Rule::GaussPatterson);
        assert_eq!(n, points, "{name}");
    }
    let pd = case::resolve("proximal-distal").expect("case");
    assert_eq!(pd.max_level, 5);
    assert!(pd.check_level(5).is_ok());
    let e = pd.check_level(6).expect_err("level 6 refused").to_string();
    assert!(e.contains("from 1 to 5"), "{e}");
}

/// Table 1 of Brault et al.: T = 0.86 s +- 20 %, so std = 0.2 * 0.86 / sqrt(3) = 0.0993 s.
#[test]
fn inflow_ranges_are_table_1() {
    let c = case::resolve("inflow").expect("case");
    let t = &c.inputs[0];
    assert_eq!(t.parameter, Parameter::Period);
    let (a, b) = t.distribution.support();
    assert!(
        (a - 0.688).abs() < 1e-12 && (b - 1.032).abs() < 1e-12,
        "[{a}, {b}]"
    );
    assert!((t.distribution.std() - 0.2 * 0.86 / 3f64.sqrt()).abs() < 1e-12);
}

/// The proximal case's c0_1 matches the field over segment 1: its mean is the average of the
/// mean profile and its std the average of the field's pointwise std, recomputed here with a
/// 2000-interval trapezoid rule (reference) to 1e-4 relative (the case uses 200 midpoints).
#[test]
fn proximal_c0_matches_the_field_average() {
    let c = case::resolve("proximal").expect("case");
    let f = c.field.as_ref().expect("field");
    assert!(!f.applied, "the proximal case does not apply the field");
    let d = c.inputs[3].distribution;
    let l1 = c.scenario.network.vessels[f.vessels[0]].length_m;
    let n = 2000;
    let (mut m, mut s) = (0.0, 0.0);
    for i in 0..=n {
        let x = l1 * i as f64 / n as f64;
        let w = if i == 0 || i == n { 0.5 } else { 1.0 };
        m += w * f.mu(x);
        s += w * f.std_at(x);
    }
    let (m, s) = (m / n as f64, s / n as f64);
    assert!((d.mean() - m).abs() < 1e-4 * m, "{} vs {m}", d.mean());
    assert!((d.std() - s).abs() < 1e-4 * s, "{} vs {s}", d.std());
    // The mean profile averages to the nominal c0 of the ascending aorta over segment 1
    // (3.409 m/s, network55 preset header), to the 2000-interval trapezoid's accuracy.
    let rho = c.scenario.network.blood.rho;
    let nominal = c.scenario.network.vessels[f.vessels[0]].c0_at(0.5 * l1, rho);
    assert!((m - nominal).abs() < 1e-6 * nominal, "{m} vs {nominal}");
    assert!((nominal - 3.409).abs() < 1e-3, "{nominal}");
}

/// At xi = 0 the KL field reproduces the nominal network: on every aortic segment the
/// segment-averaged c0 of the realised stiffness (beta tables every 1 cm, c0 =
/// sqrt(beta sqrt(A0) / (2 rho)), averaged by a 4000-interval trapezoid rule) equals the
/// segment's nominal c0 from the network preset. Tolerance 1e-3 relative: the mean profile
/// itself averages exactly (see `nominal_mean_profile`, and the proximal test above to 1e-6),
/// but the tables interpolate beta = 2 rho c0^2 / sqrt(A0), not c0, linearly between nodes
/// 1 cm apart, and sqrt of a linear beta lies above the linear c0: measured 6.5e-4 on the
/// 2-cm aortic arch I of network55-paper-beta, where c0 falls by 0.5 m/s from segment 1.
#[test]
fn kl_field_at_xi_zero_is_the_nominal_network() {
    for name in ["proximal-distal"] {
        for network in ["network55-paper-beta", "network55"] {
            let c = case::resolve_on(name, Some(network)).expect("case");
            let f = c.field.as_ref().expect("field");
            // Every input at its mean: the nominal inflow and xi = 0 for the KL modes.
            let x0: Vec<f64> = c.inputs.iter().map(|i| i.distribution.mean()).collect();
            let sc = pulsescope::study::sample::scenario_at(&c, &x0).expect("scenario at xi = 0");
            let rho = c.scenario.network.blood.rho;
            for &vi in &f.vessels {
                let nominal_v = &c.scenario.network.vessels[vi];
                let nominal = nominal_v.c0_at(0.5 * nominal_v.length_m, rho);
                let v = &sc.network.vessels[vi];
                let n = 4000;
                let mut avg = 0.0;
                for i in 0..=n {
                    let x = v.length_m * i as f64 / n as f64;
                    let w = if i == 0 || i == n { 0.5 } else { 1.0 };
                    avg += w * v.c0_at(x, rho) / n as f64;
                }
                assert!(
                    (avg - nominal).abs() < 1e-3 * nominal,
                    "{network}: artery {} ({}) averages c0 = {avg:.5} m/s at xi = 0, nominal {nominal:.5}",
                    nominal_v.id,
                    nominal_v.name
                );
            }
        }
    }
}

/// The KL field is continuous across the aortic segments (beta tables written from one c0(s)),
/// positive, equal to the mean at xi = 0, and the 3 modes keep most of the variance of a
/// Gaussian kernel with Cl = l/3 (> 90 %).
#[test]
fn kl_field_is_continuous_and_positive() {
    let c = case::resolve("proximal-distal").expect("case");
    let f = c.field.as_ref().expect("field");
    assert!(f.applied);
    assert!(f.variance_fraction() > 0.9, "{}", f.variance_fraction());
    let rho = c.scenario.network.blood.rho;
    let corner = [0.86, 100.0, 650.0, 3f64.sqrt(), -3f64.sqrt(), 3f64.sqrt()];
    let sc = scenario_at(&c, &corner).expect("scenario");
    let c0_end = |k: usize, at_end: bool| {
        let v = &sc.network.vessels[f.vessels[k]];
        let x = if at_end { v.length_m } else { 0.0 };
        assert!(matches!(v.stiffness, Stiffness::Table { .. }));
        v.c0_at(x, rho)
    };
    for k in 0..f.vessels.len() - 1 {
        let (a, b) = (c0_end(k, true), c0_end(k + 1, false));
        assert!(
            (a - b).abs() < 1e-9 * a,
            "jump between aortic segments {k} and {}: {a} vs {b}",
            k + 1
        );
        assert!(a > 0.0);
    }
    let nominal = scenario_at(&c, &[0.86, 100.0, 650.0, 0.0, 0.0, 0.0]).expect("scenario");
    let v = &nominal.network.vessels[f.vessels[3]];
    let s = f.starts_m[3] + 0.5 * v.length_m;
    assert!((v.c0_at(0.5 * v.length_m, rho) - f.mu(s)).abs() < 1e-9 * f.mu(s));
}

/// A sigma so large that the field could reach c0 <= 0 is a case error naming the field.
#[test]
fn a_field_that_allows_nonpositive_c0_is_rejected() {
    let text = case::builtin("proximal-distal")
        .expect("case")
        .replace("sigma_start_percent = 15.0", "sigma_start_percent = 90.0");
    let e = case::parse(&text, "wide.toml", None)
        .expect_err("rejected")
        .to_string();
    assert!(
        e.contains("wide.toml") && e.contains("field.sigma_start_percent") && e.contains("c0 > 0"),
        "{e}"
    );
}

/// Case errors name file, field, value and what is allowed.
#[test]
fn case_errors_are_precise() {
    let base = case::builtin("inflow").expect("case");
    let cases = [
        (
            base.replace("half_width_percent = 20.0", "half_width_percent = -3.0"),
            "input[0].half_width_percent",
            "-3",
        ),
        (
            base.replace("level = 5\n", "level = 9\n"),
            "grid.level",
            "9",
        ),
        (
            base.replace("\"p_dia\"]", "\"xx\"]"),
            "output.quantities[6]",
            "\"xx\"",
        ),
        (
            base.replace("\"p_dia\"]", "\"pp\"]"),
            "output.quantities[6]",
            "each quantity once",
        ),
        (
            base.replace("mean = 650.0", "mean = 90.0"),
            "input (q_mean_ml_s, q_max_ml_s)",
            "Stevens",
        ),
    ];
    for (text, field, value) in cases {
        let e = case::parse(&text, "c.toml", None)
            .expect_err("rejected")
            .to_string();
        assert!(
            e.contains("c.toml") && e.contains(field) && e.contains(value),
            "{e}"
        );
    }
}

/// Path distance and generation along the tree (Sherwin et al. 2003 topology): the aortic
/// root's midpoint is at L1/2, the arch I's at L1 + L2/2; the right brachial side (7, R.
/// subclavian II) is 3 junctions from the root and the left one (21) 4 — the paper's
/// left/right arm asymmetry.
#[test]
fn tree_metadata() {
    let c = case::resolve("inflow").expect("case");
    let net = &c.scenario.network;
    let info = artery_info(net);
    let by_id = |id: u32| info.iter().find(|a| a.id == id).expect("artery");
    let l = |id: u32| net.vessels[net.index_of(id).expect("id")].length_m;
    assert!((by_id(1).path_distance_m - 0.5 * l(1)).abs() < 1e-12);
    assert!((by_id(2).path_distance_m - (l(1) + 0.5 * l(2))).abs() < 1e-12);
    assert_eq!(by_id(1).generation, 0);
    assert_eq!(by_id(7).generation, 3);
    assert_eq!(by_id(21).generation, 4);
}

/// A case's `[solver]` table follows the preset's rules (one validator): cfl in (0, 1],
/// lts_levels up to 6, and the errors name the case file and the field.
#[test]
fn case_solver_settings_follow_the_preset_rules() {
    let base = case::builtin("inflow").expect("case");
    for (table, field, value) in [
        ("[solver]\ncfl = 1.5\n", "solver.cfl", "1.5"),
        ("[solver]\nlts_levels = 9\n", "solver.lts_levels", "9"),
        ("[solver]\norder = 0\n", "solver.order", "0"),
        ("[grid]\nrule = \"clenshaw\"\n", "grid.rule", "\"clenshaw\""),
    ] {
        let text = if table.starts_with("[grid]") {
            base.replace("rule = \"gauss-patterson\"", "rule = \"clenshaw\"")
        } else {
            format!("{base}\n{table}")
        };
        let e = case::parse(&text, "s.toml", None)
            .expect_err("rejected")
            .to_string();
        assert!(
            e.contains("s.toml") && e.contains(field) && e.contains(value),
            "{e}"
        );
    }
    let ok = format!("{base}\n[solver]\ncfl = 1.0\nsamples_per_cycle = 2\nlts_levels = 6\n");
    let c = case::parse(&ok, "s.toml", None).expect("accepted");
    assert_eq!(c.scenario.solver.lts_levels, 6);
}

/// `--network` (study, slurm, the workbench) runs a case on another network: the override is
/// written into the case text, so the manifest hash differs and a store of the case on one
/// network is refused for the other; the default directory names the network; naming the
/// case's own network changes nothing. Reference: the built-in cases (network = "network55").
#[test]
fn a_case_runs_on_either_network() {
    let own = case::resolve("inflow").expect("case");
    let same = case::resolve_on("inflow", Some("network55")).expect("case");
    assert_eq!(
        (own.hash, own.dir_name().ok()),
        (same.hash, Some("inflow".to_string()))
    );
    assert_eq!(own.scenario.network.name, "network55");
    let other = case::resolve_on("inflow", Some("network55-paper-beta")).expect("case");
    assert_eq!(other.scenario.network.name, "network55-paper-beta");
    assert_eq!(other.network, "network55-paper-beta");
    assert_ne!(other.hash, own.hash);
    assert_eq!(
        other.dir_name().ok().as_deref(),
        Some("inflow-network55-paper-beta")
    );
    let reparsed = case::parse(&other.text, &other.origin, None).expect("stored text parses");
    assert_eq!(
        (reparsed.hash, reparsed.scenario.network.name.as_str()),
        (other.hash, "network55-paper-beta")
    );
    assert_eq!(reparsed.inputs.len(), own.inputs.len());
    let err = case::resolve_on("inflow", Some("no-such-network")).expect_err("refused");
    let msg = err.to_string();
    assert!(
        msg.contains("network")
            && msg.contains("no-such-network")
            && msg.contains("network55-paper-beta"),
        "{msg}"
    );
}
