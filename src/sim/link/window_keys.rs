//! The windows a link opens beside the scene — a parameter map, an orbit diagram,
//! a Poincaré section being recorded — as link keys, written and read:
//! `view=map,orbit` names the windows; `map_*` and `orbit_*` hold their choices;
//! `section=r:0:up&section_plane=p1:p2` records a section. Errors name the key.

use crate::sim::FieldError;
use crate::sim::explore::map::{Axis, MapSpec};
use crate::sim::explore::orbit::OrbitSpec;
use crate::sim::explore::section::{Crossing, SectionSpec, Surface};
use crate::sim::explore::sweep::{Observable, RunColumn, Target};
use crate::sim::link::codec::{number, shorten};
use crate::sim::scenario::Scenario;

/// The keys, in the order they are written.
pub const KEYS: [&str; 13] = [
    "view",
    "map_x",
    "map_y",
    "map_observe",
    "map_t",
    "orbit_x",
    "orbit_y",
    "orbit_surface",
    "orbit_transient",
    "orbit_count",
    "orbit_t",
    "section",
    "section_plane",
];

const MAP_KEYS: [&str; 4] = ["map_x", "map_y", "map_observe", "map_t"];
const ORBIT_KEYS: [&str; 6] = ["orbit_x", "orbit_y", "orbit_surface", "orbit_transient", "orbit_count", "orbit_t"];

/// What a link opens beside the scene.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Views {
    pub map: Option<MapSpec>,
    pub orbit: Option<OrbitSpec>,
    pub section: Option<SectionSpec>,
}

fn column(key: &str, v: &str) -> Result<RunColumn, FieldError> {
    RunColumn::parse(v).ok_or_else(|| {
        let names = crate::sim::explore::sweep::DEFAULT_OBSERVE.replace(',', ", ");
        FieldError::new(key, format!("{:?} is not a run column; one of {names}", shorten(v)))
    })
}

fn axis(key: &str, v: &str) -> Result<Axis, FieldError> {
    let parts: Vec<&str> = v.split(':').collect();
    let [name, from, to] = parts[..] else {
        return Err(FieldError::new(key, format!("must be NAME:FROM:TO, e.g. alpha:-3.14:3.14, got {:?}", shorten(v))));
    };
    let target = Target::parse(name)
        .ok_or_else(|| FieldError::new(key, format!("{:?} is not a scenario number", shorten(name))))?;
    Ok(Axis { target, from: number(key, from)?, to: number(key, to)? })
}

/// `COLUMN:VALUE`, as a surface.
fn surface(key: &str, v: &str) -> Result<Surface, FieldError> {
    let (c, value) = v
        .split_once(':')
        .ok_or_else(|| FieldError::new(key, format!("must be COLUMN:VALUE, e.g. r:0, got {:?}", shorten(v))))?;
    Ok(Surface { column: column(key, c)?, value: number(key, value)? })
}

impl Views {
    /// Appends the keys of what is open to a link's query, numbers written by `num`.
    pub fn write(&self, q: &mut Vec<(&'static str, String)>, num: fn(f64) -> String) {
        // A gait's numbers go by their path: their keys (`mean`, `period`) are
        // the mass's and the rotor's alike.
        let axis = |a: &Axis| {
            let key = match a.target {
                Target::MassGait(_) | Target::RotorGait { .. } => a.target.path(),
                t => t.key().to_string(),
            };
            format!("{key}:{}:{}", num(a.from), num(a.to))
        };
        let windows: Vec<&str> = [self.map.map(|_| "map"), self.orbit.map(|_| "orbit")].into_iter().flatten().collect();
        if !windows.is_empty() {
            q.push(("view", windows.join(",")));
        }
        if let Some(m) = &self.map {
            q.push(("map_x", axis(&m.x)));
            q.push(("map_y", axis(&m.y)));
            q.push(("map_observe", m.observe.name().into()));
            q.push(("map_t", num(m.t_end)));
        }
        if let Some(o) = &self.orbit {
            q.push(("orbit_x", axis(&o.x)));
            q.push(("orbit_y", o.y.name().into()));
            q.push(match o.phase {
                Some(phi) => ("orbit_surface", format!("phase:{}", num(phi))),
                None => ("orbit_surface", format!("{}:{}", o.surface.column.name(), num(o.surface.value))),
            });
            q.push(("orbit_transient", num(o.transient)));
            q.push(("orbit_count", o.count.to_string()));
            q.push(("orbit_t", num(o.t_end)));
        }
        if let Some(s) = &self.section {
            let surface = format!("{}:{}:{}", s.surface.column.name(), num(s.surface.value), s.direction.name());
            q.push(("section", surface));
            q.push(("section_plane", format!("{}:{}", s.x.name(), s.y.name())));
        }
    }

    /// Reads them back for scenario `s`; keys of a window the link does not open
    /// are refused, so a typo does not pass unnoticed.
    pub fn read<'a>(s: &Scenario, get: &dyn Fn(&str) -> Option<&'a str>) -> Result<Views, FieldError> {
        let windows: Vec<&str> = get("view").map(|v| v.split(',').map(str::trim).collect()).unwrap_or_default();
        if let Some(w) = windows.iter().find(|w| !["scene", "map", "orbit"].contains(w)) {
            return Err(FieldError::new(
                "view",
                format!("must be scene, map, orbit or a list (map,orbit), got {:?}", shorten(w)),
            ));
        }
        let only = |keys: &[&str], window: &str| match keys.iter().find(|k| get(k).is_some()) {
            Some(k) if !windows.contains(&window) => Err(FieldError::new(*k, format!("only with view={window}"))),
            _ => Ok(()),
        };
        only(&MAP_KEYS, "map")?;
        only(&ORBIT_KEYS, "orbit")?;
        let map = windows.contains(&"map").then(|| read_map(s, get)).transpose()?;
        let orbit = windows.contains(&"orbit").then(|| read_orbit(get)).transpose()?;
        let section = match (get("section"), get("section_plane")) {
            (None, None) => None,
            (None, Some(_)) => return Err(FieldError::new("section_plane", "only with section=COLUMN:VALUE")),
            (Some(v), plane) => Some(read_section(v, plane)?),
        };
        Ok(Views { map, orbit, section })
    }
}

/// `map_x=NAME:FROM:TO` (likewise `map_y`), `map_observe` (a sweep observable,
/// default R_limit), `map_t` (default 200).
fn read_map<'a>(s: &Scenario, get: &dyn Fn(&str) -> Option<&'a str>) -> Result<MapSpec, FieldError> {
    let needed = |key: &str| {
        get(key).ok_or_else(|| FieldError::new(key, "needed with view=map: NAME:FROM:TO, e.g. alpha:-3.14:3.14"))
    };
    let observe = match get("map_observe") {
        None => Observable::RLimit,
        Some(o) => Observable::parse_list(o).ok().filter(|l| l.len() == 1).map(|l| l[0]).ok_or_else(|| {
            let why = format!("must be one observable of `sleigh sweep --observe`, got {:?}", shorten(o));
            FieldError::new("map_observe", why)
        })?,
    };
    let t_end = get("map_t").map(|v| number("map_t", v)).transpose()?.unwrap_or(200.0);
    let spec = MapSpec { x: axis("map_x", needed("map_x")?)?, y: axis("map_y", needed("map_y")?)?, observe, t_end };
    spec.validate(s).map_err(|e| if e.field == "t-end" { FieldError::new("map_t", e.message) } else { e })?;
    Ok(spec)
}

/// `orbit_x=NAME:FROM:TO` (needed), `orbit_y` (a run column), `orbit_surface`
/// (`COLUMN:VALUE`, crossed going up, or `phase:PHI`, the stroboscopic section), `orbit_transient`, `orbit_count`,
/// `orbit_t`; the rest default to the window's defaults.
fn read_orbit<'a>(get: &dyn Fn(&str) -> Option<&'a str>) -> Result<OrbitSpec, FieldError> {
    let mut o = OrbitSpec::default();
    let x = get("orbit_x")
        .ok_or_else(|| FieldError::new("orbit_x", "needed with view=orbit: NAME:FROM:TO, e.g. k:0.2:3"))?;
    o.x = axis("orbit_x", x)?;
    if let Some(v) = get("orbit_y") {
        o.y = column("orbit_y", v)?;
    }
    if let Some(v) = get("orbit_surface") {
        match v.strip_prefix("phase:") {
            Some(phi) => o.phase = Some(number("orbit_surface", phi)?),
            None => o.surface = surface("orbit_surface", v)?,
        }
    }
    for (key, slot) in [("orbit_transient", &mut o.transient), ("orbit_t", &mut o.t_end)] {
        if let Some(v) = get(key) {
            *slot = number(key, v)?;
        }
    }
    if let Some(v) = get("orbit_count") {
        o.count = v.parse().map_err(|_| {
            FieldError::new("orbit_count", format!("must be a whole number in [1, 10000], got {:?}", shorten(v)))
        })?;
    }
    o.validate()?;
    Ok(o)
}

/// `section=COLUMN:VALUE[:up|down|both]` (default up), `section_plane=X:Y`
/// (default p1:p2).
fn read_section(v: &str, plane: Option<&str>) -> Result<SectionSpec, FieldError> {
    let mut spec = SectionSpec::default();
    let (surf, direction) = match v.matches(':').count() {
        2 => v.rsplit_once(':').map(|(s, d)| (s, Some(d))).unwrap_or((v, None)),
        _ => (v, None),
    };
    spec.surface = surface("section", surf)?;
    if let Some(d) = direction {
        spec.direction = Crossing::parse(d).ok_or_else(|| {
            FieldError::new("section", format!("the direction must be up, down or both, got {:?}", shorten(d)))
        })?;
    }
    if let Some(p) = plane {
        let (x, y) = p.split_once(':').ok_or_else(|| {
            FieldError::new("section_plane", format!("must be X:Y, e.g. p1:p2, got {:?}", shorten(p)))
        })?;
        (spec.x, spec.y) = (column("section_plane", x)?, column("section_plane", y)?);
        if spec.x == spec.y {
            return Err(FieldError::new("section_plane", "needs two different columns"));
        }
    }
    Ok(spec)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::scenario::presets;

    fn read(q: &[(&str, &str)]) -> Result<Views, FieldError> {
        let s = presets::find("fig-3.4.7").unwrap().scenario;
        Views::read(&s, &|k| q.iter().find(|(g, _)| *g == k).map(|(_, v)| *v))
    }

    #[test]
    fn orbit_and_section_read_with_defaults_and_round_trip() {
        let v = read(&[("view", "orbit"), ("orbit_x", "k:0.5:2"), ("section", "p1:0")]).unwrap();
        let o = v.orbit.unwrap();
        assert_eq!((o.x.target.key(), o.x.from, o.x.to), ("k", 0.5, 2.0));
        assert_eq!((o.y, o.count, o.t_end), (OrbitSpec::default().y, 30, 400.0));
        let sec = v.section.unwrap();
        assert_eq!((sec.surface.column, sec.surface.value, sec.direction), (RunColumn::P1, 0.0, Crossing::Up));
        let full = [
            ("view", "map,orbit"),
            ("map_x", "alpha:-1:1"),
            ("map_y", "a:-0.5:0.5"),
            ("orbit_x", "eps:0:2"),
            ("orbit_y", "r_dot"),
            ("orbit_surface", "p2:0.5"),
            ("orbit_transient", "50"),
            ("orbit_count", "12"),
            ("orbit_t", "300"),
            ("section", "r:0.25:down"),
            ("section_plane", "r_dot:p1"),
        ];
        let v = read(&full).unwrap();
        let mut q = Vec::new();
        v.write(&mut q, |x| format!("{x}"));
        let owned: Vec<(&str, String)> = q.clone();
        let again = read(&owned.iter().map(|(k, v)| (*k, v.as_str())).collect::<Vec<_>>()).unwrap();
        assert_eq!(again, v, "{q:?}");
        assert_eq!(v.section.unwrap().direction, Crossing::Down);
        assert_eq!(v.orbit.unwrap().surface.column, RunColumn::P2);
        // The stroboscopic section round-trips too.
        let strobe = read(&[("view", "orbit"), ("orbit_x", "k:0.5:2"), ("orbit_surface", "phase:1.5")]).unwrap();
        assert_eq!(strobe.orbit.unwrap().phase, Some(1.5));
        let mut q = Vec::new();
        strobe.write(&mut q, |x| format!("{x}"));
        assert!(q.contains(&("orbit_surface", "phase:1.5".to_string())), "{q:?}");
        // A gait's number across goes by its path, and reads back.
        let s = presets::find("ellipse-swimmer").unwrap().scenario;
        let get = |q: &[(&str, &str)]| Views::read(&s, &|k| q.iter().find(|(g, _)| *g == k).map(|(_, v)| *v));
        let gait = get(&[("view", "orbit"), ("orbit_x", "mode.driven.gait.amplitude:0.4:1.2")]).unwrap();
        let mut q = Vec::new();
        gait.write(&mut q, |x| format!("{x}"));
        assert!(q.contains(&("orbit_x", "mode.driven.gait.amplitude:0.4:1.2".to_string())), "{q:?}");
    }

    #[test]
    fn bad_view_keys_are_named() {
        let field = |q: &[(&str, &str)]| read(q).unwrap_err().field;
        assert_eq!(field(&[("view", "plot")]), "view");
        assert_eq!(field(&[("orbit_x", "k:0:1")]), "orbit_x", "only with view=orbit");
        assert_eq!(field(&[("view", "orbit")]), "orbit_x", "needed");
        assert_eq!(field(&[("view", "orbit"), ("orbit_x", "k:1:1")]), "orbit_x");
        assert_eq!(field(&[("view", "orbit"), ("orbit_x", "k:0:1"), ("orbit_y", "q")]), "orbit_y");
        assert_eq!(field(&[("view", "orbit"), ("orbit_x", "k:0:1"), ("orbit_count", "0")]), "orbit_count");
        assert_eq!(field(&[("view", "orbit"), ("orbit_x", "k:0:1"), ("orbit_t", "50")]), "orbit_t");
        assert_eq!(field(&[("section", "r")]), "section");
        assert_eq!(field(&[("section", "r:0:sideways")]), "section");
        assert_eq!(field(&[("section", "r:0"), ("section_plane", "p1:p1")]), "section_plane");
        assert_eq!(field(&[("section_plane", "p1:p2")]), "section_plane");
        assert_eq!(field(&[("view", "map"), ("map_x", "alpha:-1:1")]), "map_y");
    }
}
