//! A whole scenario and the view on it as a page link's query string, readable and
//! hand-editable: keys are the scenario file's field names (`A=2&eps=0&p1=1`), a
//! schedule is `schedule=0:1,10:0.4`, sample times `samples=800:2000:0.5` (a grid)
//! or `samples=-1,0,1` (a list). Keys left out are taken from `preset=` (or the
//! default preset), so `?preset=fig-4.2.1&eps=0` is a valid link. Errors name the
//! key and the allowed range, as the scenario file's do.

mod beyond;
mod codec;
mod parse;
pub mod window_keys;
mod write;

use crate::sim::explore::ensemble::EnsembleSpec;
use crate::sim::link::window_keys::Views;
use crate::sim::model::limits::Range;
use crate::sim::model::params::PARAMS;
use crate::sim::scenario::presets;
use crate::sim::scenario::whatif::Change;
use crate::sim::scenario::{INITIAL, Scenario, WN};

/// Simulated seconds per real second.
pub const SPEED_RANGE: Range = Range::new(0.1, 1000.0);
/// Points (logical pixels) per world unit.
pub const ZOOM_RANGE: Range = Range::new(0.05, 5000.0);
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
    /// Points per unit length; `None` where the link gives none: the scene
    /// then fits the body.
    pub zoom: Option<f64>,
    pub follow: bool,
}

impl Default for View {
    fn default() -> Self {
        Self { speed: 1.0, center: glam::DVec2::ZERO, zoom: None, follow: true }
    }
}

/// How the page presents itself: `present=1` (presenter mode: larger, high
/// contrast, the expert panels hidden) and `embed=1` (the scene and a minimal
/// bar, for an iframe).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PageMode {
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
    /// a section to record (`section=r:0:up`); see `sim::link::window_keys`.
    pub views: Views,
    /// An ensemble around the scenario (`ensemble=100&spread=p1:0.1`).
    pub ensemble: Option<EnsembleSpec>,
    pub view: View,
    pub page_mode: PageMode,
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
            page_mode: PageMode::default(),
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
    k.extend(beyond::keys());
    k.extend(crate::sim::link::window_keys::KEYS);
    k.extend(["speed", "cx", "cy", "zoom", "follow", "present", "embed", "lesson", "step", "workers"]);
    k
}

/// The text a query gives `key`, as written: for what the app reads apart
/// from [`Link::from_query`] (the worker count).
pub fn raw_value<'a>(query: &'a str, key: &str) -> Option<&'a str> {
    query.strip_prefix('?').unwrap_or(query).split('&').find_map(|p| p.strip_prefix(key)?.strip_prefix('='))
}

/// Most page workers a link may ask for.
pub const MAX_WORKERS: usize = 16;

/// The worker count a link asks the page for (`workers=N`, 0 to
/// [`MAX_WORKERS`]; 0: maps are computed in the frame). Read apart from the
/// rest of the link, so a bad count only falls back to the default count.
pub fn workers(query: &str) -> Result<Option<usize>, crate::sim::FieldError> {
    let Some(v) = raw_value(query, "workers") else { return Ok(None) };
    v.parse::<usize>().ok().filter(|n| *n <= MAX_WORKERS).map(Some).ok_or_else(|| {
        crate::sim::FieldError::new(
            "workers",
            format!("must be a whole number from 0 to {MAX_WORKERS}, got {:?}", codec::shorten(v)),
        )
    })
}

#[cfg(test)]
mod tests {
    use super::codec::num;
    use super::*;
    use crate::sim::scenario::{Driven, Mode};

    #[test]
    fn every_preset_round_trips_and_keeps_its_name() {
        for p in presets::all() {
            let link = Link::of_preset(p.clone());
            let q = link.to_query();
            assert!(q.starts_with(&format!("preset={}&", p.name)), "{q}");
            assert_eq!(Link::from_query(&q).unwrap(), link, "{q}");
        }
    }

    /// `workers=N` is read apart: the rest of the link opens whatever it says.
    #[test]
    fn a_link_asks_for_a_worker_count() {
        assert_eq!(workers("preset=fig-4.2.1&workers=3").unwrap(), Some(3));
        assert_eq!(workers("?workers=0").unwrap(), Some(0));
        assert_eq!(workers("preset=fig-4.2.1").unwrap(), None);
        for bad in ["workers=17", "workers=-1", "workers=two"] {
            let e = workers(bad).unwrap_err();
            assert!(e.field == "workers" && e.message.contains("0 to 16"), "{bad}: {e}");
        }
        assert!(Link::from_query("preset=fig-4.2.1&workers=99").is_ok(), "the link itself opens");
    }

    #[test]
    fn presenter_and_embed_modes_travel_in_links() {
        let l = Link::from_query("preset=fig-4.2.1&present=1&embed=1").unwrap();
        assert_eq!(l.page_mode, PageMode { present: true, embed: true, lesson: None });
        assert_eq!(Link::from_query(&l.to_query()).unwrap(), l);
        assert!(!Link::default().to_query().contains("present"), "written only when on");
        let l = Link::from_query("preset=fig-4.2.1&lesson=2&step=3").unwrap();
        assert_eq!(l.page_mode.lesson, Some([2, 3]));
        assert_eq!(Link::from_query(&l.to_query()).unwrap().page_mode.lesson, Some([2, 3]));
        assert_eq!(Link::from_query("lesson=4").unwrap().page_mode.lesson, Some([4, 1]), "step 1 unless named");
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
