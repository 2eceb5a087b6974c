//! Manual-control task simulation (docs/models.md §Manual-control tasks, paper Fig. 4): forcing
//! function → displayed error (with the display delay) → pilot model with remnant → stick
//! (saturating at ±1) → gearing → controlled element → attitude; pitch and roll together.
//!
//! Per axis the true error is `e = r − attitude − d` and its rate `ė = ṙ − rate − ḋ`, where
//! `r` is the demand (a tracking history plus optional target sines) and `d` an attitude
//! disturbance (sums of sines, already shaped). The display shows `r`, `e`, `ė` delayed by
//! `display_delay_s` (linear interpolation between samples for a fractional delay). Every
//! element runs at the sample time `dt` with a zero-order hold, so a recorded run is reproduced
//! exactly by [`crate::DiscreteAxis::filter`] driven with the recorded displayed signals (plus
//! the recorded remnant, before saturation).

use crate::element::ControlledElement;
use crate::element_step::{ElementStep, Fixed, General, Ports};
use crate::error::{PilotError, Result};
use crate::forcing::{SinesSampler, SumOfSines};
use crate::loop_analysis::{axis_margins, check_stability, Axis, LoopMargins};
use crate::params::PilotParams;
use crate::stepper::{Displayed, PilotStepper};
use nalgebra::Vector3;
use serde::Serialize;

/// Demand and forcing of one axis.
#[derive(Debug, Clone, Default)]
pub struct AxisTask {
    /// Demanded attitude increment, rad, sampled every `dt` from `t = 0` (held after its end);
    /// `None` for no demand history.
    pub demand_rad: Option<Vec<f64>>,
    /// Target sines added to the demand.
    pub target: Option<SumOfSines>,
    /// Attitude disturbance sines (added to the displayed attitude).
    pub disturbance: Option<SumOfSines>,
}

/// A task: duration, sampling, display delay, per-axis forcing and the seed of the remnant.
#[derive(Debug, Clone)]
pub struct TaskSpec {
    /// Sample time, s (default 0.01).
    pub dt_s: f64,
    /// Run length, s.
    pub duration_s: f64,
    /// Display (computational) delay, s (default 0.013).
    pub display_delay_s: f64,
    /// Whether the pilot's feed-forward path sees the demand (tracking tasks) or not
    /// (compensatory display only).
    pub feedforward: bool,
    /// Pitch axis.
    pub pitch: AxisTask,
    /// Roll axis.
    pub roll: AxisTask,
    /// Seed of the remnant noise (streams [`crate::seed::REMNANT_STREAMS`] for pitch and roll).
    pub seed: u64,
    /// An attitude beyond this (rad) stops the run as diverged (default 60°).
    pub max_attitude_rad: f64,
}

impl TaskSpec {
    /// A compensatory task of `duration_s` with the given per-axis attitude disturbances.
    pub fn compensatory(duration_s: f64, pitch: SumOfSines, roll: SumOfSines, seed: u64) -> Self {
        Self {
            dt_s: 0.01,
            duration_s,
            display_delay_s: 0.013,
            feedforward: false,
            pitch: AxisTask {
                disturbance: Some(pitch),
                ..Default::default()
            },
            roll: AxisTask {
                disturbance: Some(roll),
                ..Default::default()
            },
            seed,
            max_attitude_rad: 60f64.to_radians(),
        }
    }

    /// A tracking task following sampled demand histories (rad, every `dt_s`).
    pub fn tracking(dt_s: f64, pitch_rad: Vec<f64>, roll_rad: Vec<f64>, seed: u64) -> Self {
        let duration_s = (pitch_rad.len().max(roll_rad.len()).max(1) - 1) as f64 * dt_s;
        Self {
            dt_s,
            duration_s,
            display_delay_s: 0.013,
            feedforward: true,
            pitch: AxisTask {
                demand_rad: Some(pitch_rad),
                ..Default::default()
            },
            roll: AxisTask {
                demand_rad: Some(roll_rad),
                ..Default::default()
            },
            seed,
            max_attitude_rad: 60f64.to_radians(),
        }
    }
}

/// The recorded signals of one axis (SI: rad, rad/s, stick ±1), one entry per sample.
#[derive(Debug, Clone, Default, Serialize)]
pub struct AxisRecord {
    /// Demand shown on the display (delayed), rad.
    pub demand: Vec<f64>,
    /// Displayed error, rad (what the pilot model sees).
    pub error: Vec<f64>,
    /// Displayed error rate, rad/s.
    pub error_rate: Vec<f64>,
    /// Stick after saturation.
    pub stick: Vec<f64>,
    /// Pilot-model stick before remnant and saturation.
    pub model_stick: Vec<f64>,
    /// Remnant added to the stick.
    pub remnant: Vec<f64>,
    /// Attitude of the controlled element (without the disturbance), rad.
    pub attitude: Vec<f64>,
    /// Attitude disturbance, rad.
    pub disturbance: Vec<f64>,
}

impl AxisRecord {
    /// Empty every signal, keeping (and growing to `n`) the allocated capacity.
    fn reset(&mut self, n: usize) {
        for v in [
            &mut self.demand,
            &mut self.error,
            &mut self.error_rate,
            &mut self.stick,
            &mut self.model_stick,
            &mut self.remnant,
            &mut self.attitude,
            &mut self.disturbance,
        ] {
            v.clear();
            v.reserve(n);
        }
    }
}

/// A simulated run.
#[derive(Debug, Clone, Default, Serialize)]
pub struct TaskRun {
    /// Sample times, s.
    pub t: Vec<f64>,
    /// Pitch signals.
    pub pitch: AxisRecord,
    /// Roll signals.
    pub roll: AxisRecord,
}

/// Summary statistics of one axis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AxisSummary {
    /// RMS of the displayed error, deg.
    pub rms_error_deg: f64,
    /// RMS of the attitude disturbance, deg.
    pub rms_disturbance_deg: f64,
    /// RMS of the demand, deg.
    pub rms_demand_deg: f64,
    /// Variance of the (saturated) stick, stick².
    pub stick_variance: f64,
    /// Sample variance of the injected remnant, stick².
    pub remnant_variance: f64,
    /// Fraction of samples at the stick limit.
    pub saturated_fraction: f64,
    /// Open-loop crossover and margins (linear analysis).
    pub margins: LoopMargins,
}

fn rms(x: &[f64]) -> f64 {
    (x.iter().map(|v| v * v).sum::<f64>() / x.len().max(1) as f64).sqrt()
}

fn variance(x: &[f64]) -> f64 {
    let n = x.len().max(1) as f64;
    let m = x.iter().sum::<f64>() / n;
    x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / n
}

impl AxisRecord {
    /// Statistics of this axis (margins supplied by the caller).
    pub fn summary(&self, margins: LoopMargins) -> AxisSummary {
        AxisSummary {
            rms_error_deg: rms(&self.error).to_degrees(),
            rms_disturbance_deg: rms(&self.disturbance).to_degrees(),
            rms_demand_deg: rms(&self.demand).to_degrees(),
            stick_variance: variance(&self.stick),
            remnant_variance: variance(&self.remnant),
            saturated_fraction: self.stick.iter().filter(|s| s.abs() >= 1.0).count() as f64
                / self.stick.len().max(1) as f64,
            margins,
        }
    }
}

/// Fractional delay line: `y[k] = (1 − f) x[k − n] + f x[k − n − 1]` for a delay `(n + f) dt`;
/// samples before the start are 0. Public so that the experiment rig (crate `rig`) delays its
/// display exactly as the simulated task does.
#[derive(Debug, Clone)]
pub struct DelayLine {
    buf: Vec<Vector3<f64>>,
    head: usize,
    n: usize,
    frac: f64,
}

impl DelayLine {
    /// A line of `delay` s at sample time `dt` s, filled with zeros.
    pub fn new(delay: f64, dt: f64) -> Self {
        let steps = delay / dt;
        let n = steps.floor() as usize;
        Self {
            buf: vec![Vector3::zeros(); n + 2],
            head: 0,
            n,
            frac: steps - n as f64,
        }
    }

    /// Push the current sample `x`, return the delayed one.
    #[inline]
    pub fn push(&mut self, x: Vector3<f64>) -> Vector3<f64> {
        let len = self.buf.len();
        // ring index arithmetic by comparison, not `%` (an integer division per sample)
        let back = |i: usize, k: usize| if i >= k { i - k } else { i + len - k };
        self.head = if self.head + 1 == len {
            0
        } else {
            self.head + 1
        };
        self.buf[self.head] = x;
        let a = self.buf[back(self.head, self.n)];
        let b = self.buf[back(self.head, self.n + 1)];
        a * (1.0 - self.frac) + b * self.frac
    }
}

struct AxisState<'a> {
    demand: Option<&'a [f64]>,
    target: Option<SinesSampler>,
    dist: Option<SinesSampler>,
}

impl AxisState<'_> {
    #[inline]
    fn demand_at(&self, k: usize, dt: f64) -> (f64, f64) {
        match self.demand {
            Some(d) if !d.is_empty() => {
                let last = d.len() - 1;
                let at = |i: usize| d[i.min(last)];
                let r = at(k);
                let rdot = if k == 0 {
                    (at(1) - at(0)) / dt
                } else if k >= last {
                    0.0
                } else {
                    (at(k + 1) - at(k - 1)) / (2.0 * dt)
                };
                (r, rdot)
            }
            _ => (0.0, 0.0),
        }
    }
}

/// Simulate a task. The linear closed loop is checked first (an unstable loop is an error,
/// never a diverging run), then the time simulation runs; a run whose attitude leaves
/// `±max_attitude_rad` or turns non-finite stops with an error naming time and axis.
pub fn simulate(
    params: &PilotParams,
    element: &ControlledElement,
    spec: &TaskSpec,
) -> Result<TaskRun> {
    params.validate()?;
    if !(spec.dt_s > 0.0 && spec.dt_s <= 0.1) {
        return Err(PilotError::Input(format!(
            "dt_s = {} must be in (0, 0.1] s",
            spec.dt_s
        )));
    }
    if !(spec.duration_s > 0.0 && spec.duration_s <= 3600.0) {
        return Err(PilotError::Input(format!(
            "duration_s = {} must be in (0, 3600] s",
            spec.duration_s
        )));
    }
    if !(spec.display_delay_s >= 0.0 && spec.display_delay_s <= 1.0) {
        return Err(PilotError::Input(format!(
            "display_delay_s = {} must be in [0, 1] s",
            spec.display_delay_s
        )));
    }
    check_stability(params, element, spec.display_delay_s)?;
    simulate_unchecked(params, element, spec)
}

/// [`simulate`] without the validation and the linear stability check (for benchmarks and
/// callers that checked once for many runs). Divergence is still detected.
pub fn simulate_unchecked(
    params: &PilotParams,
    element: &ControlledElement,
    spec: &TaskSpec,
) -> Result<TaskRun> {
    let mut run = TaskRun::default();
    simulate_unchecked_into(params, element, spec, &mut run)?;
    Ok(run)
}

/// [`simulate_unchecked`] writing into `run`, whose signal buffers are reused: a campaign
/// that simulates many runs on one thread allocates (and the OS maps) the ~1.6 MB of a
/// 120 s record once instead of per run. On error `run` holds the samples before the stop.
pub fn simulate_unchecked_into(
    params: &PilotParams,
    element: &ControlledElement,
    spec: &TaskSpec,
    run: &mut TaskRun,
) -> Result<()> {
    let ce_d = element.model.c2d_zoh(spec.dt_s)?;
    let sig = element.signals;
    let ports = Ports {
        inputs: [sig.nz_cmd, sig.p_cmd],
        outputs: [sig.theta, sig.q, sig.phi, sig.p],
    };
    match ce_d.a.nrows() {
        0..=4 => run_loop(params, element, spec, Fixed::<4>::new(&ce_d, ports), run),
        5 => run_loop(params, element, spec, Fixed::<5>::new(&ce_d, ports), run),
        6 => run_loop(params, element, spec, Fixed::<6>::new(&ce_d, ports), run),
        7..=8 => run_loop(params, element, spec, Fixed::<8>::new(&ce_d, ports), run),
        9..=12 => run_loop(params, element, spec, Fixed::<12>::new(&ce_d, ports), run),
        13..=16 => run_loop(params, element, spec, Fixed::<16>::new(&ce_d, ports), run),
        17..=32 => run_loop(params, element, spec, Fixed::<32>::new(&ce_d, ports), run),
        _ => run_loop(params, element, spec, General::new(&ce_d, ports), run),
    }
}

/// The sample loop of [`simulate_unchecked`] for one element stepper type.
fn run_loop<E: ElementStep>(
    params: &PilotParams,
    element: &ControlledElement,
    spec: &TaskSpec,
    mut ce: E,
    run: &mut TaskRun,
) -> Result<()> {
    let dt = spec.dt_s;
    let steps = (spec.duration_s / dt).round() as usize + 1;
    run.t.clear();
    run.t.extend((0..steps).map(|k| k as f64 * dt));
    run.pitch.reset(steps);
    run.roll.reset(steps);
    let mut pilot = PilotStepper::new(
        params,
        dt,
        spec.display_delay_s,
        spec.feedforward,
        spec.seed,
    );
    let mk = |task: &'_ AxisTask| AxisState {
        demand: None,
        target: task.target.as_ref().map(|s| s.sampler(0.0, dt)),
        dist: task.disturbance.as_ref().map(|s| s.sampler(0.0, dt)),
    };
    let mut ax = [mk(&spec.pitch), mk(&spec.roll)];
    let mut recs = [&mut run.pitch, &mut run.roll];
    ax[0].demand = spec.pitch.demand_rad.as_deref();
    ax[1].demand = spec.roll.demand_rad.as_deref();
    for (k, &tk) in run.t.iter().enumerate() {
        // 1. stick from the pilot state (strictly proper) plus remnant, saturated
        let sticks = pilot.stick();
        for (s, rec) in sticks.iter().zip(recs.iter_mut()) {
            rec.model_stick.push(s.model);
            rec.remnant.push(s.remnant);
            rec.stick.push(s.stick);
        }
        // 2. gearing → element output [θ, q, φ, p] at this sample
        let u_ce = [
            element.gearing.nz_cmd_g(sticks[0].stick),
            element.gearing.p_cmd_rad_s(sticks[1].stick),
        ];
        let y_ce = ce.output(u_ce);
        // 3. errors, display delay, pilot update
        let mut truth = [Displayed::default(); 2];
        for (i, a) in ax.iter_mut().enumerate() {
            let (mut r, mut rdot) = a.demand_at(k, dt);
            if let Some(s) = a.target.as_mut() {
                let (v, w) = s.next_value_rate();
                r += v;
                rdot += w;
            }
            let (d, ddot) = a.dist.as_mut().map_or((0.0, 0.0), |s| s.next_value_rate());
            let (att, rate) = (y_ce[2 * i], y_ce[2 * i + 1]);
            if !att.is_finite() || att.abs() > spec.max_attitude_rad {
                return Err(PilotError::Unstable(format!(
                    "{} attitude reached {:.1} deg at t = {tk:.2} s (limit {:.0} deg)",
                    if i == 0 { "pitch" } else { "roll" },
                    att.to_degrees(),
                    spec.max_attitude_rad.to_degrees()
                )));
            }
            truth[i] = Displayed {
                demand: r,
                error: r - att - d,
                error_rate: rdot - rate - ddot,
            };
            recs[i].attitude.push(att);
            recs[i].disturbance.push(d);
        }
        let shown = pilot.show(truth);
        for (s, rec) in shown.iter().zip(recs.iter_mut()) {
            rec.demand.push(s.demand);
            rec.error.push(s.error);
            rec.error_rate.push(s.error_rate);
        }
        ce.advance(u_ce);
    }
    Ok(())
}

/// Summary of both axes of a run, with the linear margins of each axis.
pub fn summarize(
    params: &PilotParams,
    element: &ControlledElement,
    spec: &TaskSpec,
    run: &TaskRun,
) -> [AxisSummary; 2] {
    [
        run.pitch.summary(axis_margins(
            &params.pitch,
            element,
            Axis::Pitch,
            spec.display_delay_s,
        )),
        run.roll.summary(axis_margins(
            &params.roll,
            element,
            Axis::Roll,
            spec.display_delay_s,
        )),
    ]
}
