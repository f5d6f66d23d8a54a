//! The scenario's numbers beyond the ideal fluid (MODEL.md's last section): the
//! damper, the track, the rotor, the drag and the rotor's initial state, each
//! named by its full path (their bare names, `c`, `k`, `J`, would be ambiguous),
//! and the gaits' four numbers. Sweeps and links name them by these paths.

use crate::sim::FieldError;
use crate::sim::model::additions::{Gait, RotorDrive};
use crate::sim::model::field::{Field, FieldId, Group, Meta};
use crate::sim::model::limits::{Allowed, Range};
use crate::sim::scenario::{Mode, Scenario};

/// A number of [`EXTRA`] by its place.
pub type ExtraId = FieldId<Scenario>;

/// A number of a [`Gait`] (of the mass's or the rotor's) by its place in [`GAIT`].
pub type GaitId = FieldId<Gait>;

const fn meta(name: &'static str, group: Group, allowed: Allowed, unit: &'static str, doc: &'static str) -> Meta {
    Meta { name, label: name, group, allowed, slider: None, log: false, unit, doc }
}

/// One entry: `entry!("params.c", "damper c", (0.0, 2.0, false), Mass, NonNegative,
/// "…", "…", params.c)`: its path, its slider's label, range and whether the
/// slider is logarithmic, its group, what it accepts, unit, doc and place.
macro_rules! entry {
    ($name:expr, $label:expr, ($lo:expr, $hi:expr, $log:expr), $group:ident, $allowed:ident, $unit:expr, $doc:expr, $($path:tt)+) => {
        Field::<Scenario> {
            meta: Meta {
                label: $label,
                slider: Some(Range::new($lo, $hi)),
                log: $log,
                ..meta($name, Group::$group, Allowed::$allowed, $unit, $doc)
            },
            get: |s| s.$($path)+,
            set: |s, v| s.$($path)+ = v,
        }
    };
}

/// The numbers beyond the ideal fluid, by their full paths. All default to 0.
pub const EXTRA: &[Field<Scenario>] = &[
    entry!(
        "params.c",
        "damper c",
        (0.0, 2.0, false),
        Mass,
        NonNegative,
        "force·time/length",
        "Damper on the mass's spring (a free mass only)",
        params.c
    ),
    entry!(
        "params.track.along",
        "track d1",
        (-3.0, 3.0, false),
        Mass,
        Signed,
        "length",
        "The mass's track: its origin d1 along the blade",
        params.track.along
    ),
    entry!(
        "params.track.across",
        "track d2",
        (-3.0, 3.0, false),
        Mass,
        Signed,
        "length",
        "The track's origin d2 across the blade",
        params.track.across
    ),
    entry!(
        "params.track.angle",
        "track β",
        (-std::f64::consts::PI, std::f64::consts::PI, false),
        Mass,
        Angle,
        "rad",
        "The track's angle beta from the blade",
        params.track.angle
    ),
    entry!(
        "params.rotor.J",
        "rotor J",
        (0.0, 1.0, true),
        Rotor,
        ZeroOrPositive,
        "mass·length²",
        "The rotor's moment of inertia J_r (0: no rotor)",
        params.rotor.J
    ),
    entry!(
        "params.rotor.k",
        "rotor k",
        (0.0, 10.0, true),
        Rotor,
        NonNegative,
        "torque/rad",
        "The rotor's torsion spring k_psi (acts always)",
        params.rotor.k
    ),
    entry!(
        "params.rotor.c",
        "rotor c",
        (0.0, 1.0, true),
        Rotor,
        NonNegative,
        "torque·time/rad",
        "The rotor's bearing damper c_psi (a free or torque-driven rotor)",
        params.rotor.c
    ),
    entry!(
        "params.drag.linear[0]",
        "drag ω",
        (0.0, 2.0, false),
        Fluid,
        NonNegative,
        "torque·time",
        "Linear drag on the turning rate at the centroid",
        params.drag.linear[0]
    ),
    entry!(
        "params.drag.linear[1]",
        "drag f1",
        (0.0, 2.0, false),
        Fluid,
        NonNegative,
        "force·time/length",
        "Linear drag along the body axis f1",
        params.drag.linear[1]
    ),
    entry!(
        "params.drag.linear[2]",
        "drag f2",
        (0.0, 2.0, false),
        Fluid,
        NonNegative,
        "force·time/length",
        "Linear drag along f2",
        params.drag.linear[2]
    ),
    entry!(
        "params.drag.quadratic[0]",
        "drag² ω",
        (0.0, 2.0, false),
        Fluid,
        NonNegative,
        "torque·time²",
        "Quadratic drag on the turning rate",
        params.drag.quadratic[0]
    ),
    entry!(
        "params.drag.quadratic[1]",
        "drag² f1",
        (0.0, 2.0, false),
        Fluid,
        NonNegative,
        "force·time²/length²",
        "Quadratic drag along f1",
        params.drag.quadratic[1]
    ),
    entry!(
        "params.drag.quadratic[2]",
        "drag² f2",
        (0.0, 2.0, false),
        Fluid,
        NonNegative,
        "force·time²/length²",
        "Quadratic drag along f2",
        params.drag.quadratic[2]
    ),
    entry!(
        "initial.psi",
        "ψ0",
        (-std::f64::consts::PI, std::f64::consts::PI, false),
        Initial,
        Signed,
        "rad",
        "The rotor's angle at t = 0",
        initial.psi
    ),
    entry!(
        "initial.psi_dot",
        "ψ'0",
        (-10.0, 10.0, false),
        Initial,
        Signed,
        "rad/time",
        "The rotor's rate at t = 0 (a rate-driven rotor starts at its gait's)",
        initial.psi_dot
    ),
];

const fn gait(name: &'static str, doc: &'static str) -> Meta {
    meta(name, Group::Drive, Allowed::Signed, "as driven", doc)
}

/// A gait's numbers: `mean + amplitude sin(2 pi t / period + phase)`.
pub const GAIT: &[Field<Gait>] = &[
    Field { meta: gait("mean", "The gait's mean (its bias)"), get: |g| g.mean, set: |g, v| g.mean = v },
    Field { meta: gait("amplitude", "The gait's amplitude"), get: |g| g.amplitude, set: |g, v| g.amplitude = v },
    Field {
        meta: Meta {
            allowed: Allowed::Within(crate::sim::model::additions::PERIOD_RANGE),
            unit: "time",
            ..gait("period", "The gait's period")
        },
        get: |g| g.period,
        set: |g, v| g.period = v,
    },
    Field {
        meta: Meta { unit: "rad", ..gait("phase", "The gait's phase at t = 0") },
        get: |g| g.phase,
        set: |g, v| g.phase = v,
    },
];

pub const GAIT_PERIOD: GaitId = FieldId::named(GAIT, "period");

/// The mass's gait in `s`, if it has one.
pub fn mass_gait(s: &Scenario) -> Option<&Gait> {
    match &s.mode {
        Mode::Driven(d) => d.gait.as_ref(),
        Mode::Free => None,
    }
}

pub fn mass_gait_mut(s: &mut Scenario) -> Option<&mut Gait> {
    match &mut s.mode {
        Mode::Driven(d) => d.gait.as_mut(),
        Mode::Free => None,
    }
}

pub fn rotor_gait_mut(s: &mut Scenario) -> Option<&mut Gait> {
    match &mut s.rotor_drive {
        RotorDrive::Free => None,
        RotorDrive::Torque(g) | RotorDrive::Rate(g) => Some(g),
    }
}

/// Checks the numbers of [`EXTRA`] and the rotor's drive, naming each by its path.
pub fn validate(s: &Scenario) -> Result<(), FieldError> {
    for f in EXTRA {
        f.allowed.check((f.get)(s)).map_err(|message| FieldError::new(f.name, message))?;
    }
    if let Some(g) = s.rotor_drive.gait() {
        let path = format!("rotor_drive.{}", s.rotor_drive.kind());
        g.validate(&path)?;
        if s.params.rotor.J == 0.0 {
            return Err(FieldError::new(
                "rotor_drive",
                "drives a rotor, but there is none: params.rotor.J must be > 0 (got 0) or rotor_drive \"free\"",
            ));
        }
        if s.t_start < 0.0 {
            return Err(FieldError::new(
                "rotor_drive",
                format!("a driven rotor runs forward in time only: t_start must be 0, got {}", s.t_start),
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::scenario::presets;

    fn base() -> Scenario {
        presets::find(presets::DEFAULT_PRESET).unwrap().scenario.clone()
    }

    #[test]
    fn every_entry_reads_what_it_writes() {
        for f in EXTRA {
            let mut s = base();
            (f.set)(&mut s, 0.25);
            assert_eq!((f.get)(&s), 0.25, "{}", f.name);
            assert!(f.name.starts_with("params.") || f.name.starts_with("initial."));
        }
    }

    #[test]
    fn bad_values_name_their_path() {
        for name in ["params.c", "params.rotor.J", "params.rotor.k", "params.rotor.c", "params.drag.quadratic[1]"] {
            let mut s = base();
            let f = EXTRA.iter().find(|f| f.name == name).unwrap();
            (f.set)(&mut s, -1.0);
            assert_eq!(s.validate().unwrap_err().field, name);
        }
        let mut s = base();
        s.rotor_drive = RotorDrive::Rate(Gait { mean: 0.0, amplitude: 1.0, period: 1.0, phase: 0.0 });
        s.t_start = 0.0;
        assert_eq!(s.validate().unwrap_err().field, "rotor_drive", "no rotor");
        s.params.rotor.J = 0.1;
        assert!(s.validate().is_ok());
        if let RotorDrive::Rate(g) = &mut s.rotor_drive {
            g.period = -1.0;
        }
        assert_eq!(s.validate().unwrap_err().field, "rotor_drive.rate.period");
    }
}
