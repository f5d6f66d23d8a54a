//! What the app (or a test, or a benchmark) asks of the lab: one [`LabCommand`]
//! at a time, carried out by [`Lab::apply`]. A bad value is refused with the
//! field's error and the lab stays on its last valid state; the caller shows the
//! error once, whatever the command.

use glam::DVec2;

use super::Lab;
use super::live_section::SectionSpec;
use crate::sim::explore::ensemble::EnsembleSpec;
use crate::sim::explore::map::MapSpec;
use crate::sim::explore::orbit::OrbitSpec;
use crate::sim::model::shape::Body;
use crate::sim::scenario::whatif::Change;
use crate::sim::scenario::{Driven, WN};
use crate::sim::{FieldError, Initial, Mode, Params, steer};

#[derive(Clone, Debug, PartialEq)]
pub enum LabCommand {
    TogglePlay,
    /// One sample of simulated time, also while paused.
    Step,
    Reset,
    SetSpeed(f64),
    /// What a frame may spend on steering's re-plans (the rest wait a frame);
    /// the tests give plans all they need, so a route does not hang on the
    /// machine's speed.
    SetPlanBudget(web_time::Duration),
    /// Speed times this factor (the + and − keys).
    SpeedBy(f64),
    /// The integrator's relative tolerance.
    SetTolerance(f64),
    LoadPreset(String),
    /// The running sleigh's parameters, changed live.
    SetParams(Params),
    /// Another body (a, b and the rest kept); velocities kept.
    SetBody(Body),
    /// The polygon's vertices edited: the rest of the outline stays where it is
    /// in the scene (a, b follow the centroid).
    SetOutline(Vec<DVec2>),
    /// New initial conditions (the sleigh resets).
    SetInitial(Initial),
    /// Free spring, or the actuator (the sleigh resets).
    SetMode(Mode),
    /// The actuator's rate, the current target kept.
    SetWn(f64),
    /// The mass's gait, live (driven mode): its four numbers, swimming by hand;
    /// `None` stops it, the mass held at its target.
    SetGait(Option<crate::sim::model::additions::Gait>),
    /// `past` seconds before 0 and `t_end`: the past trail's and the CSV's span.
    SetSpan {
        past: f64,
        t_end: f64,
    },
    /// The mass to r (its target when driven), held while `hold` in free mode.
    MoveMass {
        r: f64,
        hold: bool,
    },
    ReleaseMass,
    SteerTo(DVec2),
    /// A waypoint after the route's last.
    AddWaypoint(DVec2),
    CancelSteering,
    SetSteerConfig(steer::Config),
    StartChallenge,
    /// Race mode: gates by hand, then the controller over the same course.
    StartRace,
    StopRace,
    StartTwin(Change),
    StopTwin,
    ClearTrail,
    /// Compute a parameter map over the current scenario.
    OpenMap(MapSpec),
    CloseMap,
    /// Stops computing the map; the finest level done stays.
    CancelMap,
    /// Load the sleigh of the map's cell (i across, j up).
    LoadMapCell {
        i: usize,
        j: usize,
    },
    OpenOrbit(OrbitSpec),
    CloseOrbit,
    /// Load the sleigh of the orbit diagram's column.
    LoadOrbitColumn(usize),
    /// Record the running sleigh's crossings of this section from now on.
    RecordSection(SectionSpec),
    StopSection,
    ClearSection,
    /// Start a sleigh on the section at this point of its plane, at the same energy.
    SeedSection {
        x: f64,
        y: f64,
    },
    /// N sleighs from a cloud around the scenario (the lab resets to t = 0).
    StartEnsemble(EnsembleSpec),
    StopEnsemble,
}

/// Why a command was refused: a value outside its field's range, or the
/// sleigh's integration failing (it stays at its last valid state).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum LabError {
    #[error(transparent)]
    Field(#[from] FieldError),
    #[error("{0}")]
    Failed(String),
}

impl Lab {
    /// Carries out one command.
    pub fn apply(&mut self, cmd: LabCommand) -> Result<(), LabError> {
        use LabCommand as C;
        // A body's fields are named under `params`, as a scenario file has them.
        let in_params = |e: FieldError| FieldError::new(format!("params.{}", e.field), e.message);
        match cmd {
            C::TogglePlay => self.playing = !self.playing,
            C::Step => return self.single_step().failure.map_or(Ok(()), |e| Err(LabError::Failed(e))),
            C::Reset => self.reset(),
            C::SetSpeed(s) => self.set_speed(s),
            C::SetPlanBudget(b) => self.set_plan_budget(b),
            C::SpeedBy(f) => self.set_speed(self.speed() * f),
            C::SetTolerance(rtol) => self.set_tolerance(rtol),
            C::LoadPreset(name) => self.load_preset(&name),
            C::SetParams(p) => self.set_params(p)?,
            C::SetBody(b) => self.set_body(&b, false).map_err(in_params)?,
            C::SetOutline(v) => self.set_body(&Body::Polygon(v), true).map_err(in_params)?,
            C::SetInitial(i) => self.set_initial(i)?,
            C::SetMode(m) => self.set_mode(m)?,
            C::SetWn(wn) => {
                let Some(d) = self.driven().cloned() else {
                    return Err(FieldError::new(WN.name, "only in driven mode").into());
                };
                let target = self.sim().r_target();
                self.set_mode(Mode::Driven(Driven { wn, ..d }))?;
                if let Some(t) = target {
                    self.move_mass(t, false);
                }
            }
            C::SetGait(g) => self.set_gait(g)?,
            C::SetSpan { past, t_end } => self.set_span(past, t_end)?,
            C::MoveMass { r, hold } => self.move_mass(r, hold),
            C::ReleaseMass => self.release_mass(),
            C::SteerTo(goal) => self.steer_to(goal)?,
            C::AddWaypoint(goal) => self.add_waypoint(goal)?,
            C::CancelSteering => self.cancel_steering(),
            C::SetSteerConfig(c) => self.set_steer_config(c)?,
            C::StartChallenge => self.start_challenge(),
            C::StartRace => self.start_race()?,
            C::StopRace => self.stop_race(),
            C::StartTwin(c) => {
                self.start_twin(c).map_err(|e| FieldError::new(format!("what if ({})", c.describe()), e.to_string()))?
            }
            C::StopTwin => self.stop_twin(),
            C::ClearTrail => self.clear_trail(),
            C::OpenMap(spec) => self.open_map(spec)?,
            C::CloseMap => self.close_map(),
            C::CancelMap => self.cancel_map(),
            C::LoadMapCell { i, j } => self.load_map_cell(i, j)?,
            C::OpenOrbit(spec) => self.open_orbit(spec)?,
            C::CloseOrbit => self.close_orbit(),
            C::LoadOrbitColumn(c) => self.load_orbit_column(c)?,
            C::RecordSection(spec) => self.record_section(spec),
            C::StopSection => self.stop_section(),
            C::ClearSection => self.clear_section(),
            C::SeedSection { x, y } => self.seed_section(x, y).map_err(|e| FieldError::new("section", e))?,
            C::StartEnsemble(spec) => self.start_ensemble(spec)?,
            C::StopEnsemble => self.stop_ensemble(),
        }
        Ok(())
    }
}
