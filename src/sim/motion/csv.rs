//! The trajectory as CSV, the command line's output format (and the app's export):
//! numbers in Rust's shortest round-trip form, so nothing is lost.

use std::io::{self, Write};

use crate::sim::motion::trajectory::Trajectory;

pub const HEADER: &str = "t,x,y,theta,r,r_dot,omega,u,p1,p2,energy";
pub const DRIVEN_HEADER: &str = ",r_target,F,work";

pub fn write<W: Write + ?Sized>(w: &mut W, traj: &Trajectory) -> io::Result<()> {
    write!(w, "{HEADER}")?;
    if traj.driven {
        write!(w, "{DRIVEN_HEADER}")?;
    }
    writeln!(w)?;
    for s in &traj.samples {
        let o = &s.obs;
        write!(
            w,
            "{},{},{},{},{},{},{},{},{},{},{}",
            s.t, o.x, o.y, o.theta, o.r, o.r_dot, o.omega, o.u, o.p1, o.p2, o.energy
        )?;
        if traj.driven {
            write!(w, ",{},{},{}", s.r_target.unwrap_or(o.r), o.force, o.work)?;
        }
        writeln!(w)?;
    }
    Ok(())
}
