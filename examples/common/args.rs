//! The command line of an example: `--name VALUE` options and bare `--name` switches, shared
//! by the examples (each includes this file with `#[path = "common/args.rs"] mod args;`).
//!
//! A value that does not read as the option's type is an error naming the option and the
//! value, never a silent fallback to the default.

// Each example uses some of these.
#![allow(dead_code)]

use std::fmt;
use std::str::FromStr;

/// The words after the program's name.
pub struct Args(Vec<String>);

/// An option whose value is missing or does not read.
pub struct ArgError(String);

impl fmt::Display for ArgError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

// The message alone: a `main` that returns the error prints it with `Debug`.
impl fmt::Debug for ArgError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for ArgError {}

impl Args {
    /// The process's command line.
    pub fn from_env() -> Self {
        Self(std::env::args().skip(1).collect())
    }

    /// Words given directly (as a test runs an example).
    pub fn from_words(words: &[&str]) -> Self {
        Self(words.iter().map(|w| w.to_string()).collect())
    }

    /// Whether the switch `name` (e.g. `"--json"`) is given.
    pub fn has(&self, name: &str) -> bool {
        self.0.iter().any(|a| a == name)
    }

    /// The word after the option `name`; `None` where the option is not given, an error
    /// where it is the last word.
    pub fn value(&self, name: &str) -> Result<Option<&str>, ArgError> {
        match self.0.iter().position(|a| a == name) {
            None => Ok(None),
            Some(i) => match self.0.get(i + 1) {
                Some(v) => Ok(Some(v.as_str())),
                None => Err(ArgError(format!("{name}: a value must follow"))),
            },
        }
    }

    /// The value of `name` read as a `T`; `None` where the option is not given.
    pub fn parse<T: FromStr>(&self, name: &str) -> Result<Option<T>, ArgError> {
        match self.value(name)? {
            None => Ok(None),
            Some(v) => v.parse().map(Some).map_err(|_| {
                ArgError(format!(
                    "{name} {v}: not a valid {}",
                    std::any::type_name::<T>()
                ))
            }),
        }
    }

    /// The value of `name` read as a `T`, or `default` where the option is not given.
    pub fn get<T: FromStr>(&self, name: &str, default: T) -> Result<T, ArgError> {
        Ok(self.parse(name)?.unwrap_or(default))
    }
}

/// `r`'s value, or the error printed on stderr and the process ended with status 2 (for the
/// examples whose `main` returns no `Result`).
pub fn or_exit<T>(r: Result<T, ArgError>) -> T {
    r.unwrap_or_else(|e| {
        eprintln!("{e}");
        std::process::exit(2)
    })
}
