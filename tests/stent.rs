//! The stiffened-section (stent-like) set-up, preset `stent`: a straight vessel whose middle
//! third is 100x stiffer, with smooth (logistic) transitions; a half-sine flow pulse enters.
//!
//! Reference: Brault et al. (2017), §3.1.2 (after Formaggia et al. 2003): the stiff section
//! reflects part of the incoming wave, "a pressure build-up at the proximal point (P)". In
//! linear theory a step of stiffness factor k (c0 ratio sqrt(k) = 10 at equal A0) reflects a
//! pressure wave with R = (Y0 - Y1)/(Y0 + Y1) = (10 - 1)/(10 + 1) = 0.818; at P the peak
//! pressure of the stented vessel therefore exceeds that of the same vessel without a stent by
//! a large factor (incident plus reflected), while in the stent (M) the pressure moves
//! faster: its peak arrives earlier than P's reflected peak would in the plain vessel.

use pulsescope::validation::stent_peaks;

#[test]
fn the_stent_builds_up_pressure_proximally() {
    let peaks = stent_peaks().expect("stent runs");
    let (stent, plain) = (peaks.stent, peaks.plain);
    assert_eq!(stent.len(), 3);
    let (p_stent, p_plain) = (stent[0].0, plain[0].0);
    eprintln!("peak pressure at P: stent {p_stent:.1} Pa, plain {p_plain:.1} Pa");
    // Incident + reflected: at least 1 + 0.5 R of the plain vessel's peak (R = 0.818; the
    // incident and reflected peaks only partly overlap at P).
    assert!(p_stent > 1.4 * p_plain, "{p_stent} vs {p_plain}");
    // The wave crosses the stent ten times faster: the peak at D comes earlier relative to P
    // than in the plain vessel.
    let lag_stent = stent[2].1 - stent[0].1;
    let lag_plain = plain[2].1 - plain[0].1;
    assert!(lag_stent < 0.8 * lag_plain, "{lag_stent} vs {lag_plain}");
}
