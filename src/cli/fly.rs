//! `flightloads fly`: one pilot-in-the-loop flight of the flexible aircraft along a reference
//! trajectory ([`pvs::fly`]): the flight director's demands for the aircraft's own lift curve
//! with path corrections, the displayed errors, the pilot model with feed-forward and remnant,
//! the FCS, the nonlinear flexible aircraft (optionally in turbulence).
//!
//! # Outputs (`--out DIR`)
//!
//! * `fly.json` — [`FlyJson`]: the flight's summary ([`pvs::FlightSummary`]: peak load
//!   factors against the reference's, the largest distance to the reference path and whether
//!   the flight stayed inside the tunnel, RMS and largest tracking errors, stick use, root
//!   bending and torsion extremes), the task, seed, pilot, trim and lift curve;
//! * `fly.csv` — every FCS frame (100 Hz): demands, path corrections, true and displayed
//!   errors, sticks, remnant, Euler angles, position and the reference's, deviations, load
//!   factors, airspeed, throttle lever;
//! * `loads.csv` — shear, bending and torsion at every station at 50 Hz;
//! * figures `path`, `stick`, `attitudes`, `wing_loads` (`.png`, `.svg`).

use crate::cli::flight_setup::{pvs_error, SetupArgs};
use crate::cli::pilot::response::load_params;
use crate::error::{CliError, CliResult};
use crate::output::Staging;
use crate::plot::{Figure, Panel, Series, Style};
use pvs::{Flight, FlightSummary, LiftCurve};
use serde::Serialize;
use std::path::{Path, PathBuf};

/// Rate of the loads time history (Hz).
pub const LOADS_RATE_HZ: f64 = 50.0;

/// Arguments of `flightloads fly`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The reference, the aircraft and the flight.
    #[command(flatten)]
    pub setup: SetupArgs,
    /// Pilot parameters (TOML or JSON, `data/pilot/typical.toml` layout); default: the
    /// embedded typical pilot.
    #[arg(long)]
    pub pilot: Option<PathBuf>,
    /// Fly without the pilot's remnant (both variances zero).
    #[arg(long)]
    pub no_remnant: bool,
    /// Seed of the remnant (and of the FCS sensor noise and the turbulence).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Output folder.
    #[arg(long, default_value = "out/fly")]
    pub out: PathBuf,
}

/// `fly.json`.
#[derive(Debug, Clone, Serialize)]
pub struct FlyJson {
    /// Task name.
    pub task: String,
    /// Seed.
    pub seed: u64,
    /// Where the pilot came from.
    pub pilot: String,
    /// Whether the remnant was off.
    pub no_remnant: bool,
    /// Trim Mach number, altitude (m), airspeed (m/s) at the start.
    pub mach: f64,
    /// Start altitude (m).
    pub alt_m: f64,
    /// Start true airspeed (m/s).
    pub tas_m_s: f64,
    /// The aircraft's trimmed lift curve the demands use.
    pub lift_curve: LiftCurve,
    /// The flight.
    pub summary: FlightSummary,
}

/// Run `flightloads fly`.
pub fn run(args: &Args) -> CliResult {
    let json = execute(args, &args.out)?;
    let s = &json.summary;
    println!(
        "task {}: nz {:.2}..{:.2} g (reference {:.2}..{:.2}), path deviation {:.0} m (tunnel {:.0} m, {}), root bending {:.1}..{:.1} MN m",
        json.task,
        s.nz_min,
        s.nz_max,
        s.nz_ref_min,
        s.nz_ref_max,
        s.max_path_deviation_m,
        s.tunnel_radius_m,
        if s.inside_tunnel { "inside" } else { "left it" },
        s.root_bending_min_nm / 1e6,
        s.root_bending_max_nm / 1e6
    );
    Ok(())
}

/// Fly and write everything into `out` (atomically); returns `fly.json`.
pub fn execute(args: &Args, out: &Path) -> CliResult<FlyJson> {
    let mut params = load_params(args.pilot.as_deref())?;
    if args.no_remnant {
        params.remnant.pitch_variance = 0.0;
        params.remnant.roll_variance = 0.0;
    }
    let setup = args.setup.setup()?;
    let flight =
        pvs::fly(&setup, &params, args.seed, args.seed, Some(LOADS_RATE_HZ)).map_err(pvs_error)?;
    let staging = Staging::new(out)?;
    let json = FlyJson {
        task: setup.reference.name.clone(),
        seed: args.seed,
        pilot: args
            .pilot
            .as_ref()
            .map_or("typical (embedded)".into(), |p| p.display().to_string()),
        no_remnant: args.no_remnant,
        mach: setup.flight_point.mach(),
        alt_m: setup.flight_point.alt_m(),
        tas_m_s: setup.trim.tas_m_s,
        lift_curve: setup.lift,
        summary: flight.summary,
    };
    write_frames(&staging, &flight)?;
    if let Some(h) = &flight.history {
        if let Some(l) = &h.loads {
            let head: Vec<&str> = l.header.iter().map(String::as_str).collect();
            staging.write_table("loads.csv", &head, l.rows())?;
        }
    }
    staging.write_json("fly.json", &json)?;
    figures(&staging, &setup.reference, &flight)?;
    staging.commit()?;
    Ok(json)
}

fn write_frames(staging: &Staging, f: &Flight) -> CliResult {
    let header = [
        "t_s",
        "pitch_demand_rad",
        "roll_demand_rad",
        "pitch_correction_rad",
        "roll_correction_rad",
        "pitch_error_rad",
        "roll_error_rad",
        "pitch_displayed_error_rad",
        "roll_displayed_error_rad",
        "pitch_stick",
        "roll_stick",
        "pitch_remnant",
        "roll_remnant",
        "phi_rad",
        "theta_rad",
        "psi_rad",
        "p_north_m",
        "p_east_m",
        "p_down_m",
        "ref_north_m",
        "ref_east_m",
        "ref_down_m",
        "path_deviation_m",
        "same_time_deviation_m",
        "nz_cg",
        "nz_pilot",
        "nz_ref",
        "tas_m_s",
        "throttle_lever",
    ];
    let rows = f.frames.iter().map(|r| {
        let mut v = vec![r.t_s];
        v.extend(r.demand_rad);
        v.extend(r.correction_rad);
        v.extend(r.error_rad);
        v.extend(r.displayed_error_rad);
        v.extend(r.stick);
        v.extend(r.remnant);
        v.extend(r.euler_rad);
        v.extend(r.p_m);
        v.extend(r.p_ref_m);
        v.extend([
            r.path_deviation_m,
            r.same_time_deviation_m,
            r.nz[0],
            r.nz[1],
            r.nz_ref,
            r.tas_m_s,
            r.throttle_lever,
        ]);
        v
    });
    staging.write_table("fly.csv", &header, rows)
}

fn figures(staging: &Staging, reference: &pvs::Reference, f: &Flight) -> CliResult {
    let fr = &f.frames;
    let pts = |g: &dyn Fn(&pvs::FrameRecord) -> (f64, f64)| fr.iter().map(g).collect::<Vec<_>>();
    // Plan view and altitude, with the tunnel's edges (±R about the reference, normal to it).
    let r = reference.tunnel_radius_m;
    let edge = |side: f64| -> Vec<(f64, f64)> {
        reference
            .samples
            .iter()
            .step_by(10)
            .map(|s| {
                let (sc, cc) = s.chi_rad.sin_cos();
                (s.p_m[1] + side * r * cc, s.p_m[0] - side * r * sc)
            })
            .collect()
    };
    let plan = Panel::new(
        "Flown path and the reference tunnel (plan)",
        "east (m)",
        "north (m)",
    )
    .with(
        Series::line("reference", pts(&|r| (r.p_ref_m[1], r.p_ref_m[0])), 1).styled(Style::Dashed),
    )
    .with(Series::line("tunnel", edge(1.0), 7).styled(Style::Dashed))
    .with(Series::line("", edge(-1.0), 7).styled(Style::Dashed))
    .with(Series::line("flown", pts(&|r| (r.p_m[1], r.p_m[0])), 0));
    let alt = Panel::new("Altitude", "north (m)", "altitude (m)")
        .with(
            Series::line("reference", pts(&|r| (r.p_ref_m[0], -r.p_ref_m[2])), 1)
                .styled(Style::Dashed),
        )
        .with(Series::line("flown", pts(&|r| (r.p_m[0], -r.p_m[2])), 0));
    let dev = Panel::new("Distance to the reference path", "t (s)", "m")
        .with(Series::line(
            "to the path",
            pts(&|r| (r.t_s, r.path_deviation_m)),
            0,
        ))
        .with(
            Series::line(
                "to the same-time point",
                pts(&|r| (r.t_s, r.same_time_deviation_m)),
                2,
            )
            .styled(Style::Dashed),
        )
        .with(
            Series::line("R_circ", vec![(0.0, r), (reference.duration_s(), r)], 3)
                .styled(Style::Dashed),
        );
    let nz = Panel::new("Normal load factor", "t (s)", "g")
        .with(Series::line("reference", pts(&|r| (r.t_s, r.nz_ref)), 1).styled(Style::Dashed))
        .with(Series::line("CG", pts(&|r| (r.t_s, r.nz[0])), 0));
    Figure::grid(vec![plan, alt, dev, nz], 2, 2).save(&staging.path("path"))?;
    let stick = Panel::new("Pilot sticks", "t (s)", "stick (-1..1)")
        .with(Series::line("pitch", pts(&|r| (r.t_s, r.stick[0])), 0))
        .with(Series::line("roll", pts(&|r| (r.t_s, r.stick[1])), 2));
    Figure::single(stick).save(&staging.path("stick"))?;
    let deg = f64::to_degrees;
    let theta0 = fr.first().map_or(0.0, |r| r.euler_rad[1]);
    let pitch = Panel::new("Pitch attitude (increment from trim)", "t (s)", "deg")
        .with(
            Series::line("demand", pts(&|r| (r.t_s, deg(r.demand_rad[0]))), 1)
                .styled(Style::Dashed),
        )
        .with(Series::line(
            "flown",
            pts(&|r| (r.t_s, deg(r.euler_rad[1] - theta0))),
            0,
        ));
    let roll = Panel::new("Bank", "t (s)", "deg")
        .with(
            Series::line("demand", pts(&|r| (r.t_s, deg(r.demand_rad[1]))), 1)
                .styled(Style::Dashed),
        )
        .with(Series::line(
            "flown",
            pts(&|r| (r.t_s, deg(r.euler_rad[0]))),
            0,
        ));
    Figure::grid(vec![pitch, roll], 2, 1).save(&staging.path("attitudes"))?;
    wing_loads_figure(staging, f)
}

/// Right-wing bending and torsion (streamwise axes) at the root (side of body) and mid-span
/// against time.
fn wing_loads_figure(staging: &Staging, f: &Flight) -> CliResult {
    let Some(loads) = f.history.as_ref().and_then(|h| h.loads.as_ref()) else {
        return Ok(());
    };
    let wing: Vec<&pvs::StationInfo> = f
        .stations
        .iter()
        .filter(|s| s.component == "wing_right")
        .collect();
    let root = wing.iter().find(|s| s.side_of_body).or(wing.first());
    let (Some(root), Some(tip)) = (root, wing.last()) else {
        return Err(CliError::failure("the aircraft has no right-wing stations"));
    };
    let half = tip.y_m * 0.5;
    let mid = wing
        .iter()
        .min_by(|a, b| (a.y_m - half).abs().total_cmp(&(b.y_m - half).abs()))
        .expect("stations");
    let t = loads.column("t_s").unwrap_or_default();
    let col = |s: &pvs::StationInfo, q: &str| -> Vec<(f64, f64)> {
        let c = loads.column(&format!("{}_{q}", s.name)).unwrap_or_default();
        t.iter().zip(c).map(|(t, v)| (*t, v / 1e6)).collect()
    };
    let bending = Panel::new("Right-wing bending moment", "t (s)", "MN m")
        .with(Series::line(
            format!("root (y = {:.1} m)", root.y_m),
            col(root, "bending_stream_nm"),
            0,
        ))
        .with(Series::line(
            format!("mid-span (y = {:.1} m)", mid.y_m),
            col(mid, "bending_stream_nm"),
            2,
        ));
    let torsion = Panel::new("Right-wing torsion (body y axis)", "t (s)", "MN m")
        .with(Series::line(
            "side of body",
            col(root, "torsion_stream_nm"),
            0,
        ))
        .with(Series::line("mid-span", col(mid, "torsion_stream_nm"), 2));
    Figure::grid(vec![bending, torsion], 2, 1).save(&staging.path("wing_loads"))
}
