//! The trajectory as CSV, the command line's output format (and the app's export):
//! numbers in Rust's shortest round-trip form, so nothing is lost. The columns
//! beyond the first eleven appear only where the scenario has what they report,
//! so a scenario without them gives the bytes it always gave.

use std::io::{self, Write};

use crate::sim::model::additions::RotorDrive;
use crate::sim::motion::trajectory::Trajectory;
use crate::sim::scenario::{Mode, Scenario};

pub const HEADER: &str = "t,x,y,theta,r,r_dot,omega,u,p1,p2,energy";

/// Which optional columns a run writes, in this order.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Columns {
    /// `r_target,F`: the mass is driven.
    pub driven: bool,
    /// `psi,psi_dot,tau`: there is a rotor (J_r > 0).
    pub rotor: bool,
    /// `work`: the mass is driven or the rotor's motor is.
    pub work: bool,
    /// `dissipated`: drag or a damper is on.
    pub dissipated: bool,
}

impl Columns {
    pub fn of(s: &Scenario) -> Self {
        let p = &s.params;
        let driven = matches!(s.mode, Mode::Driven(_));
        Columns {
            driven,
            rotor: p.rotor.J > 0.0,
            work: driven || !matches!(s.rotor_drive, RotorDrive::Free),
            dissipated: p.c > 0.0 || p.rotor.c > 0.0 || p.drag.linear.iter().chain(&p.drag.quadratic).any(|&v| v > 0.0),
        }
    }

    /// The header line's names, the first eleven included.
    pub fn names(&self) -> Vec<&'static str> {
        let mut v: Vec<&str> = HEADER.split(',').collect();
        if self.driven {
            v.extend(["r_target", "F"]);
        }
        if self.rotor {
            v.extend(["psi", "psi_dot", "tau"]);
        }
        if self.work {
            v.push("work");
        }
        if self.dissipated {
            v.push("dissipated");
        }
        v
    }
}

pub fn write<W: Write + ?Sized>(w: &mut W, traj: &Trajectory) -> io::Result<()> {
    let cols = traj.columns;
    writeln!(w, "{}", cols.names().join(","))?;
    for s in &traj.samples {
        let o = &s.obs;
        write!(
            w,
            "{},{},{},{},{},{},{},{},{},{},{}",
            s.t, o.x, o.y, o.theta, o.r, o.r_dot, o.omega, o.u, o.p1, o.p2, o.energy
        )?;
        if cols.driven {
            write!(w, ",{},{}", s.r_target.unwrap_or(o.r), o.force)?;
        }
        if cols.rotor {
            write!(w, ",{},{},{}", o.psi, o.psi_dot, o.tau)?;
        }
        if cols.work {
            write!(w, ",{}", o.work)?;
        }
        if cols.dissipated {
            write!(w, ",{}", o.dissipated)?;
        }
        writeln!(w)?;
    }
    Ok(())
}
