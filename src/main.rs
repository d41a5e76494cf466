//! `hisrl`: simulate the half car with passive and HIS suspensions, inspect its modes and
//! frequency responses, train and compare controllers, reproduce the paper's study.
//! Exit codes: 0 success, 2 bad input, 1 runtime failure.
use std::process::ExitCode;

use clap::Parser;

mod cli;

fn main() -> ExitCode {
    let args = cli::Cli::parse();
    match cli::run(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            let mut source = std::error::Error::source(&e);
            while let Some(s) = source {
                eprintln!("  caused by: {s}");
                source = s.source();
            }
            ExitCode::from(e.exit_code())
        }
    }
}
