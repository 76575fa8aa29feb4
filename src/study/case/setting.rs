//! Model settings a case input can make uncertain beyond the paper's (T, Qmean, Qmax, c0, KL
//! modes): relative factors on arteries and outlets, whole-network values, blood properties and
//! the inflow's scale and time shift. The closed set [`Setting`] names them; [`super::apply`]
//! writes a value into a scenario.
//!
//! # Names in case files
//!
//! ```text
//! parameter              unit      target                  what the value x does
//! beta_factor            1         artery | group | all    beta <- x beta          (c0 <- sqrt(x) c0)
//! c0_factor              1         artery | group | all    c0 <- x c0              (beta <- x^2 beta)
//! a0_factor              1         artery | group | all    A0 <- x A0 at both ends, beta kept
//! radius_factor          1         artery | group | all    r0 <- x r0              (A0 <- x^2 A0)
//! length_factor          1         artery | group | all    L <- x L (beta tables stretched along)
//! r1_factor              1         outlet | group | all    R1 <- x R1 (windkessels)
//! r2_factor              1         outlet | group | all    R2 <- x R2 (windkessels)
//! r_total_factor         1         outlet | group | all    steady resistance <- x (R1 + R2), R1 kept
//! c_factor               1         outlet | group | all    C <- x C (windkessels)
//! peripheral_compliance_ml_mmhg    ml/mmHg (network)       every C <- C x / sum C
//! p_venous_mmhg          mmHg      (network)               every outlet's venous pressure <- x
//! blood_viscosity_mpa_s  mPa s     (network)               mu <- x
//! blood_density_kg_m3    kg/m^3    (network)               rho <- x (beta kept: c0 ~ rho^-1/2)
//! inflow_scale           1         (inflow)                Q(t) <- x Q(t)
//! inflow_shift_s         s         (inflow, table/Fourier) Q(t) <- Q(t - x)
//! ```
//!
//! `r_total_factor` keeps R1 (the characteristic impedance the outlet matches) and moves the
//! difference to R2, `R2' = x (R1 + R2) - R1`, so a factor below `R1 / (R1 + R2)` is refused
//! before the study starts; on a four-element windkessel the steady resistance is R2 alone and
//! on a pure resistance R itself. `r_total_factor` with `all = true` is the whole-network
//! resistance scale, `c_factor` with `all = true` the compliance scale.
//!
//! A target is one of `artery = ID` (for outlet settings: a terminal artery), `group = "NAME"`
//! (a group of the network preset; for outlet settings, its terminal arteries) or `all = true`.

use crate::network::{Network, Outlet, VesselIdx};

/// What a target names, as written in the case file.
#[derive(Clone, Debug, PartialEq)]
pub enum Scope {
    Artery(u32),
    Group(String),
    All,
}

impl Scope {
    /// The target as the file writes it (`artery = 3`, `group = "aorta"`, `all = true`).
    pub fn written(&self) -> String {
        match self {
            Scope::Artery(id) => format!("artery = {id}"),
            Scope::Group(g) => format!("group = \"{g}\""),
            Scope::All => "all = true".into(),
        }
    }
}

/// A set of arteries (vessel settings) or outlets (outlet settings).
#[derive(Clone, Debug, PartialEq)]
pub struct Target {
    pub scope: Scope,
    /// Vessel indices (vessel settings) or outlet indices into [`Network::outlets`].
    pub members: Vec<usize>,
}

/// A relative factor on the arteries of a target.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VesselFactor {
    Beta,
    C0,
    A0,
    Radius,
    Length,
}

/// A relative factor on the outlets of a target.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OutletFactor {
    R1,
    R2,
    RTotal,
    C,
}

/// A model setting an input sets (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub enum Setting {
    Vessel {
        factor: VesselFactor,
        target: Target,
    },
    Outlet {
        factor: OutletFactor,
        target: Target,
    },
    /// Total peripheral compliance [ml/mmHg], shared out in proportion to the outlets' C.
    PeripheralCompliance,
    /// Venous pressure of every outlet [mmHg].
    VenousPressure,
    /// Blood viscosity mu [mPa s].
    BloodViscosity,
    /// Blood density rho [kg/m^3].
    BloodDensity,
    /// Factor on the inflow Q(t) [1].
    InflowScale,
    /// Time shift of the inflow [s].
    InflowShift,
}

/// Which end of an input's range gives the largest run (the budget check of
/// [`crate::study::sample::check_size`]), or neither.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LargestRun {
    Low,
    High,
    Mean,
}

/// The values an input may take at every grid point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Domain {
    /// Strictly positive.
    Positive,
    /// Zero or positive.
    NonNegative,
    /// Any finite value.
    Any,
}

impl Domain {
    pub fn admits(self, x: f64) -> bool {
        match self {
            Domain::Positive => x > 0.0,
            Domain::NonNegative => x >= 0.0,
            Domain::Any => x.is_finite(),
        }
    }

    pub fn describe(self) -> &'static str {
        match self {
            Domain::Positive => "> 0",
            Domain::NonNegative => ">= 0",
            Domain::Any => "finite",
        }
    }
}

impl VesselFactor {
    pub fn name(self) -> &'static str {
        match self {
            VesselFactor::Beta => "beta_factor",
            VesselFactor::C0 => "c0_factor",
            VesselFactor::A0 => "a0_factor",
            VesselFactor::Radius => "radius_factor",
            VesselFactor::Length => "length_factor",
        }
    }

    /// Whether the factor changes the wall stiffness (and so clashes with an applied field).
    pub fn is_stiffness(self) -> bool {
        match self {
            VesselFactor::Beta | VesselFactor::C0 => true,
            VesselFactor::A0 | VesselFactor::Radius | VesselFactor::Length => false,
        }
    }
}

impl OutletFactor {
    pub fn name(self) -> &'static str {
        match self {
            OutletFactor::R1 => "r1_factor",
            OutletFactor::R2 => "r2_factor",
            OutletFactor::RTotal => "r_total_factor",
            OutletFactor::C => "c_factor",
        }
    }

    /// Why outlet `o` cannot take this factor, if it cannot.
    pub fn refuses(self, o: &Outlet) -> Option<&'static str> {
        match (self, o) {
            (_, Outlet::Reflection { .. }) => Some("a reflection outlet has no R1, R2 or C"),
            (OutletFactor::R1 | OutletFactor::R2 | OutletFactor::C, Outlet::Resistance { .. }) => {
                Some("a pure-resistance outlet has only R (use r_total_factor)")
            }
            (
                OutletFactor::R1 | OutletFactor::R2 | OutletFactor::RTotal | OutletFactor::C,
                Outlet::Windkessel { .. } | Outlet::Windkessel4 { .. },
            )
            | (OutletFactor::RTotal, Outlet::Resistance { .. }) => None,
        }
    }

    /// The smallest factor outlet `o` admits (exclusive): `R1 / (R1 + R2)` for the total
    /// resistance of a three-element windkessel (R2 must stay > 0), else 0.
    pub fn lower_limit(self, o: &Outlet) -> f64 {
        match (self, o) {
            (OutletFactor::RTotal, Outlet::Windkessel { r1, r2, .. }) => r1 / (r1 + r2),
            (
                OutletFactor::R1 | OutletFactor::R2 | OutletFactor::RTotal | OutletFactor::C,
                Outlet::Windkessel { .. }
                | Outlet::Windkessel4 { .. }
                | Outlet::Resistance { .. }
                | Outlet::Reflection { .. },
            ) => 0.0,
        }
    }
}

impl Setting {
    /// The `parameter` name in case files.
    pub fn name(&self) -> &'static str {
        match self {
            Setting::Vessel { factor, .. } => factor.name(),
            Setting::Outlet { factor, .. } => factor.name(),
            Setting::PeripheralCompliance => "peripheral_compliance_ml_mmhg",
            Setting::VenousPressure => "p_venous_mmhg",
            Setting::BloodViscosity => "blood_viscosity_mpa_s",
            Setting::BloodDensity => "blood_density_kg_m3",
            Setting::InflowScale => "inflow_scale",
            Setting::InflowShift => "inflow_shift_s",
        }
    }

    /// Unit of the values in the case file (and in the records).
    pub fn unit(&self) -> &'static str {
        match self {
            Setting::Vessel { .. } | Setting::Outlet { .. } | Setting::InflowScale => "1",
            Setting::PeripheralCompliance => "ml/mmHg",
            Setting::VenousPressure => "mmHg",
            Setting::BloodViscosity => "mPa s",
            Setting::BloodDensity => "kg/m^3",
            Setting::InflowShift => "s",
        }
    }

    /// The values the setting admits.
    pub fn domain(&self) -> Domain {
        match self {
            Setting::Vessel { .. }
            | Setting::Outlet { .. }
            | Setting::PeripheralCompliance
            | Setting::BloodViscosity
            | Setting::BloodDensity
            | Setting::InflowScale => Domain::Positive,
            Setting::VenousPressure => Domain::NonNegative,
            Setting::InflowShift => Domain::Any,
        }
    }

    /// Which end of its range makes the run largest (longer arteries, faster waves).
    pub fn largest_run(&self) -> LargestRun {
        match self {
            Setting::Vessel { .. } => LargestRun::High,
            Setting::BloodDensity => LargestRun::Low,
            Setting::Outlet { .. }
            | Setting::PeripheralCompliance
            | Setting::VenousPressure
            | Setting::BloodViscosity
            | Setting::InflowScale
            | Setting::InflowShift => LargestRun::Mean,
        }
    }

    /// The arteries whose wall stiffness or geometry it changes (for the clash with a field).
    pub fn vessels(&self) -> &[VesselIdx] {
        match self {
            Setting::Vessel { target, .. } => &target.members,
            Setting::Outlet { .. }
            | Setting::PeripheralCompliance
            | Setting::VenousPressure
            | Setting::BloodViscosity
            | Setting::BloodDensity
            | Setting::InflowScale
            | Setting::InflowShift => &[],
        }
    }
}

/// The terminal arteries of the network, as user ids (for messages).
pub fn terminal_ids(net: &Network) -> String {
    let ids: Vec<String> = net
        .outlets
        .iter()
        .map(|(v, _)| net.vessels[*v].id.to_string())
        .collect();
    ids.join(", ")
}

/// The group names of the network (for messages).
pub fn group_names(net: &Network) -> String {
    let names: Vec<&str> = net.groups.iter().map(|g| g.name.as_str()).collect();
    names.join(", ")
}
