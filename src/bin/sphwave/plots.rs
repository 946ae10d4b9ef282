//! PNG plots (plotters, bitmap backend, the bundled DejaVu Sans font registered once).

use crate::error::CliError;
use crate::output::OutDir;
use crate::sim_output::SimOutput;
use crate::validate::Plan;
use plotters::prelude::*;
use plotters::style::{FontStyle, register_font};
use sphwave::spectral::analysis::{Window, analyse};
use sphwave::tank::HarmonicReport;
use std::sync::Once;

static FONT: Once = Once::new();

/// Registers the bundled font as "sans-serif" (idempotent).
pub fn init_font() {
    FONT.call_once(|| {
        // The font is compiled in; a failure would be a corrupt asset, and plots then fall
        // back to no text rather than failing the run.
        let _ = register_font(
            "sans-serif",
            FontStyle::Normal,
            include_bytes!("../../../assets/DejaVuSans.ttf"),
        );
    });
}

fn pe<E: std::fmt::Display>(what: &str) -> impl Fn(E) -> CliError + '_ {
    move |e| CliError::Io(format!("plot {what}: {e}"))
}

fn range(vals: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in vals.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (-1.0, 1.0);
    }
    let pad = ((hi - lo) * 0.08).max(1e-9 + 1e-6 * hi.abs());
    (lo - pad, hi + pad)
}

const COLORS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(23, 190, 207),
];

/// The plots of a run: elevation at each gauge (against the Airy target over the analysis
/// window for regular waves), amplitude ratio and phase error along the tank, the amplitude
/// spectrum at the gauge nearest 1.5 wavelengths (the first gauge for a dam break).
pub fn run_plots(
    plan: &Plan,
    sim: &SimOutput,
    analysis: Option<&[HarmonicReport]>,
    out: &mut OutDir,
) -> Result<(), CliError> {
    init_font();
    let ng = sim.columns.len();
    if ng > 0 {
        out.write_at("plots/elevation.png", |path| {
            let root =
                BitMapBackend::new(&path, (1000, (170 * ng).max(300) as u32)).into_drawing_area();
            root.fill(&WHITE).map_err(pe("elevation"))?;
            let areas = root.split_evenly((ng, 1));
            let t_end = sim.times.last().copied().unwrap_or(1.0);
            for (i, area) in areas.iter().enumerate() {
                let col = &sim.columns[i];
                let target: Option<Vec<(f64, f64)>> = match (analysis, &sim.tank) {
                    (Some(rep), Some(t)) => rep.get(i).map(|r| {
                        let a = 0.5 * t.height;
                        let phi = -t.wave.k() * (r.x - t.x_target);
                        let t0 = t_end - plan.analysis_periods * plan.period;
                        sim.times
                            .iter()
                            .filter(|&&s| s >= t0)
                            .map(|&s| (s, a * (t.wave.omega() * s + phi).cos()))
                            .collect()
                    }),
                    _ => None,
                };
                let (lo, hi) = range(
                    col.iter()
                        .copied()
                        .chain(target.iter().flatten().map(|p| p.1)),
                );
                let mut chart = ChartBuilder::on(area)
                    .caption(&sim.labels[i], ("sans-serif", 14))
                    .margin(6)
                    .x_label_area_size(28)
                    .y_label_area_size(60)
                    .build_cartesian_2d(0.0..t_end.max(1e-9), lo..hi)
                    .map_err(pe("elevation"))?;
                chart
                    .configure_mesh()
                    .x_desc("t (s)")
                    .y_desc("elevation (m)")
                    .label_style(("sans-serif", 11))
                    .draw()
                    .map_err(pe("elevation"))?;
                let pts = sim
                    .times
                    .iter()
                    .zip(col)
                    .filter(|(_, v)| v.is_finite())
                    .map(|(t, v)| (*t, *v));
                chart
                    .draw_series(LineSeries::new(pts, COLORS[0].stroke_width(2)))
                    .map_err(pe("elevation"))?
                    .label("SPH")
                    .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], COLORS[0]));
                if let Some(tg) = target {
                    chart
                        .draw_series(LineSeries::new(tg, COLORS[1]))
                        .map_err(pe("elevation"))?
                        .label("Airy target (analysis window)")
                        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], COLORS[1]));
                }
                chart
                    .configure_series_labels()
                    .position(SeriesLabelPosition::UpperLeft)
                    .label_font(("sans-serif", 11))
                    .background_style(WHITE.mix(0.8))
                    .border_style(BLACK)
                    .draw()
                    .map_err(pe("elevation"))?;
            }
            root.present().map_err(pe("elevation"))?;
            Ok(())
        })?;
    }
    if let Some(rep) = analysis.filter(|r| !r.is_empty()) {
        out.write_at("plots/along_tank.png", |path| {
            let root = BitMapBackend::new(&path, (900, 600)).into_drawing_area();
            root.fill(&WHITE).map_err(pe("along_tank"))?;
            let (top, bottom) = root.split_vertically(300);
            let xs = range(rep.iter().map(|r| r.x_over_lambda));
            type Panel<'a> = (&'a str, &'a str, Vec<(f64, f64)>, (f64, f64));
            let series: [Panel; 2] = [
                (
                    "first-harmonic amplitude / Airy target",
                    "amp ratio (-)",
                    rep.iter().map(|r| (r.x_over_lambda, r.amp_ratio)).collect(),
                    range(rep.iter().map(|r| r.amp_ratio).chain([1.0])),
                ),
                (
                    "phase error against Airy",
                    "phase error (rad)",
                    rep.iter()
                        .map(|r| (r.x_over_lambda, r.phase_error))
                        .collect(),
                    range(rep.iter().map(|r| r.phase_error).chain([0.0])),
                ),
            ];
            for (area, (cap, ylab, pts, yr)) in [top, bottom].iter().zip(series) {
                let mut chart = ChartBuilder::on(area)
                    .caption(cap, ("sans-serif", 15))
                    .margin(8)
                    .x_label_area_size(30)
                    .y_label_area_size(60)
                    .build_cartesian_2d(xs.0..xs.1, yr.0..yr.1)
                    .map_err(pe("along_tank"))?;
                chart
                    .configure_mesh()
                    .x_desc("x / wavelength")
                    .y_desc(ylab)
                    .draw()
                    .map_err(pe("along_tank"))?;
                chart
                    .draw_series(LineSeries::new(pts.clone(), COLORS[0].stroke_width(2)))
                    .map_err(pe("along_tank"))?;
                chart
                    .draw_series(pts.iter().map(|p| Circle::new(*p, 4, COLORS[0].filled())))
                    .map_err(pe("along_tank"))?;
            }
            root.present().map_err(pe("along_tank"))?;
            Ok(())
        })?;
    }
    // Spectrum at one gauge, over the record after the first fifth (start-up).
    let pick = match &sim.tank {
        Some(t) if !t.gauge_x.is_empty() => {
            let l = t.wave.wavelength();
            (0..t.gauge_x.len())
                .min_by(|&a, &b| {
                    let d = |i: usize| (t.gauge_x[i] / l - 1.5).abs();
                    d(a).total_cmp(&d(b))
                })
                .unwrap_or(0)
        }
        _ => 0,
    };
    if let Some(col) = sim.columns.get(pick) {
        let start = col.len() / 5;
        let rec: Vec<f64> = col[start..].to_vec();
        if rec.len() >= 8 && rec.iter().all(|v| v.is_finite()) {
            let an = analyse(&rec, plan.gauge_interval, 0.0, Window::Hann)
                .map_err(|e| CliError::Io(format!("spectrum: {e}")))?;
            let f_max = if plan.period > 0.0 {
                4.0 / plan.period
            } else {
                10.0
            };
            let pts: Vec<(f64, f64)> = (1..an.len())
                .map(|k| (an.frequency(k), an.amplitudes()[k]))
                .filter(|(f, _)| *f <= f_max)
                .collect();
            if !pts.is_empty() {
                out.write_at("plots/spectrum.png", |path| {
                    let root = BitMapBackend::new(&path, (900, 450)).into_drawing_area();
                    root.fill(&WHITE).map_err(pe("spectrum"))?;
                    let yr = range(pts.iter().map(|p| p.1).chain([0.0]));
                    let mut chart = ChartBuilder::on(&root)
                        .caption(
                            format!("amplitude spectrum at {} (Hann window)", sim.labels[pick]),
                            ("sans-serif", 15),
                        )
                        .margin(8)
                        .x_label_area_size(30)
                        .y_label_area_size(60)
                        .build_cartesian_2d(0.0..f_max, 0.0..yr.1)
                        .map_err(pe("spectrum"))?;
                    chart
                        .configure_mesh()
                        .x_desc("f (Hz)")
                        .y_desc("amplitude (m)")
                        .draw()
                        .map_err(pe("spectrum"))?;
                    chart
                        .draw_series(LineSeries::new(pts, COLORS[0].stroke_width(2)))
                        .map_err(pe("spectrum"))?;
                    root.present().map_err(pe("spectrum"))?;
                    Ok(())
                })?;
            }
        }
    }
    Ok(())
}

/// Calibration convergence: amplitude and phase errors per iteration.
pub fn convergence(
    out: &mut OutDir,
    amp: &[f64],
    phase: &[f64],
    tol: (f64, f64),
) -> Result<(), CliError> {
    init_font();
    out.write_at("plots/convergence.png", |path| {
        let root = BitMapBackend::new(&path, (900, 600)).into_drawing_area();
        root.fill(&WHITE).map_err(pe("convergence"))?;
        let (top, bottom) = root.split_vertically(300);
        let n = amp.len().max(1) as f64;
        for (area, (cap, vals, t)) in [top, bottom].iter().zip([
            ("amplitude error per iteration", amp, tol.0),
            ("phase error per iteration (rad)", phase, tol.1),
        ]) {
            let yr = range(vals.iter().copied().chain([0.0, t]));
            let mut chart = ChartBuilder::on(area)
                .caption(cap, ("sans-serif", 15))
                .margin(8)
                .x_label_area_size(30)
                .y_label_area_size(60)
                .build_cartesian_2d(0.5..n + 0.5, yr.0..yr.1)
                .map_err(pe("convergence"))?;
            chart
                .configure_mesh()
                .x_desc("iteration")
                .draw()
                .map_err(pe("convergence"))?;
            let pts: Vec<(f64, f64)> = vals
                .iter()
                .enumerate()
                .map(|(i, v)| (i as f64 + 1.0, *v))
                .collect();
            chart
                .draw_series(LineSeries::new(pts.clone(), COLORS[0].stroke_width(2)))
                .map_err(pe("convergence"))?;
            chart
                .draw_series(pts.iter().map(|p| Circle::new(*p, 4, COLORS[0].filled())))
                .map_err(pe("convergence"))?;
            chart
                .draw_series(LineSeries::new(vec![(0.5, t), (n + 0.5, t)], COLORS[1]))
                .map_err(pe("convergence"))?
                .label("tolerance")
                .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], COLORS[1]));
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .draw()
                .map_err(pe("convergence"))?;
        }
        root.present().map_err(pe("convergence"))?;
        Ok(())
    })?;
    Ok(())
}

/// A study: particle-steps per second against the amplitude error `|amp_ratio - 1|` at the
/// gauge nearest 1.5 wavelengths, one labelled point per variant.
pub fn speed_error(out: &mut OutDir, pts: &[(String, f64, f64)]) -> Result<(), CliError> {
    init_font();
    out.write_at("speed_error.png", |path| {
        let root = BitMapBackend::new(&path, (900, 600)).into_drawing_area();
        root.fill(&WHITE).map_err(pe("speed_error"))?;
        let xr = range(pts.iter().map(|p| p.1));
        let yr = range(pts.iter().map(|p| p.2).chain([0.0]));
        let mut chart = ChartBuilder::on(&root)
            .caption(
                "study: speed against error at 1.5 wavelengths",
                ("sans-serif", 16),
            )
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(70)
            .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)
            .map_err(pe("speed_error"))?;
        chart
            .configure_mesh()
            .x_desc("particle-steps per second")
            .x_label_formatter(&|x| format!("{x:.3e}"))
            .y_desc("|amp ratio - 1| at 1.5 lambda")
            .draw()
            .map_err(pe("speed_error"))?;
        for (i, (label, x, y)) in pts.iter().enumerate() {
            if !(x.is_finite() && y.is_finite()) {
                continue;
            }
            let c = COLORS[i % COLORS.len()];
            chart
                .draw_series([EmptyElement::at((*x, *y))
                    + Circle::new((0, 0), 5, c.filled())
                    + Text::new(label.clone(), (8, -6), ("sans-serif", 12))])
                .map_err(pe("speed_error"))?;
        }
        root.present().map_err(pe("speed_error"))?;
        Ok(())
    })?;
    Ok(())
}
