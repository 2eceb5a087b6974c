//! Recorders of the runner: what they see at each model evaluation ([`Snapshot`]) and two that
//! every flight wants — time histories at a chosen rate ([`TimeHistory`]) and the running
//! extremes of every load at every station ([`LoadExtremes`]).

use crate::error::AircraftError;
use crate::loads::{LoadsRecovery, SectionLoads};
use crate::model::{Controls, FlexibleAircraft};
use crate::simulation::{Outputs, Simulation};

/// One model evaluation of the run: time, state, controls, `f(t, x, u)` and the sensor outputs;
/// the model's workspace holds the strip loads of this evaluation.
#[derive(Debug, Clone, Copy)]
pub struct Snapshot<'a> {
    /// Time `t_n` (s).
    pub t_s: f64,
    /// Integration step of the evaluation (the step it starts; the last snapshot's index is the
    /// number of steps).
    pub step: usize,
    /// Step length to the next evaluation (s).
    pub dt_s: f64,
    /// `false` for the final evaluation (no step follows).
    pub more: bool,
    /// The state `x(t_n)`.
    pub x: &'a [f64],
    /// `f(t_n, x_n, u)`.
    pub dx: &'a [f64],
    /// The controls held over the step.
    pub controls: &'a Controls,
    /// Sensor outputs at `t_n`.
    pub outputs: &'a Outputs,
    /// The model, its workspace holding this evaluation's element loads.
    pub model: &'a FlexibleAircraft,
}

impl<'a> Snapshot<'a> {
    /// The snapshot of `sim`'s last evaluation, the start of step `step`.
    pub fn new(sim: &'a Simulation, step: usize, more: bool) -> Self {
        Self {
            t_s: sim.t(),
            step,
            dt_s: sim.dt(),
            more,
            x: sim.x(),
            dx: sim.last_derivatives(),
            controls: sim.last_controls(),
            outputs: sim.last_outputs(),
            model: &sim.model,
        }
    }
}

/// Something that watches a run (see [`super::run`]).
pub trait Recorder {
    /// Called once before the first evaluation of a run of `steps` steps of `dt_s` seconds
    /// ending at `t_end_s`: a recorder may reserve its storage (no regrowth during the run).
    fn start(&mut self, _t_end_s: f64, _dt_s: f64, _steps: usize) {}
    /// Called at every model evaluation of the run, in time order.
    fn record(&mut self, s: &Snapshot<'_>) -> Result<(), AircraftError>;
    /// Called once after the last evaluation.
    fn finish(&mut self) -> Result<(), AircraftError> {
        Ok(())
    }
}

/// A table of rows of equal width.
#[derive(Debug, Clone, Default)]
pub struct Table {
    /// Column names (units in the names).
    pub header: Vec<String>,
    /// Values, row-major.
    pub data: Vec<f64>,
}

impl Table {
    /// Number of rows.
    pub fn n_rows(&self) -> usize {
        self.data.len() / self.header.len().max(1)
    }

    /// Row `i`.
    pub fn row(&self, i: usize) -> &[f64] {
        let w = self.header.len();
        &self.data[i * w..(i + 1) * w]
    }

    /// The rows.
    pub fn rows(&self) -> impl Iterator<Item = &[f64]> {
        self.data.chunks_exact(self.header.len().max(1))
    }

    /// The column named `name`, if any.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let j = self.header.iter().position(|h| h == name)?;
        Some(self.rows().map(|r| r[j]).collect())
    }
}

/// What a [`TimeHistory`] records at each sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TimeHistoryOptions {
    /// Number of leading states written (the rigid-body, modal and engine states are
    /// `layout.aero` of them; `layout.len` writes every state).
    pub n_states: usize,
    /// Also record the spanwise loads (shear, bending, torsion at every station).
    pub loads: bool,
}

/// Time histories sampled every `1/rate` seconds (from `t = 0`): `t_s`, the outputs, the
/// leading states (less the body rates, which are outputs) and the applied controls in
/// [`Self::states`], and optionally every load at every station in [`Self::loads`].
///
/// A sample time that an evaluation falls on (within `10⁻⁹ dt`) takes that evaluation as is
/// (its own time in `t_s`); one between two evaluations is the linear interpolation of the
/// values at both (time `k/rate`), so the output rate never changes the integration step. The
/// interpolation error of a quantity oscillating at `ω` is at most `(ω dt)²/8` of its amplitude
/// (8·10⁻⁴ for the 18.4 rad/s highest retained mode at 4.9 ms).
#[derive(Debug, Clone)]
pub struct TimeHistory {
    period_s: f64,
    /// Index of the next sample time.
    next: u64,
    /// Indices of the states written.
    state_cols: Vec<usize>,
    n_engines: usize,
    n_channels: usize,
    /// The states table (outputs, states, controls).
    pub states: Table,
    /// The loads table (`t_s`, then shear, bending, torsion per station), if recorded.
    pub loads: Option<Table>,
    recovery: Option<LoadsRecovery>,
    sections: Vec<SectionLoads>,
    /// This evaluation's states row and loads row (without `t_s`).
    cur: (Vec<f64>, Vec<f64>),
    /// The previous evaluation's time and rows, when a sample lies after it.
    prev: (Option<f64>, Vec<f64>, Vec<f64>),
}

impl TimeHistory {
    /// A recorder at `rate_hz` (> 0) for `model`.
    pub fn new(
        model: &FlexibleAircraft,
        rate_hz: f64,
        opts: TimeHistoryOptions,
    ) -> Result<Self, AircraftError> {
        if !(rate_hz.is_finite() && rate_hz > 0.0) {
            return Err(AircraftError::range("rate_hz", rate_hz, "> 0"));
        }
        let l = model.layout();
        let n_states = opts.n_states.min(l.len);
        let mut header: Vec<String> = vec!["t_s".into()];
        header.extend(Outputs::NAMES[..13].iter().map(|s| s.to_string()));
        // The states, less those an output already is (the body rates).
        let state_cols: Vec<usize> = (0..n_states)
            .filter(|&i| !Outputs::NAMES.contains(&model.state_name(i).as_str()))
            .collect();
        header.extend(state_cols.iter().map(|&i| model.state_name(i)));
        header.extend(model.control_names());
        let (recovery, loads) = if opts.loads {
            let rec = LoadsRecovery::new(model)?;
            let t = Table {
                header: rec.header(),
                data: Vec::new(),
            };
            (Some(rec), Some(t))
        } else {
            (None, None)
        };
        let sections =
            vec![SectionLoads::default(); recovery.as_ref().map_or(0, |r| r.n_stations())];
        Ok(Self {
            period_s: 1.0 / rate_hz,
            next: 0,
            state_cols,
            n_engines: l.n_engines,
            n_channels: model.n_channels(),
            states: Table {
                header,
                data: Vec::new(),
            },
            loads,
            recovery,
            sections,
            cur: (Vec::new(), Vec::new()),
            prev: (None, Vec::new(), Vec::new()),
        })
    }

    /// The load stations (if loads are recorded).
    pub fn recovery(&self) -> Option<&LoadsRecovery> {
        self.recovery.as_ref()
    }

    fn sample_time(&self, k: u64) -> f64 {
        k as f64 * self.period_s
    }

    /// The states row and loads row of snapshot `s` (without `t_s`) into `self.cur`.
    fn fill(&mut self, s: &Snapshot<'_>) {
        let (row, lr) = &mut self.cur;
        row.clear();
        row.extend_from_slice(&s.outputs.to_row()[..13]);
        row.extend(self.state_cols.iter().map(|&i| s.x[i]));
        row.extend_from_slice(&s.controls.surfaces_rad[..self.n_channels]);
        row.extend_from_slice(&s.controls.throttle[..self.n_engines]);
        lr.clear();
        if let Some(rec) = &mut self.recovery {
            rec.force_summation(s.model, s.x, s.dx, &mut self.sections);
            lr.extend(self.sections.iter().flat_map(|f| f.values()));
        }
    }

    /// Append the sample at `t` that is `w` of the way from the previous evaluation's rows to
    /// this one's (`w = 1`: this evaluation's rows as they are).
    fn push(&mut self, t: f64, w: f64) {
        let mix = |out: &mut Vec<f64>, a: &[f64], b: &[f64]| {
            out.push(t);
            if w == 1.0 {
                out.extend_from_slice(b);
            } else {
                out.extend(a.iter().zip(b).map(|(a, b)| a + w * (b - a)));
            }
        };
        mix(&mut self.states.data, &self.prev.1, &self.cur.0);
        if let Some(l) = &mut self.loads {
            mix(&mut l.data, &self.prev.2, &self.cur.1);
        }
    }
}

impl Recorder for TimeHistory {
    fn start(&mut self, t_end_s: f64, dt_s: f64, _steps: usize) {
        let last = ((t_end_s + 1e-9 * dt_s) / self.period_s).floor() as u64;
        let rows = (last + 1).saturating_sub(self.next) as usize;
        self.states.data.reserve(rows * self.states.header.len());
        if let Some(l) = &mut self.loads {
            l.data.reserve(rows * l.header.len());
        }
    }

    fn record(&mut self, s: &Snapshot<'_>) -> Result<(), AircraftError> {
        let tol = 1e-9 * s.dt_s;
        let t = s.t_s;
        let mut filled = false;
        // Samples up to this evaluation: interpolated from the previous one, or this one.
        while self.sample_time(self.next) <= t + tol {
            let ts = self.sample_time(self.next);
            if !filled {
                self.fill(s);
                filled = true;
            }
            if (ts - t).abs() <= tol {
                self.push(t, 1.0);
            } else if let Some(t0) = self.prev.0 {
                self.push(ts, (ts - t0) / (t - t0));
            } else {
                // Before the first evaluation (a run starting after t = 0): skip the sample.
            }
            self.next += 1;
        }
        // A sample strictly inside the next step needs this evaluation's values.
        self.prev.0 = None;
        if s.more && self.sample_time(self.next) < t + s.dt_s - tol {
            if !filled {
                self.fill(s);
            }
            std::mem::swap(&mut self.prev.1, &mut self.cur.0);
            std::mem::swap(&mut self.prev.2, &mut self.cur.1);
            self.prev.0 = Some(t);
        }
        Ok(())
    }
}

/// Largest and smallest value of one load quantity with the times they occurred.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Extreme {
    /// Smallest value.
    pub min: f64,
    /// Its time (s).
    pub t_min_s: f64,
    /// Largest value.
    pub max: f64,
    /// Its time (s).
    pub t_max_s: f64,
}

impl Default for Extreme {
    fn default() -> Self {
        Self {
            min: f64::INFINITY,
            t_min_s: f64::NAN,
            max: f64::NEG_INFINITY,
            t_max_s: f64::NAN,
        }
    }
}

impl Extreme {
    fn add(&mut self, v: f64, t: f64) {
        if v < self.min {
            self.min = v;
            self.t_min_s = t;
        }
        if v > self.max {
            self.max = v;
            self.t_max_s = t;
        }
    }
}

/// The axes a [`LoadExtremes`] recorder resolves bending and torsion on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LoadAxes {
    /// About the elastic axis: bending about `span × up` normal to it, torsion about it
    /// ([`SectionLoads::bending_nm`], [`SectionLoads::torsion_nm`]).
    #[default]
    ElasticAxis,
    /// About the streamwise axes through the station: bending about body x, torsion about body
    /// y ([`SectionLoads::bending_stream_nm`], [`SectionLoads::torsion_stream_nm`]) — the axes
    /// of the loads envelope and of the paper's Figs. 15–16.
    Streamwise,
}

/// Running extremes of the shear, bending moment and torsion at every load station over every
/// model evaluation of the run (every integration step: no peak between output samples is lost).
#[derive(Debug, Clone)]
pub struct LoadExtremes {
    recovery: LoadsRecovery,
    sections: Vec<SectionLoads>,
    axes: LoadAxes,
    /// Per station `[shear, bending, torsion]`.
    pub extremes: Vec<[Extreme; 3]>,
}

impl LoadExtremes {
    /// A recorder for `model`'s load stations, bending and torsion about the elastic axis.
    pub fn new(model: &FlexibleAircraft) -> Result<Self, AircraftError> {
        Self::with_axes(model, LoadAxes::ElasticAxis)
    }

    /// A recorder for `model`'s load stations with bending and torsion on `axes`.
    pub fn with_axes(model: &FlexibleAircraft, axes: LoadAxes) -> Result<Self, AircraftError> {
        let recovery = LoadsRecovery::new(model)?;
        let n = recovery.n_stations();
        Ok(Self {
            recovery,
            sections: vec![SectionLoads::default(); n],
            axes,
            extremes: vec![[Extreme::default(); 3]; n],
        })
    }

    /// The load stations.
    pub fn recovery(&self) -> &LoadsRecovery {
        &self.recovery
    }
}

impl Recorder for LoadExtremes {
    fn record(&mut self, s: &Snapshot<'_>) -> Result<(), AircraftError> {
        self.recovery
            .force_summation(s.model, s.x, s.dx, &mut self.sections);
        let stream = self.axes == LoadAxes::Streamwise;
        for (e, f) in self.extremes.iter_mut().zip(&self.sections) {
            let (b, t) = if stream {
                (f.bending_stream_nm, f.torsion_stream_nm)
            } else {
                (f.bending_nm, f.torsion_nm)
            };
            e[0].add(f.shear_n, s.t_s);
            e[1].add(b, s.t_s);
            e[2].add(t, s.t_s);
        }
        Ok(())
    }
}
