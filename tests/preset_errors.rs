//! Every kind of preset error names the file, the field and the value (and, for TOML errors,
//! toml's line and column).

use pulsescope::inflow::InflowError;
use pulsescope::preset::{self, PresetError, TopologyError};

const FILE: &str = "tiny.toml";

/// A valid three-artery preset (tree style) to break one field at a time.
const BASE: &str = r#"name = "tiny"
groups = ["main"]

[blood]
rho_kg_m3 = 1060.0
mu_pa_s = 4.0e-3
zeta = 9.0

[inflow.stevens]
period_s = 0.86
q_mean_ml_s = 100.0
q_max_ml_s = 650.0

[outlets]
resistance_scale = 0.6
peripheral_compliance_ml_per_mmhg = 1.0
p_venous_mmhg = 0.0

[solver]
order = 3
elements_per_m = 13.0
cfl = 0.9
periodic_tolerance = 1e-3
max_cycles = 20

[[artery]]
id = 1
name = "trunk"
group = "main"
length_m = 0.1
a0_m2 = 5.0e-4
beta_pa_per_m = 1.0e6
daughters = [2, 3]

[[artery]]
id = 2
name = "left"
group = "main"
length_m = 0.2
a0_m2 = 2.0e-4
beta_pa_per_m = 2.0e6
parent = 1
rt = 0.8

[[artery]]
id = 3
name = "right"
group = "main"
length_m = 0.2
a0_m2 = 2.0e-4
beta_pa_per_m = 2.0e6
parent = 1
r1_pa_s_per_m3 = 1.0e8
c_m3_per_pa = 1.0e-10
r2_pa_s_per_m3 = 1.0e9
"#;

/// The same network in sn/tn style (nodes 1 -> 2 -> {3, 4}).
const NODES: &str = r#"name = "tiny-nodes"
groups = ["main"]

[blood]
rho_kg_m3 = 1060.0
mu_pa_s = 4.0e-3
zeta = 9.0

[inflow.table]
t_s = [0.0, 0.3, 1.0]
q_m3_s = [0.0, 1.0e-4, 0.0]

[[artery]]
id = 1
group = "main"
sn = 1
tn = 2
length_m = 0.1
a0_m2 = 5.0e-4
beta_pa_per_m = 1.0e6

[[artery]]
id = 2
group = "main"
sn = 2
tn = 3
length_m = 0.2
a0_m2 = 2.0e-4
beta_pa_per_m = 2.0e6
reflection = 0.0

[[artery]]
id = 3
group = "main"
sn = 2
tn = 4
length_m = 0.2
a0_m2 = 2.0e-4
beta_pa_per_m = 2.0e6
reflection = 0.0
"#;

/// Replaces exactly one occurrence of `from` (after the `nth` artery header, 1-based; 0 = anywhere).
fn edit(text: &str, nth: usize, from: &str, to: &str) -> String {
    let start = if nth == 0 {
        0
    } else {
        text.match_indices("[[artery]]")
            .nth(nth - 1)
            .map(|(i, _)| i)
            .unwrap_or_else(|| panic!("no artery #{nth}"))
    };
    let at = text[start..]
        .find(from)
        .unwrap_or_else(|| panic!("`{from}` not in the text"))
        + start;
    format!("{}{}{}", &text[..at], to, &text[at + from.len()..])
}

fn error(text: &str) -> PresetError {
    match preset::parse(text, FILE) {
        Ok(_) => panic!("the preset was accepted:\n{text}"),
        Err(e) => {
            // `SHOW_PRESET_ERRORS=1 cargo test --test preset_errors -- --nocapture` prints them.
            if std::env::var_os("SHOW_PRESET_ERRORS").is_some() {
                eprintln!("{e}");
            }
            e
        }
    }
}

/// The message names the file, the field and the value.
fn assert_names(e: &PresetError, field: &str, value: &str) {
    let msg = e.to_string();
    assert!(msg.contains(FILE), "no file name in: {msg}");
    assert!(msg.contains(field), "no field `{field}` in: {msg}");
    assert!(msg.contains(value), "no value `{value}` in: {msg}");
}

fn topology_kind(e: &PresetError) -> Option<TopologyError> {
    match e {
        PresetError::Topology { kind, .. } => Some(*kind),
        _ => None,
    }
}

#[test]
fn the_bases_are_valid() {
    let s = preset::parse(BASE, FILE).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.network.vessels.len(), 3);
    let s = preset::parse(NODES, FILE).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.network.junctions.len(), 1);
}

#[test]
fn toml_syntax_error_has_line_and_column() {
    let text = edit(BASE, 2, "length_m = 0.2", "length_m = 0.2.5");
    let e = error(&text);
    let line = text
        .lines()
        .position(|l| l.contains("0.2.5"))
        .map(|i| i + 1)
        .unwrap_or(0);
    match &e {
        PresetError::Syntax {
            line: l, column, ..
        } => {
            assert_eq!(*l, line);
            assert!(*column >= 1);
        }
        other => panic!("expected a syntax error, got {other:?}"),
    }
    assert_names(&e, &format!("{FILE}:{line}:"), "0.2.5");
}

#[test]
fn unknown_key_is_reported_with_its_position() {
    let text = edit(BASE, 2, "length_m = 0.2", "lenght_m = 0.2");
    let e = error(&text);
    let line = text
        .lines()
        .position(|l| l.starts_with("lenght_m"))
        .map(|i| i + 1)
        .unwrap_or(0);
    match &e {
        PresetError::Syntax {
            line: l, column, ..
        } => assert_eq!((*l, *column), (line, 1)),
        other => panic!("expected a syntax error, got {other:?}"),
    }
    assert_names(&e, "lenght_m", "unknown field");
    // Unknown tables and unknown keys in sub-tables too.
    let e = error(&edit(BASE, 0, "zeta = 9.0", "zeta = 9.0\nalpha = 1.1"));
    assert_names(&e, "alpha", "unknown field");
    let e = error(&edit(BASE, 0, "[inflow.stevens]", "[inflow.stevenz]"));
    assert_names(&e, "stevenz", "unknown variant");
}

#[test]
fn missing_field() {
    let e = error(&edit(BASE, 2, "length_m = 0.2\n", ""));
    assert!(matches!(e, PresetError::Missing { .. }), "{e:?}");
    assert_names(&e, "artery[id=2].length_m", "missing");
    let e = error(&edit(BASE, 0, "q_max_ml_s = 650.0\n", ""));
    assert_names(&e, "inflow.stevens.q_max_ml_s", "missing");
    let e = error(&edit(BASE, 0, "name = \"tiny\"\n", ""));
    assert_names(&e, "name", "missing");
    let e = error(&edit(BASE, 3, "beta_pa_per_m = 2.0e6\n", ""));
    assert_names(&e, "artery[id=3].beta_pa_per_m", "missing");
    // A terminal without any outlet model.
    let e = error(&edit(BASE, 2, "rt = 0.8\n", ""));
    assert_names(&e, "artery[id=2].rt", "missing");
}

#[test]
fn non_positive_length_or_area() {
    let e = error(&edit(BASE, 2, "length_m = 0.2", "length_m = -0.02"));
    assert!(matches!(e, PresetError::Invalid { .. }));
    assert_names(&e, "artery[id=2].length_m", "-0.02");
    let e = error(&edit(BASE, 2, "length_m = 0.2", "length_m = 0.0"));
    assert_names(&e, "artery[id=2].length_m", "= 0");
    let e = error(&edit(BASE, 3, "a0_m2 = 2.0e-4", "a0_m2 = 0.0"));
    assert_names(&e, "artery[id=3].a0_m2", "= 0");
    let e = error(&edit(BASE, 1, "a0_m2 = 5.0e-4", "a0_m2 = -5.0e-4"));
    assert_names(&e, "artery[id=1].a0_m2", "-0.0005");
}

#[test]
fn non_positive_stiffness() {
    let e = error(&edit(
        BASE,
        2,
        "beta_pa_per_m = 2.0e6",
        "beta_pa_per_m = -2.0e6",
    ));
    assert_names(&e, "artery[id=2].beta_pa_per_m", "-2000000");
    let e = error(&edit(
        BASE,
        2,
        "beta_pa_per_m = 2.0e6",
        "beta_table = { x_m = [0.0, 0.1, 0.2], beta_pa_per_m = [2.0e6, 0.0, 2.0e6] }",
    ));
    assert_names(&e, "artery[id=2].beta_table.beta_pa_per_m[1]", "= 0");
    let e = error(&edit(
        BASE,
        2,
        "beta_pa_per_m = 2.0e6",
        "young_modulus_pa = 0.0\nwall_thickness_m = 1.0e-3",
    ));
    assert_names(&e, "artery[id=2].young_modulus_pa", "= 0");
    let e = error(&edit(
        BASE,
        2,
        "beta_pa_per_m = 2.0e6",
        "beta_logistic = { beta0_pa_per_m = -1.0, factor = 100.0, x1_m = 0.05, x2_m = 0.1, k_per_m = 200.0 }",
    ));
    assert_names(&e, "artery[id=2].beta_logistic.beta0_pa_per_m", "-1");
}

#[test]
fn unknown_daughter_or_parent() {
    let e = error(&edit(
        BASE,
        1,
        "daughters = [2, 3]",
        "daughters = [2, 3, 7]",
    ));
    assert_eq!(topology_kind(&e), Some(TopologyError::UnknownVessel));
    assert_names(&e, "artery[id=1].daughters", "= 7");
    let e = error(&edit(BASE, 3, "parent = 1", "parent = 9"));
    assert_eq!(topology_kind(&e), Some(TopologyError::UnknownVessel));
    assert_names(&e, "artery[id=3].parent", "= 9");
    // parent and daughters that disagree
    let e = error(&edit(BASE, 1, "daughters = [2, 3]", "daughters = [2]"));
    assert_eq!(topology_kind(&e), Some(TopologyError::Inconsistent));
    assert_names(&e, "artery[id=3].parent", "= 1");
}

#[test]
fn cycle() {
    // Tree style: 2 and 3 are each other's parent (and 1 has no daughters).
    let t = edit(BASE, 1, "daughters = [2, 3]\n", "");
    let t = edit(&t, 2, "parent = 1", "parent = 3");
    let t = edit(&t, 3, "parent = 1", "parent = 2");
    let e = error(&t);
    assert_eq!(topology_kind(&e), Some(TopologyError::Cycle), "{e}");
    assert_names(&e, "artery[id=", "form a cycle");
    assert!(e.to_string().contains("2 -> 3 -> 2") || e.to_string().contains("3 -> 2 -> 3"));
    // Node style: 2 -> 3 -> 2 through nodes 2 and 3.
    let t = edit(NODES, 3, "sn = 2\ntn = 4", "sn = 3\ntn = 2");
    let e = error(&t);
    assert_eq!(topology_kind(&e), Some(TopologyError::Cycle), "{e}");
    assert_names(&e, "artery[id=", "form a cycle");
}

#[test]
fn disconnected_artery() {
    // Artery 3 has no parent and no artery lists it.
    let t = edit(BASE, 1, "daughters = [2, 3]", "daughters = [2]");
    let t = edit(&t, 3, "parent = 1\n", "");
    let e = error(&t);
    assert_eq!(topology_kind(&e), Some(TopologyError::Disconnected), "{e}");
    assert_names(&e, "artery[id=3].parent", "(none)");
    assert!(e.to_string().contains("root artery 1"));
    // Node style: a vessel between nodes 7 and 8 that nothing feeds.
    let t = edit(NODES, 3, "sn = 2\ntn = 4", "sn = 7\ntn = 8");
    let e = error(&t);
    assert_eq!(topology_kind(&e), Some(TopologyError::Disconnected), "{e}");
    assert_names(&e, "artery[id=3].sn", "= 7");
}

#[test]
fn duplicate_id() {
    let e = error(&edit(BASE, 3, "id = 3", "id = 2"));
    assert_eq!(topology_kind(&e), Some(TopologyError::DuplicateId));
    assert_names(&e, "artery[2].id", "= 2");
}

#[test]
fn inlet_and_outlet_topology() {
    // Two vessels start at the inlet node.
    let e = error(&edit(NODES, 3, "sn = 2", "sn = 1"));
    assert_eq!(topology_kind(&e), Some(TopologyError::Inlet), "{e}");
    assert_names(&e, "artery[id=3].sn", "= 1");
    // Two vessels end at the same outlet node.
    let e = error(&edit(NODES, 3, "tn = 4", "tn = 3"));
    assert_eq!(topology_kind(&e), Some(TopologyError::MergingOutlet), "{e}");
    assert_names(&e, "artery[id=3].tn", "= 3");
    // Styles cannot be mixed.
    let e = error(&edit(NODES, 2, "sn = 2", "parent = 1\nsn = 2"));
    assert_eq!(topology_kind(&e), Some(TopologyError::Inconsistent), "{e}");
}

#[test]
fn merging_junction_is_accepted() {
    // 1 -> node 2 -> {2, 3} -> both end at node 3 -> 4 -> outlet: an anastomosis.
    let t = edit(NODES, 3, "sn = 2\ntn = 4", "sn = 2\ntn = 3");
    let t = edit(&t, 2, "reflection = 0.0\n", "");
    let t = edit(&t, 3, "reflection = 0.0\n", "");
    let t = format!(
        "{t}\n[[artery]]\nid = 4\ngroup = \"main\"\nsn = 3\ntn = 5\nlength_m = 0.1\na0_m2 = 3.0e-4\nbeta_pa_per_m = 1.5e6\nr1_pa_s_per_m3 = 1.0e7\nc_m3_per_pa = 1.0e-9\nr2_pa_s_per_m3 = 1.0e8\n"
    );
    let s = preset::parse(&t, FILE).unwrap_or_else(|e| panic!("{e}"));
    let net = &s.network;
    assert_eq!(net.junctions.len(), 2);
    assert_eq!(net.junctions[1].incoming, vec![1, 2]);
    assert_eq!(net.junctions[1].outgoing, vec![3]);
    // Total resistance: trunk + (2 || 3) + 4 + (R1 + R2), with R_f = 22 pi mu L / A0^2.
    let rf = |l: f64, a: f64| 22.0 * std::f64::consts::PI * 4.0e-3 * l / (a * a);
    let expected = rf(0.1, 5e-4) + 0.5 * rf(0.2, 2e-4) + rf(0.1, 3e-4) + 1.1e8;
    let got = net.total_resistance().unwrap_or(f64::NAN);
    assert!((got / expected - 1.0).abs() < 1e-9, "{got} vs {expected}");
}

#[test]
fn inflow_without_phase() {
    let e = error(&edit(BASE, 0, "q_max_ml_s = 650.0", "q_max_ml_s = 150.0"));
    match &e {
        PresetError::Inflow { source, .. } => {
            assert!(matches!(source, InflowError::NoPhase { .. }))
        }
        other => panic!("expected an inflow error, got {other:?}"),
    }
    assert_names(&e, "inflow.stevens.q_max_ml_s", "150");
    assert!(e.to_string().contains("no phase angle"));
    // And out-of-range Stevens values are field errors.
    let e = error(&edit(BASE, 0, "period_s = 0.86", "period_s = -1.0"));
    assert_names(&e, "inflow.stevens.period_s", "-1");
    // A bad table is reported against inflow.table.
    let e = error(&edit(
        NODES,
        0,
        "t_s = [0.0, 0.3, 1.0]",
        "t_s = [0.0, 0.3, 0.3]",
    ));
    assert_names(&e, "inflow.table", "0.3");
}

#[test]
fn bad_solver_values() {
    for (from, to, field, value) in [
        ("order = 3", "order = 0", "solver.order", "= 0"),
        ("order = 3", "order = 11", "solver.order", "= 11"),
        (
            "elements_per_m = 13.0",
            "elements_per_m = 0.0",
            "solver.elements_per_m",
            "= 0",
        ),
        (
            "elements_per_m = 13.0",
            "elements_per_m = -2.0",
            "solver.elements_per_m",
            "= -2",
        ),
        ("cfl = 0.9", "cfl = 1.5", "solver.cfl", "= 1.5"),
        ("cfl = 0.9", "cfl = 0.0", "solver.cfl", "= 0"),
        (
            "periodic_tolerance = 1e-3",
            "periodic_tolerance = 0.0",
            "solver.periodic_tolerance",
            "= 0",
        ),
        (
            "max_cycles = 20",
            "max_cycles = 0",
            "solver.max_cycles",
            "= 0",
        ),
    ] {
        let e = error(&edit(BASE, 0, from, to));
        assert!(matches!(e, PresetError::Invalid { .. }), "{e:?}");
        assert_names(&e, field, value);
    }
    let e = error(&edit(
        BASE,
        0,
        "max_cycles = 20",
        "max_cycles = 20\nlts_levels = 7",
    ));
    assert_names(&e, "solver.lts_levels", "= 7");
    // cfl = 1 is allowed (the interval is (0, 1]).
    assert!(preset::parse(&edit(BASE, 0, "cfl = 0.9", "cfl = 1.0"), FILE).is_ok());
    // Probes must name an existing artery.
    let e = error(&edit(
        BASE,
        0,
        "max_cycles = 20",
        "max_cycles = 20\nprobes = [{ artery = 12, fraction = 0.5 }]",
    ));
    assert_names(&e, "solver.probes[0].artery", "= 12");
}

/// `[solver] first_cycle_test` (issue 22): on by default, off when written so, and a value
/// that is not a boolean names the key.
#[test]
fn first_cycle_test_key() {
    let on = preset::parse(BASE, FILE).unwrap_or_else(|e| panic!("{e}"));
    assert!(
        on.solver.first_cycle_test,
        "the default is the first-cycle test"
    );
    let with = |v: &str| {
        edit(
            BASE,
            0,
            "max_cycles = 20",
            &format!("max_cycles = 20\nfirst_cycle_test = {v}"),
        )
    };
    let off = preset::parse(&with("false"), FILE).unwrap_or_else(|e| panic!("{e}"));
    assert!(!off.solver.first_cycle_test);
    let e = error(&with("1"));
    assert!(e.to_string().contains("first_cycle_test"), "{e}");
}

#[test]
fn windkessel_with_non_positive_values() {
    for (from, to, field, value) in [
        (
            "r1_pa_s_per_m3 = 1.0e8",
            "r1_pa_s_per_m3 = 0.0",
            "artery[id=3].r1_pa_s_per_m3",
            "= 0",
        ),
        (
            "c_m3_per_pa = 1.0e-10",
            "c_m3_per_pa = -1.0e-10",
            "artery[id=3].c_m3_per_pa",
            "= -1e-10",
        ),
        (
            "r2_pa_s_per_m3 = 1.0e9",
            "r2_pa_s_per_m3 = -5.0",
            "artery[id=3].r2_pa_s_per_m3",
            "= -5",
        ),
    ] {
        let e = error(&edit(BASE, 3, from, to));
        assert_names(&e, field, value);
    }
    // An incomplete explicit windkessel is a missing field.
    let e = error(&edit(BASE, 3, "c_m3_per_pa = 1.0e-10\n", ""));
    assert_names(&e, "artery[id=3].c_m3_per_pa", "missing");
    // The network-wide rule is checked too.
    let e = error(&edit(
        BASE,
        0,
        "peripheral_compliance_ml_per_mmhg = 1.0",
        "peripheral_compliance_ml_per_mmhg = 0.0",
    ));
    assert_names(&e, "outlets.peripheral_compliance_ml_per_mmhg", "= 0");
}

#[test]
fn derived_r2_must_stay_positive() {
    // rt = 0.8 gives R_T = 9 Z0; with resistance_scale = 0.1, R2 = 0.9 Z0 - Z0 < 0.
    let e = error(&edit(
        BASE,
        0,
        "resistance_scale = 0.6",
        "resistance_scale = 0.1",
    ));
    assert!(matches!(e, PresetError::Invalid { .. }), "{e:?}");
    assert_names(&e, "artery[id=2].rt", "= 0.8");
    assert!(e.to_string().contains("R2"), "{e}");
    // The smallest rt that works at s = 0.1 is (1 - s)/(1 + s) = 0.8182.
    assert!(e.to_string().contains("0.8182"), "{e}");
    // Without an [outlets] rule, an rt terminal cannot be derived.
    let t = BASE.replace(
        "[outlets]\nresistance_scale = 0.6\nperipheral_compliance_ml_per_mmhg = 1.0\np_venous_mmhg = 0.0\n",
        "",
    );
    let e = error(&t);
    assert_names(&e, "outlets", "artery[id=2]");
    // A reflection coefficient outside (-1, 1).
    let e = error(&edit(BASE, 2, "rt = 0.8", "rt = 1.0"));
    assert_names(&e, "artery[id=2].rt", "= 1");
}

#[test]
fn io_error_names_the_file() {
    let e = preset::load(std::path::Path::new("/nonexistent/dir/preset.toml"))
        .err()
        .unwrap_or_else(|| panic!("a missing file loads"));
    assert!(matches!(e, PresetError::Io { .. }));
    assert!(e.to_string().contains("/nonexistent/dir/preset.toml"));
}
