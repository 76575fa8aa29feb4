//! Cardiac inflow models: the Stevens-type pulse (SPEC section 2), the benchmarks' Fourier
//! series against their published 1 ms samples, and periodic tables.

use pulsescope::inflow::{Inflow, InflowError, Stevens, Table};
use pulsescope::preset;

const ML: f64 = 1e-6;

/// Periodic trapezoid rule: spectrally accurate for a smooth periodic integrand. The Stevens
/// pulse sin^13(pi s/T) cos(pi s/T - phi) has 12 continuous derivatives across the cycle
/// boundary, so 2^16 points are far beyond what 1e-10 needs.
fn cycle_mean(f: impl Fn(f64) -> f64, period: f64, n: usize) -> f64 {
    let h = period / n as f64;
    (0..n).map(|i| f(i as f64 * h)).sum::<f64>() / n as f64
}

fn paper_inflow() -> Stevens {
    Stevens::new(0.86, 100.0 * ML, 650.0 * ML, 13).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn stevens_mean_is_qmean() {
    // Reference: the mean-preserving K of SPEC section 2; tolerance 1e-10 relative.
    for &(t, qm, qx) in &[
        (0.86, 100.0, 650.0),
        (0.86 * 0.8, 90.0, 715.0),
        (0.86 * 1.2, 110.0, 585.0),
    ] {
        let s = Stevens::new(t, qm * ML, qx * ML, 13).unwrap_or_else(|e| panic!("{e}"));
        let mean = cycle_mean(|x| s.flow(x), t, 1 << 16);
        assert!(
            (mean / (qm * ML) - 1.0).abs() < 1e-10,
            "T = {t}: mean {mean} vs {qm} ml/s"
        );
        assert_eq!(Inflow::Stevens(s).mean(), qm * ML);
    }
}

#[test]
fn stevens_peak_is_qmax() {
    let s = paper_inflow();
    let peak = s.flow(s.peak_time());
    assert!((peak / (650.0 * ML) - 1.0).abs() < 1e-9, "peak {peak}");
    // No sample of a dense scan exceeds the analytic peak.
    let n = 200_000;
    let max = (0..n)
        .map(|i| s.flow(0.86 * i as f64 / n as f64))
        .fold(f64::MIN, f64::max);
    assert!(max <= peak * (1.0 + 1e-12), "{max} > {peak}");
    assert!((max / peak - 1.0).abs() < 1e-6);
}

#[test]
fn stevens_paper_values() {
    // SPEC section 2: phi about 0.25 and a small late-systolic back-flow of about -100 ml/s.
    // Our bisection gives phi = 0.25135 rad; the minimum is -98.8 ml/s at t = 0.545 s
    // (values checked independently with a Python transcription of the formula).
    let s = paper_inflow();
    assert!((0.245..0.255).contains(&s.phi), "phi = {}", s.phi);
    let n = 100_000;
    let (tmin, qmin) = (0..n)
        .map(|i| {
            let t = 0.86 * i as f64 / n as f64;
            (t, s.flow(t))
        })
        .fold((0.0, f64::MAX), |a, b| if b.1 < a.1 { b } else { a });
    assert!(
        (-105.0 * ML..-95.0 * ML).contains(&qmin),
        "min {} ml/s",
        qmin / ML
    );
    assert!((0.52..0.57).contains(&tmin), "t_min = {tmin}");
    // Periodic, zero at the start of each cycle; the peak phase
    // theta* = (phi + acos(-(n-1)/(n+1) cos phi))/2 = 1.4010 rad, i.e. t* = 0.3835 s.
    assert_eq!(s.flow(0.0), 0.0);
    assert!((s.flow(0.3) - s.flow(0.3 + 3.0 * 0.86)).abs() < 1e-15);
    assert!((0.383..0.384).contains(&s.peak_time()), "{}", s.peak_time());
}

#[test]
fn stevens_without_phase_is_rejected() {
    // The smallest reachable ratio Qmax/Qmean at n = 13 (phi = pi/2) is 4.7739.
    match Stevens::new(0.86, 100.0 * ML, 450.0 * ML, 13) {
        Err(InflowError::NoPhase {
            ratio, min_ratio, ..
        }) => {
            assert!((ratio - 4.5).abs() < 1e-12);
            assert!(
                (min_ratio - 4.773_892_773_892_77).abs() < 1e-9,
                "{min_ratio}"
            );
        }
        other => panic!("expected NoPhase, got {other:?}"),
    }
    assert!(Stevens::new(0.86, 100.0 * ML, 480.0 * ML, 13).is_ok());
    assert!(matches!(
        Stevens::new(0.0, 100.0 * ML, 650.0 * ML, 13),
        Err(InflowError::OutOfRange { .. })
    ));
}

/// Parses a `time_s,Q_m3_per_s` CSV.
fn samples(csv: &str) -> Vec<(f64, f64)> {
    csv.lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let mut it = l
                .split(',')
                .map(|v| v.trim().parse::<f64>().unwrap_or(f64::NAN));
            (it.next().unwrap_or(f64::NAN), it.next().unwrap_or(f64::NAN))
        })
        .collect()
}

#[test]
fn fourier_benchmark_inflows_match_their_samples() {
    // Reference: the 1 ms samples of each series in the shared benchmark data (copied into
    // presets/benchmarks/*/inflow_fourier_sampled_1ms.csv), written with 10 significant
    // digits. Tolerance: 1e-9 relative to each sample (the rounding of the file is 5e-10),
    // plus 1e-12 of the peak flow for the samples next to a zero crossing.
    for case in [
        "boileau-aortic-bifurcation",
        "boileau-common-carotid",
        "boileau-upper-thoracic-aorta",
    ] {
        let s = preset::load_builtin(case).unwrap_or_else(|e| panic!("{e}"));
        assert!(matches!(s.inflow, Inflow::Fourier(_)), "{case}");
        let csv = preset::benchmark_inflow_samples(case).unwrap_or_default();
        let pts = samples(csv);
        assert!(pts.len() > 900, "{case}");
        let qpeak = pts.iter().map(|p| p.1.abs()).fold(0.0, f64::max);
        let mut worst: f64 = 0.0;
        for &(t, q) in &pts {
            let ours = s.inflow.flow(t);
            let err = (ours - q).abs();
            assert!(
                err <= 1e-9 * q.abs() + 1e-12 * qpeak,
                "{case}: t = {t}: {ours} vs {q}"
            );
            worst = worst.max(err / q.abs().max(1e-300));
        }
        assert!(worst < 1e-9, "{case}: worst relative error {worst}");
    }
}

#[test]
fn tables_interpolate_and_wrap() {
    // Samples at 0 and 0.5 s, period 1 s: linear inside, and from the last sample back to the
    // first one of the next cycle over [0.5, 1].
    let tb =
        Table::new(vec![0.0, 0.5], vec![0.0, 1.0], Some(1.0)).unwrap_or_else(|e| panic!("{e}"));
    let close = |a: f64, b: f64| (a - b).abs() < 1e-15;
    assert!(close(tb.flow(0.25), 0.5));
    assert!(close(tb.flow(0.5), 1.0));
    assert!(close(tb.flow(0.75), 0.5));
    assert!(close(tb.flow(1.25), 0.5));
    assert!(close(tb.flow(-0.25), 0.5));
    assert!(close(tb.flow(7.0), 0.0));
    // First sample after 0: the wrap interval runs from the last sample to t0 + T.
    let tb =
        Table::new(vec![0.1, 0.6], vec![0.0, 1.0], Some(1.0)).unwrap_or_else(|e| panic!("{e}"));
    assert!(close(tb.flow(0.05), 0.1), "{}", tb.flow(0.05));
    assert!(close(tb.flow(0.85), 0.5), "{}", tb.flow(0.85));
    assert!(close(tb.flow(1.35), 0.5));
    // The period defaults to the last sample time.
    let tb = Table::new(vec![0.0, 0.5, 1.0], vec![1.0, 3.0, 1.0], None)
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(tb.period_s, 1.0);
    let inflow = Inflow::Table(tb);
    // Exact mean of the triangle: 2; the 4096-point midpoint sum is exact for it too.
    assert!((inflow.mean() - 2.0).abs() < 1e-12);
    assert!(close(inflow.flow(1.25), 2.0));

    assert!(matches!(
        Table::new(vec![0.0, 0.5, 0.5], vec![0.0, 1.0, 2.0], None),
        Err(InflowError::Table(_))
    ));
    assert!(matches!(
        Table::new(vec![0.0, 0.5], vec![0.0], None),
        Err(InflowError::Table(_))
    ));
    assert!(matches!(
        Table::new(vec![0.0, 0.5], vec![0.0, 1.0], Some(0.4)),
        Err(InflowError::Table(_))
    ));
}

#[test]
fn adan56_table_inflow() {
    // openBF's 22-point ADAN56 inlet, T = 1 s; the exact mean of the piecewise-linear curve is
    // 1.1290134e-4 m^3/s (trapezoid sum printed by tools/gen_presets.py).
    let s = preset::load_builtin("adan56").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.inflow.period(), 1.0);
    assert!((s.inflow.mean() / 1.129_013_385_638_5e-4 - 1.0).abs() < 1e-4);
    // At a sample time the table returns the sample (t = 0.128492 s, 5.72734e-4 m^3/s).
    assert!((s.inflow.flow(0.128492) - 5.72734e-4).abs() < 1e-15);
}
