//! A whole scenario and the view on it as a page link's query string, readable and
//! hand-editable: keys are the scenario file's field names (`A=2&eps=0&p1=1`), a
//! schedule is `schedule=0:1,10:0.4`, sample times `samples=800:2000:0.5` (a grid)
//! or `samples=-1,0,1` (a list). Keys left out are taken from `preset=` (or the
//! default preset), so `?preset=fig-4.2.1&eps=0` is a valid link. Errors name the
//! key and the allowed range, as the scenario file's do.

pub mod window_keys;

use crate::sim::FieldError;
use crate::sim::explore::ensemble::EnsembleSpec;
use crate::sim::link::window_keys::Views;
use crate::sim::model::actuator::Schedule;
use crate::sim::model::params::PARAMS;
use crate::sim::scenario::presets;
use crate::sim::scenario::whatif::Change;
use crate::sim::scenario::{Driven, Grid, INITIAL, Mode, Samples, Scenario, WN};

/// Simulated seconds per real second.
pub const SPEED_RANGE: (f64, f64) = (0.1, 1000.0);
/// Points (logical pixels) per world unit.
pub const ZOOM_RANGE: (f64, f64) = (0.05, 5000.0);
/// Largest camera coordinate.
pub const CENTER_LIMIT: f64 = 1e9;
/// Largest lesson or step number a link may name (the app has far fewer).
pub const MAX_LESSON: usize = 99;
/// Longest query string accepted (a long sample list is better sent as a file).
pub const MAX_QUERY: usize = 64 * 1024;

/// How the scene is shown: speed, camera centre and zoom, and whether it follows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct View {
    pub speed: f64,
    pub center: glam::DVec2,
    pub zoom: f64,
    pub follow: bool,
}

impl Default for View {
    fn default() -> Self {
        Self { speed: 1.0, center: glam::DVec2::ZERO, zoom: 40.0, follow: true }
    }
}

/// How the page presents itself: `present=1` (presenter mode: larger, high
/// contrast, the expert panels hidden) and `embed=1` (the scene and a minimal
/// bar, for an iframe).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Show {
    pub present: bool,
    pub embed: bool,
    /// A guided lesson's step, from 1 (`lesson=2&step=3`; the app checks that it exists).
    pub lesson: Option<[usize; 2]>,
}

/// What a link carries.
#[derive(Clone, Debug, PartialEq)]
pub struct Link {
    pub scenario: Scenario,
    /// The preset it is, when the scenario is exactly that preset's.
    pub preset: Option<String>,
    /// A "what if" twin running beside the sleigh (`twin=mass:1`); a preset's own
    /// twin (fig-4.2.4's other future) unless the link says `twin=none`.
    pub twin: Option<Change>,
    /// The windows to open beside the scene: a parameter map
    /// (`view=map&map_x=alpha:-3.14:3.14&…`), an orbit diagram (`view=orbit&orbit_x=…`),
    /// a section to record (`section=r:0:up`); see `sim::views`.
    pub views: Views,
    /// An ensemble around the scenario (`ensemble=100&spread=p1:0.1`).
    pub ensemble: Option<EnsembleSpec>,
    pub view: View,
    pub show: Show,
}

impl Default for Link {
    fn default() -> Self {
        let p = presets::find(presets::DEFAULT_PRESET).unwrap_or_else(|| presets::all()[0].clone());
        Self::of_preset(p)
    }
}

impl Link {
    /// A preset as it opens: its scenario, its twin, the default view.
    pub fn of_preset(p: presets::Preset) -> Self {
        Self {
            scenario: p.scenario,
            preset: Some(p.name),
            twin: p.twin,
            views: Views::default(),
            ensemble: None,
            view: View::default(),
            show: Show::default(),
        }
    }
}

/// The keys a link may hold, in the order [`Link::to_query`] writes them: the
/// parameters' and initial conditions' names come from their tables.
pub fn keys() -> Vec<&'static str> {
    let mut k = vec!["preset"];
    k.extend(PARAMS.iter().map(|f| f.name));
    k.push("body");
    k.extend(INITIAL.iter().map(|f| f.name));
    k.extend(["mode", WN.name, "schedule", "t_start", "t_end", "samples", "twin", "ensemble", "spread"]);
    k.extend(crate::sim::link::window_keys::KEYS);
    k.extend(["speed", "cx", "cy", "zoom", "follow", "present", "embed", "lesson", "step"]);
    k
}

/// A number as short as round-tripping allows: `2`, `0.1`, `1e-7`.
fn num(v: f64) -> String {
    if v == 0.0 && v.is_sign_negative() {
        "-0".into()
    } else if v == v.trunc() && v.abs() < 1e15 {
        format!("{}", v as i64)
    } else {
        format!("{v:?}")
    }
}

fn pairs(list: impl IntoIterator<Item = [f64; 2]>) -> String {
    list.into_iter().map(|[a, b]| format!("{}:{}", num(a), num(b))).collect::<Vec<_>>().join(",")
}

impl Link {
    /// The query string (without `?`) holding every field, so a link opens the same
    /// run even if presets change; `preset=` names it when it is one, unedited.
    pub fn to_query(&self) -> String {
        let s = &self.scenario;
        let mut q: Vec<(&str, String)> = Vec::new();
        let preset = self.preset.as_deref().and_then(presets::find).filter(|p| p.scenario == *s);
        if let Some(p) = &preset {
            q.push(("preset", p.name.clone()));
        }
        q.extend(PARAMS.iter().map(|f| (f.name, num((f.get)(&s.params)))));
        if let Some(body) = s.params.body.body() {
            q.push(("body", body.to_link(num)));
        }
        q.extend(INITIAL.iter().map(|f| (f.name, num((f.get)(&s.initial)))));
        match &s.mode {
            Mode::Free => q.push(("mode", "free".into())),
            Mode::Driven(d) => {
                q.push(("mode", "driven".into()));
                q.push((WN.name, num(d.wn)));
                q.push(("schedule", pairs(d.schedule.0.iter().copied())));
            }
        }
        q.push(("t_start", num(s.t_start)));
        q.push(("t_end", num(s.t_end)));
        q.push((
            "samples",
            match &s.samples {
                None => "auto".into(),
                Some(Samples::Grid(g)) => format!("{}:{}:{}", num(g.from), num(g.to), num(g.every)),
                Some(Samples::Times(v)) if v.is_empty() => "none".into(),
                Some(Samples::Times(v)) => v.iter().map(|&t| num(t)).collect::<Vec<_>>().join(","),
            },
        ));
        // The twin is written when it is not what `preset=` brings anyway.
        let implied = preset.and_then(|p| p.twin);
        match self.twin {
            Some(c) if implied != Some(c) => q.push(("twin", c.to_link(num))),
            None if implied.is_some() => q.push(("twin", "none".into())),
            _ => {}
        }
        if let Some(e) = &self.ensemble {
            q.push(("ensemble", e.n.to_string()));
            q.push(("spread", e.spread_to_link(num)));
        }
        self.views.write(&mut q, num);
        let v = &self.view;
        q.push(("speed", num(v.speed)));
        q.push(("cx", num(v.center.x)));
        q.push(("cy", num(v.center.y)));
        q.push(("zoom", num(v.zoom)));
        q.push(("follow", if v.follow { "1" } else { "0" }.into()));
        for (key, on) in [("present", self.show.present), ("embed", self.show.embed)] {
            if on {
                q.push((key, "1".into()));
            }
        }
        if let Some([lesson, step]) = self.show.lesson {
            q.push(("lesson", lesson.to_string()));
            q.push(("step", step.to_string()));
        }
        q.into_iter().map(|(k, v)| format!("{k}={v}")).collect::<Vec<_>>().join("&")
    }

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
                let extent = s.params.body.shaped().map_or([s.params.A, s.params.B], |b| b.half_extent);
                (s.params.A, s.params.B) = (extent[0], extent[1]);
            }
        }
        for f in INITIAL {
            if let Some(v) = get(f.name) {
                (f.set)(&mut s.initial, number(f.name, v)?);
            }
        }
        for (k, slot) in
            [("t_start", &mut s.t_start), ("t_end", &mut s.t_end), ("speed", &mut view.speed), ("zoom", &mut view.zoom)]
        {
            if let Some(v) = get(k) {
                *slot = number(k, v)?;
            }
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
        let show = Show { present: flag("present")?, embed: flag("embed")?, lesson };
        s.mode = mode(&s, get("mode"), get(WN.name), get("schedule"))?;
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
        Ok(Link { scenario: s, preset, twin, views, ensemble, view, show })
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

fn decode(text: &str) -> Result<String, FieldError> {
    let plus = text.replace('+', " ");
    percent_encoding::percent_decode_str(&plus)
        .decode_utf8()
        .map(|c| c.trim().to_string())
        .map_err(|_| FieldError::new("link", "is not valid UTF-8 after percent-decoding"))
}

pub(super) fn number(key: &str, v: &str) -> Result<f64, FieldError> {
    match v.parse::<f64>() {
        Ok(x) if x.is_finite() => Ok(x),
        _ => Err(FieldError::new(key, format!("must be a finite number, got {:?}", shorten(v)))),
    }
}

pub(super) fn shorten(v: &str) -> String {
    if v.chars().count() > 40 { format!("{}…", v.chars().take(40).collect::<String>()) } else { v.to_string() }
}

/// The mode from `mode`, `wn` and `schedule`: giving either of the latter means
/// driven; what is left out comes from the base scenario.
fn mode(s: &Scenario, mode: Option<&str>, wn: Option<&str>, schedule: Option<&str>) -> Result<Mode, FieldError> {
    let driven = match mode {
        None => matches!(s.mode, Mode::Driven(_)) || wn.is_some() || schedule.is_some(),
        Some("free") => false,
        Some("driven") => true,
        Some(other) => {
            return Err(FieldError::new("mode", format!("must be free or driven, got {:?}", shorten(other))));
        }
    };
    if !driven {
        for (k, v) in [(WN.name, wn), ("schedule", schedule)] {
            if v.is_some() {
                return Err(FieldError::new(k, "only with mode=driven"));
            }
        }
        return Ok(Mode::Free);
    }
    let (base_wn, base_schedule) = match &s.mode {
        Mode::Driven(d) => (d.wn, d.schedule.clone()),
        Mode::Free => (presets::PRESET_WN, Schedule::constant(s.initial.r)),
    };
    let wn = wn.map(|v| number(WN.name, v)).transpose()?.unwrap_or(base_wn);
    let schedule = match schedule {
        None => base_schedule,
        Some(v) => {
            let mut entries = Vec::new();
            for (n, e) in v.split(',').enumerate() {
                let (t, r) = e.split_once(':').ok_or_else(|| {
                    FieldError::new(format!("schedule[{n}]"), format!("must be t:r, got {:?}", shorten(e)))
                })?;
                entries.push([number(&format!("schedule[{n}][0]"), t)?, number(&format!("schedule[{n}][1]"), r)?]);
            }
            Schedule(entries)
        }
    };
    Ok(Mode::Driven(Driven { wn, schedule }))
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
    for prefix in ["params.", "initial.", "mode.driven."] {
        if let Some(rest) = e.field.strip_prefix(prefix) {
            e.field = rest.to_string();
        }
    }
    e
}

fn view_ok(v: &View) -> Result<(), FieldError> {
    let (lo, hi) = SPEED_RANGE;
    if !(lo..=hi).contains(&v.speed) {
        return Err(FieldError::new("speed", format!("must be in [{lo}, {hi}], got {}", v.speed)));
    }
    let (lo, hi) = ZOOM_RANGE;
    if !(lo..=hi).contains(&v.zoom) {
        return Err(FieldError::new("zoom", format!("must be in [{lo}, {hi}], got {}", v.zoom)));
    }
    for (k, c) in [("cx", v.center.x), ("cy", v.center.y)] {
        if c.abs() > CENTER_LIMIT {
            return Err(FieldError::new(k, format!("must be in [-{CENTER_LIMIT:e}, {CENTER_LIMIT:e}], got {c}")));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_preset_round_trips_and_keeps_its_name() {
        for p in presets::all() {
            let link = Link::of_preset(p.clone());
            let q = link.to_query();
            assert!(q.starts_with(&format!("preset={}&", p.name)), "{q}");
            assert_eq!(Link::from_query(&q).unwrap(), link, "{q}");
        }
    }

    #[test]
    fn presenter_and_embed_modes_travel_in_links() {
        let l = Link::from_query("preset=fig-4.2.1&present=1&embed=1").unwrap();
        assert_eq!(l.show, Show { present: true, embed: true, lesson: None });
        assert_eq!(Link::from_query(&l.to_query()).unwrap(), l);
        assert!(!Link::default().to_query().contains("present"), "written only when on");
        let l = Link::from_query("preset=fig-4.2.1&lesson=2&step=3").unwrap();
        assert_eq!(l.show.lesson, Some([2, 3]));
        assert_eq!(Link::from_query(&l.to_query()).unwrap().show.lesson, Some([2, 3]));
        assert_eq!(Link::from_query("lesson=4").unwrap().show.lesson, Some([4, 1]), "step 1 unless named");
        assert_eq!(Link::from_query("step=2").unwrap_err().field, "step");
        assert_eq!(Link::from_query("lesson=0").unwrap_err().field, "lesson");
        assert_eq!(Link::from_query("lesson=1&step=x").unwrap_err().field, "step");
        assert_eq!(Link::from_query("embed=yes").unwrap_err().field, "embed");
    }

    #[test]
    fn a_body_travels_in_links() {
        for body in [
            "naca4:2412:3",
            "naca4:0.15,0.02,0.3:2",
            "polygon:0,0;3,0.4;2,1.5;0.3,1",
            "fish:3:0.25",
            "stadium:2:0.5",
            "rounded_rectangle:3:1:0.2",
            "joukowski:0.5:0.1:0.05",
            "tensor:1.2:0.5,0.1,-0.2,1.5,0.3,2:1.5:0.8",
        ] {
            let l =
                Link::from_query(&format!("preset=fig-3.4.15&body={body}")).unwrap_or_else(|e| panic!("{body}: {e}"));
            assert!(!l.scenario.params.body.is_ellipse(), "{body}");
            assert_eq!(l.scenario.params.body.body().unwrap().to_link(num), body);
            assert_eq!(Link::from_query(&l.to_query()).unwrap(), l, "{body}");
        }
        let field = |q: &str| Link::from_query(q).unwrap_err();
        assert_eq!(field("body=blob").field, "body");
        let crossing = field("body=polygon:0,0;1,1;1,0;0,1");
        assert!(crossing.field == "body" && crossing.message.contains("crosses itself"), "{crossing}");
    }

    #[test]
    fn a_short_link_edits_a_preset() {
        let l = Link::from_query("?preset=fig-4.2.1&eps=0&speed=4").unwrap();
        let base = presets::find("fig-4.2.1").unwrap().scenario;
        assert_eq!(l.scenario.params.eps, 0.0);
        assert_eq!(l.scenario.params.A, base.params.A);
        assert_eq!(l.view.speed, 4.0);
        assert_eq!(l.preset, None, "edited");
        let d = Link::from_query("schedule=0:1,10:0.4").unwrap();
        assert!(
            matches!(&d.scenario.mode, Mode::Driven(Driven { schedule, .. }) if schedule.0 == [[0.0, 1.0], [10.0, 0.4]])
        );
        assert_eq!(Link::from_query("").unwrap(), Link::default());
        assert_eq!(Link::from_query("A=%32.5").unwrap().scenario.params.A, 2.5, "percent-decoded");
    }

    #[test]
    fn errors_name_the_key_and_the_range() {
        let field = |q: &str| Link::from_query(q).unwrap_err().field;
        assert_eq!(field("A=-1"), "A");
        assert_eq!(Link::from_query("A=-1").unwrap_err().to_string(), "A: must be in [1e-6, 1e6], got -1");
        assert_eq!(field("A=abc"), "A");
        assert_eq!(field("A=NaN"), "A");
        assert_eq!(field("Q=1"), "Q");
        assert_eq!(field("A=1&A=2"), "A");
        assert_eq!(field("A"), "A");
        assert_eq!(field("mode=walk"), "mode");
        assert_eq!(field("mode=free&wn=3"), "wn");
        assert_eq!(field("schedule=0:1,0:2"), "schedule[1][0]");
        assert_eq!(field("schedule=0-1"), "schedule[0]");
        assert_eq!(field("samples=1:2"), "samples");
        assert_eq!(field("speed=0"), "speed");
        assert_eq!(field("zoom=1e9"), "zoom");
        assert_eq!(field("follow=maybe"), "follow");
        assert_eq!(field("preset=fig-9"), "preset");
        assert_eq!(field("A=%FF"), "link");
        let (link, e) = Link::open("eps=-3");
        assert_eq!(link, Link::default());
        assert_eq!(e.unwrap().field, "eps");
    }

    /// A preset's second future comes with it; `twin=none` leaves it out, and a
    /// link to another twin says so.
    #[test]
    fn twins_travel_in_links() {
        let l = Link::from_query("preset=fig-4.2.4").unwrap();
        assert_eq!(l.twin, Some(Change::MassMoved(1.0)));
        assert!(!l.to_query().contains("twin="), "implied by the preset: {}", l.to_query());
        let none = Link::from_query("preset=fig-4.2.4&twin=none").unwrap();
        assert_eq!(none.twin, None);
        assert_eq!(Link::from_query(&none.to_query()).unwrap(), none);
        let other = Link::from_query("preset=fig-3.4.7&twin=alpha:0.25").unwrap();
        assert!(other.to_query().contains("twin=alpha:0.25"), "{}", other.to_query());
        assert_eq!(Link::from_query("twin=bogus:1").unwrap_err().field, "twin");
    }

    #[test]
    fn a_map_travels_in_links() {
        let q = "preset=fig-3.4.15&view=map&map_x=alpha:-3.14:3.14&map_y=a:-1:1&map_observe=net&map_t=50";
        let l = Link::from_query(q).unwrap();
        let m = l.views.map.expect("a map");
        assert_eq!(
            (m.x.target.path(), m.y.target.path(), m.observe.name(), m.t_end),
            ("params.alpha".into(), "params.a".into(), "net", 50.0)
        );
        assert_eq!(Link::from_query(&l.to_query()).unwrap(), l);
        let field = |q: &str| Link::from_query(q).unwrap_err().field;
        assert_eq!(field("view=map&map_y=a:-1:1"), "map_x");
        assert_eq!(field("view=map&map_x=alpha:1:1&map_y=a:-1:1"), "map_x");
        assert_eq!(field("view=map&map_x=A:-1:1&map_y=a:-1:1"), "map_x");
        assert_eq!(field("view=map&map_x=alpha:0:1&map_y=a:-1:1&map_observe=speed"), "map_observe");
        assert_eq!(field("map_x=alpha:0:1"), "map_x");
        assert_eq!(field("view=table"), "view");
    }

    #[test]
    fn an_ensemble_travels_in_links() {
        let l = Link::from_query("preset=fig-3.4.15&ensemble=250&spread=disc:0.05").unwrap();
        let e = l.ensemble.expect("an ensemble");
        assert_eq!((e.n, e.spread), (250, crate::sim::explore::ensemble::Spread::Disc(0.05)));
        assert_eq!(Link::from_query(&l.to_query()).unwrap(), l);
        let field = |q: &str| Link::from_query(q).unwrap_err().field;
        assert_eq!(field("ensemble=0"), "ensemble");
        assert_eq!(field("ensemble=20000"), "ensemble");
        assert_eq!(field("ensemble=10&spread=Q:1"), "spread");
        assert_eq!(field("spread=p1:0.1"), "spread");
    }
}
