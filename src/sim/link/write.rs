//! A link written: [`Link::to_query`].

use super::Link;
use super::codec::{num, pairs};
use crate::sim::model::params::PARAMS;
use crate::sim::scenario::presets;
use crate::sim::scenario::{INITIAL, Mode, Samples, WN};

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
                match &d.gait {
                    Some(g) => q.push((super::beyond::GAIT_KEY, super::beyond::gait_text(g, num))),
                    None => q.push(("schedule", pairs(d.schedule.0.iter().map(|&k| k.into())))),
                }
            }
        }
        super::beyond::write(s, &mut q, num);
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
        if let Some(z) = v.zoom {
            q.push(("zoom", num(z)));
        }
        q.push(("follow", if v.follow { "1" } else { "0" }.into()));
        for (key, on) in [("present", self.page_mode.present), ("embed", self.page_mode.embed)] {
            if on {
                q.push((key, "1".into()));
            }
        }
        if let Some([lesson, step]) = self.page_mode.lesson {
            q.push(("lesson", lesson.to_string()));
            q.push(("step", step.to_string()));
        }
        q.into_iter().map(|(k, v)| format!("{k}={v}")).collect::<Vec<_>>().join("&")
    }
}
