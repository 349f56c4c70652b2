//! Exit codes shared by every subcommand.

use std::process::ExitCode;

/// No error (warnings allowed); for `plan`, a plan was found.
pub const OK: u8 = 0;
/// The input has errors (`check`, `chronicle`); for `plan`, proved unsolvable; for `stnu check`, not controllable.
pub const FAILED: u8 = 1;
/// Usage or I/O problem, or input that cannot be read at all; for `plan` and `validate`, any input error.
pub const USAGE: u8 = 2;
/// A search limit (time or nodes) was reached without an answer, or a
/// search that proves nothing (`--strategy sequential`) gave up.
pub const LIMIT: u8 = 3;

pub fn code(c: u8) -> ExitCode {
    ExitCode::from(c)
}
