//! Non-intrusive uncertainty quantification (SPEC §3, §4).
