//! The link keys beyond the ideal fluid, each named by its scenario path:
//! the numbers of `sim::scenario::extra::EXTRA` (`params.drag.linear[1]=0.85`),
//! the mass's gait `mode.driven.gait=MEAN:AMPLITUDE:PERIOD:PHASE` and the
//! rotor's drive `rotor_drive=free`, `rotor_drive=rate:MEAN:AMPLITUDE:PERIOD:PHASE`
//! (or `torque:…`). A link writes them only where they are not zero or free,
//! so every earlier link reads and writes as it did.

use super::codec::{number, shorten};
use crate::sim::FieldError;
use crate::sim::model::additions::{Gait, RotorDrive};
use crate::sim::scenario::Scenario;
use crate::sim::scenario::extra::EXTRA;

pub const GAIT_KEY: &str = "mode.driven.gait";
pub const ROTOR_KEY: &str = "rotor_drive";

/// The keys this module reads.
pub fn keys() -> impl Iterator<Item = &'static str> {
    EXTRA.iter().map(|f| f.name).chain([GAIT_KEY, ROTOR_KEY])
}

/// `MEAN:AMPLITUDE:PERIOD:PHASE`, each number named by its path under `key`.
pub fn gait(key: &str, v: &str) -> Result<Gait, FieldError> {
    let parts: Vec<&str> = v.split(':').collect();
    let [mean, amplitude, period, phase] = parts[..] else {
        return Err(FieldError::new(key, format!("must be MEAN:AMPLITUDE:PERIOD:PHASE, got {:?}", shorten(v))));
    };
    let g = Gait {
        mean: number(&format!("{key}.mean"), mean)?,
        amplitude: number(&format!("{key}.amplitude"), amplitude)?,
        period: number(&format!("{key}.period"), period)?,
        phase: number(&format!("{key}.phase"), phase)?,
    };
    g.validate(key)?;
    Ok(g)
}

/// Sets the numbers and the rotor's drive the link gives (the mass's gait goes
/// with the mode, see `parse::mode`).
pub fn read<'a>(s: &mut Scenario, get: &dyn Fn(&str) -> Option<&'a str>) -> Result<(), FieldError> {
    for f in EXTRA {
        if let Some(v) = get(f.name) {
            (f.set)(s, number(f.name, v)?);
        }
    }
    if let Some(v) = get(ROTOR_KEY) {
        s.rotor_drive = match v.split_once(':') {
            None if v == "free" => RotorDrive::Free,
            Some(("torque", g)) => RotorDrive::Torque(gait("rotor_drive.torque", g)?),
            Some(("rate", g)) => RotorDrive::Rate(gait("rotor_drive.rate", g)?),
            _ => {
                return Err(FieldError::new(
                    ROTOR_KEY,
                    format!("must be free, torque:MEAN:AMPLITUDE:PERIOD:PHASE or rate:…, got {:?}", shorten(v)),
                ));
            }
        };
    }
    Ok(())
}

pub fn gait_text(g: &Gait, num: fn(f64) -> String) -> String {
    [g.mean, g.amplitude, g.period, g.phase].map(num).join(":")
}

/// The keys to write: the numbers that are not zero, and a driven rotor.
pub fn write(s: &Scenario, q: &mut Vec<(&'static str, String)>, num: fn(f64) -> String) {
    for f in EXTRA {
        let v = (f.get)(s);
        if v != 0.0 {
            q.push((f.name, num(v)));
        }
    }
    if let Some(g) = s.rotor_drive.gait() {
        q.push((ROTOR_KEY, format!("{}:{}", s.rotor_drive.kind(), gait_text(g, num))));
    }
}

#[cfg(test)]
mod tests {
    use crate::sim::link::Link;
    use crate::sim::scenario::presets;

    #[test]
    fn the_new_keys_round_trip_by_their_paths() {
        let q = "preset=fig-4.2.1&t_start=0&mode.driven.gait=0.5:1:3:0.2&params.rotor.J=0.1&params.rotor.k=2\
                 &params.drag.linear[1]=0.85&params.track.angle=0.3&initial.psi_dot=1&rotor_drive=torque:0:0.5:3:0";
        let link = Link::from_query(q).unwrap();
        let s = &link.scenario;
        assert_eq!(s.params.rotor.J, 0.1);
        assert_eq!(s.params.drag.linear, [0.0, 0.85, 0.0]);
        assert!(matches!(&s.mode, crate::sim::Mode::Driven(d) if d.gait.is_some() && d.schedule.0.is_empty()));
        let back = Link::from_query(&link.to_query()).unwrap();
        assert_eq!(back, link);
        let rotor = Link::of_preset(presets::find(presets::ROTOR_PRESET).unwrap());
        assert!(rotor.to_query().contains("rotor_drive=rate:"), "{}", rotor.to_query());
    }

    #[test]
    fn bad_values_name_their_key() {
        let field = |q: &str| Link::from_query(q).unwrap_err().field;
        assert_eq!(field("params.rotor.J=-1"), "params.rotor.J");
        assert_eq!(field("t_start=0&mode.driven.gait=0:1:0:0"), "mode.driven.gait.period");
        assert_eq!(field("mode.driven.gait=0:1"), "mode.driven.gait");
        assert_eq!(field("rotor_drive=spin"), "rotor_drive");
        assert_eq!(field("t_start=0&rotor_drive=rate:0:1:1:0"), "rotor_drive", "no rotor");
        assert_eq!(field("schedule=0:1&mode.driven.gait=0:1:1:0"), "mode.driven.gait");
    }
}
