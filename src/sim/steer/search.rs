//! The controller's Nelder-Mead, taken a score at a time ([`Stepped`]), and
//! the search that ends every re-plan of [`Planner::Pump`] on it: the switch
//! times and levels of a two-switch plan (docs/STEERING.md, *The search*).

use std::cell::{Cell, RefCell};

use argmin::core::{CostFunction, IterState, Problem, Solver, State, TerminationStatus};
use argmin::solver::neldermead::NelderMead;
use argmin_math::{ArgminAdd, ArgminMul, ArgminSub};

use super::{Controller, Planner, Prediction};
use crate::sim::motion::simulation::Simulation;

/// Levels a [`PlanSearch`] holds in turn: the first from now, each of the
/// others after a duration (so 2 switches, 5 numbers).
pub(super) const SEARCH_SEGMENTS: usize = 3;
/// Predictions one re-plan's search may spend (its first simplex included) on
/// a straight blade. 48 came to the 8-goal medians sooner there too but missed
/// a goal with the blade offset b = 0.3 (STEERING.md).
pub(super) const SEARCH_EVALS: usize = 24;
/// The same on a rotated blade, where 48 came to fig-4.4.1's 8 goals in
/// 124.5 s against 134.4 s with 24 (STEERING.md).
pub(super) const SEARCH_EVALS_ROTATED: usize = 48;
/// The first simplex's step in a duration, seconds (a level's is a quarter of
/// the bounds).
const SEARCH_STEP_T: f64 = 4.0;

/// A plan's numbers as the search varies them: levels and durations in turn.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Point(pub(super) Vec<f64>);

impl ArgminAdd<Point, Point> for Point {
    fn add(&self, other: &Point) -> Point {
        Point(self.0.iter().zip(&other.0).map(|(a, b)| a + b).collect())
    }
}

impl ArgminSub<Point, Point> for Point {
    fn sub(&self, other: &Point) -> Point {
        Point(self.0.iter().zip(&other.0).map(|(a, b)| a - b).collect())
    }
}

impl ArgminMul<f64, Point> for Point {
    fn mul(&self, k: &f64) -> Point {
        Point(self.0.iter().map(|a| a * k).collect())
    }
}

/// argmin's Nelder-Mead taken a score at a time, so the app can spread it
/// over frames: `score` may say no (`None`: no planning time left in this
/// frame), and the step it cut short is taken again next time, the scores
/// so far remembered. Every search of the controller runs on it.
#[derive(Clone)]
pub(super) struct Stepped {
    solver: NelderMead<Point, f64>,
    /// The first simplex's vertices.
    start: Vec<Point>,
    /// None until the first simplex has been scored.
    state: Option<IterState<Point, (), (), (), (), f64>>,
    /// The scores it may spend.
    evals: usize,
    /// Every score so far, by the numbers scored.
    scored: Vec<(Point, f64)>,
    done: bool,
}

/// A search's score of a point, or `None` when there is no time for it now.
pub(super) type Score<'f> = dyn FnMut(&Point) -> Option<f64> + 'f;

/// The score as argmin asks for it: remembered, or `score`'s while it allows.
struct Scores<'a, 'f> {
    score: &'a RefCell<&'a mut Score<'f>>,
    scored: &'a RefCell<Vec<(Point, f64)>>,
    cut: &'a Cell<bool>,
    cap: usize,
}

impl CostFunction for Scores<'_, '_> {
    type Param = Point;
    type Output = f64;

    fn cost(&self, x: &Point) -> Result<f64, argmin::core::Error> {
        if let Some((_, c)) = self.scored.borrow().iter().find(|(y, _)| y == x) {
            return Ok(*c);
        }
        let score = if self.scored.borrow().len() >= self.cap { None } else { (self.score.borrow_mut())(x) };
        let Some(c) = score else {
            self.cut.set(true);
            return Err(argmin::core::Error::msg("no planning time left"));
        };
        // Nelder-Mead orders by score: a failed one must not be NaN.
        let c = if c.is_finite() { c } else { f64::MAX };
        self.scored.borrow_mut().push((x.clone(), c));
        Ok(c)
    }
}

/// A first simplex about `x0`: `x0` and one vertex per number, that number
/// moved by `step(j, x0[j])`.
pub(super) fn simplex_about(x0: &[f64], step: impl Fn(usize, f64) -> f64) -> Vec<Point> {
    let mut simplex = vec![Point(x0.to_vec())];
    for (j, &v) in x0.iter().enumerate() {
        let mut p = x0.to_vec();
        p[j] += step(j, v);
        simplex.push(Point(p));
    }
    simplex
}

impl Stepped {
    /// From `simplex`, spending `evals` scores; `scored` are known already.
    pub(super) fn new(simplex: Vec<Point>, evals: usize, scored: Vec<(Point, f64)>) -> Self {
        Self { solver: NelderMead::new(simplex.clone()), start: simplex, state: None, evals, scored, done: false }
    }

    /// The most scores it takes: a step under way when its budget is reached
    /// may shrink the simplex (one per vertex).
    pub(super) fn cap(&self) -> usize {
        self.evals + self.start.len()
    }

    /// Scores taken so far.
    pub(super) fn scores(&self) -> usize {
        self.scored.len()
    }

    pub(super) fn done(&self) -> bool {
        self.done
    }

    /// Steps the search while `score` allows and its budget lasts; whether it
    /// is done.
    pub(super) fn run(&mut self, score: &mut Score<'_>) -> bool {
        let score = RefCell::new(score);
        let scored = RefCell::new(std::mem::take(&mut self.scored));
        let cut = Cell::new(false);
        let cap = self.cap();
        let mut problem = Problem::new(Scores { score: &score, scored: &scored, cut: &cut, cap });
        // argmin's Nelder-Mead scores its first simplex in `init` and unwraps
        // each score, so the vertices are scored here first, one at a time
        // like the rest: `init` then only reads them back.
        if self.state.is_none() {
            for v in &self.start {
                if problem.cost(v).is_err() {
                    self.done = !(cut.get() && scored.borrow().len() < cap);
                    cut.set(true);
                    break;
                }
            }
            if cut.get() {
                self.scored = scored.into_inner();
                return self.done;
            }
        }
        while !self.done {
            let before = (self.solver.clone(), self.state.clone());
            let stepped = match self.state.take() {
                None => self.solver.init(&mut problem, IterState::new()),
                Some(state) => self.solver.next_iter(&mut problem, state),
            };
            match stepped {
                Ok((state, _)) => {
                    let converged = matches!(
                        Solver::<Scores, _>::terminate(&mut self.solver, &state),
                        TerminationStatus::Terminated(_)
                    );
                    self.done = converged || scored.borrow().len() >= self.evals;
                    self.state = Some(state);
                }
                // Out of time in this frame: the step is taken again next time.
                Err(_) if cut.get() && scored.borrow().len() < cap => {
                    (self.solver, self.state) = before;
                    break;
                }
                Err(_) => self.done = true,
            }
        }
        self.scored = scored.into_inner();
        self.done
    }
}

/// A derivative-free search over multi-switch plans: Nelder-Mead ([`Stepped`])
/// on the [`SEARCH_SEGMENTS`] levels and the durations between them,
/// warm-started from the plan being played (the re-plan's best candidate when
/// there is none), scored by the same prediction as the candidates. Started
/// from the best candidate instead, it chose a different plan nearly every
/// re-plan and thrashed the mass on a far straight-blade goal until the sleigh
/// cruised straight and could no longer turn (STEERING.md). The score is
/// piecewise (capture times come in samples), which a simplex method takes
/// without gradients.
#[derive(Clone)]
pub(super) struct PlanSearch {
    nm: Stepped,
    t0: f64,
}

impl std::fmt::Debug for PlanSearch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PlanSearch")
            .field("t0", &self.t0)
            .field("predictions", &self.nm.scores())
            .field("done", &self.nm.done())
            .finish()
    }
}

impl PlanSearch {
    /// The most predictions it makes.
    #[cfg(test)]
    pub(super) fn cap(&self) -> usize {
        self.nm.cap()
    }

    /// Predictions made so far.
    pub(super) fn predictions(&self) -> usize {
        self.nm.scores()
    }

    /// Steps the search while `more()` allows and its budget of predictions
    /// lasts; whether it is done. `best` is replaced by any better prediction
    /// it finds.
    pub(super) fn run(
        &mut self,
        ctl: &Controller,
        from: &Simulation,
        best: &mut Option<Prediction>,
        more: &mut dyn FnMut() -> bool,
    ) -> bool {
        let t0 = self.t0;
        self.nm.run(&mut |x| {
            if !more() {
                return None;
            }
            let pred = ctl.predict(from, ctl.search_plan(&x.0, t0));
            let cost = pred.cost;
            if best.as_ref().is_none_or(|b| cost < b.cost) {
                *best = Some(pred);
            }
            Some(cost)
        })
    }
}

impl Controller {
    /// The search starting from `best`'s commands, or none for [`Planner::Steer`].
    pub(super) fn plan_search(&self, from: &Simulation, best: &Prediction) -> Option<PlanSearch> {
        if self.config.planner != Planner::Pump {
            return None;
        }
        let lim = self.config.limits;
        let t0 = from.t();
        let cmds: Vec<[f64; 2]> = best.commands.iter().copied().filter(|c| c[0] >= t0 - 1e-9).collect();
        let last = cmds.last().map_or(lim.clamp(from.command().unwrap_or(0.0)), |c| c[1]);
        let mut x0 = Vec::with_capacity(2 * SEARCH_SEGMENTS - 1);
        for i in 0..SEARCH_SEGMENTS {
            x0.push(cmds.get(i).map_or(last, |c| c[1]));
            if i + 1 < SEARCH_SEGMENTS {
                let d = match (cmds.get(i), cmds.get(i + 1)) {
                    (Some(a), Some(b)) => (b[0] - a[0]).max(0.0),
                    _ => 2.0 * SEARCH_STEP_T,
                };
                x0.push(d);
            }
        }
        let level_step = (lim.r_max - lim.r_min) / 4.0;
        let simplex = simplex_about(&x0, |j, v| {
            if j % 2 == 1 {
                SEARCH_STEP_T
            } else if v + level_step > lim.r_max {
                -level_step
            } else {
                level_step
            }
        });
        // The start is the best candidate itself where the numbers say all of
        // it (held levels padded with the last play the same path): not
        // predicted again.
        let scored = if cmds.len() == best.commands.len() && cmds.len() <= SEARCH_SEGMENTS {
            vec![(Point(x0), best.cost)]
        } else {
            Vec::new()
        };
        let evals = if self.walks(from).is_some() { SEARCH_EVALS_ROTATED } else { SEARCH_EVALS };
        Some(PlanSearch { nm: Stepped::new(simplex, evals, scored), t0 })
    }

    /// The commands a search's numbers stand for: levels clamped to the
    /// bounds, durations taken as their size, up to the horizon.
    fn search_plan(&self, x: &[f64], t0: f64) -> Vec<[f64; 2]> {
        let lim = self.config.limits;
        let mut t = t0;
        let mut plan = Vec::with_capacity(SEARCH_SEGMENTS);
        for (i, pair) in x.chunks(2).enumerate() {
            plan.push([t, lim.clamp(pair[0])]);
            if let Some(d) = pair.get(1).filter(|_| i + 1 < SEARCH_SEGMENTS) {
                t += d.abs().min(self.horizon());
            }
        }
        plan
    }
}
