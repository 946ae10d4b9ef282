//! Paddle motion time series `(t, x)` and their text files, as DualSPHysics reads for a
//! prescribed rectilinear motion (`<mvrectfile>` with `fieldtime="0" fieldx="1"`).
//!
//! **Format written**: UTF-8 text, one header line `time [s];x [m]`, then one line per sample
//! `t;x` with `;` as separator (DualSPHysics's CSV convention) and every number in Rust's
//! shortest round-trip form, so reading a written file gives back the same `f64`s bitwise.
//!
//! **Formats read**: fields separated by `;`, `,`, tabs or spaces (any mix); the first field is
//! the time (s), the second the displacement (m), further fields (e.g. `y`, `z` of a
//! DualSPHysics four-column file) are ignored. Blank lines and lines starting with `#` are
//! skipped, and so are header lines (lines whose first field is not a number) before the first
//! data line. Times must be finite and strictly increasing.

use std::fmt::Write as _;
use std::io::{BufRead, Write};
use std::path::Path;

use crate::ConfigError;

/// An error reading or writing a motion file.
#[derive(Debug, thiserror::Error)]
pub enum MotionFileError {
    /// The file could not be read or written.
    #[error("motion file I/O: {0}")]
    Io(#[from] std::io::Error),
    /// A line could not be parsed.
    #[error("motion file line {line}: {reason}")]
    Parse {
        /// 1-based line number.
        line: usize,
        /// What is wrong with it.
        reason: String,
    },
    /// The series read is not a valid motion (e.g. times not increasing).
    #[error("motion series: {0}")]
    Config(#[from] ConfigError),
}

/// A sampled paddle motion: times `t` (s) and displacements `x` (m) (for a flap, the
/// horizontal displacement at the still water level).
#[derive(Debug, Clone, PartialEq)]
pub struct MotionSeries {
    time: Vec<f64>,
    position: Vec<f64>,
}

impl MotionSeries {
    /// A validated series: equal lengths, at least one sample, finite values, strictly
    /// increasing times.
    ///
    /// # Errors
    /// [`ConfigError`] naming `time` or `position`.
    pub fn new(time: Vec<f64>, position: Vec<f64>) -> Result<Self, ConfigError> {
        if time.is_empty() {
            return Err(ConfigError::Invalid {
                field: "time".into(),
                reason: "empty series".into(),
            });
        }
        if time.len() != position.len() {
            return Err(ConfigError::Invalid {
                field: "position".into(),
                reason: format!("{} values for {} times", position.len(), time.len()),
            });
        }
        for (i, (&t, &x)) in time.iter().zip(&position).enumerate() {
            if !t.is_finite() {
                return Err(ConfigError::out_of_range(format!("time[{i}]"), t, "finite"));
            }
            if !x.is_finite() {
                return Err(ConfigError::out_of_range(
                    format!("position[{i}]"),
                    x,
                    "finite",
                ));
            }
            if i > 0 && t <= time[i - 1] {
                return Err(ConfigError::out_of_range(
                    format!("time[{i}]"),
                    t,
                    format!("> time[{}] = {} (strictly increasing)", i - 1, time[i - 1]),
                ));
            }
        }
        Ok(Self { time, position })
    }

    /// Times (s).
    pub fn time(&self) -> &[f64] {
        &self.time
    }
    /// Displacements (m).
    pub fn position(&self) -> &[f64] {
        &self.position
    }
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.time.len()
    }
    /// Always false (a series has at least one sample); for clippy's `len_without_is_empty`.
    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }

    /// Linear interpolation of the displacement at `t` (s), held constant outside the series.
    pub fn position_at(&self, t: f64) -> f64 {
        let n = self.time.len();
        if t <= self.time[0] {
            return self.position[0];
        }
        if t >= self.time[n - 1] {
            return self.position[n - 1];
        }
        let j = self.time.partition_point(|&s| s <= t);
        let (t0, t1) = (self.time[j - 1], self.time[j]);
        let (x0, x1) = (self.position[j - 1], self.position[j]);
        x0 + (x1 - x0) * (t - t0) / (t1 - t0)
    }

    /// The file text in the written format (header and `t;x` lines).
    pub fn to_text(&self) -> String {
        let mut s = String::with_capacity(self.time.len() * 40 + 16);
        s.push_str("time [s];x [m]\n");
        for (t, x) in self.time.iter().zip(&self.position) {
            // Writing to a String cannot fail.
            let _ = writeln!(s, "{t:?};{x:?}");
        }
        s
    }

    /// Writes the series in the written format.
    ///
    /// # Errors
    /// [`MotionFileError::Io`].
    pub fn write<W: Write>(&self, mut w: W) -> Result<(), MotionFileError> {
        w.write_all(self.to_text().as_bytes())?;
        Ok(())
    }

    /// Writes the series to a file at `path`.
    ///
    /// # Errors
    /// [`MotionFileError::Io`].
    pub fn write_file(&self, path: impl AsRef<Path>) -> Result<(), MotionFileError> {
        let f = std::fs::File::create(path)?;
        self.write(std::io::BufWriter::new(f))
    }

    /// Reads a series in any of the accepted formats.
    ///
    /// # Errors
    /// [`MotionFileError::Parse`] with the line number, or [`MotionFileError::Config`] when
    /// the series is invalid (e.g. times not increasing), or [`MotionFileError::Io`].
    ///
    /// ```
    /// use sphwave::wave::MotionSeries;
    /// let text = "Time (s);X (m);Y (m);Z (m)\n0.0;0.0;0;0\n0.1;0.01;0;0\n";
    /// let m = MotionSeries::read(text.as_bytes()).unwrap();
    /// assert_eq!(m.position(), &[0.0, 0.01]);
    /// let m2 = MotionSeries::read("# t x\n0 0\n0.1\t0.01\n".as_bytes()).unwrap();
    /// assert_eq!(m, m2);
    /// ```
    pub fn read<R: BufRead>(r: R) -> Result<Self, MotionFileError> {
        let mut time = Vec::new();
        let mut position = Vec::new();
        for (i, line) in r.lines().enumerate() {
            let line = line?;
            let trimmed = line.trim();
            if trimmed.is_empty() || trimmed.starts_with('#') {
                continue;
            }
            let mut fields = trimmed
                .split(|c: char| c == ';' || c == ',' || c.is_whitespace())
                .filter(|f| !f.is_empty());
            let first = fields.next().unwrap_or("");
            let t = match first.parse::<f64>() {
                Ok(t) => t,
                Err(_) if time.is_empty() => continue, // header
                Err(_) => {
                    return Err(MotionFileError::Parse {
                        line: i + 1,
                        reason: format!("time field `{first}` is not a number"),
                    });
                }
            };
            let second = fields.next().ok_or_else(|| MotionFileError::Parse {
                line: i + 1,
                reason: "missing displacement field".into(),
            })?;
            let x = second.parse::<f64>().map_err(|_| MotionFileError::Parse {
                line: i + 1,
                reason: format!("displacement field `{second}` is not a number"),
            })?;
            time.push(t);
            position.push(x);
        }
        Ok(Self::new(time, position)?)
    }

    /// Reads a series from the file at `path`.
    ///
    /// # Errors
    /// As [`MotionSeries::read`].
    pub fn read_file(path: impl AsRef<Path>) -> Result<Self, MotionFileError> {
        let f = std::fs::File::open(path)?;
        Self::read(std::io::BufReader::new(f))
    }
}
