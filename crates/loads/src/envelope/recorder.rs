//! The recorder of a case: at every model evaluation, the force-summation loads at every
//! station, their running extremes (with the other two quantities at the same instant: the
//! correlated loads of the potato plots) while the case counts, and, for turbulence, their
//! running moments and level crossings.
//!
//! Load quantities ([`Quantity`]): the shear force `V` (N), the bending moment about the
//! streamwise (body x) axis through the station and the torsion about the body y axis through
//! it (N·m) — the streamwise axes of the paper's Figs. 15–16
//! (`SectionLoads::{shear_n, bending_stream_nm, torsion_stream_nm}`).

use aircraft::loads::{LoadsRecovery, SectionLoads};
use aircraft::model::FlexibleAircraft;
use aircraft::runner::{Recorder, Snapshot};
use aircraft::AircraftError;
use serde::{Deserialize, Serialize};
use std::cell::Cell;
use std::rc::Rc;

/// The three load quantities of the envelope.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Quantity {
    /// Shear force (N).
    Shear,
    /// Bending moment about the streamwise axis (N·m).
    Bending,
    /// Torsion about the body y axis (N·m).
    Torsion,
}

impl Quantity {
    /// All three, in the order of the arrays `[shear, bending, torsion]`.
    pub const ALL: [Quantity; 3] = [Quantity::Shear, Quantity::Bending, Quantity::Torsion];

    /// Column stem with unit, e.g. `bending_nm`.
    pub fn column(self) -> &'static str {
        match self {
            Quantity::Shear => "shear_n",
            Quantity::Bending => "bending_nm",
            Quantity::Torsion => "torsion_nm",
        }
    }
}

/// `[shear, bending, torsion]` of a section (module docs).
#[inline]
pub fn triple(s: &SectionLoads) -> [f64; 3] {
    [s.shear_n, s.bending_stream_nm, s.torsion_stream_nm]
}

/// A peak of one quantity with the time and the three quantities at that instant.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Peak {
    /// The value (N or N·m).
    pub value: f64,
    /// Its time (s).
    pub t_s: f64,
    /// `[shear, bending, torsion]` at that instant.
    pub at: [f64; 3],
}

impl Peak {
    fn empty(v: f64) -> Self {
        Self {
            value: v,
            t_s: f64::NAN,
            at: [f64::NAN; 3],
        }
    }
}

/// Largest and smallest value of a quantity at a station.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StationPeaks {
    /// The maximum.
    pub max: Peak,
    /// The minimum.
    pub min: Peak,
}

impl Default for StationPeaks {
    fn default() -> Self {
        Self {
            max: Peak::empty(f64::NEG_INFINITY),
            min: Peak::empty(f64::INFINITY),
        }
    }
}

/// Running moments and crossings of one quantity at one station (turbulence).
#[derive(Debug, Clone, Copy, Default)]
pub struct Moments {
    /// Samples.
    pub n: u64,
    /// Running mean (Welford).
    pub mean: f64,
    /// Running sum of squared deviations.
    pub m2: f64,
    /// Up-crossings of the reference level (the 1 g value).
    pub up_crossings: u64,
    above: bool,
}

impl Moments {
    fn add(&mut self, v: f64, reference: f64) {
        self.n += 1;
        let d = v - self.mean;
        self.mean += d / self.n as f64;
        self.m2 += d * (v - self.mean);
        let above = v > reference;
        if self.n > 1 && above && !self.above {
            self.up_crossings += 1;
        }
        self.above = above;
    }

    /// Standard deviation `σ = √(Σ(x − x̄)²/n)`.
    pub fn sigma(&self) -> f64 {
        if self.n == 0 {
            f64::NAN
        } else {
            (self.m2 / self.n as f64).sqrt()
        }
    }
}

/// The recorder (module docs). `count_from`/`count_until` (s) bound the counted window of the
/// extremes; a case's pilot may move `count_until` as it flies (shared cell).
pub struct CaseRecorder {
    recovery: LoadsRecovery,
    sections: Vec<SectionLoads>,
    /// Per station `[shear, bending, torsion]` peaks within the counted window.
    pub peaks: Vec<[StationPeaks; 3]>,
    /// The values at the first evaluation (the trimmed 1 g loads).
    pub first: Vec<[f64; 3]>,
    /// Load factor at the CG: smallest and largest within the counted window.
    pub nz_range: (f64, f64),
    /// Start of the counted window (s).
    pub count_from: f64,
    /// End of the counted window (s), shared with the pilot that ends it.
    pub count_until: Rc<Cell<f64>>,
    /// Running moments per station and quantity (turbulence only).
    pub moments: Option<Vec<[Moments; 3]>>,
    /// Running bending–torsion co-moment per station (turbulence only).
    pub co_bt: Option<Vec<f64>>,
    /// Series of one station's three quantities at every evaluation, if asked for.
    pub series: Option<(usize, Vec<[f64; 3]>)>,
    steps: u64,
}

impl CaseRecorder {
    /// A recorder on `model`'s stations; `statistics` turns on the moments (turbulence).
    pub fn new(model: &FlexibleAircraft, statistics: bool) -> Result<Self, AircraftError> {
        let recovery = LoadsRecovery::new(model)?;
        let n = recovery.n_stations();
        Ok(Self {
            sections: vec![SectionLoads::default(); n],
            peaks: vec![[StationPeaks::default(); 3]; n],
            first: Vec::new(),
            nz_range: (f64::INFINITY, f64::NEG_INFINITY),
            count_from: 0.0,
            count_until: Rc::new(Cell::new(f64::INFINITY)),
            moments: statistics.then(|| vec![[Moments::default(); 3]; n]),
            co_bt: statistics.then(|| vec![0.0; n]),
            series: None,
            recovery,
            steps: 0,
        })
    }

    /// Also keep every evaluation's loads at station `s`.
    pub fn with_series(mut self, s: usize) -> Self {
        self.series = Some((s, Vec::new()));
        self
    }

    /// The stations.
    pub fn recovery(&self) -> &LoadsRecovery {
        &self.recovery
    }

    /// Evaluations seen.
    pub fn evaluations(&self) -> u64 {
        self.steps
    }
}

impl Recorder for CaseRecorder {
    fn record(&mut self, s: &Snapshot<'_>) -> Result<(), AircraftError> {
        self.steps += 1;
        self.recovery
            .force_summation(s.model, s.x, s.dx, &mut self.sections);
        if self.first.is_empty() {
            self.first = self.sections.iter().map(triple).collect();
        }
        let counted = s.t_s >= self.count_from - 1e-9 && s.t_s <= self.count_until.get() + 1e-9;
        if counted {
            let nz = s.outputs.nz_cg;
            self.nz_range = (self.nz_range.0.min(nz), self.nz_range.1.max(nz));
            for (p, sec) in self.peaks.iter_mut().zip(&self.sections) {
                let v = triple(sec);
                for q in 0..3 {
                    if v[q] > p[q].max.value {
                        p[q].max = Peak {
                            value: v[q],
                            t_s: s.t_s,
                            at: v,
                        };
                    }
                    if v[q] < p[q].min.value {
                        p[q].min = Peak {
                            value: v[q],
                            t_s: s.t_s,
                            at: v,
                        };
                    }
                }
            }
        }
        if let (Some(mo), Some(co)) = (&mut self.moments, &mut self.co_bt) {
            if s.more && counted {
                for (k, sec) in self.sections.iter().enumerate() {
                    let v = triple(sec);
                    // Co-moment update before the means move (Welford's covariance).
                    let n1 = mo[k][1].n as f64 + 1.0;
                    let db = v[1] - mo[k][1].mean;
                    let dt_new = v[2] - (mo[k][2].mean + (v[2] - mo[k][2].mean) / n1);
                    co[k] += db * dt_new;
                    for q in 0..3 {
                        mo[k][q].add(v[q], self.first[k][q]);
                    }
                }
            }
        }
        if let Some((st, ser)) = &mut self.series {
            if s.more && counted {
                ser.push(triple(&self.sections[*st]));
            }
        }
        Ok(())
    }
}
