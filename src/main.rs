//! `recad`: the command-line program.
//!
//! Exit codes: 0 ok; 1 the model failed (a feature, a sketch or the result is invalid);
//! 2 usage or I/O error (bad arguments, unreadable or unwritable files).

mod cli;

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    let args = cli::Cli::parse();
    cli::run(args)
}
