//! Parameter sweeps: a base scenario, some of its numbers varied over evenly
//! spaced values, each cell integrated from t = 0 to T and reduced to a row of
//! observables. Cells are independent, so the command line spreads them over every
//! core (and a cluster over its machines, by shards); each cell's row depends on
//! the cell alone, so the output is the same whatever runs it.

use crate::sim::FieldError;
pub use crate::sim::explore::observable::{DEFAULT_OBSERVE, Observable, RunColumn};
use crate::sim::math;
use crate::sim::model::held_mass::{Heading, heading};
use crate::sim::motion::simulation::{Direction, Simulation};
use crate::sim::motion::trajectory::MAX_STEPS;
pub use crate::sim::scenario::target::{self, Target};
use crate::sim::scenario::{Mode, Samples, Scenario};
use crate::sim::{Model, Tolerance};

/// One `--vary NAME=FROM:TO:N`: N evenly spaced values from FROM to TO inclusive.
#[derive(Clone, Copy, Debug)]
pub struct Vary {
    pub target: Target,
    pub from: f64,
    pub to: f64,
    pub n: usize,
}

impl Vary {
    /// Parses `NAME=FROM:TO:N`; errors say what is wrong (the caller names the flag).
    pub fn parse(text: &str) -> Result<Vary, String> {
        let (name, range) = text.split_once('=').ok_or_else(|| format!("expected NAME=FROM:TO:N, got {text:?}"))?;
        let target = Target::parse(name.trim()).ok_or_else(|| {
            format!("{name:?} is not a scenario number; one of {} (or its path, e.g. params.alpha)", target::names())
        })?;
        let parts: Vec<&str> = range.split(':').collect();
        let [from, to, n] = parts[..] else { return Err(format!("{name}: expected FROM:TO:N, got {range:?}")) };
        let num = |v: &str, what: &str| {
            v.trim()
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| format!("{name}: {what} must be a finite number, got {v:?}"))
        };
        let (from, to) = (num(from, "FROM")?, num(to, "TO")?);
        let n: usize = n
            .trim()
            .parse()
            .ok()
            .filter(|&n| n >= 1)
            .ok_or_else(|| format!("{name}: N must be a whole number >= 1, got {n:?}"))?;
        for v in [from, to] {
            target.allowed().check(v).map_err(|e| format!("{}: {e}", target.path()))?;
        }
        Ok(Vary { target, from, to, n })
    }

    /// The k-th of the N values (k < N).
    pub fn value(&self, k: usize) -> f64 {
        if self.n == 1 || k == 0 {
            self.from
        } else if k == self.n - 1 {
            self.to
        } else {
            self.from + (self.to - self.from) * k as f64 / (self.n - 1) as f64
        }
    }
}

/// FTLE: the neighbour starts this far off (unit weights on p1, p2, r and p_r or r')
/// and is brought back to it every [`FTLE_RENORMALISE`] (Benettin's method).
pub const FTLE_OFFSET: f64 = 1e-8;
pub const FTLE_RENORMALISE: f64 = 1.0;

/// A whole sweep: the base scenario, what varies, what is reported.
pub struct Sweep {
    pub base: Scenario,
    pub vary: Vec<Vary>,
    pub observe: Vec<Observable>,
    pub t_end: f64,
    pub tol: Tolerance,
}

impl Sweep {
    /// Checks what does not depend on a cell: the span, the tolerance, and that
    /// `wn` is varied only in driven mode.
    pub fn validate(&self) -> Result<(), FieldError> {
        self.tol.validate()?;
        check_t_end(self.t_end)?;
        if matches!(self.base.mode, Mode::Free) && self.vary.iter().any(|v| matches!(v.target, Target::Wn)) {
            return Err(FieldError::new("vary", "mode.driven.wn: the scenario is in free mode (no actuator)"));
        }
        if let Some(v) = self.vary.iter().find(|v| !v.target.applies(&self.base)) {
            return Err(FieldError::new(
                "vary",
                format!(
                    "{}: the scenario has no such gait (its mass or rotor is not driven that way)",
                    v.target.path()
                ),
            ));
        }
        Ok(())
    }

    /// How many cells: the product of the N's.
    pub fn len(&self) -> usize {
        self.vary.iter().map(|v| v.n).product()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The CSV header: the varied paths, the observables, `error`.
    pub fn header(&self) -> String {
        let mut cols: Vec<String> = self.vary.iter().map(|v| v.target.path()).collect();
        cols.extend(self.observe.iter().map(|o| o.name().to_string()));
        cols.push("error".into());
        cols.join(",")
    }

    /// Cell `index`'s values, row-major (the last `--vary` fastest).
    pub fn values(&self, index: usize) -> Vec<f64> {
        let mut rest = index;
        let mut out = vec![0.0; self.vary.len()];
        for (k, v) in self.vary.iter().enumerate().rev() {
            out[k] = v.value(rest % v.n);
            rest /= v.n;
        }
        out
    }

    /// The cell's scenario: the base with its values, from 0 to T, sampled at 0 and T.
    pub fn scenario(&self, values: &[f64]) -> Scenario {
        let mut s = self.base.clone();
        for (v, &x) in self.vary.iter().zip(values) {
            v.target.set(&mut s, x);
        }
        s.t_start = 0.0;
        s.t_end = self.t_end;
        s.samples = Some(Samples::Times(vec![0.0, self.t_end]));
        s
    }

    /// Cell `index`'s CSV row: the values, the observables (empty if the cell
    /// failed), the reason it failed (empty if not).
    pub fn row(&self, index: usize) -> String {
        let values = self.values(index);
        let mut cols: Vec<String> = values.iter().map(|v| format!("{v}")).collect();
        match self.observe_cell(&self.scenario(&values)) {
            Ok(obs) => {
                cols.extend(obs.iter().map(|v| format!("{v}")));
                cols.push(String::new());
            }
            Err(e) => {
                cols.extend(self.observe.iter().map(|_| String::new()));
                // One line, and no comma to break the columns.
                cols.push(e.replace(['\n', '\r'], " ").replace(',', ";"));
            }
        }
        cols.join(",")
    }

    /// The observables of one cell's scenario.
    pub fn observe_cell(&self, s: &Scenario) -> Result<Vec<f64>, String> {
        // The closed form needs no run (a map of R_limit is instant).
        let needs_run =
            self.observe.iter().any(|o| matches!(o, Observable::Run(_) | Observable::Net | Observable::Turning));
        let (first, last) = if needs_run {
            let traj = crate::sim::run(s, self.tol).map_err(|e| e.to_string())?;
            match traj.samples.as_slice() {
                [first, .., last] => (first.obs, last.obs),
                _ => return Err("the run gave no samples".into()),
            }
        } else {
            s.validate().map_err(|e| e.to_string())?;
            let o = self.simulation(s).observe();
            (o, o)
        };
        let needs_distance = self.observe.iter().any(|o| matches!(o, Observable::Distance | Observable::MeanSpeed));
        let distance = if needs_distance { Some(self.distance(s)?) } else { None };
        let ftle = if self.observe.contains(&Observable::Ftle) { Some(self.ftle(s)?) } else { None };
        let gait = self.observe.iter().any(|o| matches!(o, Observable::MeanU | Observable::MeanOmega));
        let means =
            if gait { Some(crate::sim::explore::cycle::last_period_means(s, self.t_end, self.tol)?) } else { None };
        Ok(self
            .observe
            .iter()
            .map(|o| match o {
                Observable::Run(c) => c.of(&last),
                Observable::RLimit => match heading(&Model::new(s.params), s.initial.r) {
                    Heading::Circle { radius } => radius,
                    // −I13 / 0: a straight line, signed as the circle's radius would be.
                    Heading::Line => -Model::new(s.params).inertia.locked(s.initial.r).I13 / 0.0,
                },
                Observable::Net => last.position().distance(first.position()),
                Observable::Turning => last.theta - first.theta,
                Observable::Distance => distance.unwrap_or(f64::NAN),
                Observable::MeanSpeed => distance.unwrap_or(f64::NAN) / self.t_end,
                Observable::Ftle => ftle.unwrap_or(f64::NAN),
                Observable::MeanU => means.map_or(f64::NAN, |m| m.0),
                Observable::MeanOmega => means.map_or(f64::NAN, |m| m.1),
            })
            .collect())
    }

    fn simulation(&self, s: &Scenario) -> Simulation {
        let mut sim = Simulation::of(s, Direction::Forward, self.t_end, self.tol);
        sim.set_max_steps(MAX_STEPS);
        sim
    }

    /// ∫|u| dt over [0, T], from every step's dense output (see [`integral_of_abs`]).
    fn distance(&self, s: &Scenario) -> Result<f64, String> {
        let mut sim = self.simulation(s);
        let mut total = 0.0;
        let mut on_step = |t0: f64, t1: f64, at: &mut dyn FnMut(f64) -> crate::sim::Observables| {
            total += integral_of_abs(&mut |t| at(t).u, t0, t1);
        };
        // The horizon is T, so the last step ends there: nothing to take off.
        sim.advance_to_observed(self.t_end, &mut on_step).map_err(|e| e.to_string())?;
        Ok(total)
    }

    /// The largest finite-time Lyapunov exponent over [0, T] by renormalised
    /// neighbours: (1/T) Σ ln(|δ| / δ0) over renormalisations every
    /// [`FTLE_RENORMALISE`].
    fn ftle(&self, s: &Scenario) -> Result<f64, String> {
        use crate::sim::model::dynamics::slot::{P1, P2, R, Z};
        const REDUCED: [usize; 4] = [P1, P2, R, Z];
        let mut a = self.simulation(s);
        let mut b = a.clone();
        let mut y = *b.state();
        for k in REDUCED {
            y[k] += FTLE_OFFSET / 2.0; // a unit direction over four slots
        }
        b.set_state(y);
        let (mut sum, mut t) = (0.0, 0.0);
        while t < self.t_end {
            t = (t + FTLE_RENORMALISE).min(self.t_end);
            a.advance_to_exactly(t).map_err(|e| e.to_string())?;
            b.advance_to_exactly(t).map_err(|e| e.to_string())?;
            let (ya, mut yb) = (*a.state(), *b.state());
            let d = REDUCED.iter().map(|&k| (yb[k] - ya[k]).powi(2)).sum::<f64>().sqrt();
            if !(d.is_finite() && d > 0.0) {
                return Err(format!("ftle: the neighbour's distance became {d} at t = {t}"));
            }
            sum += math::ln(d / FTLE_OFFSET);
            for k in REDUCED {
                yb[k] = ya[k] + (yb[k] - ya[k]) * FTLE_OFFSET / d;
            }
            b.set_state(yb);
        }
        Ok(sum / self.t_end)
    }
}

/// ∫ |f| over [a, b] for a smooth f: 5-point Gauss–Legendre on each piece
/// between the sign changes of f (found on 8 sub-intervals and bisected), since
/// the kink of |f| at a root would cost Gauss its order.
pub(crate) fn integral_of_abs(f: &mut dyn FnMut(f64) -> f64, a: f64, b: f64) -> f64 {
    const NODES: [(f64, f64); 5] = [
        (0.0, 0.568_888_888_888_888_9),
        (-0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
        (0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
        (-0.906_179_845_938_664, 0.236_926_885_056_189_1),
        (0.906_179_845_938_664, 0.236_926_885_056_189_1),
    ];
    const PIECES: usize = 8;
    let gauss = |lo: f64, hi: f64, f: &mut dyn FnMut(f64) -> f64| {
        let (mid, half) = (0.5 * (lo + hi), 0.5 * (hi - lo));
        (half * NODES.iter().map(|&(x, w)| w * f(mid + half * x)).sum::<f64>()).abs()
    };
    let mut cuts = vec![a];
    let mut prev = (a, f(a));
    for k in 1..=PIECES {
        let t = if k == PIECES { b } else { a + (b - a) * k as f64 / PIECES as f64 };
        let ft = f(t);
        if prev.1 * ft < 0.0 {
            let (mut lo, mut hi, flo) = (prev.0, t, prev.1);
            for _ in 0..60 {
                let m = 0.5 * (lo + hi);
                if f(m) * flo > 0.0 { lo = m } else { hi = m }
            }
            cuts.push(0.5 * (lo + hi));
        }
        prev = (t, ft);
    }
    cuts.push(b);
    cuts.windows(2).map(|w| gauss(w[0], w[1], f)).sum()
}

/// An end time T for runs from 0 (sweeps, sections): in (0, TIME_LIMIT].
pub fn check_t_end(t_end: f64) -> Result<(), FieldError> {
    let hi = crate::sim::scenario::TIME_LIMIT;
    if t_end.is_finite() && t_end > 0.0 && t_end <= hi {
        Ok(())
    } else {
        Err(FieldError::new("t-end", format!("must be in (0, {hi:e}], got {t_end}")))
    }
}

/// Rows `⌊(K−1)n/N⌋ .. ⌊Kn/N⌋` of `n` for shard K of N (1-based).
pub fn shard_rows(k: usize, of: usize, n: usize) -> std::ops::Range<usize> {
    ((k - 1) * n / of)..(k * n / of)
}

/// Parses `--shard K/N`.
pub fn parse_shard(text: &str) -> Result<(usize, usize), String> {
    let bad = || format!("expected K/N with 1 <= K <= N, got {text:?}");
    let (k, n) = text.split_once('/').ok_or_else(bad)?;
    let (k, n): (usize, usize) = (k.trim().parse().map_err(|_| bad())?, n.trim().parse().map_err(|_| bad())?);
    if k >= 1 && k <= n { Ok((k, n)) } else { Err(bad()) }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::scenario::presets;

    fn sweep(vary: &[&str], observe: &str, t_end: f64) -> Sweep {
        Sweep {
            base: presets::find("fig-3.4.15").unwrap().scenario,
            vary: vary.iter().map(|v| Vary::parse(v).unwrap()).collect(),
            observe: Observable::parse_list(observe).unwrap(),
            t_end,
            tol: Tolerance::default(),
        }
    }

    #[test]
    fn names_paths_and_values() {
        assert_eq!(Target::parse("alpha").unwrap().path(), "params.alpha");
        assert_eq!(Target::parse("r").unwrap().path(), "initial.r");
        assert_eq!(Target::parse("mode.driven.wn").unwrap().path(), "mode.driven.wn");
        assert!(Target::parse("initial.alpha").is_none(), "a path names its table");
        assert!(Target::parse("Q").is_none());
        let v = Vary::parse("alpha=-1:1:5").unwrap();
        assert_eq!((0..5).map(|k| v.value(k)).collect::<Vec<_>>(), vec![-1.0, -0.5, 0.0, 0.5, 1.0]);
        assert_eq!(Vary::parse("eps=2:3:1").unwrap().value(0), 2.0);
        assert!(Vary::parse("A=-1:1:3").unwrap_err().contains("params.A: must be in [1e-6, 1e6]"));
        assert!(Vary::parse("A=1:2:0").unwrap_err().contains("N must be"));
        let s = sweep(&["alpha=0:1:2", "eps=0:2:3"], "x", 1.0);
        assert_eq!(s.len(), 6);
        assert_eq!(s.values(4), vec![1.0, 1.0], "row-major, the last fastest");
        assert_eq!(shard_rows(1, 3, 10), 0..3);
        assert_eq!(shard_rows(3, 3, 10), 6..10);
        assert!(parse_shard("0/2").is_err() && parse_shard("3/2").is_err() && parse_shard("1/2").is_ok());
    }

    /// The distance is ∫|u| dt: against a fine trapezoid over the same run.
    #[test]
    fn distance_against_a_fine_quadrature() {
        let s = sweep(&["alpha=1:1:1"], "distance,mean_speed,net,turning", 20.0);
        let cell = s.scenario(&s.values(0));
        let obs = s.observe_cell(&cell).unwrap();
        let mut sim = s.simulation(&cell);
        let n = 200_000;
        let mut fine = 0.0;
        let mut last = sim.observe().u.abs();
        for k in 1..=n {
            sim.advance_to(20.0 * k as f64 / n as f64).unwrap();
            let u = sim.observe().u.abs();
            fine += 0.5 * (last + u) * 20.0 / n as f64;
            last = u;
        }
        const QUADRATURE: f64 = 1e-8;
        assert!((obs[0] - fine).abs() < QUADRATURE * fine, "{} vs {fine}", obs[0]);
        assert_eq!(obs[1], obs[0] / 20.0);
        assert!(obs[2] <= obs[0], "the net displacement is at most the distance");
    }

    /// A sleigh whose reduced motion settles has a non-positive exponent; the
    /// exponent does not depend on the renormalisation's start offset much.
    #[test]
    fn ftle_of_a_settling_sleigh_is_not_positive() {
        let s = sweep(&["alpha=1:1:1"], "ftle", 200.0);
        let obs = s.observe_cell(&s.scenario(&s.values(0))).unwrap();
        assert!(obs[0] < 0.01, "{}", obs[0]);
    }
}
