//! The command's errors and their exit codes: 2 for anything the user must fix in the case or
//! the command line (nothing has been written then), 1 for a run that failed, 3 for a collect
//! that found rows of a study not finished.

/// The exit code of `study --collect` when rows of the study did not finish.
pub const INCOMPLETE: u8 = 3;

/// An error of the command.
#[derive(Debug)]
pub enum CliError {
    /// Case, validation or usage problems (exit code 2), one message each.
    Case(Vec<String>),
    /// A command-line problem outside the case, e.g. an output folder that holds a previous
    /// run (exit code 2; nothing written).
    Usage(String),
    /// A simulation failure, e.g. a blow-up (exit code 1).
    Simulation(String),
    /// A simulation failure already reported in the JSON summary (exit code 1).
    Reported(String),
    /// An output could not be written (exit code 1).
    Io(String),
    /// Stopped by Ctrl-C or SIGTERM, a checkpoint written; the message says how to resume
    /// (exit code 130).
    Interrupted(String),
    /// `study --collect`: rows not finished, listed in the message and in the summary, which
    /// has been written for the rows that finished (exit code 3).
    Incomplete(String),
}

impl CliError {
    /// One case problem.
    pub fn case(msg: impl Into<String>) -> Self {
        CliError::Case(vec![msg.into()])
    }
    /// The process exit code.
    pub fn code(&self) -> u8 {
        match self {
            CliError::Case(_) | CliError::Usage(_) => 2,
            CliError::Interrupted(_) => crate::interrupt::EXIT_CODE,
            CliError::Incomplete(_) => INCOMPLETE,
            _ => 1,
        }
    }
}

impl std::fmt::Display for CliError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            CliError::Case(v) => {
                writeln!(
                    f,
                    "invalid case ({} problem{}):",
                    v.len(),
                    if v.len() == 1 { "" } else { "s" }
                )?;
                for m in v {
                    writeln!(f, "  {m}")?;
                }
                Ok(())
            }
            CliError::Simulation(m) | CliError::Reported(m) => {
                writeln!(f, "simulation failed: {m}")
            }
            CliError::Usage(m) => writeln!(f, "{m}"),
            CliError::Io(m) => writeln!(f, "output error: {m}"),
            CliError::Interrupted(m) | CliError::Incomplete(m) => writeln!(f, "{m}"),
        }
    }
}

impl From<std::io::Error> for CliError {
    fn from(e: std::io::Error) -> Self {
        CliError::Io(e.to_string())
    }
}
