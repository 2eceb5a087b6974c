//! `flightloads simulate`: open-loop simulation of the nonlinear flexible aircraft from trimmed
//! level flight, driven by control time histories read from a CSV file, with loads recovery.
//!
//! # Inputs file (`--inputs FILE.csv`)
//!
//! Comma-separated, one header line, `#` starts a comment line. The first column is `t_s`
//! (time, s, starting at or after 0, non-decreasing; a repeated time makes a step). The other
//! columns, any subset in any order, are **increments on the trimmed setting**:
//!
//! | column | meaning |
//! |---|---|
//! | `elevator_deg`, `stabiliser_deg`, `aileron_inboard_deg`, `aileron_outboard_deg`, `spoiler_left_deg`, `spoiler_right_deg`, `rudder_deg` | surface channel increment (deg, the aircraft file's sign convention), \|value\| ≤ 30 |
//! | `throttle` | throttle increment of every engine (–) |
//! | `throttle1` … `throttleN` | throttle increment of engine *i* (file order), added to `throttle` |
//!
//! Between rows the inputs are interpolated linearly; after the last row they hold its values.
//! Each throttle (trim + increments) must stay within 0..1. The run lasts `--duration-s`, by
//! default the last `t_s` of the file. Example: `data/inputs/elevator_doublet.csv`.
//!
//! # Outputs (`--out DIR`)
//!
//! * `states.csv` — `t_s`, the outputs (Euler angles, body rates, α, β, TAS, altitude, nz at the
//!   CG and at the pilot station, ny), the rigid-body states, the modal coordinates and rates, the
//!   engine thrust fractions and the applied (absolute) controls, at `--rate-hz`; with
//!   `--all-states` also every unsteady aerodynamic state;
//! * `loads.csv` — `t_s`, then per load station (both wings and both HTP halves, root → tip) the
//!   shear (N), bending moment (N·m) and torsion about the elastic axis (N·m) by force summation,
//!   columns `<component>_y<|y| m>_shear_n`, `…_bending_nm`, `…_torsion_nm`;
//! * `stations.csv` — `index,y_m` of every station in `loads.csv` order (y negative on the left;
//!   `index` counts root → tip on each component);
//! * `simulate.json` — flight point, trim, step and method, duration, wall time, and per wing-root
//!   station the extreme bending moments.
//!
//! A diverging simulation stops with an error naming the time and the state (exit 1) and writes
//! nothing; a bad inputs file or flag is bad input (exit 2) naming the row and column or flag.

use crate::cli::aircraft::{model_error, trimmed_model, FlightArgs};
use crate::error::{CliError, CliResult};
use crate::output::Staging;
use aircraft::dynamics::gust::{GustField, NoGust, OneMinusCosine, PathLine};
use aircraft::dynamics::simulation::{default_step, Method, Outputs, Simulation, MAX_STEP_S};
use aircraft::loads::{LoadsRecovery, SectionLoads};
use aircraft::model::Controls;
use aircraft::structure::Component;
use serde_json::json;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The example inputs shipped with the program (`data/inputs/elevator_doublet.csv`).
pub const EXAMPLE_INPUTS: &str = include_str!("../../data/inputs/elevator_doublet.csv");

/// Largest surface increment accepted (deg).
const MAX_SURFACE_DEG: f64 = 30.0;

/// Arguments of `flightloads simulate`.
#[derive(Debug, clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct Args {
    /// Control time histories (CSV; see the module docs for the columns).
    #[arg(long)]
    pub inputs: PathBuf,
    /// Flight point and aircraft of the initial trim.
    #[command(flatten)]
    pub flight: FlightArgs,
    /// Simulated time (s); default: the last `t_s` of the inputs file.
    #[arg(long)]
    pub duration_s: Option<f64>,
    /// Largest integration step (s), 0 < dt <= 0.005; default: the model's (min(5 ms, 0.6 ×
    /// fastest aerodynamic lag)). The step used is shortened so that a whole number of steps fits
    /// one output period (1/--rate-hz).
    #[arg(long)]
    pub dt_s: Option<f64>,
    /// Time-stepping method: `ab4` (exponential Adams–Bashforth 4, one model evaluation per
    /// step) or `rk4` (Lawson RK4, four); both fourth order.
    #[arg(long, value_enum, default_value_t = MethodArg::Ab4)]
    pub method: MethodArg,
    /// Output sample rate (Hz) of states.csv and loads.csv, at most 1/dt.
    #[arg(long, default_value_t = 50.0)]
    pub rate_hz: f64,
    /// Peak up-gust of an optional 1 − cos vertical gust (m/s, TAS); 0 = still air.
    #[arg(long, default_value_t = 0.0)]
    pub gust_w_mps: f64,
    /// Gust gradient H (m): distance from the gust start to its peak, in [9, 107] m (CS 25.341).
    #[arg(long, default_value_t = 107.0)]
    pub gust_h_m: f64,
    /// Distance ahead of the initial CG position where the gust starts (m), >= 0.
    #[arg(long, default_value_t = 400.0)]
    pub gust_start_m: f64,
    /// Also write every unsteady aerodynamic state into states.csv.
    #[arg(long)]
    pub all_states: bool,
    /// Output folder.
    #[arg(long, default_value = "out/simulate")]
    pub out: PathBuf,
}

/// `--method` values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum MethodArg {
    /// Exponential Adams–Bashforth 4.
    Ab4,
    /// Lawson RK4.
    Rk4,
}

impl MethodArg {
    fn method(self) -> Method {
        match self {
            Self::Ab4 => Method::Ab4,
            Self::Rk4 => Method::Rk4,
        }
    }

    fn name(self) -> &'static str {
        match self {
            Self::Ab4 => "ab4",
            Self::Rk4 => "rk4",
        }
    }
}

/// Control channels of the inputs file: surface columns (deg) then throttles.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Column {
    Surface(usize),
    ThrottleAll,
    Throttle(usize),
}

/// Parsed control time histories (increments on trim).
#[derive(Debug, Clone)]
pub struct Inputs {
    columns: Vec<Column>,
    t_s: Vec<f64>,
    rows: Vec<Vec<f64>>,
}

fn bad(file: &str, msg: impl std::fmt::Display) -> CliError {
    CliError::input(format!("{file}: {msg}"))
}

impl Inputs {
    /// Parse the inputs file text; `file` names it in errors; `n_engines` bounds `throttleN`.
    pub fn parse(text: &str, file: &str, n_engines: usize) -> CliResult<Self> {
        let mut rdr = csv::ReaderBuilder::new()
            .comment(Some(b'#'))
            .trim(csv::Trim::All)
            .from_reader(text.as_bytes());
        let header = rdr
            .headers()
            .map_err(|e| bad(file, format!("cannot read the header: {e}")))?
            .clone();
        if header.get(0) != Some("t_s") {
            return Err(bad(file, "the first column must be `t_s`"));
        }
        let mut columns = Vec::new();
        for name in header.iter().skip(1) {
            let col = if let Some(ch) = name.strip_suffix("_deg").and_then(Controls::channel) {
                Column::Surface(ch)
            } else if name == "throttle" {
                Column::ThrottleAll
            } else if let Some(k) = name
                .strip_prefix("throttle")
                .and_then(|k| k.parse::<usize>().ok())
                .filter(|&k| (1..=n_engines).contains(&k))
            {
                Column::Throttle(k - 1)
            } else {
                return Err(bad(
                    file,
                    format!(
                        "unknown column `{name}`: allowed are {}_deg, throttle and \
                         throttle1..throttle{n_engines}",
                        Controls::CHANNELS.join("_deg, ")
                    ),
                ));
            };
            if columns.contains(&col) {
                return Err(bad(file, format!("column `{name}` appears twice")));
            }
            columns.push(col);
        }
        let mut t_s = Vec::new();
        let mut rows = Vec::new();
        for (i, rec) in rdr.records().enumerate() {
            let rec = rec.map_err(|e| bad(file, format!("data row {}: {e}", i + 1)))?;
            let mut vals = Vec::with_capacity(rec.len());
            for (j, field) in rec.iter().enumerate() {
                let v: f64 = field.parse().map_err(|_| {
                    bad(
                        file,
                        format!(
                            "data row {}, column `{}`: `{field}` is not a number",
                            i + 1,
                            &header[j]
                        ),
                    )
                })?;
                if !v.is_finite() {
                    return Err(bad(
                        file,
                        format!("data row {}, column `{}`: not finite", i + 1, &header[j]),
                    ));
                }
                if j > 0
                    && matches!(columns[j - 1], Column::Surface(_))
                    && v.abs() > MAX_SURFACE_DEG
                {
                    return Err(bad(
                        file,
                        format!(
                            "data row {}, column `{}` = {v}: must be within ±{MAX_SURFACE_DEG} deg",
                            i + 1,
                            &header[j]
                        ),
                    ));
                }
                vals.push(v);
            }
            let t = vals[0];
            if t < 0.0 || t_s.last().is_some_and(|&p| t < p) {
                return Err(bad(
                    file,
                    format!(
                        "data row {}, column `t_s` = {t}: times must start at >= 0 and not decrease",
                        i + 1
                    ),
                ));
            }
            t_s.push(t);
            rows.push(vals[1..].to_vec());
        }
        if t_s.is_empty() {
            return Err(bad(file, "no data rows"));
        }
        Ok(Self { columns, t_s, rows })
    }

    /// Last time of the file (s).
    pub fn end_s(&self) -> f64 {
        *self.t_s.last().expect("at least one row")
    }

    /// Increments at time `t` (linear interpolation, held outside the table) into `out`
    /// (one per column). At a repeated time the later row applies.
    fn at(&self, t: f64, out: &mut [f64]) {
        let k = self.t_s.partition_point(|&ti| ti <= t);
        if k == 0 {
            out.copy_from_slice(&self.rows[0]);
        } else if k == self.t_s.len() {
            out.copy_from_slice(&self.rows[k - 1]);
        } else {
            let (t0, t1) = (self.t_s[k - 1], self.t_s[k]);
            let w = (t - t0) / (t1 - t0);
            for (j, o) in out.iter_mut().enumerate() {
                *o = self.rows[k - 1][j] + w * (self.rows[k][j] - self.rows[k - 1][j]);
            }
        }
    }

    /// Absolute controls at `t`: `trim` plus the increments; `scratch` has one entry per column.
    fn controls(&self, t: f64, trim: &Controls, n_engines: usize, scratch: &mut [f64]) -> Controls {
        self.at(t, scratch);
        let mut u = *trim;
        for (c, &v) in self.columns.iter().zip(scratch.iter()) {
            match *c {
                Column::Surface(k) => u.surfaces_rad[k] += v.to_radians(),
                Column::ThrottleAll => {
                    for th in &mut u.throttle[..n_engines] {
                        *th += v;
                    }
                }
                Column::Throttle(k) => u.throttle[k] += v,
            }
        }
        u
    }

    /// Check every throttle (trim + increments) stays within 0..1 at every row.
    fn check_throttle(&self, file: &str, trim: &Controls, n_engines: usize) -> CliResult {
        let mut s = vec![0.0; self.columns.len()];
        for (i, &t) in self.t_s.iter().enumerate() {
            let u = self.controls(t, trim, n_engines, &mut s);
            if let Some(k) = (0..n_engines).find(|&k| !(0.0..=1.0).contains(&u.throttle[k])) {
                return Err(bad(
                    file,
                    format!(
                        "data row {}: throttle of engine {} = trim {:.4} + increment = {:.4}, \
                         must stay within 0..1",
                        i + 1,
                        k + 1,
                        trim.throttle[k],
                        u.throttle[k]
                    ),
                ));
            }
        }
        Ok(())
    }
}

fn check_flags(args: &Args) -> CliResult {
    if let Some(d) = args.duration_s {
        if !(d.is_finite() && d > 0.0 && d <= 3600.0) {
            return Err(CliError::input(format!(
                "--duration-s = {d} is out of range: must be in (0, 3600] s"
            )));
        }
    }
    if let Some(dt) = args.dt_s {
        if !(dt.is_finite() && dt > 0.0 && dt <= MAX_STEP_S) {
            return Err(CliError::input(format!(
                "--dt-s = {dt} is out of range: must be in (0, {MAX_STEP_S}] s"
            )));
        }
    }
    if !(args.rate_hz.is_finite() && args.rate_hz > 0.0) {
        return Err(CliError::input(format!(
            "--rate-hz = {} is out of range: must be > 0",
            args.rate_hz
        )));
    }
    if !(args.gust_w_mps.is_finite() && args.gust_w_mps.abs() <= 30.0) {
        return Err(CliError::input(format!(
            "--gust-w-mps = {} is out of range: must be within ±30 m/s",
            args.gust_w_mps
        )));
    }
    if !(args.gust_h_m.is_finite() && (9.0..=107.0).contains(&args.gust_h_m)) {
        return Err(CliError::input(format!(
            "--gust-h-m = {} is out of range: must be in [9, 107] m",
            args.gust_h_m
        )));
    }
    if !(args.gust_start_m.is_finite() && args.gust_start_m >= 0.0) {
        return Err(CliError::input(format!(
            "--gust-start-m = {} is out of range: must be >= 0 m",
            args.gust_start_m
        )));
    }
    Ok(())
}

/// Run the simulation of `args` with the inputs file text `inputs_text` (named `file`) and write
/// everything into `args.out`; returns the `simulate.json` summary.
pub fn execute(args: &Args, inputs_text: &str, file: &str) -> CliResult<serde_json::Value> {
    check_flags(args)?;
    let (model, fp, trim) = trimmed_model(&args.flight)?;
    let ne = model.n_engines();
    let inputs = Inputs::parse(inputs_text, file, ne)?;
    inputs.check_throttle(file, &trim.controls, ne)?;
    let duration = args.duration_s.unwrap_or(inputs.end_s());
    if duration <= 0.0 {
        return Err(bad(file, "the last t_s is 0: give --duration-s"));
    }
    let dt_max = args
        .dt_s
        .unwrap_or_else(|| default_step(&model, trim.tas_m_s));
    let period = 1.0 / args.rate_hz;
    if period < dt_max * (1.0 - 1e-9) {
        return Err(CliError::input(format!(
            "--rate-hz = {} is out of range: must be at most 1/dt = {:.1} Hz",
            args.rate_hz,
            1.0 / dt_max
        )));
    }
    // The step is shortened, if needed, so a whole number of steps fits one output period.
    let every = ((period / dt_max) * (1.0 - 1e-12)).ceil().max(1.0) as usize;
    let dt = period / every as f64;
    let n_steps = (duration / dt).round() as usize;
    let gust = OneMinusCosine {
        w_up_mps: args.gust_w_mps,
        h_m: args.gust_h_m,
        path: PathLine::new([args.gust_start_m, 0.0, 0.0], 0.0),
    };
    let gust_field: &dyn GustField = if args.gust_w_mps == 0.0 {
        &NoGust
    } else {
        &gust
    };
    let aircraft_file = args.flight.aircraft_name();
    let mut rec = LoadsRecovery::new(&model).map_err(|e| model_error(&aircraft_file, e))?;
    let l = model.layout;
    let sim =
        Simulation::new(model, trim.x.clone(), dt).map_err(|e| model_error(&aircraft_file, e))?;
    let mut sim = sim.with_method(args.method.method());

    // Headers.
    let n_state_cols = if args.all_states { l.len } else { l.aero };
    let mut state_header: Vec<String> = vec!["t_s".into()];
    state_header.extend(Outputs::NAMES[..13].iter().map(|s| s.to_string()));
    state_header.extend((0..n_state_cols).map(|i| sim.model.state_name(i)));
    state_header.extend(Controls::names(ne).iter().map(|s| s.to_string()));
    let loads_header = rec.header();
    let n_st = rec.n_stations();
    let mut fs = vec![SectionLoads::default(); n_st];
    let mut state_rows: Vec<Vec<f64>> = Vec::with_capacity(n_steps / every + 2);
    let mut load_rows: Vec<Vec<f64>> = Vec::with_capacity(n_steps / every + 2);
    let roots: Vec<(usize, String)> = [Component::WingRight, Component::WingLeft]
        .iter()
        .filter_map(|&c| rec.root(c).map(|r| (r, rec.stations[r].name.clone())))
        .collect();
    let mut extremes = vec![[f64::INFINITY, f64::NEG_INFINITY]; roots.len()];
    let mut scratch = vec![0.0; inputs.columns.len()];

    let mut sample = |sim: &mut Simulation, u: &Controls, rec: &mut LoadsRecovery| {
        let o = sim.outputs(u, gust_field);
        let mut row = Vec::with_capacity(state_header.len());
        row.push(sim.t());
        row.extend_from_slice(&o.to_row()[..13]);
        row.extend_from_slice(&sim.x()[..n_state_cols]);
        row.extend(u.to_vec(ne));
        state_rows.push(row);
        // `outputs` evaluated f(t, x) at this state with these controls.
        rec.force_summation(&sim.model, sim.x(), sim.last_derivatives(), &mut fs);
        let mut lr = Vec::with_capacity(1 + 3 * n_st);
        lr.push(sim.t());
        for s in &fs {
            lr.extend([s.shear_n, s.bending_nm, s.torsion_nm]);
        }
        load_rows.push(lr);
        for (e, (r, _)) in extremes.iter_mut().zip(&roots) {
            e[0] = e[0].min(fs[*r].bending_nm);
            e[1] = e[1].max(fs[*r].bending_nm);
        }
    };

    let wall = Instant::now();
    let u0 = inputs.controls(0.0, &trim.controls, ne, &mut scratch);
    sample(&mut sim, &u0, &mut rec);
    for k in 0..n_steps {
        // Controls held over the step at their value at its start (zero-order hold).
        let u = inputs.controls(k as f64 * dt, &trim.controls, ne, &mut scratch);
        sim.step(&u, gust_field)
            .map_err(|e| CliError::failure(e.to_string()))?;
        if (k + 1) % every == 0 {
            let un = inputs.controls((k + 1) as f64 * dt, &trim.controls, ne, &mut scratch);
            sample(&mut sim, &un, &mut rec);
        }
    }
    let wall_s = wall.elapsed().as_secs_f64();
    let summary = json!({
        "aircraft": sim.model.config.name,
        "inputs": file,
        "mach": fp.mach,
        "alt_m": fp.alt_m,
        "tas_m_s": trim.tas_m_s,
        "mass_kg": sim.model.rigid.mass_kg,
        "trim": {
            "alpha_deg": trim.alpha_rad.to_degrees(),
            "pitch_control_deg": trim.pitch_control_rad.to_degrees(),
            "throttle": trim.throttle,
            "CL": trim.cl,
            "max_residual": trim.max_residual,
        },
        "dt_s": dt,
        "method": args.method.name(),
        "steps": n_steps,
        "duration_s": n_steps as f64 * dt,
        "samples": state_rows.len(),
        "gust_w_mps": args.gust_w_mps,
        "wall_s": wall_s,
        "root_bending_nm": roots.iter().zip(&extremes).map(|((_, name), e)| {
            json!({ "station": name, "min": e[0], "max": e[1] })
        }).collect::<Vec<_>>(),
    });

    let staging = Staging::new(&args.out)?;
    let sh: Vec<&str> = state_header.iter().map(|s| s.as_str()).collect();
    staging.write_table("states.csv", &sh, &state_rows)?;
    let lh: Vec<&str> = loads_header.iter().map(|s| s.as_str()).collect();
    staging.write_table("loads.csv", &lh, &load_rows)?;
    let station_rows: Vec<[f64; 2]> = rec
        .stations
        .iter()
        .map(|s| [s.index as f64, s.y_m])
        .collect();
    staging.write_table("stations.csv", &["index", "y_m"], &station_rows)?;
    staging.write_json("simulate.json", &summary)?;
    staging.commit()?;
    Ok(summary)
}

/// Run the command.
pub fn run(args: &Args) -> CliResult {
    let text =
        std::fs::read_to_string(&args.inputs).map_err(|e| CliError::input_in(&args.inputs, e))?;
    let file = args.inputs.display().to_string();
    let s = execute(args, &text, &file)?;
    println!(
        "simulated {:.2} s in {} steps of {:.2} ms ({:.3} s wall) -> {}",
        s["duration_s"].as_f64().unwrap_or(f64::NAN),
        s["steps"],
        1e3 * s["dt_s"].as_f64().unwrap_or(f64::NAN),
        s["wall_s"].as_f64().unwrap_or(f64::NAN),
        args.out.display()
    );
    Ok(())
}

/// The pipeline stage: the shipped elevator doublet (`data/inputs/elevator_doublet.csv`) from
/// trim at the paper's flight point (M 0.6, 12 000 ft), written into `out`. Deterministic: `seed`
/// is unused. Returns the `simulate.json` summary. Used by `flightloads run`.
pub fn stage(_seed: u64, out: &Path) -> CliResult<serde_json::Value> {
    let args = Args {
        inputs: PathBuf::from("data/inputs/elevator_doublet.csv"),
        flight: FlightArgs::default(),
        duration_s: None,
        dt_s: None,
        method: MethodArg::Ab4,
        rate_hz: 50.0,
        gust_w_mps: 0.0,
        gust_h_m: 107.0,
        gust_start_m: 400.0,
        all_states: false,
        out: out.to_path_buf(),
    };
    execute(&args, EXAMPLE_INPUTS, "elevator_doublet.csv (embedded)")
}
