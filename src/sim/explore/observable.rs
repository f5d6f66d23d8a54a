//! What a sweep's row reports about its cell, by name: a column of `sleigh
//! run`'s row at T, the held-mass limit radius, or a number of the whole run
//! (distance, net displacement, turning, mean speed, the largest FTLE).

/// What a row reports about its cell.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Observable {
    /// A column of `sleigh run`'s row at T.
    Run(RunColumn),
    /// The held-mass limit radius −I13/I23 at r = initial.r (±inf: a straight line).
    RLimit,
    /// ∫|u| dt over [0, T].
    Distance,
    /// |P(T) − P(0)|.
    Net,
    /// θ(T) − θ(0).
    Turning,
    /// Distance / T.
    MeanSpeed,
    /// The largest finite-time Lyapunov exponent of the reduced state.
    Ftle,
    /// The mean of u over the last whole gait period before T.
    MeanU,
    /// The mean of omega over the same period.
    MeanOmega,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RunColumn {
    X,
    Y,
    Theta,
    R,
    RDot,
    Omega,
    U,
    P1,
    P2,
    Energy,
}

/// The observables a sweep reports unless told otherwise: `sleigh run`'s columns at T.
pub const DEFAULT_OBSERVE: &str = "x,y,theta,r,r_dot,omega,u,p1,p2,energy";

const NAMES: &[(&str, Observable)] = &[
    ("x", Observable::Run(RunColumn::X)),
    ("y", Observable::Run(RunColumn::Y)),
    ("theta", Observable::Run(RunColumn::Theta)),
    ("r", Observable::Run(RunColumn::R)),
    ("r_dot", Observable::Run(RunColumn::RDot)),
    ("omega", Observable::Run(RunColumn::Omega)),
    ("u", Observable::Run(RunColumn::U)),
    ("p1", Observable::Run(RunColumn::P1)),
    ("p2", Observable::Run(RunColumn::P2)),
    ("energy", Observable::Run(RunColumn::Energy)),
    ("R_limit", Observable::RLimit),
    ("distance", Observable::Distance),
    ("net", Observable::Net),
    ("turning", Observable::Turning),
    ("mean_speed", Observable::MeanSpeed),
    ("ftle", Observable::Ftle),
    ("mean_u", Observable::MeanU),
    ("mean_omega", Observable::MeanOmega),
];

impl Observable {
    pub fn name(self) -> &'static str {
        NAMES.iter().find(|(_, o)| *o == self).map_or("?", |(n, _)| n)
    }

    /// A comma-separated list of names.
    pub fn parse_list(text: &str) -> Result<Vec<Observable>, String> {
        text.split(',')
            .map(|n| {
                let n = n.trim();
                NAMES.iter().find(|(name, _)| *name == n).map(|(_, o)| *o).ok_or_else(|| {
                    let all: Vec<&str> = NAMES.iter().map(|(n, _)| *n).collect();
                    format!("{n:?} is not an observable; one of {}", all.join(", "))
                })
            })
            .collect()
    }
}

impl RunColumn {
    /// A run column by its CSV name (`x` … `energy`).
    pub fn parse(name: &str) -> Option<RunColumn> {
        NAMES.iter().find_map(|(n, o)| match o {
            Observable::Run(c) if *n == name => Some(*c),
            _ => None,
        })
    }

    pub fn name(self) -> &'static str {
        Observable::Run(self).name()
    }

    /// Its value in `o`.
    pub fn of(self, o: &crate::sim::Observables) -> f64 {
        match self {
            RunColumn::X => o.x,
            RunColumn::Y => o.y,
            RunColumn::Theta => o.theta,
            RunColumn::R => o.r,
            RunColumn::RDot => o.r_dot,
            RunColumn::Omega => o.omega,
            RunColumn::U => o.u,
            RunColumn::P1 => o.p1,
            RunColumn::P2 => o.p2,
            RunColumn::Energy => o.energy,
        }
    }
}
