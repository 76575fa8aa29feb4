//! Case inputs on any model parameter (issue 20): the names of `[[input]] parameter`, their
//! targets, how a value is written into the scenario, the errors, and the identity of the
//! existing cases.

use pulsescope::network::{Outlet, Stiffness};
use pulsescope::study::case::{self, Parameter, Setting};
use pulsescope::study::sample::scenario_at;
use pulsescope::study::Study;
use pulsescope::units::PA_PER_MMHG;

/// The FNV-1a 64 hashes of the built-in case texts and the study ids of their default levels,
/// as main computed them before issue 20 (`fnv1a64(text)`, `fnv1a64(text + "\nlevel=L")`):
/// a case file written before the new inputs keeps its hash, so its store is still its own.
#[test]
fn existing_cases_keep_their_hash_and_study_id() {
    for (name, hash, id) in [
        ("inflow", 0x4f9f_55b9_dd36_4f02_u64, "c3535cabda6b2494"),
        ("proximal", 0xa39d_0f7f_0974_a39e, "e25d214af8370a08"),
        ("proximal-distal", 0x8a28_9c44_5049_3090, "7ba6640ec3310835"),
    ] {
        let c = case::resolve(name).expect("builtin case");
        assert_eq!(c.hash, hash, "{name}");
        assert!(
            c.inputs
                .iter()
                .all(|i| !matches!(i.parameter, Parameter::Setting(_))),
            "{name}: the paper's inputs stay the paper's parameters"
        );
        let study = Study::new(c, None).expect("study");
        assert_eq!(study.id.to_string(), id, "{name}");
    }
}

fn case_with(inputs: &str) -> Result<case::Case, String> {
    let text = format!(
        "name = \"t\"\nnetwork = \"network55\"\n[grid]\nlevel = 2\n[pce]\norder = 2\n{inputs}"
    );
    case::parse(&text, "t.toml", None).map_err(|e| e.to_string())
}

/// A terminal artery id of network55 with an RCR outlet, and its outlet.
fn terminal(c: &case::Case) -> (u32, Outlet) {
    let net = &c.scenario.network;
    let (v, o) = net.outlets[0].clone();
    (net.vessels[v].id, o)
}

/// Each vessel factor multiplies what its docs say, on its target only (exact up to one
/// rounding: the factor is one multiplication).
#[test]
fn vessel_factors_scale_their_target() {
    let c = case_with(
        "[[input]]\nname = \"b\"\nparameter = \"beta_factor\"\ngroup = \"aorta\"\nmin = 0.8\nmax = 1.2\n\
         [[input]]\nname = \"r\"\nparameter = \"radius_factor\"\nartery = 7\nmin = 0.9\nmax = 1.1\n\
         [[input]]\nname = \"l\"\nparameter = \"length_factor\"\nall = true\nmin = 0.9\nmax = 1.1\n\
         [[input]]\nname = \"c\"\nparameter = \"c0_factor\"\nartery = 7\nmin = 0.9\nmax = 1.1\n",
    )
    .expect("case");
    let nominal = &c.scenario.network;
    let sc = scenario_at(&c, &[1.1, 1.05, 0.95, 1.02]).expect("scenario");
    let aorta = nominal.group_vessels("aorta").expect("aorta group");
    let rho = nominal.blood.rho;
    for (k, (v0, v1)) in nominal.vessels.iter().zip(&sc.network.vessels).enumerate() {
        let rel = |a: f64, b: f64| ((a - b) / b).abs();
        assert!(
            rel(v1.length_m, 0.95 * v0.length_m) < 1e-15,
            "length of {}",
            v0.id
        );
        let mid0 = 0.5 * v0.length_m;
        let mid1 = 0.5 * v1.length_m;
        let (b0, b1) = (v0.stiffness.beta_at(mid0), v1.stiffness.beta_at(mid1));
        let fb =
            if aorta.contains(&k) { 1.1 } else { 1.0 } * if v0.id == 7 { 1.02 * 1.02 } else { 1.0 };
        assert!(
            rel(b1, fb * b0) < 1e-14,
            "beta of {}: {b1} vs {}",
            v0.id,
            fb * b0
        );
        let fa = if v0.id == 7 { 1.05 * 1.05 } else { 1.0 };
        assert!(
            rel(v1.a0_in_m2, fa * v0.a0_in_m2) < 1e-15,
            "A0 of {}",
            v0.id
        );
        if v0.id == 7 {
            // c0 ~ sqrt(beta) A0^(1/4): the c0 factor and the radius factor (beta kept).
            let c0 = v0.c0_at(mid0, rho) * 1.02 * 1.05f64.sqrt();
            assert!(rel(v1.c0_at(mid1, rho), c0) < 1e-12);
        }
    }
}

/// Outlet factors: R1 + R2 times x with R1 kept (r_total_factor), C times x, and the total
/// compliance and venous pressure set as given (exact to rounding, 1e-13).
#[test]
fn outlet_and_network_settings_are_written() {
    let c0 =
        case_with("[[input]]\nname = \"x\"\nparameter = \"inflow_scale\"\nmin = 0.9\nmax = 1.1\n")
            .expect("case");
    let (id, _) = terminal(&c0);
    let c = case_with(&format!(
        "[[input]]\nname = \"R\"\nparameter = \"r_total_factor\"\nall = true\nmin = 0.95\nmax = 1.3\n\
         [[input]]\nname = \"C\"\nparameter = \"c_factor\"\nartery = {id}\nmin = 0.5\nmax = 1.5\n\
         [[input]]\nname = \"Cp\"\nparameter = \"peripheral_compliance_ml_mmhg\"\nmin = 0.3\nmax = 0.7\n\
         [[input]]\nname = \"pv\"\nparameter = \"p_venous_mmhg\"\nmin = 0\nmax = 10\n\
         [[input]]\nname = \"mu\"\nparameter = \"blood_viscosity_mpa_s\"\nmin = 3\nmax = 5\n\
         [[input]]\nname = \"rho\"\nparameter = \"blood_density_kg_m3\"\nmin = 1000\nmax = 1100\n"
    ))
    .expect("case");
    let sc = scenario_at(&c, &[1.2, 1.4, 0.6, 7.5, 4.5, 1060.0]).expect("scenario");
    let net = &sc.network;
    for ((_, o0), (_, o1)) in c.scenario.network.outlets.iter().zip(&net.outlets) {
        if let (
            Outlet::Windkessel { r1, r2, .. },
            Outlet::Windkessel {
                r1: s1,
                r2: s2,
                p_venous,
                ..
            },
        ) = (o0, o1)
        {
            assert_eq!(r1, s1, "R1 kept");
            assert!(((s1 + s2) / (1.2 * (r1 + r2)) - 1.0).abs() < 1e-13);
            assert!((p_venous - 7.5 * PA_PER_MMHG).abs() < 1e-9);
        } else {
            panic!("network55's outlets are RCR windkessels");
        }
    }
    let total_ml_mmhg = net.peripheral_compliance() * PA_PER_MMHG * 1e6;
    assert!((total_ml_mmhg - 0.6).abs() < 1e-13, "{total_ml_mmhg}");
    assert!((net.blood.mu - 4.5e-3).abs() < 1e-18);
    assert_eq!(net.blood.rho, 1060.0);
}

/// The errors name the file, the field, the value and what is allowed; ranges that make a run
/// impossible are refused before any run.
#[test]
fn bad_setting_inputs_are_refused_with_names() {
    let cases = [
        (
            "[[input]]\nname = \"b\"\nparameter = \"beta_factor\"\ngroup = \"legs\"\nmin = 0.8\nmax = 1.2\n",
            &["t.toml", "input[0].group", "\"legs\"", "aorta"][..],
        ),
        (
            "[[input]]\nname = \"b\"\nparameter = \"beta_factor\"\nmin = 0.8\nmax = 1.2\n",
            &["input[0].artery", "all = true"][..],
        ),
        (
            "[[input]]\nname = \"b\"\nparameter = \"r1_factor\"\nartery = 1\nmin = 0.8\nmax = 1.2\n",
            &["input[0].artery", "artery = 1", "terminal"][..],
        ),
        (
            "[[input]]\nname = \"b\"\nparameter = \"r_total_factor\"\nall = true\nmin = 0.05\nmax = 1.2\n",
            &["input[0].min", "0.05", "R1 / (R1 + R2)"][..],
        ),
        (
            "[[input]]\nname = \"b\"\nparameter = \"c_factor\"\nall = true\nmin = -0.5\nmax = 1.2\n",
            &["input[0].min", "-0.5", "> 0"][..],
        ),
        (
            "[[input]]\nname = \"b\"\nparameter = \"blood_density_kg_m3\"\nall = true\nmin = 1000\nmax = 1100\n",
            &["input[0].all", "no target"][..],
        ),
        (
            "[[input]]\nname = \"b\"\nparameter = \"inflow_shift_s\"\nmin = 0\nmax = 0.1\n",
            &["input[0].parameter", "inflow_shift_s", "table or a Fourier"][..],
        ),
        (
            "[[input]]\nname = \"b\"\nparameter = \"stiffness\"\nmin = 0\nmax = 0.1\n",
            &["input[0].parameter", "\"stiffness\"", "beta_factor", "inflow_shift_s"][..],
        ),
    ];
    for (inputs, needles) in cases {
        let e = case_with(inputs).expect_err("refused");
        for n in needles {
            assert!(e.contains(n), "`{n}` not in: {e}");
        }
    }
}

/// A setting reaches the scan's and the predictor's list of inputs by name (they read the
/// case's inputs), and its unit is the setting's.
#[test]
fn setting_inputs_carry_their_unit() {
    let c = case_with(
        "[[input]]\nname = \"mu\"\nparameter = \"blood_viscosity_mpa_s\"\nmin = 3\nmax = 5\n",
    )
    .expect("case");
    assert_eq!(c.inputs[0].parameter.unit(), "mPa s");
    assert!(matches!(
        c.inputs[0].parameter,
        Parameter::Setting(Setting::BloodViscosity)
    ));
}

/// A field on beta writes beta itself (a table), and its mean at xi = 0 reproduces the
/// nominal network's beta on average over each artery (the `nominal` mean profile).
#[test]
fn a_field_on_beta_writes_beta() {
    let c = case_with(
        "[[input]]\nname = \"xi1\"\nparameter = \"kl_mode\"\nmode = 1\n\
         [field]\nquantity = \"beta\"\narteries = [1, 2]\nsigma_start_percent = 10\n\
         sigma_end_percent = 10\ncorrelation_length_m = 0.05\nmodes = 1\n",
    )
    .expect("case");
    let sc = scenario_at(&c, &[0.0]).expect("scenario");
    let v = &sc.network.vessels[0];
    let Stiffness::Table { x_m, beta } = &v.stiffness else {
        panic!("a table");
    };
    // Trapezoid mean of the piecewise-linear table against the nominal uniform beta.
    let mut m = 0.0;
    for k in 0..x_m.len() - 1 {
        m += 0.5 * (beta[k] + beta[k + 1]) * (x_m[k + 1] - x_m[k]);
    }
    m /= v.length_m;
    let b0 = c.scenario.network.vessels[0].stiffness.beta_at(0.0);
    assert!((m / b0 - 1.0).abs() < 1e-9, "{m} vs {b0}");
    let e = case_with(
        "[[input]]\nname = \"xi1\"\nparameter = \"kl_mode\"\nmode = 1\n\
         [field]\nquantity = \"a0\"\narteries = [1]\nsigma_start_percent = 10\n\
         sigma_end_percent = 10\ncorrelation_length_m = 0.05\nmodes = 1\n",
    )
    .expect_err("a0 field refused")
    .to_string();
    assert!(e.contains("field.quantity") && e.contains("\"a0\""), "{e}");
}

/// The five families in a case file, and their errors (field, value, what is allowed).
#[test]
fn distributions_in_case_files() {
    let c = case_with(
        "[[input]]\nname = \"a\"\nparameter = \"beta_factor\"\nall = true\ndistribution = \"lognormal\"\nmean = 1\nstd = 0.1\n\
         [[input]]\nname = \"b\"\nparameter = \"r_total_factor\"\nall = true\ndistribution = \"normal\"\nmean = 1\nstd = 0.05\n\
         [[input]]\nname = \"c\"\nparameter = \"c_factor\"\nall = true\ndistribution = \"truncated_normal\"\nmean = 1\nstd = 0.3\nmin = 0.5\nmax = 1.5\n\
         [[input]]\nname = \"d\"\nparameter = \"inflow_scale\"\ndistribution = \"beta\"\nshape_a = 2\nshape_b = 3\nmin = 0.8\nmax = 1.2\n",
    )
    .expect("case");
    let fam: Vec<&str> = c.inputs.iter().map(|i| i.distribution.family()).collect();
    assert_eq!(fam, ["lognormal", "normal", "truncated_normal", "beta"]);
    // Lognormal with mean 1, std 0.1 (of X): the closed-form moments give them back (1e-14).
    let d = c.inputs[0].distribution;
    assert!((d.mean() - 1.0).abs() < 1e-14 && (d.std() - 0.1).abs() < 1e-14);
    let bad = [
        (
            "distribution = \"gamma\"\nmean = 1\nstd = 0.1",
            &["input[0].distribution", "\"gamma\"", "truncated_normal"][..],
        ),
        (
            "distribution = \"normal\"\nmean = 1",
            &["input[0].std", "mean + std"][..],
        ),
        (
            "distribution = \"normal\"\nmean = 1\nstd = 0.1\nmin = 0.5",
            &["input[0].min", "no min for a normal"][..],
        ),
        (
            "distribution = \"beta\"\nshape_a = -1\nshape_b = 2\nmin = 0.5\nmax = 1.5",
            &["input[0].shape_a", "-1"][..],
        ),
        (
            "mean = 1\nstd = 0.1\nshape_a = 2",
            &["input[0].shape_a", "beta"][..],
        ),
        // A normal factor whose grid reaches below 0 (mean - 4.29 std < 0) is refused.
        (
            "distribution = \"normal\"\nmean = 1\nstd = 0.3",
            &["input[0]", "> 0 at every grid point"][..],
        ),
    ];
    for (dist, needles) in bad {
        let e = case_with(&format!(
            "[[input]]\nname = \"a\"\nparameter = \"beta_factor\"\nall = true\n{dist}\n"
        ))
        .expect_err("refused");
        for n in needles {
            assert!(e.contains(n), "`{n}` not in: {e}");
        }
    }
}

/// The ten-input example case ships and loads: ten inputs, five of them settings, the grid
/// size of a 10-dimensional Gauss-Patterson sparse grid (level 3: the points whose node levels
/// k_j have sum (k_j - 1) <= 2, with 1, 2, 4 new nodes at levels 1, 2, 3:
/// 1 + 2 d + 4 d + 4 d (d - 1) / 2 = 241 for d = 10).
#[test]
fn ten_input_example_case_loads() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/presets/cases/limbs10.toml");
    let c = case::resolve(path).expect("limbs10 case");
    assert_eq!(c.dim(), 10);
    let settings = c
        .inputs
        .iter()
        .filter(|i| matches!(i.parameter, Parameter::Setting(_)))
        .count();
    assert_eq!(settings, 7);
    let n = pulsescope::uq::SparseGrid::count(10, 3, pulsescope::uq::Rule::GaussPatterson);
    assert_eq!(n, 241);
    Study::new(c, None).expect("study binds");
}
