//! The `cofre` command: parses arguments, runs the command, maps the outcome
//! to an exit code (0 success, 1 plan incomplete, 2 bad input or usage).

mod args;
mod commands;

use std::process::ExitCode;

fn main() -> ExitCode {
    let config = match args::parse(std::env::args_os()) {
        Ok(config) => config,
        Err(exit) => return exit,
    };
    match commands::run(config) {
        Ok(outcome) => outcome.exit_code(),
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(2)
        }
    }
}
