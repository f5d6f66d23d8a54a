//! `sleigh params`: the scenario's fields as a Markdown table, from the same
//! table the app's sliders and checks use, so the two cannot disagree.

use chaplygin_sleigh::sim::scenario;

use crate::{Failure, to_stdout};

pub fn params() -> Result<(), Failure> {
    to_stdout(|w| write!(w, "{}", scenario::fields_markdown()))
}
