//! A number of the scenario by its table: a parameter, an initial condition or
//! the actuator's rate. Sweeps, maps, orbit diagrams, ensembles and the app's
//! menus name what they vary with it.

use crate::sim::model::additions::RotorDrive;
use crate::sim::model::field::{FieldId, Meta};
use crate::sim::model::params::{Allowed, Group, PARAMS, ParamId, Range};
use crate::sim::scenario::extra::{self, EXTRA, ExtraId, GAIT, GaitId};
use crate::sim::scenario::{INITIAL, InitialId, Mode, Scenario, WN};

/// A number of the scenario, by its table's handle.
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum Target {
    Param(ParamId),
    Initial(InitialId),
    Wn,
    /// Beyond the ideal fluid (`params.rotor.J`, `initial.psi`, …).
    Extra(ExtraId),
    /// A number of the mass's gait (`mode.driven.gait.period`).
    MassGait(GaitId),
    /// A number of the rotor's gait (`rotor_drive.rate.period`; `rate` false: torque).
    RotorGait {
        rate: bool,
        field: GaitId,
    },
}

impl std::fmt::Debug for Target {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.path())
    }
}

impl Target {
    /// A scenario path (`params.alpha`, `initial.r`, `mode.driven.wn`) or its bare
    /// key (`alpha`, `r`, `wn`: the names are unique across the tables).
    pub fn parse(name: &str) -> Option<Target> {
        if let Some(f) = FieldId::by_name(EXTRA, name) {
            return Some(Target::Extra(f));
        }
        if let Some(key) = name.strip_prefix("mode.driven.gait.") {
            return FieldId::by_name(GAIT, key).map(Target::MassGait);
        }
        for (kind, rate) in [("rotor_drive.torque.", false), ("rotor_drive.rate.", true)] {
            if let Some(key) = name.strip_prefix(kind) {
                return FieldId::by_name(GAIT, key).map(|field| Target::RotorGait { rate, field });
            }
        }
        let bare = name.strip_prefix("params.").or(name.strip_prefix("initial.")).or(name.strip_prefix("mode.driven."));
        let key = bare.unwrap_or(name);
        let p = ParamId::param(key).map(Target::Param);
        let i = InitialId::by_name(INITIAL, key).map(Target::Initial);
        let w = (key == WN.name).then_some(Target::Wn);
        let found = p.or(i).or(w)?;
        // A full path must name the right table.
        (bare.is_none() || found.path() == name).then_some(found)
    }

    /// Every number: the parameters, the initial conditions, the rate, and those
    /// beyond the ideal fluid (the gaits' numbers are not listed: they exist only
    /// where a gait drives).
    pub fn all() -> impl Iterator<Item = Target> {
        ParamId::all()
            .map(Target::Param)
            .chain(InitialId::every(INITIAL).map(Target::Initial))
            .chain([Target::Wn])
            .chain(ExtraId::every(EXTRA).map(Target::Extra))
    }

    /// Its table entry's description: name, label, group, range, slider, doc.
    pub fn meta(&self) -> Meta {
        match self {
            Target::Param(f) => f.field().meta,
            Target::Initial(f) => f.field().meta,
            Target::Wn => WN.meta,
            Target::Extra(f) => f.field().meta,
            Target::MassGait(f) | Target::RotorGait { field: f, .. } => f.field().meta,
        }
    }

    /// Its bare key, as links and the app's menus name it (`alpha`, `r`, `wn`).
    pub fn key(&self) -> &'static str {
        self.meta().name
    }

    /// What its slider says (`r0` for the initial r).
    pub fn label(&self) -> &'static str {
        self.meta().label
    }

    pub fn path(&self) -> String {
        let table = match self {
            Target::Param(_) => "params",
            Target::Initial(_) => "initial",
            Target::Wn => "mode.driven",
            Target::Extra(f) => return f.name().to_string(),
            Target::MassGait(_) => "mode.driven.gait",
            Target::RotorGait { rate: false, .. } => "rotor_drive.torque",
            Target::RotorGait { rate: true, .. } => "rotor_drive.rate",
        };
        format!("{table}.{}", self.key())
    }

    pub fn allowed(&self) -> Allowed {
        self.meta().allowed
    }

    /// Its group in the panel and its tab in the phone drawer.
    pub fn group(&self) -> Group {
        self.meta().group
    }

    /// Its slider's range, if it has one.
    pub fn slider(&self) -> Option<Range> {
        self.meta().slider
    }

    /// Its value in `s` (NaN for `wn` in free mode).
    pub fn get(&self, s: &Scenario) -> f64 {
        match self {
            Target::Param(f) => (f.field().get)(&s.params),
            Target::Initial(f) => (f.field().get)(&s.initial),
            Target::Wn => match &s.mode {
                Mode::Driven(d) => (WN.get)(d),
                Mode::Free => f64::NAN,
            },
            Target::Extra(f) => (f.field().get)(s),
            Target::MassGait(f) => extra::mass_gait(s).map_or(f64::NAN, |g| (f.field().get)(g)),
            Target::RotorGait { rate, field } => match (s.rotor_drive, rate) {
                (RotorDrive::Torque(g), false) | (RotorDrive::Rate(g), true) => (field.field().get)(&g),
                _ => f64::NAN,
            },
        }
    }

    /// Whether `s` has this number (a gait's only where that gait drives).
    pub fn applies(&self, s: &Scenario) -> bool {
        !self.get(s).is_nan()
    }

    pub fn set(&self, s: &mut Scenario, v: f64) {
        match self {
            Target::Param(f) => (f.field().set)(&mut s.params, v),
            Target::Initial(f) => (f.field().set)(&mut s.initial, v),
            Target::Wn => {
                if let Mode::Driven(d) = &mut s.mode {
                    (WN.set)(d, v);
                }
            }
            Target::Extra(f) => (f.field().set)(s, v),
            Target::MassGait(f) => {
                if let Some(g) = extra::mass_gait_mut(s) {
                    (f.field().set)(g, v);
                }
            }
            Target::RotorGait { rate, field } => {
                if matches!(s.rotor_drive, RotorDrive::Rate(_)) == *rate
                    && let Some(g) = extra::rotor_gait_mut(s)
                {
                    (field.field().set)(g, v);
                }
            }
        }
    }
}

/// Every parameter's and initial condition's name, then the rate's: what a
/// message lists when a name is none of them.
pub fn names() -> String {
    let names: Vec<&str> = PARAMS
        .iter()
        .map(|f| f.name)
        .chain(INITIAL.iter().map(|f| f.name))
        .chain([WN.name])
        .chain(EXTRA.iter().map(|f| f.name))
        .chain(["mode.driven.gait.*", "rotor_drive.torque.*", "rotor_drive.rate.*"])
        .collect();
    names.join(", ")
}
