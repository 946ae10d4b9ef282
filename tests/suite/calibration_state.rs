//! Calibrations one iteration at a time: every step from a state written to text and read
//! back (as a chain of batch jobs does) gives bit for bit the iterations of the one-call
//! drivers; a state of another target, truncated, edited or of another format is refused.

use sphwave::calibration::{
    CalibrationError, CalibrationState, Flume, FocusedGroup, IrregularCalibrator, IrregularConfig,
    Record, RegularCalibrator, RegularConfig, RegularTarget, StateError, Status, SurrogateFlume,
    TargetKind, calibrate_irregular, calibrate_regular,
};
use sphwave::wave::synthesis::Band;
use sphwave::wave::{JonswapNormalisation, MotionSeries, PaddleConfig, PaddleKind, Spectrum};

/// The linear surrogate followed by a saturation `s tanh(eta / s)`: a flume on which the
/// amplitude update is not exact, so that a calibration takes several iterations.
struct Saturating {
    linear: SurrogateFlume,
    scale: f64,
}

impl Flume for Saturating {
    type Error = sphwave::ConfigError;
    fn paddle(&self) -> &PaddleConfig {
        self.linear.paddle()
    }
    fn run(&mut self, paddle: &MotionSeries) -> Result<Record, Self::Error> {
        let r = self.linear.run(paddle)?;
        let eta = r
            .eta()
            .iter()
            .map(|e| self.scale * (e / self.scale).tanh())
            .collect();
        Record::new(r.dt(), r.t0(), eta)
    }
}

fn regular_flume() -> Saturating {
    let paddle = PaddleConfig::new(PaddleKind::Piston, 1.0, 0.0, 3.0)
        .unwrap()
        .with_ramp(2.0)
        .unwrap();
    Saturating {
        linear: SurrogateFlume::new(paddle)
            .with_gain(0.8)
            .unwrap()
            .with_phase_lag(0.6)
            .unwrap(),
        scale: 0.06,
    }
}

fn regular_setup() -> (RegularTarget, RegularConfig) {
    let target = RegularTarget::new(0.1, 1.0, 2.5).unwrap();
    let mut config = RegularConfig::new(20.0, 0.05);
    config.tolerance = 1e-3;
    config.correct_phase = true;
    config.phase_tolerance = 1e-3;
    (target, config)
}

fn irregular_flume() -> Saturating {
    let paddle = PaddleConfig::new(PaddleKind::Flap, 1.0, 0.0, 4.2).unwrap();
    Saturating {
        linear: SurrogateFlume::new(paddle)
            .with_gain(0.8)
            .unwrap()
            .with_phase_lag(0.5)
            .unwrap(),
        scale: 0.08,
    }
}

fn band() -> Band {
    Band::new(0.6, 0.9).unwrap()
}

fn irregular_setup(paddle: &PaddleConfig) -> (Record, IrregularConfig) {
    let target = FocusedGroup {
        spectrum: Spectrum::jonswap(0.1, 0.75, 3.3, JonswapNormalisation::Goda).unwrap(),
        band: band(),
        crest: 0.05,
        t_focus: 20.0,
        duration: 40.0,
        dt: 0.05,
        bound_waves: false,
    }
    .record(paddle)
    .unwrap();
    let mut config = IrregularConfig::new(band());
    config.amplitude_tolerance = 1e-3;
    config.phase_tolerance = 1e-3;
    (target, config)
}

/// The state through its file text, as the next process of a chain reads it.
fn through_text(state: &CalibrationState) -> CalibrationState {
    let text = state.to_text();
    let back = CalibrationState::from_text(&text).unwrap();
    // The text of what was read back is the same text: nothing was rounded.
    assert_eq!(back.to_text(), text);
    back
}

#[test]
fn regular_steps_through_the_state_file_equal_one_call() {
    let (target, config) = regular_setup();
    let mut flume = regular_flume();
    let one = calibrate_regular(&mut flume, &target, &config).unwrap();
    // Measured: 7 iterations (the saturation costs the update its exactness); at least 3
    // make the chain a chain.
    assert!(one.iterations() >= 3, "{} iterations", one.iterations());
    let paddle = *flume.paddle();
    let mut state = RegularCalibrator::new(paddle, target, config)
        .unwrap()
        .state()
        .clone();
    let mut steps = 0;
    loop {
        // A new process: a new flume, the state read back from its text.
        let mut cal =
            RegularCalibrator::resume(paddle, target, config, through_text(&state)).unwrap();
        let status = cal.step(&mut regular_flume()).unwrap();
        steps += 1;
        state = cal.state().clone();
        if status != Status::Next {
            assert_eq!(status, Status::Converged);
            break;
        }
    }
    assert_eq!(steps, one.iterations());
    let stepped = RegularCalibrator::resume(paddle, target, config, through_text(&state))
        .unwrap()
        .finish()
        .unwrap();
    // Bit for bit: the CSVs write every value with its shortest exact decimal.
    assert_eq!(
        stepped.history.components_csv(),
        one.history.components_csv()
    );
    assert_eq!(stepped.history.records_csv(), one.history.records_csv());
    assert_eq!(stepped.history, one.history);
}

#[test]
fn irregular_steps_through_the_state_file_equal_one_call() {
    let mut flume = irregular_flume();
    let paddle = *flume.paddle();
    let (target, config) = irregular_setup(&paddle);
    let one = calibrate_irregular(&mut flume, &target, &config).unwrap();
    // Measured: 4 iterations.
    assert!(one.iterations() >= 3, "{} iterations", one.iterations());
    let mut state = IrregularCalibrator::new(paddle, &target, config)
        .unwrap()
        .state()
        .clone();
    while {
        let mut cal =
            IrregularCalibrator::resume(paddle, &target, config, through_text(&state)).unwrap();
        let status = cal.step(&mut irregular_flume()).unwrap();
        state = cal.state().clone();
        status == Status::Next
    } {}
    let stepped = IrregularCalibrator::resume(paddle, &target, config, state)
        .unwrap()
        .finish()
        .unwrap();
    assert_eq!(stepped.history, one.history);
    assert_eq!(stepped.dominant, one.dominant);
    assert_eq!(stepped.second_order, one.second_order);
}

#[test]
fn a_calibration_that_ran_out_of_iterations_goes_on_with_more() {
    let (target, config) = regular_setup();
    let mut flume = regular_flume();
    let paddle = *flume.paddle();
    let one = calibrate_regular(&mut flume, &target, &config).unwrap();
    let mut short = config;
    short.max_iterations = 1;
    let mut cal = RegularCalibrator::new(paddle, target, short).unwrap();
    assert_eq!(cal.step(&mut flume).unwrap(), Status::NotConverged);
    // Nothing more runs: the flume is not called again.
    let mut counted = SurrogateFlume::new(paddle);
    assert_eq!(cal.step(&mut counted).unwrap(), Status::NotConverged);
    assert_eq!(counted.runs(), 0);
    let state = cal.state().clone();
    match cal.finish() {
        Err(CalibrationError::NotConverged { iterations: 1, .. }) => {}
        other => panic!("expected NotConverged after 1 iteration, got {other:?}"),
    }
    let mut more = RegularCalibrator::resume(paddle, target, config, state).unwrap();
    while more.step(&mut flume).unwrap() == Status::Next {}
    assert_eq!(more.finish().unwrap().history, one.history);
}

#[test]
fn a_state_of_another_calibration_is_refused() {
    let (target, config) = regular_setup();
    let mut flume = regular_flume();
    let paddle = *flume.paddle();
    let mut cal = RegularCalibrator::new(paddle, target, config).unwrap();
    cal.step(&mut flume).unwrap();
    let state = cal.state().clone();
    let mismatch = |r: Result<RegularCalibrator, CalibrationError>| match r {
        Err(CalibrationError::State(StateError::Mismatch(m))) => m,
        other => panic!("expected a mismatch, got {other:?}"),
    };
    // Another height: iteration 1 targeted 0.05 m.
    let higher = RegularTarget::new(0.12, 1.0, 2.5).unwrap();
    let m = mismatch(RegularCalibrator::resume(
        paddle,
        higher,
        config,
        state.clone(),
    ));
    assert!(m.contains("iteration 1 targets 0.05 m"), "{m}");
    // Another period: the input component's frequency differs.
    let slower = RegularTarget::new(0.1, 1.25, 2.5).unwrap();
    let m = mismatch(RegularCalibrator::resume(
        paddle,
        slower,
        config,
        state.clone(),
    ));
    assert!(m.contains("input component 0 at 1 Hz"), "{m}");
    // A regular state given to an irregular calibration.
    let iflume = irregular_flume();
    let (record, iconfig) = irregular_setup(iflume.paddle());
    match IrregularCalibrator::resume(*iflume.paddle(), &record, iconfig, state) {
        Err(CalibrationError::State(StateError::Mismatch(m))) => {
            assert!(m.contains("of a regular target"), "{m}")
        }
        other => panic!("expected a mismatch, got {other:?}"),
    }
}

#[test]
fn a_damaged_state_file_is_detected() {
    let (target, config) = regular_setup();
    let mut flume = regular_flume();
    let mut cal = RegularCalibrator::new(*flume.paddle(), target, config).unwrap();
    cal.step(&mut flume).unwrap();
    cal.set_label("case default, flume 1234abcd");
    let text = cal.state().to_text();
    let back = CalibrationState::from_text(&text).unwrap();
    assert_eq!(back.label, "case default, flume 1234abcd");
    assert_eq!(back.kind, TargetKind::Regular);
    // Cut anywhere before its last line: truncated, or (cut inside the checksum) corrupt.
    for cut in [text.len() / 3, text.len() - 20, text.len() - 5] {
        match CalibrationState::from_text(&text[..cut]) {
            Err(StateError::Truncated | StateError::Checksum { .. }) => {}
            other => panic!("cut at {cut}: expected truncated, got {other:?}"),
        }
    }
    // One sample edited.
    let line = text.lines().nth(12).unwrap();
    let edited = text.replacen(line, &format!("{line}1"), 1);
    assert!(matches!(
        CalibrationState::from_text(&edited),
        Err(StateError::Checksum { .. })
    ));
    // Another format version is named as such.
    let v2 = text.replacen("format 1\n", "format 2\n", 1);
    assert!(matches!(
        CalibrationState::from_text(&v2),
        Err(StateError::Version {
            found: 2,
            supported: 1
        })
    ));
    assert!(matches!(
        CalibrationState::from_text("iteration,t [s],eta [m]\n"),
        Err(StateError::NotAState)
    ));
    assert!(matches!(
        CalibrationState::read(&[0xff, 0xfe, 0x00][..]),
        Err(StateError::NotAState)
    ));
}
