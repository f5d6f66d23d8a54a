//! chaplygin-sleigh: a laboratory for the Chaplygin sleigh with an internal mass in an
//! ideal fluid. [`sim`] is the physics shared by the command line and the app.

pub mod sim;
