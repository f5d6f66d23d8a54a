//! How far ahead the controller looks and how fast it reckons: the horizon
//! (longer once pumped or for a near goal), the pace that scales it to the
//! speed, and the held-mass closed form's estimates of the time to go.

use super::candidates::{PACE_MIN, T_REF};
use super::walk::Circles;
use super::{Controller, Planner};
use crate::sim::motion::simulation::Simulation;

impl Controller {
    /// The horizon before [`Controller::pace`] scales it: the configured one,
    /// [`LONG_HORIZON`] times that once the controller has pumped or for a
    /// near goal.
    pub(super) fn horizon(&self) -> f64 {
        if self.pump_until.is_some() || self.near == Some(true) {
            self.config.horizon * LONG_HORIZON
        } else {
            self.config.horizon
        }
    }

    /// Whether the goal is near for [`Planner::Pump`] on a rotated blade:
    /// closer than [`NEAR_GOAL`] times the widest held circle's radius, so
    /// one loop of the circles reaches it.
    pub(super) fn is_near(&self, s: &Simulation) -> bool {
        self.walks(s).is_some_and(|c| self.distance(s) < NEAR_GOAL * c.ra.abs().max(c.rb.abs()))
    }

    /// The factor on the horizon and the turn allowance: 1 for [`Planner::Steer`]
    /// and for a sleigh no faster than at [`T_REF`], else the ratio of the
    /// speeds, sqrt(T_REF / T), down to [`PACE_MIN`].
    pub(super) fn pace(&self, s: &Simulation) -> f64 {
        if self.pump_until.is_none() {
            return 1.0;
        }
        // All the kinetic energy, the mass's motion on the blade too: the
        // locked part alone swings while the mass moves.
        let o = s.observe();
        let kinetic = o.energy - 0.5 * s.model().params.k * o.r * o.r;
        (T_REF / kinetic.max(1e-12)).sqrt().clamp(PACE_MIN, 1.0)
    }
}

/// The kinetic energy of the sleigh moving with its mass locked where it is,
/// 1/2 xi^T I(r) xi on the blade's constraint: kept while the mass is held.
pub fn locked_kinetic_energy(s: &Simulation) -> f64 {
    let o = s.observe();
    let i = s.model().inertia.locked(o.r);
    0.5 * (i.I11 * o.omega * o.omega + 2.0 * i.I12 * o.omega * o.u + i.I22 * o.u * o.u)
}

/// The factor on the horizon once pumped, and for a near goal ([`NEAR_GOAL`]):
/// a sleigh pumped up to speed, or one that may have to loop round to a goal
/// close by, looks further ahead (60 s at the default 40, before the pace's
/// scaling). On fig-4.4.1's 32 goals its 11 pumped goals arrived 12.3 s sooner
/// on average, and its 9 near goals 24.3 s sooner in all; for every goal it
/// lost the mid-range ones (STEERING.md).
pub(super) const LONG_HORIZON: f64 = 1.5;
/// A goal nearer than this many times the widest held circle's radius (the
/// circle's diameter: 9.7 on fig-4.4.1, 6.4 at alpha = 0.5 in the fluid) is
/// near, and planned for with [`LONG_HORIZON`].
pub(super) const NEAR_GOAL: f64 = 2.0;
/// The straight-line estimate's allowance for turning: the distance over the
/// speed times this (about what fig-4.2.1's goals took).
pub(super) const LINE_DETOUR: f64 = 1.5;

impl Controller {
    /// The estimated seconds from `s` to the goal if the mass were held now and
    /// the sleigh then steered: the closed form's walk ([`Circles::walk_time`])
    /// on a rotated blade, the distance over the straight-line speed (with
    /// [`LINE_DETOUR`]) on a straight one.
    pub(super) fn estimate_to_go(&self, s: &Simulation) -> f64 {
        // Only [`Planner::Pump`] estimates, so its cached circles serve.
        match self.walks(s) {
            Some(c) => self.walk_to_go(&c, s),
            None => {
                let t_kin = locked_kinetic_energy(s).max(1e-12);
                let o = s.observe();
                let i22 = s.model().inertia.locked(o.r).I22;
                LINE_DETOUR * self.distance(s) / (2.0 * t_kin / i22).sqrt()
            }
        }
    }

    /// The closed form's walk from `s` to the goal ([`Circles::walk_time`]).
    pub(super) fn walk_to_go(&self, c: &Circles, s: &Simulation) -> f64 {
        let t_kin = locked_kinetic_energy(s).max(1e-12);
        let o = s.observe();
        c.walk_time(o.position(), o.heading().to_angle(), o.u.signum(), t_kin, self.goal)
    }

    /// The held-mass circles [`Planner::Pump`] plans walks on (a rotated
    /// blade's): their closed-form walk is one more candidate of each re-plan
    /// (several switches over the horizon, [`Circles::walk_plan`]), and where
    /// they turn both ways ([`Circles::both_senses`]) it also scores the
    /// predictions' ends instead of the osculating circle
    /// ([`Controller::cost_to_go`]). `None` for a straight blade and for
    /// [`Planner::Steer`].
    pub(super) fn walks(&self, s: &Simulation) -> Option<Circles> {
        if self.config.planner != Planner::Pump || super::swims(s) {
            return None;
        }
        let (model, lim) = (*s.model(), self.config.limits);
        let mut cache = self.walk_cache.borrow_mut();
        match &*cache {
            Some((m, l, c)) if *m == model && *l == lim => *c,
            _ => {
                let c = Circles::new(&model, &lim);
                *cache = Some((model, lim, c));
                c
            }
        }
    }
}
