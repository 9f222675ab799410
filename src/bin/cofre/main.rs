//! The `cofre` command: parses arguments into a typed configuration, runs
//! the command over the library, and maps the outcome to an exit code (0
//! success, 1 a plan incomplete or unsafe, a check failed; 2 bad input or
//! usage; 130 interrupted, nothing left behind). A closed pipe on standard
//! output ends the output quietly.

mod args;
mod commands;
mod config;
mod console;
mod io;

use std::process::ExitCode;

fn main() -> ExitCode {
    // Interrupted (SIGINT, SIGTERM, SIGHUP): the run's temporary files and
    // staged folders are removed, after any commit under way, and the exit
    // code is the shell's for an interrupt.
    let _ = ctrlc::set_handler(|| {
        let _hold = io::remove_staged();
        std::process::exit(130);
    });
    let config = match args::parse(std::env::args_os()) {
        Ok(config) => config,
        Err(exit) => return exit,
    };
    let console = console::Console::default();
    match commands::run(config, &console) {
        Ok(outcome) => outcome.exit_code(),
        Err(e) => {
            // One line, whatever the message quotes from the input.
            let message = cofre::plan::report::printable(&format!("{e:#}"));
            console.error(&format!("error: {message}"));
            ExitCode::from(2)
        }
    }
}
