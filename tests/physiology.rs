//! The operating summary of `analysis::physiology` against analytic references.
//!
//! - Diameter: the tube law `p = p_ext + beta (sqrt(A) - sqrt(A0))` (Sherwin et al. 2003, §2)
//!   read backwards: the area of the returned diameter must give back the pressure, and at
//!   `p = p_ext` the diameter is `sqrt(4 A0 / pi)` exactly.
//! - Compliance of one uniform vessel: `L dA/dp`, against a central difference of its volume
//!   `L A(p)`; of a tapered vessel, against a fine trapezoid rule of `2 sqrt(A(p, x))/beta`.
//! - Impedance: `Z(A) = rho k A^(1/4) / A = Z0 (A/A0)^(-3/4)`, and the effective reflection
//!   coefficient `(R - Z)/(R + Z)` is the windkessel's design Rt when `A = A0`.
//! - PWV of one long uniform vessel with a non-reflecting outlet: a small smooth pulse into
//!   a vessel at rest travels at `c0 = sqrt(beta sqrt(A0)/(2 rho))` (linear theory); the
//!   foot-to-foot value between two probes 1 m apart must match it to 1 %.
//! - The tube-law scan's `network55-c0.25-rt` (tools/gen_presets.py --tube-law-scan: the former
//!   default with every terminal's effective Rt held at the table's): the run's mean effective
//!   reflection coefficient equals the table's mean Rt (tools/data) to 0.01.

mod common;

use common::{config, gaussian_pulse, single_vessel, RHO};
use pulsescope::analysis::physiology::{
    compliance_1d, diameter, effective_reflection, impedance, path_from_root, physiology,
    transit_time, vessel_compliance,
};
use pulsescope::network::{wave_speed_at_rest, Outlet, Stiffness};
use pulsescope::solver::tube_law::Wall;
use pulsescope::solver::{simulate, Probe};
use pulsescope::units::PA_PER_MMHG;
use std::path::Path;

/// The ascending aorta of the 55-artery table (Sherwin et al. 2003): A0 [m^2], beta [Pa/m].
const A0_AORTA: f64 = 5.983e-4;
const BETA_AORTA: f64 = 97.0e4;

#[test]
fn diameter_is_the_tube_law_read_backwards() {
    for p_ext in [0.0, 80.0 * PA_PER_MMHG, 95.0 * PA_PER_MMHG] {
        let wall = Wall::new(BETA_AORTA, A0_AORTA, p_ext, RHO);
        // At p_ext the tube law gives A0 exactly.
        let d0 = diameter(&wall, p_ext);
        let exact = (4.0 * A0_AORTA / std::f64::consts::PI).sqrt();
        assert!((d0 - exact).abs() < 1e-14, "{d0} vs {exact}");
        for p_mmhg in [60.0, 95.0, 140.0] {
            let p = p_mmhg * PA_PER_MMHG;
            let d = diameter(&wall, p);
            let a = std::f64::consts::PI * d * d / 4.0;
            let back = p_ext + BETA_AORTA * (a.sqrt() - A0_AORTA.sqrt());
            assert!((back - p).abs() < 1e-9 * p, "p_ext {p_ext}: {back} vs {p}");
        }
    }
}

#[test]
fn compliance_of_a_uniform_vessel_is_l_da_dp() {
    let (l, a0, beta) = (0.4, 3.0e-4, 4.0e6);
    let net = single_vessel(
        l,
        a0,
        Stiffness::Uniform(beta),
        4e-3,
        Outlet::Reflection { rt: 0.0 },
    );
    let wall = Wall::new(beta, a0, 0.0, RHO);
    for p in [0.0, 5.0e3, 12.7e3] {
        // Reference: central difference of the volume L A(p), step 1 Pa (error ~ 1e-12).
        let h = 1.0;
        let reference = l * (wall.area(p + h) - wall.area(p - h)) / (2.0 * h);
        let c = compliance_1d(&net, &[p]);
        assert!(
            (c - reference).abs() < 1e-7 * reference,
            "p = {p}: {c:e} vs {reference:e}"
        );
    }
    // At p = 0 it is the textbook A0 L / (rho c0^2).
    let c0 = wave_speed_at_rest(beta, a0, RHO);
    let at_rest = a0 * l / (RHO * c0 * c0);
    let c = compliance_1d(&net, &[0.0]);
    assert!(
        (c - at_rest).abs() < 1e-12 * at_rest,
        "{c:e} vs {at_rest:e}"
    );
}

#[test]
fn compliance_of_a_tapered_vessel_matches_a_fine_quadrature() {
    let mut net = single_vessel(
        0.3,
        4.0e-4,
        Stiffness::Uniform(1.0),
        4e-3,
        Outlet::Reflection { rt: 0.0 },
    );
    let v = &mut net.vessels[0];
    v.a0_out_m2 = 1.0e-4;
    v.stiffness = Stiffness::Table {
        x_m: vec![0.0, 0.3],
        beta: vec![2.0e6, 8.0e6],
    };
    v.p_ext_pa = 2.0e3;
    let v = &net.vessels[0];
    let p = 11.0e3;
    // Reference: trapezoid rule on 20 000 intervals of 2 sqrt(A(p, x)) / beta(x).
    let n = 20_000;
    let g = |x: f64| {
        let w = Wall::new(v.stiffness.beta_at(x), v.a0_at(x), v.p_ext_pa, RHO);
        2.0 * w.area(p).sqrt() / w.beta
    };
    let h = v.length_m / n as f64;
    let reference =
        h * (0.5 * g(0.0) + (1..n).map(|i| g(i as f64 * h)).sum::<f64>() + 0.5 * g(v.length_m));
    let c = vessel_compliance(v, p, RHO);
    assert!(
        (c - reference).abs() < 1e-6 * reference,
        "{c:e} vs {reference:e}"
    );
}

#[test]
fn impedance_and_effective_reflection_follow_the_tube_law() {
    let (l, a0, beta, rt) = (0.2, 2.0e-4, 6.0e6, 0.8);
    let z0 = RHO * wave_speed_at_rest(beta, a0, RHO) / a0;
    let r = z0 * (1.0 + rt) / (1.0 - rt);
    let outlet = Outlet::Windkessel {
        r1: z0,
        c: 1e-9,
        r2: r - z0,
        p_venous: 0.0,
    };
    let mut net = single_vessel(l, a0, Stiffness::Uniform(beta), 4e-3, outlet);
    let p_ext = 90.0 * PA_PER_MMHG;
    net.vessels[0].p_ext_pa = p_ext;
    // At the pressure where the tube law reaches A0, Z_op = Z0 and Rt_eff is the design rt.
    let at_a0 = effective_reflection(&net, &[p_ext]);
    assert!((at_a0[0].z_op - z0).abs() < 1e-12 * z0);
    assert!((at_a0[0].rt_eff - rt).abs() < 1e-12, "{}", at_a0[0].rt_eff);
    // Above it, Z = Z0 (A/A0)^(-3/4) (c grows as A^(1/4)).
    let p = p_ext + 30.0 * PA_PER_MMHG;
    let wall = Wall::new(beta, a0, p_ext, RHO);
    let ratio = wall.area(p) / a0;
    let z = impedance(&wall, p, RHO);
    let expected = z0 * ratio.powf(-0.75);
    assert!((z - expected).abs() < 1e-12 * expected, "{z} vs {expected}");
    let eff = effective_reflection(&net, &[p])[0].rt_eff;
    assert!((eff - (r - z) / (r + z)).abs() < 1e-12);
}

#[test]
fn foot_to_foot_pwv_of_a_uniform_vessel_is_c0() {
    // A 2 m vessel (c0 = 6 m/s, A0 = 3 cm^2), a Gaussian flow pulse of 1 ml/s peak (about
    // 20 Pa: linear), non-reflecting outlet, plain start at rest; probes 1 m apart.
    let (l, a0, c0) = (2.0, 3.0e-4, 6.0);
    let beta = common::beta_for_c0(c0, a0);
    let net = single_vessel(
        l,
        a0,
        Stiffness::Uniform(beta),
        1e-3,
        Outlet::Reflection { rt: 0.0 },
    );
    let inflow = gaussian_pulse(1e-6, 0.1, 0.015, 1.0);
    let mut cfg = config(3, 40.0, 2);
    cfg.init = pulsescope::solver::InitialState::Plain;
    cfg.probes = vec![
        Probe {
            vessel: 0,
            fraction: 0.25,
        },
        Probe {
            vessel: 0,
            fraction: 0.75,
        },
    ];
    let sim = simulate(&net, &inflow, &cfg).expect("run");
    let (a, b) = (&sim.probes[0], &sim.probes[1]);
    let transit = transit_time(&sim.t, &a.p, &b.p, sim.period_s).expect("feet");
    let pwv = (b.x_m - a.x_m) / transit;
    eprintln!("foot-to-foot PWV {pwv:.4} m/s, c0 {c0} m/s");
    assert!((pwv - c0).abs() < 0.01 * c0, "{pwv} vs {c0}");
    // The linear-wave value from the mean pressures: d / (tau_b - tau_a) = c(pbar) ~ c0.
    let p_op = vec![pulsescope::analysis::time_mean(&sim.t, &sim.midpoints[0].p)];
    let (sa, ta) = path_from_root(&net, 0, a.x_m, &p_op).expect("path");
    let (sb, tb) = path_from_root(&net, 0, b.x_m, &p_op).expect("path");
    assert!((sb - sa - (b.x_m - a.x_m)).abs() < 1e-12);
    let c_lin = (sb - sa) / (tb - ta);
    assert!((c_lin - c0).abs() < 1e-3 * c0, "{c_lin} vs {c0}");
}

/// The table's mean terminal Rt, from the project's copy of the data (tools/data).
fn table_mean_rt(repo: &Path) -> f64 {
    let text = std::fs::read_to_string(repo.join("tools/data/network55/arteries.csv"))
        .expect("tools/data/network55/arteries.csv");
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    let col = header.iter().position(|h| *h == "Rt").expect("Rt column");
    let rts: Vec<f64> = lines
        .filter_map(|l| l.split(',').nth(col).and_then(|v| v.parse().ok()))
        .collect();
    assert_eq!(rts.len(), 28, "28 terminals");
    rts.iter().sum::<f64>() / rts.len() as f64
}

#[test]
fn the_rt_held_scan_reading_reflects_as_the_table() {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR"));
    let out = std::env::temp_dir().join(format!("pulsescope-scan-{}", std::process::id()));
    let run = std::process::Command::new("python3")
        .current_dir(repo)
        .args(["tools/gen_presets.py", "--tube-law-scan"])
        .arg(&out)
        .output();
    let run = match run {
        Ok(r) => r,
        Err(e) if std::env::var_os("CI").is_none() => {
            eprintln!("SKIPPED: python3 not runnable here ({e})");
            return;
        }
        Err(e) => panic!("python3 tools/gen_presets.py: {e}"),
    };
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let sc = pulsescope::preset::load(&out.join("network55-c0.25-rt.toml")).expect("preset");
    let sim = simulate(&sc.network, &sc.inflow, &sc.solver).expect("run");
    let ph = physiology(&sc.network, &sim);
    let _ = std::fs::remove_dir_all(&out);
    let table = table_mean_rt(repo);
    let eff = ph.mean_effective_rt().expect("terminals");
    let mean = ph.mean_pressure / PA_PER_MMHG;
    eprintln!(
        "network55-c0.25-rt: mean effective Rt {eff:.4} (table {table:.4}), mean pressure {mean:.1} mmHg"
    );
    assert!((eff - table).abs() < 0.01, "{eff} vs {table}");
    // The venous pressure keeps the nominal mean at 95 mmHg; the run's cycle mean at the root
    // lies a few mmHg below the steady value, as in the built-in networks (91-93 mmHg).
    assert!((88.0..=97.0).contains(&mean), "{mean}");
}

#[test]
fn the_workbench_help_shows_the_nominal_summary() {
    use ratatui::backend::TestBackend;
    use ratatui::Terminal;
    let sc = pulsescope::preset::load_builtin("network55").expect("preset");
    let sim = simulate(&sc.network, &sc.inflow, &sc.solver).expect("run");
    let mut app = pulsescope::tui::fixture::app(pulsescope::tui::theme::Theme::plain());
    if let Some(mut n) = app.nominal().cloned() {
        n.physiology = Some(physiology(&sc.network, &sim));
        app.set_nominal(Box::new(n));
    }
    app.update(pulsescope::tui::Event::Input(crossterm::event::Event::Key(
        crossterm::event::KeyEvent::from(crossterm::event::KeyCode::Char('?')),
    )));
    let mut t = Terminal::new(TestBackend::new(100, 40)).expect("terminal");
    t.draw(|f| pulsescope::tui::ui::draw(f, &app))
        .expect("draw");
    let buf = t.backend().buffer().clone();
    let text: String = (0..40)
        .map(|y| (0..100).map(|x| buf[(x, y)].symbol()).collect::<String>() + "\n")
        .collect();
    // The table network's root PP (15.6 mmHg at the nominal inflow) is below the adult range.
    assert!(
        text.contains("Nominal run, root 1 Ascending Aorta"),
        "{text}"
    );
    assert!(text.contains("root PP"), "{text}");
    assert!(text.contains("adult 35-60: below"), "{text}");
    assert!(text.contains("cf-PWV, foot to foot"), "{text}");
}

/// The built-in networks of presets/README.md's operating-summary table, in its order.
const BUILTIN_NETWORKS: [&str; 7] = [
    "network55",
    "network55-paper-beta",
    "boileau-aortic-bifurcation",
    "boileau-common-carotid",
    "boileau-upper-thoracic-aorta",
    "adan56",
    "stent",
];

#[test]
fn the_presets_readme_table_is_what_the_command_prints() {
    // Reference: the block between the markers of presets/README.md; it must equal the output
    // of its documented command run now with this build (exact text).
    let repo = Path::new(env!("CARGO_MANIFEST_DIR"));
    let readme = std::fs::read_to_string(repo.join("presets/README.md")).expect("README");
    let begin = "<!-- BEGIN physiology table (generated; do not edit) -->\n";
    let start = readme.find(begin).expect("begin marker") + begin.len();
    let end = readme
        .find("<!-- END physiology table -->")
        .expect("end marker");
    let run = std::process::Command::new("python3")
        .current_dir(repo)
        .arg("tools/physiology_table.py")
        .arg(env!("CARGO_BIN_EXE_pulsescope"))
        .args(BUILTIN_NETWORKS)
        .output();
    let run = match run {
        Ok(r) => r,
        Err(e) if std::env::var_os("CI").is_none() => {
            eprintln!("SKIPPED: python3 not runnable here ({e})");
            return;
        }
        Err(e) => panic!("python3 tools/physiology_table.py: {e}"),
    };
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let fresh = String::from_utf8_lossy(&run.stdout);
    assert_eq!(
        &readme[start..end],
        fresh,
        "presets/README.md's table is stale: regenerate it with the command above it"
    );
}
