//! A grid point made ready to fly: the aircraft at its Mach number and mass, trimmed in level
//! flight, with the FCS's schedules checked there — or the reason it cannot be flown.

use super::grid::GridPoint;
use aircraft::fcs::config::ActuatorsFile;
use aircraft::fcs::{FcsConfig, FlightControlSystem, PilotCommands, TimedCommands};
use aircraft::model::{Aircraft, FlexibleAircraft, ModelOptions};
use aircraft::trim::{trim, FlightPoint, TrimOptions, TrimResult};
use serde::Serialize;
use std::sync::Arc;

/// A trimmed grid point.
#[derive(Debug, Clone)]
pub struct PreparedPoint {
    /// Index in the grid.
    pub index: usize,
    /// The point.
    pub point: GridPoint,
    /// The aircraft at the point's Mach number and mass (shares the airframe's modes).
    pub model: FlexibleAircraft,
    /// Its level-flight trim.
    pub trim: TrimResult,
}

/// Why a point was skipped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SkipKind {
    /// Mach or altitude outside the aerodynamic model or the atmosphere.
    OutsideModel,
    /// Mass outside what the model can carry as ballast.
    BadMass,
    /// Level trim did not converge.
    NoTrim,
    /// Outside the FCS's gain schedules.
    OutsideFcsSchedule,
}

/// A point that is not flown, by name, with the reason.
#[derive(Debug, Clone, Serialize)]
pub struct Skipped {
    /// Point name.
    pub name: String,
    /// Index in the grid.
    pub index: usize,
    /// The class of reason.
    pub kind: SkipKind,
    /// The model's message.
    pub reason: String,
}

/// Build the aircraft at `p` as a variant of `base` (shared structure and modes; aerodynamics at
/// the point's Mach number, ballast for its mass), trim it in level flight with the elevator,
/// and check that every FCS schedule covers the trimmed point (by starting the FCS there).
pub fn prepare(
    base: &Arc<Aircraft>,
    options: &ModelOptions,
    index: usize,
    p: &GridPoint,
    fcs: &FcsConfig,
    acts: &ActuatorsFile,
) -> Result<PreparedPoint, Skipped> {
    let skip = |kind, reason: String| Skipped {
        name: p.name.clone(),
        index,
        kind,
        reason,
    };
    let fp = FlightPoint::new(p.mach, p.alt_m)
        .map_err(|e| skip(SkipKind::OutsideModel, e.to_string()))?;
    let opts = ModelOptions {
        mass_kg: Some(p.mass_kg),
        ..options.clone()
    };
    let ac = base
        .variant(p.mach, opts)
        .map_err(|e| skip(SkipKind::BadMass, e.to_string()))?;
    let mut model = FlexibleAircraft::from_shared(Arc::new(ac));
    let t = trim(&mut model, &fp, &TrimOptions::default())
        .map_err(|e| skip(SkipKind::NoTrim, e.to_string()))?;
    FlightControlSystem::new(
        fcs,
        acts,
        &model,
        &t.controls,
        &t.x,
        TimedCommands(|_| PilotCommands::default()),
        0,
    )
    .map_err(|e| skip(SkipKind::OutsideFcsSchedule, e.to_string()))?;
    Ok(PreparedPoint {
        index,
        point: p.clone(),
        model,
        trim: t,
    })
}
