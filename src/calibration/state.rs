//! The state of a calibration between two iterations, and its file format.
//!
//! A calibration's iterations depend on each other: the input of iteration `k + 1` is computed
//! from the input and the measured output of iteration `k`. [`CalibrationState`] holds all of
//! it (the input components of the next run and every iteration so far), so that the
//! iterations can run in separate processes, e.g. as a chain of batch jobs: each one reads the
//! state, runs one flume run ([`crate::calibration::RegularCalibrator::step`],
//! [`crate::calibration::IrregularCalibrator::step`]) and writes the state back. A calibration
//! continued that way gives bit for bit the iterations of one that ran in a single call.
//!
//! # The file format (version 1)
//!
//! UTF-8 text, one record per line, fields separated by single spaces; every real number is
//! written as Rust's `{:?}` writes an `f64` (the shortest decimal that reads back to the same
//! bits; `inf`, `-inf`, `NaN`), so that the state reads back exactly:
//!
//! ```text
//! sphwave calibration state
//! format 1
//! kind regular|irregular
//! label <free text, the rest of the line>
//! input <K>
//! <frequency> <amplitude> <phase>                  (K lines: the next run's input)
//! iterations <N>
//! iteration <index> <converged 0|1> <amplitude_error> <phase_error>   (N blocks of:)
//! paddle <M>
//! <t> <position>                                   (M lines)
//! record <dt> <t0> <L>
//! <eta>                                            (L lines)
//! components <C>
//! <frequency> <dominant 0|1> <target_amplitude> <target_phase> <input_amplitude> <input_phase> <output_amplitude> <output_phase> <amplitude_error> <phase_error>
//! crc32 <8 lowercase hex digits>
//! ```
//!
//! The last line holds the CRC-32 (IEEE) of every byte before it, so that a truncated or
//! edited file is detected. The label is the caller's: e.g. a fingerprint of the flume and the
//! options, which the caller checks before continuing (the calibrators check the target).

use std::fmt::Write as _;
use std::io::{Read, Write};

use crate::calibration::history::{ComponentState, History, Iteration};
use crate::calibration::record::Record;
use crate::wave::MotionSeries;
use crate::wave::synthesis::Component;

/// The first line of a state file.
const MAGIC: &str = "sphwave calibration state";
/// The format version this crate writes and reads.
pub const STATE_FORMAT_VERSION: u32 = 1;

/// The kind of target a state belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TargetKind {
    /// A regular wave ([`crate::calibration::RegularCalibrator`]).
    Regular,
    /// An irregular record or a focused group ([`crate::calibration::IrregularCalibrator`]).
    Irregular,
}

impl TargetKind {
    /// The name in the file: `regular` or `irregular`.
    pub fn name(self) -> &'static str {
        match self {
            TargetKind::Regular => "regular",
            TargetKind::Irregular => "irregular",
        }
    }
}

/// Where a calibration stands after its last iteration.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// Another iteration is to run (none has yet, or the last one missed the tolerances and
    /// iterations are left).
    Next,
    /// The last iteration met the tolerances.
    Converged,
    /// `max_iterations` iterations ran and the last one missed the tolerances.
    NotConverged,
}

/// Why a state file cannot be read, or does not belong to the calibration it is given to.
#[derive(Debug, thiserror::Error)]
pub enum StateError {
    /// Reading failed.
    #[error("reading the calibration state: {0}")]
    Io(#[from] std::io::Error),
    /// The file is not a calibration state.
    #[error("not a sphwave calibration state (its first line is not `{MAGIC}`)")]
    NotAState,
    /// A format version this crate does not read.
    #[error("calibration state format {found}; this sphwave reads format {supported}")]
    Version {
        /// The file's version.
        found: u32,
        /// The version this crate reads.
        supported: u32,
    },
    /// The file ends before its checksum line: it was cut short.
    #[error("the calibration state is truncated (no checksum line at its end)")]
    Truncated,
    /// The checksum does not match the contents.
    #[error(
        "the calibration state is corrupt: CRC-32 {computed:08x} of its contents, {stored:08x} recorded"
    )]
    Checksum {
        /// The recorded CRC-32.
        stored: u32,
        /// The CRC-32 of the contents.
        computed: u32,
    },
    /// A line that does not read.
    #[error("calibration state, line {line}: {reason}")]
    Malformed {
        /// 1-based line number.
        line: usize,
        /// What is wrong with it.
        reason: String,
    },
    /// The state is well formed but belongs to another calibration.
    #[error("the calibration state belongs to another calibration: {0}")]
    Mismatch(String),
}

/// The state of a calibration between iterations: the kind of target, the caller's label, the
/// input components of the next run and every iteration so far. See the
/// [module documentation](self) for the file format.
#[derive(Debug, Clone, PartialEq)]
pub struct CalibrationState {
    /// The kind of target.
    pub kind: TargetKind,
    /// The caller's label (one line, no line break), written and read back as it is.
    pub label: String,
    /// The input components (at the control point) of the next run: after an iteration that
    /// missed the tolerances, the corrected ones; after a converged one, its own.
    pub input: Vec<Component>,
    /// Every iteration so far.
    pub history: History,
}

fn flag(b: bool) -> u8 {
    u8::from(b)
}

impl CalibrationState {
    /// The state as the text of its file.
    ///
    /// Line breaks in the label are written as spaces (the label is one line).
    pub fn to_text(&self) -> String {
        let mut s = String::new();
        let label = self.label.replace(['\n', '\r'], " ");
        // Writing to a String cannot fail.
        let _ = writeln!(s, "{MAGIC}\nformat {STATE_FORMAT_VERSION}");
        let _ = writeln!(s, "kind {}\nlabel {label}", self.kind.name());
        let _ = writeln!(s, "input {}", self.input.len());
        for c in &self.input {
            let _ = writeln!(s, "{:?} {:?} {:?}", c.frequency, c.amplitude, c.phase);
        }
        let _ = writeln!(s, "iterations {}", self.history.len());
        for it in &self.history.iterations {
            let _ = writeln!(
                s,
                "iteration {} {} {:?} {:?}",
                it.index,
                flag(it.converged),
                it.amplitude_error,
                it.phase_error
            );
            let _ = writeln!(s, "paddle {}", it.paddle.len());
            for (t, x) in it.paddle.time().iter().zip(it.paddle.position()) {
                let _ = writeln!(s, "{t:?} {x:?}");
            }
            let r = &it.record;
            let _ = writeln!(s, "record {:?} {:?} {}", r.dt(), r.t0(), r.len());
            for e in r.eta() {
                let _ = writeln!(s, "{e:?}");
            }
            let _ = writeln!(s, "components {}", it.components.len());
            for c in &it.components {
                let _ = writeln!(
                    s,
                    "{:?} {} {:?} {:?} {:?} {:?} {:?} {:?} {:?} {:?}",
                    c.frequency,
                    flag(c.dominant),
                    c.target_amplitude,
                    c.target_phase,
                    c.input_amplitude,
                    c.input_phase,
                    c.output_amplitude,
                    c.output_phase,
                    c.amplitude_error,
                    c.phase_error
                );
            }
        }
        let crc = crc32fast::hash(s.as_bytes());
        let _ = writeln!(s, "crc32 {crc:08x}");
        s
    }

    /// Writes [`CalibrationState::to_text`].
    ///
    /// # Errors
    /// The writer's I/O error.
    pub fn write<W: Write>(&self, mut w: W) -> std::io::Result<()> {
        w.write_all(self.to_text().as_bytes())
    }

    /// Reads a state written by [`CalibrationState::write`].
    ///
    /// # Errors
    /// [`StateError`]: not a state, another format version, truncated, a checksum that does
    /// not match, or a malformed line (named).
    pub fn read<R: Read>(mut r: R) -> Result<Self, StateError> {
        let mut text = String::new();
        r.read_to_string(&mut text).map_err(|e| {
            if e.kind() == std::io::ErrorKind::InvalidData {
                StateError::NotAState
            } else {
                StateError::Io(e)
            }
        })?;
        Self::from_text(&text)
    }

    /// Reads a state from the text of its file.
    ///
    /// # Errors
    /// As [`CalibrationState::read`].
    ///
    /// ```
    /// use sphwave::calibration::{CalibrationState, History, TargetKind};
    /// use sphwave::wave::synthesis::Component;
    /// let state = CalibrationState {
    ///     kind: TargetKind::Regular,
    ///     label: "my flume".into(),
    ///     input: vec![Component { frequency: 1.25, amplitude: 0.1 / 3.0, phase: -0.5 }],
    ///     history: History::default(),
    /// };
    /// let text = state.to_text();
    /// assert_eq!(CalibrationState::from_text(&text).unwrap(), state);
    /// // One digit changed: the checksum no longer matches.
    /// assert!(CalibrationState::from_text(&text.replace("1.25", "1.26")).is_err());
    /// ```
    pub fn from_text(text: &str) -> Result<Self, StateError> {
        if !text.starts_with(MAGIC) {
            return Err(StateError::NotAState);
        }
        let body_end = match text.trim_end_matches('\n').rfind('\n') {
            Some(i) if text[i + 1..].starts_with("crc32 ") => i + 1,
            _ => return Err(StateError::Truncated),
        };
        let crc_line = text[body_end..].trim_end();
        let stored = u32::from_str_radix(&crc_line["crc32 ".len()..], 16).map_err(|_| {
            StateError::Malformed {
                line: text[..body_end].lines().count() + 1,
                reason: format!("`{crc_line}`: not a CRC-32 in hexadecimal"),
            }
        })?;
        let computed = crc32fast::hash(&text.as_bytes()[..body_end]);
        let mut lines = Lines {
            lines: text[..body_end].lines(),
            number: 0,
        };
        // The version first: a file of another format is named as such, not as corrupt.
        lines.next()?;
        let found = lines.keyed("format")?;
        let found: u32 = lines.parse(found.trim(), "the format version")?;
        if found != STATE_FORMAT_VERSION {
            return Err(StateError::Version {
                found,
                supported: STATE_FORMAT_VERSION,
            });
        }
        if stored != computed {
            return Err(StateError::Checksum { stored, computed });
        }
        let kind = match lines.keyed("kind")? {
            "regular" => TargetKind::Regular,
            "irregular" => TargetKind::Irregular,
            other => return Err(lines.bad(format!("kind `{other}`: regular or irregular"))),
        };
        let label = lines.keyed("label")?.to_string();
        let n = lines.count("input")?;
        let mut input = Vec::with_capacity(n.min(1 << 16));
        for _ in 0..n {
            let [frequency, amplitude, phase] = lines.reals::<3>()?;
            input.push(Component {
                frequency,
                amplitude,
                phase,
            });
        }
        let n = lines.count("iterations")?;
        let mut history = History::default();
        for _ in 0..n {
            history.iterations.push(lines.iteration()?);
        }
        if lines.lines.next().is_some() {
            return Err(lines.bad("more lines than the iterations hold".into()));
        }
        Ok(Self {
            kind,
            label,
            input,
            history,
        })
    }
}

/// The lines of a state file, counted.
struct Lines<'a> {
    lines: std::str::Lines<'a>,
    number: usize,
}

impl<'a> Lines<'a> {
    fn bad(&self, reason: String) -> StateError {
        StateError::Malformed {
            line: self.number,
            reason,
        }
    }

    fn next(&mut self) -> Result<&'a str, StateError> {
        self.number += 1;
        self.lines
            .next()
            .ok_or_else(|| self.bad("the file ends early".into()))
    }

    /// The rest of a line `key rest`.
    fn keyed(&mut self, key: &str) -> Result<&'a str, StateError> {
        let line = self.next()?;
        match line.strip_prefix(key) {
            Some("") => Ok(""),
            Some(rest) if rest.starts_with(' ') => Ok(&rest[1..]),
            _ => Err(self.bad(format!("`{line}`: expected `{key} ...`"))),
        }
    }

    fn parse<T: std::str::FromStr>(&self, s: &str, what: &str) -> Result<T, StateError> {
        s.parse()
            .map_err(|_| self.bad(format!("`{s}`: not {what}")))
    }

    fn count(&mut self, key: &str) -> Result<usize, StateError> {
        let rest = self.keyed(key)?;
        self.parse(rest, "a count")
    }

    fn fields<const N: usize>(&mut self) -> Result<[&'a str; N], StateError> {
        let line = self.next()?;
        let mut out = [""; N];
        let mut it = line.split(' ');
        for o in &mut out {
            *o = it
                .next()
                .ok_or_else(|| self.bad(format!("`{line}`: fewer than {N} fields")))?;
        }
        if it.next().is_some() {
            return Err(self.bad(format!("`{line}`: more than {N} fields")));
        }
        Ok(out)
    }

    fn reals<const N: usize>(&mut self) -> Result<[f64; N], StateError> {
        let f = self.fields::<N>()?;
        let mut out = [0.0; N];
        for (o, s) in out.iter_mut().zip(f) {
            *o = self.parse(s, "a real number")?;
        }
        Ok(out)
    }

    fn bit(&self, s: &str) -> Result<bool, StateError> {
        match s {
            "0" => Ok(false),
            "1" => Ok(true),
            _ => Err(self.bad(format!("`{s}`: not 0 or 1"))),
        }
    }

    fn iteration(&mut self) -> Result<Iteration, StateError> {
        let [key, index, converged, amplitude_error, phase_error] = self.fields::<5>()?;
        if key != "iteration" {
            return Err(self.bad(format!("`{key} ...`: expected `iteration ...`")));
        }
        let index: usize = self.parse(index, "an iteration number")?;
        let converged = self.bit(converged)?;
        let amplitude_error: f64 = self.parse(amplitude_error, "a real number")?;
        let phase_error: f64 = self.parse(phase_error, "a real number")?;
        let m = self.count("paddle")?;
        let (mut time, mut position) = (Vec::new(), Vec::new());
        for _ in 0..m {
            let [t, x] = self.reals::<2>()?;
            time.push(t);
            position.push(x);
        }
        let paddle = MotionSeries::new(time, position)
            .map_err(|e| self.bad(format!("the paddle series of iteration {index}: {e}")))?;
        let [key, dt, t0, len] = self.fields::<4>()?;
        if key != "record" {
            return Err(self.bad(format!("`{key} ...`: expected `record ...`")));
        }
        let dt: f64 = self.parse(dt, "a real number")?;
        let t0: f64 = self.parse(t0, "a real number")?;
        let len: usize = self.parse(len, "a count")?;
        let mut eta = Vec::with_capacity(len.min(1 << 24));
        for _ in 0..len {
            let [e] = self.reals::<1>()?;
            eta.push(e);
        }
        let record = Record::new(dt, t0, eta)
            .map_err(|e| self.bad(format!("the record of iteration {index}: {e}")))?;
        let c = self.count("components")?;
        let mut components = Vec::with_capacity(c.min(1 << 16));
        for _ in 0..c {
            let f = self.fields::<10>()?;
            let dominant = self.bit(f[1])?;
            let mut v = [0.0; 9];
            for (o, s) in v.iter_mut().zip(f.iter().take(1).chain(&f[2..])) {
                *o = self.parse(s, "a real number")?;
            }
            components.push(ComponentState {
                frequency: v[0],
                target_amplitude: v[1],
                target_phase: v[2],
                input_amplitude: v[3],
                input_phase: v[4],
                output_amplitude: v[5],
                output_phase: v[6],
                amplitude_error: v[7],
                phase_error: v[8],
                dominant,
            });
        }
        Ok(Iteration {
            index,
            paddle,
            record,
            components,
            amplitude_error,
            phase_error,
            converged,
        })
    }
}

/// Checks that `state` can continue a calibration of `kind` whose target components are
/// `targets` (frequency, amplitude, phase, and whether each is dominant): the kind, the
/// number and frequencies of the input components, every iteration's targets and dominant
/// flags (bit for bit), and iterations numbered `1, 2, ...`.
pub(crate) fn check_state(
    state: &CalibrationState,
    kind: TargetKind,
    targets: &[(Component, bool)],
) -> Result<(), StateError> {
    let mismatch = |s: String| Err(StateError::Mismatch(s));
    if state.kind != kind {
        return mismatch(format!(
            "it is of a {} target, this calibration's is {}",
            state.kind.name(),
            kind.name()
        ));
    }
    if state.input.len() != targets.len() {
        return mismatch(format!(
            "{} input components, this calibration has {}",
            state.input.len(),
            targets.len()
        ));
    }
    for (i, (c, (t, _))) in state.input.iter().zip(targets).enumerate() {
        if c.frequency.to_bits() != t.frequency.to_bits() {
            return mismatch(format!(
                "input component {i} at {} Hz, this calibration's at {} Hz",
                c.frequency, t.frequency
            ));
        }
    }
    for (k, it) in state.history.iterations.iter().enumerate() {
        if it.index != k + 1 {
            return mismatch(format!("its iteration {} is numbered {}", k + 1, it.index));
        }
        if it.components.len() != targets.len() {
            return mismatch(format!(
                "iteration {} has {} components, this calibration {}",
                it.index,
                it.components.len(),
                targets.len()
            ));
        }
        for (c, (t, dominant)) in it.components.iter().zip(targets) {
            let same = c.frequency.to_bits() == t.frequency.to_bits()
                && c.target_amplitude.to_bits() == t.amplitude.to_bits()
                && c.target_phase.to_bits() == t.phase.to_bits()
                && c.dominant == *dominant;
            if !same {
                return mismatch(format!(
                    "iteration {} targets {} m, {} rad at {} Hz{}; this calibration targets \
                     {} m, {} rad at {} Hz{}",
                    it.index,
                    c.target_amplitude,
                    c.target_phase,
                    c.frequency,
                    if c.dominant { " (dominant)" } else { "" },
                    t.amplitude,
                    t.phase,
                    t.frequency,
                    if *dominant { " (dominant)" } else { "" }
                ));
            }
        }
    }
    Ok(())
}

/// The status of a history: converged when its last iteration is, not converged when it holds
/// `max_iterations` or more, otherwise another iteration is next.
pub(crate) fn status_of(history: &History, max_iterations: usize) -> Status {
    match history.last() {
        Some(l) if l.converged => Status::Converged,
        _ if history.len() >= max_iterations => Status::NotConverged,
        _ => Status::Next,
    }
}
