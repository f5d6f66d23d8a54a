//! Which compiled copy of the right-hand side a model runs, and the test that
//! the copies agree with the general one.

use crate::sim::model::params::Params;

/// The right-hand side is compiled four times, each without the branches and
/// the zero terms of what its models lack. Taken at run time, they cost the
/// steering planner two thirds more time per plan, and made one evaluation with
/// drag 1.6x the ideal fluid's (1.2x on its own copy; `cargo bench --bench
/// integrate`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Path {
    /// The ideal fluid on the blade line: the dissertation's arithmetic, to the bit.
    Plain,
    /// The mass on the blade line, no rotor, with drag or the mass's damper.
    Lossy,
    /// The mass on the blade line, a rotor, any drag and damper.
    Rotor,
    /// Any track, rotor, drag and damper.
    General,
}

impl Path {
    pub(super) fn of(params: &Params) -> Path {
        let lossless = params.drag.is_zero() && params.c == 0.0;
        match (params.track.is_zero(), params.rotor.J > 0.0) {
            (false, _) => Path::General,
            (true, true) => Path::Rotor,
            (true, false) if lossless => Path::Plain,
            (true, false) => Path::Lossy,
        }
    }
}

/// Calls `model.f::<TRACK, ROTOR, LOSS>(args)` with the flags of its
/// [`Path`]: the one place a path is turned into its copy's flags.
macro_rules! on_path {
    ($model:expr, $f:ident($($arg:expr),*)) => {
        match $model.path {
            $crate::sim::model::paths::Path::Plain => $model.$f::<false, false, false>($($arg),*),
            $crate::sim::model::paths::Path::Lossy => $model.$f::<false, false, true>($($arg),*),
            $crate::sim::model::paths::Path::Rotor => $model.$f::<false, true, true>($($arg),*),
            $crate::sim::model::paths::Path::General => $model.$f::<true, true, true>($($arg),*),
        }
    };
}
pub(super) use on_path;

#[cfg(test)]
mod tests {
    use super::Path;
    use crate::sim::model::additions::{Drag, Gait, Rotor, RotorDrive};
    use crate::sim::model::dynamics::{Drive, Model, Observables, Vector};
    use crate::sim::model::params::Params;

    /// An elliptic sleigh whose blade is off its axis and turned, so every term
    /// of the drag's twist is there.
    fn sleigh() -> Params {
        Params { b: 0.3, alpha: 0.4, ..Params::default() }
    }

    /// How far a copy may differ from the general path: the same equations,
    /// with the blade line's zeros and the free-mass solve written out, so they
    /// round differently.
    const PATHS_AGREE: f64 = 1e-12;

    fn seen(o: &Observables) -> [f64; 12] {
        [o.r_dot, o.omega, o.u, o.p3, o.p_r, o.energy, o.force, o.psi_dot, o.tau, o.constraint, o.work, o.dissipated]
    }

    fn close(a: &[f64], b: &[f64], what: &str) {
        for (k, (x, y)) in a.iter().zip(b).enumerate() {
            assert!((x - y).abs() <= PATHS_AGREE * (1.0 + x.abs().max(y.abs())), "{what}, entry {k}: {x} against {y}");
        }
    }

    /// Every model on the copy it runs gives what the general path gives: its
    /// right-hand side, what it shows and the mass's force, for each drive.
    #[test]
    fn each_copy_agrees_with_the_general_path() {
        let base = sleigh();
        let drag = Drag { linear: [0.05, 0.1, 0.1], quadratic: [0.02, 0.05, 0.05] };
        let rotor = Rotor { J: 0.1, k: 0.5, c: 0.05 };
        let gait = Gait { mean: 0.1, amplitude: 0.3, period: 2.0, phase: 0.4 };
        let mut lossy = base;
        lossy.drag = drag;
        let mut damped = base;
        damped.c = 0.3;
        let mut spun = lossy;
        spun.rotor = rotor;
        let mut bare_rotor = base;
        bare_rotor.rotor = rotor;
        let models = [
            (Path::Plain, Model::new(base)),
            (Path::Lossy, Model::new(lossy)),
            (Path::Lossy, Model::new(damped)),
            (Path::Rotor, Model::new(spun)),
            (Path::Rotor, Model::new(bare_rotor)),
            (Path::Rotor, Model::with_rotor(spun, RotorDrive::Torque(gait))),
            (Path::Rotor, Model::with_rotor(spun, RotorDrive::Rate(gait))),
        ];
        let drives = [Drive::Spring, Drive::Held, Drive::Actuated { wn: 3.0, r_target: 0.4 }];
        let states: [Vector; 2] = [
            [0.1, 0.2, 0.3, 1.0, 0.5, 0.5, 0.1, 0.0, 0.2, 0.05, 0.0],
            [-2.0, 1.0, -1.2, -0.7, -0.3, 1.4, -0.6, 3.0, -1.0, -0.4, 2.0],
        ];
        for (path, model) in models {
            assert_eq!(model.path, path, "{:?} runs its copy", model.params);
            let mut general = model;
            general.path = Path::General;
            for drive in drives {
                for (t, y) in states.iter().enumerate() {
                    let t = 0.7 * t as f64;
                    let what = format!("{path:?}, {drive:?}, t = {t}");
                    close(&model.rhs(t, y, &drive), &general.rhs(t, y, &drive), &format!("{what}: y'"));
                    close(&seen(&model.observe(t, y, &drive)), &seen(&general.observe(t, y, &drive)), &what);
                    close(&[model.force(t, y, &drive)], &[general.force(t, y, &drive)], &format!("{what}: F"));
                }
            }
        }
    }

    /// A track puts any model on the general path.
    #[test]
    fn a_track_takes_the_general_path() {
        let mut p = sleigh();
        p.track.angle = 0.2;
        assert_eq!(Path::of(&p), Path::General);
    }
}
