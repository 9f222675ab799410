//! Standard output and error, and how a command ended.

use anyhow::{Result, anyhow};
use std::cell::Cell;
use std::io::Write;
use std::process::ExitCode;

/// How a command that did its job ended.
pub enum Outcome {
    /// Everything is as asked.
    Success,
    /// A plan was written, but it leaves positions empty or is unsafe; or a
    /// verified plan failed a check.
    Failed,
}

impl Outcome {
    /// The process exit code.
    pub fn exit_code(self) -> ExitCode {
        match self {
            Outcome::Success => ExitCode::SUCCESS,
            Outcome::Failed => ExitCode::from(1),
        }
    }

    /// Success when `ok`.
    pub fn from_ok(ok: bool) -> Outcome {
        if ok {
            Outcome::Success
        } else {
            Outcome::Failed
        }
    }
}

/// Standard output and standard error. A closed pipe ends output quietly
/// (the reader has what it wanted, as with ripgrep); any other write
/// failure — a full disk, `/dev/full` — is an error (exit 2).
#[derive(Default)]
pub struct Console {
    out_closed: Cell<bool>,
    err_closed: Cell<bool>,
}

impl Console {
    fn write(closed: &Cell<bool>, mut stream: impl Write, what: &str, bytes: &[u8]) -> Result<()> {
        if closed.get() {
            return Ok(());
        }
        match stream.write_all(bytes).and_then(|()| stream.flush()) {
            Ok(()) => Ok(()),
            Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => {
                closed.set(true);
                Ok(())
            }
            Err(e) => Err(anyhow!("{what}: {e}")),
        }
    }

    /// Prints to standard output.
    ///
    /// # Errors
    /// A write error other than a closed pipe.
    pub fn out(&self, text: &str) -> Result<()> {
        self.out_bytes(text.as_bytes())
    }

    /// Prints bytes (a zip archive, say) to standard output.
    ///
    /// # Errors
    /// A write error other than a closed pipe.
    pub fn out_bytes(&self, bytes: &[u8]) -> Result<()> {
        Self::write(
            &self.out_closed,
            std::io::stdout().lock(),
            "standard output",
            bytes,
        )
    }

    /// Prints a line to standard error.
    pub fn note(&self, line: &str) -> Result<()> {
        Self::write(
            &self.err_closed,
            std::io::stderr().lock(),
            "standard error",
            format!("{line}\n").as_bytes(),
        )
    }

    /// Prints the final error line, ignoring failure (there is no one left
    /// to tell).
    pub fn error(&self, line: &str) {
        let _ = self.note(line);
    }
}
