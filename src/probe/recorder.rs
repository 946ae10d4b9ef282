//! Sampling gauges at a fixed interval during a run, into columns and CSV.

use super::{GaugeSource, PointGauge, SurfaceGauge};
use crate::error::{ConfigError, require_positive};
use crate::neighbours::CellList;
use crate::real::Real;
use std::io::Write;

/// What one recorder column measures.
#[derive(Debug, Clone, PartialEq)]
enum Probe<const D: usize> {
    Surface(SurfaceGauge<D>),
    Velocity(PointGauge<D>, usize),
    Pressure(PointGauge<D>),
}

/// Gauges sampled at a fixed interval whatever the time step: pass
/// [`GaugeRecorder::interval`] as the output interval of [`Solver::run_until`](crate::solver::Solver::run_until) and call
/// [`GaugeRecorder::sample`] from its observer (the solver lands exactly on the sample
/// times). Free-surface columns hold the elevation relative to a reference level (m; the
/// still water level for a tank), velocity columns one component (m/s), pressure columns Pa;
/// `NaN` where a probe is dry. The neighbour grid is built once and reused (no allocation per
/// sample beyond the columns' growth).
///
/// ```
/// use sphwave::probe::{GaugeRecorder, PointGauge, SurfaceGauge};
/// let mut r = GaugeRecorder::<f64, 2>::new(0.05, 0.3).unwrap();
/// r.add_surface("eta_0.5", SurfaceGauge::new([0.5, 0.0], 0.1, 0.6, 0.01, 0.5).unwrap());
/// r.add_velocity("u_a", PointGauge::new([0.5, 0.2]).unwrap());
/// assert_eq!(r.labels(), vec!["eta_0.5", "u_a_x", "u_a_z"]);
/// ```
pub struct GaugeRecorder<T: Real, const D: usize> {
    probes: Vec<(String, Probe<D>)>,
    interval: f64,
    level: f64,
    cells: Option<CellList<T, D>>,
    time: Vec<f64>,
    values: Vec<Vec<f64>>,
    /// One sample's values, and whether this process measured each (a split run).
    row: Vec<f64>,
    mine: Vec<bool>,
}

impl<T: Real, const D: usize> GaugeRecorder<T, D> {
    /// A recorder sampling every `interval` (s), elevations relative to `level` (m).
    ///
    /// # Errors
    /// [`ConfigError`] naming `gauges.interval` or `gauges.level`.
    pub fn new(interval: f64, level: f64) -> Result<Self, ConfigError> {
        require_positive("gauges.interval", interval)?;
        crate::wave::require_finite("gauges.level", level)?;
        Ok(Self {
            probes: Vec::new(),
            interval,
            level,
            cells: None,
            time: Vec::new(),
            values: Vec::new(),
            row: Vec::new(),
            mine: Vec::new(),
        })
    }

    /// Adds a free-surface column.
    pub fn add_surface(&mut self, label: impl Into<String>, gauge: SurfaceGauge<D>) {
        self.probes.push((label.into(), Probe::Surface(gauge)));
        self.values.push(Vec::new());
    }

    /// Adds one velocity column per component (`label_x`, `label_y`, `label_z`).
    pub fn add_velocity(&mut self, label: impl Into<String>, gauge: PointGauge<D>) {
        let label = label.into();
        let names = if D == 2 {
            ["x", "z", ""]
        } else {
            ["x", "y", "z"]
        };
        for (k, n) in names.iter().enumerate().take(D) {
            self.probes
                .push((format!("{label}_{n}"), Probe::Velocity(gauge, k)));
            self.values.push(Vec::new());
        }
    }

    /// Adds a pressure column.
    pub fn add_pressure(&mut self, label: impl Into<String>, gauge: PointGauge<D>) {
        self.probes.push((label.into(), Probe::Pressure(gauge)));
        self.values.push(Vec::new());
    }

    /// The sampling interval (s).
    pub fn interval(&self) -> f64 {
        self.interval
    }

    /// Column labels, in order.
    pub fn labels(&self) -> Vec<&str> {
        self.probes.iter().map(|(l, _)| l.as_str()).collect()
    }

    /// Sample times (s).
    pub fn times(&self) -> &[f64] {
        &self.time
    }

    /// Column `i` (see [`GaugeRecorder::labels`]).
    pub fn column(&self, i: usize) -> Option<&[f64]> {
        self.values.get(i).map(|v| v.as_slice())
    }

    /// The column with label `label`.
    pub fn column_by_label(&self, label: &str) -> Option<&[f64]> {
        self.probes
            .iter()
            .position(|(l, _)| l == label)
            .and_then(|i| self.column(i))
    }

    /// Replaces the samples with `times` (s) and one column per label (see
    /// [`GaugeRecorder::labels`]), each as long as `times`: the records of a run resumed from
    /// a checkpoint.
    ///
    /// # Errors
    /// [`ConfigError`] naming `gauges.records` when the number or the lengths of the columns
    /// do not fit.
    pub fn restore(&mut self, times: Vec<f64>, columns: Vec<Vec<f64>>) -> Result<(), ConfigError> {
        let bad = |reason: String| ConfigError::Invalid {
            field: "gauges.records".into(),
            reason,
        };
        if columns.len() != self.probes.len() {
            return Err(bad(format!(
                "{} columns for {} probes",
                columns.len(),
                self.probes.len()
            )));
        }
        if let Some(c) = columns.iter().find(|c| c.len() != times.len()) {
            return Err(bad(format!(
                "a column of {} samples for {} times",
                c.len(),
                times.len()
            )));
        }
        self.time = times;
        self.values = columns;
        Ok(())
    }

    /// Samples every probe on the current state of `s` (a [`Solver`](crate::solver::Solver), or any other
    /// [`GaugeSource`]).
    pub fn sample<S: GaugeSource<T, D>>(&mut self, s: &S) {
        let radius = s.kernel().support_radius();
        let p = s.particles();
        let cells = match &mut self.cells {
            Some(c) => c,
            None => match CellList::new(*s.domain(), radius) {
                Ok(c) => self.cells.insert(c),
                Err(_) => return,
            },
        };
        // Each cell's particles by id: the sums of a gauge then do not depend on the
        // particles' order (the same in a process holding part of them, for a split run).
        cells.build_by_key(&p.pos, &p.id);
        self.time.push(s.time());
        let mut velocity: Option<(usize, Option<[f64; D]>)> = None;
        self.row.clear();
        self.mine.clear();
        for (j, (_, probe)) in self.probes.iter().enumerate() {
            let x = match probe {
                Probe::Surface(g) => g.horizontal()[0],
                Probe::Velocity(g, _) | Probe::Pressure(g) => g.position()[0],
            };
            let mine = s.measures_at(x);
            self.mine.push(mine);
            if !mine {
                self.row.push(f64::NAN);
                continue;
            }
            let v = match probe {
                Probe::Surface(g) => g
                    .measure(p, s.kernel(), cells)
                    .map_or(f64::NAN, |z| z - self.level),
                Probe::Velocity(g, k) => {
                    // One interpolation per gauge, reused for its components.
                    let u = match velocity {
                        Some((i, u)) if i + k == j => u,
                        _ => {
                            let u = g.velocity(p, s.kernel(), cells);
                            velocity = Some((j - k, u));
                            u
                        }
                    };
                    u.map_or(f64::NAN, |u| u[*k])
                }
                Probe::Pressure(g) => g
                    .pressure(p, s.kernel(), cells, s.eos())
                    .unwrap_or(f64::NAN),
            };
            self.row.push(v);
        }
        s.share_row(&mut self.row, &self.mine);
        for (col, &v) in self.values.iter_mut().zip(&self.row) {
            col.push(v);
        }
    }

    /// Writes `time_s,<labels...>` and one row per sample.
    ///
    /// # Errors
    /// The writer's I/O error.
    pub fn write_csv<W: Write>(&self, mut w: W) -> std::io::Result<()> {
        write!(w, "time_s")?;
        for (l, _) in &self.probes {
            write!(w, ",{l}")?;
        }
        writeln!(w)?;
        for (m, t) in self.time.iter().enumerate() {
            write!(w, "{t}")?;
            for col in &self.values {
                write!(w, ",{}", col[m])?;
            }
            writeln!(w)?;
        }
        Ok(())
    }
}
