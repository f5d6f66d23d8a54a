//! The model: MODEL.md's parameters and their table, the body's shape and the
//! fluid's added mass (the panel method), the equations of motion, the actuator's
//! schedules and the held-mass closed form. Nothing here integrates in time.

pub mod actuator;
pub mod additions;
pub mod body_report;
pub mod dynamics;
pub mod field;
pub mod held_mass;
pub mod inertia;
pub mod kinematics;
pub mod limits;
pub mod observe;
pub mod panel_method;
pub mod params;
pub mod paths;
pub mod shape;
pub mod state;
