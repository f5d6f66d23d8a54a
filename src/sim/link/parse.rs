//! A link read: [`Link::from_query`] and [`Link::open`], with the readers of
//! the mode, the schedule and the samples, and the view's checks.

use super::codec::{decode, number, shorten};
use super::window_keys::Views;
use super::{CENTER_LIMIT, Link, MAX_LESSON, MAX_QUERY, PageMode, SPEED_RANGE, View, ZOOM_RANGE, keys};
use crate::sim::FieldError;
use crate::sim::explore::ensemble::EnsembleSpec;
use crate::sim::model::actuator::Knot;
use crate::sim::model::actuator::Schedule;
use crate::sim::model::limits::Range;
use crate::sim::model::params::PARAMS;
use crate::sim::scenario::presets;
use crate::sim::scenario::whatif::Change;
use crate::sim::scenario::{Driven, Grid, INITIAL, Mode, Samples, Scenario, WN};

impl Link {
    /// Parses a query string (with or without the leading `?`). Every error names
    /// the link's key and what it allows.
    pub fn from_query(query: &str) -> Result<Self, FieldError> {
        let query = query.strip_prefix('?').unwrap_or(query);
        if query.len() > MAX_QUERY {
            return Err(FieldError::new("link", format!("at most {MAX_QUERY} characters, got {}", query.len())));
        }
        let mut given: Vec<(String, String)> = Vec::new();
        for part in query.split('&').filter(|p| !p.is_empty()) {
            let (k, v) = part.split_once('=').unwrap_or((part, ""));
            let (k, v) = (decode(k)?, decode(v)?);
            if k.is_empty() {
                return Err(FieldError::new("link", format!("a value without a key: {:?}", shorten(part))));
            }
            let keys = keys();
            if !keys.contains(&k.as_str()) {
                let shown: String = k.chars().take(40).collect();
                return Err(FieldError::new(shown, format!("not a link key; the keys are {}", keys.join(", "))));
            }
            if given.iter().any(|(g, _)| *g == k) {
                return Err(FieldError::new(k, "given twice"));
            }
            if v.is_empty() {
                return Err(FieldError::new(k, "needs a value"));
            }
            given.push((k, v));
        }
        let get = |k: &str| given.iter().find(|(g, _)| g == k).map(|(_, v)| v.as_str());

        let base = match get("preset") {
            None => Link::default(),
            Some(name) => match presets::find(name) {
                Some(p) => Link::of_preset(p),
                None => {
                    return Err(FieldError::new(
                        "preset",
                        format!("no preset is called {name:?} (`sleigh presets` lists them)"),
                    ));
                }
            },
        };
        let mut s = base.scenario.clone();
        let mut view = base.view;
        for f in PARAMS {
            if let Some(v) = get(f.name) {
                (f.set)(&mut s.params, number(f.name, v)?);
            }
        }
        if let Some(v) = get("body") {
            let body = crate::sim::model::shape::Body::from_link(v)?;
            s.params.body = crate::sim::model::shape::intern(&body).map_err(|e| FieldError::new("body", e.message))?;
            if get("A").is_none() && get("B").is_none() {
                let extent = s.params.body.shaped().map_or([s.params.A, s.params.B], |b| b.half_extent.to_array());
                (s.params.A, s.params.B) = (extent[0], extent[1]);
            }
        }
        for f in INITIAL {
            if let Some(v) = get(f.name) {
                (f.set)(&mut s.initial, number(f.name, v)?);
            }
        }
        for (k, slot) in [("t_start", &mut s.t_start), ("t_end", &mut s.t_end), ("speed", &mut view.speed)] {
            if let Some(v) = get(k) {
                *slot = number(k, v)?;
            }
        }
        if let Some(v) = get("zoom") {
            view.zoom = Some(number("zoom", v)?);
        }
        for (k, n) in [("cx", 0), ("cy", 1)] {
            if let Some(v) = get(k) {
                view.center[n] = number(k, v)?;
            }
        }
        let flag = |k: &str| match get(k) {
            None | Some("0" | "false") => Ok(false),
            Some("1" | "true") => Ok(true),
            Some(v) => Err(FieldError::new(k, format!("must be 1 or 0, got {:?}", shorten(v)))),
        };
        if get("follow").is_some() {
            view.follow = flag("follow")?;
        }
        let count = |k: &str, v: &str| match v.parse::<usize>() {
            Ok(n) if (1..=MAX_LESSON).contains(&n) => Ok(n),
            _ => {
                Err(FieldError::new(k, format!("must be a whole number from 1 to {MAX_LESSON}, got {:?}", shorten(v))))
            }
        };
        let lesson = match (get("lesson"), get("step")) {
            (None, None) => None,
            (None, Some(_)) => return Err(FieldError::new("step", "only with lesson=N")),
            (Some(l), step) => Some([count("lesson", l)?, step.map_or(Ok(1), |k| count("step", k))?]),
        };
        let page_mode = PageMode { present: flag("present")?, embed: flag("embed")?, lesson };
        s.mode = mode(&s, get("mode"), get(WN.name), get("schedule"), get(super::beyond::GAIT_KEY))?;
        super::beyond::read(&mut s, &get)?;
        let twin = match get("twin") {
            None => base.twin,
            Some("none") => None,
            Some(v) => Some(Change::from_link(v)?),
        };
        if let Some(v) = get("samples") {
            s.samples = samples(v)?;
        }
        s.validate().map_err(link_field)?;
        view_ok(&view)?;
        let views = Views::read(&s, &get)?;
        let ensemble = match (get("ensemble"), get("spread")) {
            (None, None) => None,
            (None, Some(_)) => return Err(FieldError::new("spread", "only with ensemble=N")),
            (Some(n), spread) => {
                let n = n.parse::<usize>().map_err(|_| {
                    FieldError::new("ensemble", format!("must be a whole number of members, got {:?}", shorten(n)))
                })?;
                let mut e = EnsembleSpec { n, ..EnsembleSpec::default() };
                if let Some(v) = spread {
                    e.spread = EnsembleSpec::spread_from_link(v)?;
                }
                e.validate()?;
                Some(e)
            }
        };
        let preset = base.preset.filter(|name| presets::find(name).is_some_and(|p| p.scenario == s));
        Ok(Link { scenario: s, preset, twin, views, ensemble, view, page_mode })
    }

    /// What opening a link gives: the link, or the default and why the link was
    /// refused (shown to the user; the page never opens blank).
    pub fn open(query: &str) -> (Link, Option<FieldError>) {
        match Self::from_query(query) {
            Ok(link) => (link, None),
            Err(e) => (Link::default(), Some(e)),
        }
    }
}

/// The mode from `mode`, `wn` and `schedule`: giving either of the latter means
/// driven; what is left out comes from the base scenario.
fn mode(
    s: &Scenario,
    mode: Option<&str>,
    wn: Option<&str>,
    schedule: Option<&str>,
    gait: Option<&str>,
) -> Result<Mode, FieldError> {
    let driven = match mode {
        None => matches!(s.mode, Mode::Driven(_)) || wn.is_some() || schedule.is_some() || gait.is_some(),
        Some("free") => false,
        Some("driven") => true,
        Some(other) => {
            return Err(FieldError::new("mode", format!("must be free or driven, got {:?}", shorten(other))));
        }
    };
    if !driven {
        for (k, v) in [(WN.name, wn), ("schedule", schedule), (super::beyond::GAIT_KEY, gait)] {
            if v.is_some() {
                return Err(FieldError::new(k, "only with mode=driven"));
            }
        }
        return Ok(Mode::Free);
    }
    let (base_wn, base_schedule, base_gait) = match &s.mode {
        Mode::Driven(d) => (d.wn, d.schedule.clone(), d.gait),
        Mode::Free => (presets::PRESET_WN, Schedule::constant(s.initial.r), None),
    };
    let wn = wn.map(|v| number(WN.name, v)).transpose()?.unwrap_or(base_wn);
    match (gait, schedule) {
        (Some(_), Some(_)) => {
            return Err(FieldError::new(super::beyond::GAIT_KEY, "give a gait or a schedule, not both"));
        }
        (Some(g), None) => {
            let gait = super::beyond::gait(super::beyond::GAIT_KEY, g)?;
            return Ok(Mode::Driven(Driven { wn, schedule: Schedule::default(), gait: Some(gait) }));
        }
        (None, None) if base_gait.is_some() => {
            return Ok(Mode::Driven(Driven { wn, schedule: Schedule::default(), gait: base_gait }));
        }
        _ => {}
    }
    let schedule = match schedule {
        None => base_schedule,
        Some(v) => {
            let mut entries = Vec::new();
            for (n, e) in v.split(',').enumerate() {
                let (t, r) = e.split_once(':').ok_or_else(|| {
                    FieldError::new(format!("schedule[{n}]"), format!("must be t:r, got {:?}", shorten(e)))
                })?;
                entries.push(Knot::new(
                    number(&format!("schedule[{n}][0]"), t)?,
                    number(&format!("schedule[{n}][1]"), r)?,
                ));
            }
            Schedule(entries)
        }
    };
    Ok(Mode::Driven(Driven::scheduled(wn, schedule)))
}

fn samples(v: &str) -> Result<Option<Samples>, FieldError> {
    Ok(match v {
        "auto" => None,
        "none" => Some(Samples::Times(Vec::new())),
        _ if v.contains(':') => {
            let parts: Vec<&str> = v.split(':').collect();
            let [from, to, every] = parts[..] else {
                return Err(FieldError::new("samples", format!("a grid is from:to:every, got {:?}", shorten(v))));
            };
            Some(Samples::Grid(Grid {
                from: number("samples.from", from)?,
                to: number("samples.to", to)?,
                every: number("samples.every", every)?,
            }))
        }
        _ => Some(Samples::Times(
            v.split(',').enumerate().map(|(n, t)| number(&format!("samples[{n}]"), t)).collect::<Result<_, _>>()?,
        )),
    })
}

/// A scenario field's path (`params.A`, `mode.driven.schedule[1][0]`) as the link's key.
fn link_field(mut e: FieldError) -> FieldError {
    // The keys beyond the ideal fluid are their paths (the gait's numbers too).
    if super::beyond::keys().any(|k| e.field == k || e.field.starts_with(&format!("{k}."))) {
        return e;
    }
    for prefix in ["params.", "initial.", "mode.driven."] {
        if let Some(rest) = e.field.strip_prefix(prefix) {
            e.field = rest.to_string();
        }
    }
    e
}

fn view_ok(v: &View) -> Result<(), FieldError> {
    let Range { lo, hi } = SPEED_RANGE;
    if !(lo..=hi).contains(&v.speed) {
        return Err(FieldError::new("speed", format!("must be in [{lo}, {hi}], got {}", v.speed)));
    }
    let Range { lo, hi } = ZOOM_RANGE;
    if let Some(z) = v.zoom
        && !(lo..=hi).contains(&z)
    {
        return Err(FieldError::new("zoom", format!("must be in [{lo}, {hi}], got {z}")));
    }
    for (k, c) in [("cx", v.center.x), ("cy", v.center.y)] {
        if c.abs() > CENTER_LIMIT {
            return Err(FieldError::new(k, format!("must be in [-{CENTER_LIMIT:e}, {CENTER_LIMIT:e}], got {c}")));
        }
    }
    Ok(())
}
