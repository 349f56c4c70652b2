//! One module per subcommand: its clap arguments and its `run`.

pub mod check;
pub mod chronicle;
pub mod fmt;
pub mod plan;
pub mod stnu;
pub mod validate;
