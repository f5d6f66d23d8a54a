//! A number of the scenario by its table: a parameter, an initial condition or
//! the actuator's rate. Sweeps, maps, orbit diagrams, ensembles and the app's
//! menus name what they vary with it.

use crate::sim::model::field::Meta;
use crate::sim::model::params::{Allowed, Group, PARAMS, ParamId, Range};
use crate::sim::scenario::{INITIAL, InitialId, Mode, Scenario, WN};

/// A number of the scenario, by its table's handle.
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum Target {
    Param(ParamId),
    Initial(InitialId),
    Wn,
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
        let bare = name.strip_prefix("params.").or(name.strip_prefix("initial.")).or(name.strip_prefix("mode.driven."));
        let key = bare.unwrap_or(name);
        let p = ParamId::param(key).map(Target::Param);
        let i = InitialId::by_name(INITIAL, key).map(Target::Initial);
        let w = (key == WN.name).then_some(Target::Wn);
        let found = p.or(i).or(w)?;
        // A full path must name the right table.
        (bare.is_none() || found.path() == name).then_some(found)
    }

    /// Every number: the parameters, the initial conditions, the rate.
    pub fn all() -> impl Iterator<Item = Target> {
        ParamId::all().map(Target::Param).chain(InitialId::every(INITIAL).map(Target::Initial)).chain([Target::Wn])
    }

    /// Its table entry's description: name, label, group, range, slider, doc.
    pub fn meta(&self) -> Meta {
        match self {
            Target::Param(f) => f.field().meta,
            Target::Initial(f) => f.field().meta,
            Target::Wn => WN.meta,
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
        }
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
        }
    }
}

/// Every parameter's and initial condition's name, then the rate's: what a
/// message lists when a name is none of them.
pub fn names() -> String {
    let names: Vec<&str> =
        PARAMS.iter().map(|f| f.name).chain(INITIAL.iter().map(|f| f.name)).chain([WN.name]).collect();
    names.join(", ")
}
