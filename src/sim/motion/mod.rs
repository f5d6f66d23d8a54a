//! One sleigh in time: the running [`simulation::Simulation`] and its live
//! [`edit::Edit`]s, whole runs from
//! t = 0 both ways ([`trajectory`]), the trajectory CSV, and where a held mass's
//! motion settles ([`limit`]).

pub mod csv;
pub mod edit;
pub mod limit;
pub mod simulation;
mod stepper;
pub mod trajectory;
