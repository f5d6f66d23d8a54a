//! "What if": the one thing a twin sleigh does differently from the running one.
//! The app runs the twin beside the sleigh; presets whose figure draws two futures
//! (fig-4.2.4, fig-4.4.2) and links carry one.

use serde::{Deserialize, Serialize};

use crate::sim::FieldError;
pub use crate::sim::model::params::ParamId;
use crate::sim::model::params::{ALPHA, PARAMS, Params};

/// The one thing the twin does differently.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Change {
    /// No fluid: eps = 0.
    FluidOff,
    /// The mass (or its target) moved by this much along the blade.
    MassMoved(f64),
    /// One parameter changed by this much (added).
    Nudge(ParamId, f64),
}

impl Change {
    /// The nudge the panel offers first: the blade's angle, by 0.1.
    pub fn default_nudge() -> Change {
        Change::Nudge(ALPHA, 0.1)
    }

    /// The twin's parameters for the main sleigh's `p`.
    pub fn params(self, p: Params) -> Params {
        match self {
            Change::FluidOff => Params { eps: 0.0, ..p },
            Change::MassMoved(_) => p,
            Change::Nudge(which, by) => {
                let mut q = p;
                let f = which.field();
                (f.set)(&mut q, (f.get)(&p) + by);
                q
            }
        }
    }

    /// How far the twin's mass sits from the main one's.
    pub fn mass_offset(self) -> f64 {
        match self {
            Change::MassMoved(d) => d,
            _ => 0.0,
        }
    }

    /// In words, for the legend and the panel.
    pub fn describe(self) -> String {
        match self {
            Change::FluidOff => "fluid off".to_string(),
            Change::MassMoved(d) => format!("mass moved by {d:+}"),
            Change::Nudge(which, by) => format!("{} {by:+}", which.name()),
        }
    }

    /// As a link's value: `fluid_off`, `mass:1`, `alpha:0.1`.
    pub fn to_link(self, num: impl Fn(f64) -> String) -> String {
        match self {
            Change::FluidOff => "fluid_off".to_string(),
            Change::MassMoved(d) => format!("mass:{}", num(d)),
            Change::Nudge(which, by) => format!("{}:{}", which.name(), num(by)),
        }
    }

    /// A link's `twin=` value (see [`Change::to_link`]); errors name the key `twin`.
    pub fn from_link(v: &str) -> Result<Change, FieldError> {
        let bad = || {
            let names: Vec<&str> = PARAMS.iter().map(|f| f.name).collect();
            FieldError::new(
                "twin",
                format!(
                    "must be none, fluid_off, mass:DR or PARAM:BY with PARAM one of {}, got {v:?}",
                    names.join(", ")
                ),
            )
        };
        if v == "fluid_off" {
            return Ok(Change::FluidOff);
        }
        let (what, by) = v.split_once(':').ok_or_else(bad)?;
        let by: f64 = by.parse().ok().filter(|b: &f64| b.is_finite()).ok_or_else(bad)?;
        match what {
            "mass" => Ok(Change::MassMoved(by)),
            name => ParamId::param(name).map(|p| Change::Nudge(p, by)).ok_or_else(bad),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn changes_round_trip_through_links_and_files() {
        let alpha = crate::sim::model::params::ALPHA;
        for c in [Change::FluidOff, Change::MassMoved(-0.5), Change::Nudge(alpha, 0.1)] {
            assert_eq!(Change::from_link(&c.to_link(|v| format!("{v:?}"))).unwrap(), c);
            let json = serde_json::to_string(&c).unwrap();
            assert_eq!(serde_json::from_str::<Change>(&json).unwrap(), c, "{json}");
        }
        assert_eq!(Change::Nudge(alpha, 0.1).params(Params::default()).alpha, 0.1);
        assert_eq!(Change::from_link("Q:1").unwrap_err().field, "twin");
        assert_eq!(Change::from_link("mass:inf").unwrap_err().field, "twin");
        assert!(serde_json::from_str::<Change>(r#"{"Nudge":["Q",1]}"#).is_err());
    }
}
