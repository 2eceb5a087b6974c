//! The uncertain-parameter box of one task: per parameter a nominal value (the population
//! median) and bounds (the first and third quartiles), asymmetric about the nominal.
//!
//! # Normalisation (piecewise, never symmetric)
//!
//! Each parameter `x_j` is written with a normalised coordinate `δ_j ∈ [−1, 1]`:
//!
//! ```text
//! x_j(δ_j) = m_j + δ_j (m_j − l_j)   for δ_j ≤ 0,
//! x_j(δ_j) = m_j + δ_j (u_j − m_j)   for δ_j ≥ 0,
//! ```
//!
//! with `l_j = q1`, `m_j = median`, `u_j = q3`: `δ = −1, 0, 1` map to `q1`, the median and `q3`
//! whatever the asymmetry (a symmetric `m ± h` would put the box outside the quartiles on one
//! side). [`ParamBox::to_physical`] and [`ParamBox::to_normalised`] are each other's inverse on
//! the box.
//!
//! # The pilot box of a task ([`ParamBox::pilot`])
//!
//! 30 coordinates: the 15 parameters of Eq. 23 ([`pilot::params::PARAM_NAMES`]) of the pitch
//! axis, then of the roll axis, named `pitch.k_e_per_deg` … The population (`population.json`
//! of `flightloads pilot panel`, `tasks.<task>.<axis>.<param>`) must give every parameter the
//! identification frees ([`pilot::identify::TaskKind::free_params`] of a tracking task: gains,
//! delay, neuromuscular); a parameter it does not list (the equalisation time constants, which
//! the identification holds at its first guess) is held at the value of `fixed` (the typical
//! pilot the panel starts from) with zero width, and is listed in [`ParamBox::fixed`].
//!
//! A box is usable when every bound is finite, `q1 ≤ median ≤ q3`, and every model in it is a
//! valid, stable pilot: [`pilot::AxisParams::validate`] holds at the lower and at the upper
//! corner. Its ranges are intervals per parameter (lags `τ > 0`, `0 < ζn`, `0 < ωn` …), so the
//! two corners cover the box, and those ranges are exactly what makes Eq. 23 stable (its poles
//! are `−1/τI, −1/τIq, −1/τIf, −1/τILf`, the Padé poles of a positive delay, `−1/τn` and the
//! neuromuscular pair of `ζn, ωn > 0`).

use super::{Result, RobustError};
use pilot::identify::TaskKind;
use pilot::params::PARAM_NAMES;
use pilot::population::Population;
use pilot::{AxisParams, PilotParams};
use serde::Serialize;

/// Pilot axes in box order.
pub const AXES: [&str; 2] = ["pitch", "roll"];

/// Number of coordinates of the pilot box (15 per axis).
pub const PILOT_DIM: usize = 30;

/// Indices (within one axis, [`PARAM_NAMES`] order) of the feed-forward parameters of Eq. 21
/// (`Kf, τLf, τIf, τLLf, τILf`): they act on the demand only.
pub const FEEDFORWARD: [usize; 5] = [6, 7, 8, 9, 10];

/// A box of uncertain parameters: `lower ≤ nominal ≤ upper` per coordinate.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ParamBox {
    /// Coordinate names.
    pub names: Vec<String>,
    /// Lower bounds (q1).
    pub lower: Vec<f64>,
    /// Nominal values (median).
    pub nominal: Vec<f64>,
    /// Upper bounds (q3).
    pub upper: Vec<f64>,
    /// Names of the coordinates held at a fixed value because the population does not list
    /// them (zero width).
    pub fixed: Vec<String>,
}

impl ParamBox {
    /// A box from its bounds; errors name the coordinate and its three values.
    pub fn new(
        names: Vec<String>,
        lower: Vec<f64>,
        nominal: Vec<f64>,
        upper: Vec<f64>,
    ) -> Result<Self> {
        let n = names.len();
        if lower.len() != n || nominal.len() != n || upper.len() != n {
            return Err(RobustError::Input(format!(
                "parameter box: {n} names but {}/{}/{} lower/nominal/upper values",
                lower.len(),
                nominal.len(),
                upper.len()
            )));
        }
        for j in 0..n {
            let (l, m, u) = (lower[j], nominal[j], upper[j]);
            if !(l.is_finite() && m.is_finite() && u.is_finite()) {
                return Err(RobustError::Input(format!(
                    "{}: q1 = {l}, median = {m}, q3 = {u} must be finite",
                    names[j]
                )));
            }
            if l > u {
                return Err(RobustError::Input(format!(
                    "{}: q1 = {l} > q3 = {u} (the first quartile must not exceed the third)",
                    names[j]
                )));
            }
            if !(l <= m && m <= u) {
                return Err(RobustError::Input(format!(
                    "{}: median = {m} is outside [q1, q3] = [{l}, {u}]",
                    names[j]
                )));
            }
        }
        Ok(Self {
            names,
            lower,
            nominal,
            upper,
            fixed: Vec::new(),
        })
    }

    /// The zero-width box at `nominal` (every `δ` maps to `nominal`).
    pub fn point(names: Vec<String>, nominal: Vec<f64>) -> Result<Self> {
        Self::new(names, nominal.clone(), nominal.clone(), nominal)
    }

    /// The 30-coordinate pilot box of `task` from a population (see the module docs); the
    /// parameters the population does not list are held at `fixed`'s values.
    pub fn pilot(population: &Population, task: &str, fixed: &PilotParams) -> Result<Self> {
        let axes = population.tasks.get(task).ok_or_else(|| {
            let have: Vec<&str> = population.tasks.keys().map(|s| s.as_str()).collect();
            RobustError::Input(format!(
                "population has no task '{task}' (it has: {})",
                have.join(", ")
            ))
        })?;
        let required: Vec<&str> = TaskKind::Tracking
            .free_params()
            .iter()
            .map(|id| id.name())
            .collect();
        let (mut names, mut lo, mut mid, mut hi, mut held) =
            (Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new());
        for (axis, fixed_axis) in AXES.iter().zip([fixed.pitch, fixed.roll]) {
            let stats = axes.get(*axis).ok_or_else(|| {
                RobustError::Input(format!("population task '{task}' has no axis '{axis}'"))
            })?;
            let fixed_values = fixed_axis.to_array();
            for (j, name) in PARAM_NAMES.iter().enumerate() {
                let full = format!("{axis}.{name}");
                match stats.get(*name) {
                    Some(s) => {
                        lo.push(s.q1);
                        mid.push(s.median);
                        hi.push(s.q3);
                    }
                    None if required.contains(name) => {
                        return Err(RobustError::Input(format!(
                            "population task '{task}': parameter {full} is missing (the \
                             identified set {} must all be given)",
                            required.join(", ")
                        )));
                    }
                    None => {
                        let v = fixed_values[j];
                        lo.push(v);
                        mid.push(v);
                        hi.push(v);
                        held.push(full.clone());
                    }
                }
                names.push(full);
            }
        }
        let mut b = Self::new(names, lo, mid, hi)
            .map_err(|e| RobustError::Input(format!("population task '{task}': {e}")))?;
        b.fixed = held;
        b.check_pilot(task)?;
        Ok(b)
    }

    /// Error unless every pilot model in the box is valid and stable (see the module docs):
    /// [`AxisParams::validate`] at the lower and the upper corner of each axis.
    pub fn check_pilot(&self, task: &str) -> Result<()> {
        if self.dim() != PILOT_DIM {
            return Err(RobustError::Input(format!(
                "a pilot box has {PILOT_DIM} coordinates, this one {}",
                self.dim()
            )));
        }
        for (corner, v) in [("q1", &self.lower), ("q3", &self.upper)] {
            for (k, axis) in AXES.iter().enumerate() {
                let a: [f64; 15] = v[15 * k..15 * (k + 1)].try_into().expect("15 values");
                if let Err(e) = AxisParams::from_array(&a).validate(&format!("{axis}.")) {
                    // name the coordinate the validation complained about with its three values
                    let msg = e.to_string();
                    let hit = (15 * k..15 * (k + 1)).find(|&j| msg.contains(&self.names[j]));
                    let values = hit.map_or(String::new(), |j| {
                        format!(
                            " ({}: q1 = {}, median = {}, q3 = {})",
                            self.names[j], self.lower[j], self.nominal[j], self.upper[j]
                        )
                    });
                    return Err(RobustError::Input(format!(
                        "population task '{task}': the parameter box contains an invalid or \
                         unstable pilot model at its {corner} corner: {msg}{values}"
                    )));
                }
            }
        }
        Ok(())
    }

    /// The box shrunk (or grown) about the nominal by `factor ≥ 0` on each side:
    /// `l' = m − factor (m − l)`, `u' = m + factor (u − m)` (the same asymmetry).
    pub fn scaled(&self, factor: f64) -> Self {
        let f = factor.max(0.0);
        let mut b = self.clone();
        for j in 0..self.dim() {
            let m = self.nominal[j];
            b.lower[j] = m - f * (m - self.lower[j]);
            b.upper[j] = m + f * (self.upper[j] - m);
        }
        b
    }

    /// Number of coordinates.
    pub fn dim(&self) -> usize {
        self.names.len()
    }

    /// Physical value of coordinate `j` at normalised `d ∈ [−1, 1]` (clamped), piecewise
    /// linear through `(−1, q1)`, `(0, median)`, `(1, q3)`.
    pub fn value(&self, j: usize, d: f64) -> f64 {
        let d = d.clamp(-1.0, 1.0);
        let m = self.nominal[j];
        if d < 0.0 {
            m + d * (m - self.lower[j])
        } else {
            m + d * (self.upper[j] - m)
        }
    }

    /// Physical parameters of the normalised point `delta` (length [`Self::dim`]).
    pub fn to_physical(&self, delta: &[f64]) -> Vec<f64> {
        let mut x = vec![0.0; self.dim()];
        self.to_physical_into(delta, &mut x);
        x
    }

    /// [`Self::to_physical`] into `x`.
    pub fn to_physical_into(&self, delta: &[f64], x: &mut [f64]) {
        for (j, (xj, d)) in x.iter_mut().zip(delta).enumerate() {
            *xj = self.value(j, *d);
        }
    }

    /// Normalised coordinates of physical `x` (inverse of [`Self::to_physical`] on the box;
    /// a zero-width side maps to 0).
    pub fn to_normalised(&self, x: &[f64]) -> Vec<f64> {
        x.iter()
            .enumerate()
            .map(|(j, &v)| {
                let m = self.nominal[j];
                let w = if v < m {
                    m - self.lower[j]
                } else {
                    self.upper[j] - m
                };
                if w > 0.0 {
                    ((v - m) / w).clamp(-1.0, 1.0)
                } else {
                    0.0
                }
            })
            .collect()
    }

    /// Whether coordinate `j` has non-zero width.
    pub fn varies(&self, j: usize) -> bool {
        self.upper[j] > self.lower[j]
    }

    /// The pilot of a 30-coordinate physical point (pitch then roll), remnant from `base`.
    pub fn pilot_params(x: &[f64], base: &PilotParams) -> PilotParams {
        let axis = |k: usize| {
            let a: [f64; 15] = x[15 * k..15 * (k + 1)].try_into().expect("15 values");
            AxisParams::from_array(&a)
        };
        PilotParams {
            description: None,
            pitch: axis(0),
            roll: axis(1),
            remnant: base.remnant,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn piecewise_map_is_asymmetric_and_invertible() {
        let b = ParamBox::new(vec!["x".into()], vec![1.0], vec![2.0], vec![5.0]).unwrap();
        assert_eq!(b.value(0, -1.0), 1.0);
        assert_eq!(b.value(0, 0.0), 2.0);
        assert_eq!(b.value(0, 1.0), 5.0);
        assert_eq!(b.value(0, -0.5), 1.5);
        assert_eq!(b.value(0, 0.5), 3.5);
        for d in [-1.0, -0.3, 0.0, 0.25, 1.0] {
            let x = b.to_physical(&[d]);
            assert!((b.to_normalised(&x)[0] - d).abs() < 1e-15);
        }
    }

    #[test]
    fn bad_boxes_name_the_coordinate() {
        let e = ParamBox::new(vec!["pitch.tau_s".into()], vec![0.3], vec![0.25], vec![0.2])
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("pitch.tau_s") && e.contains("q1 = 0.3 > q3 = 0.2"),
            "{e}"
        );
        let e = ParamBox::new(vec!["k".into()], vec![0.1], vec![0.5], vec![0.2])
            .unwrap_err()
            .to_string();
        assert!(e.contains("median = 0.5 is outside"), "{e}");
    }
}
