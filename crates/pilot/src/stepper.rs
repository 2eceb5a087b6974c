//! The pilot as a sampled-data system, one sample at a time: the display delay, the
//! dual-channel model (Eq. 23, both axes), the remnant and the stick's travel — the per-sample
//! loop that every closed loop with a pilot model runs (the manual-control task of
//! [`crate::task`], and the pilot flying the nonlinear flexible aircraft in crate `pvs`).
//!
//! At sample `k` (sample time `dt`, zero-order hold):
//!
//! ```text
//! stick[k]      = sat(C x[k] + n[k])              (strictly proper model + remnant, |stick| ≤ 1)
//! shown[k]      = delay(r[k], e[k], ė[k])          (display delay, fractional: linear interpolation)
//! x[k+1]        = Ad x[k] + Bd shown[k]            (both axes; r enters only with feed-forward)
//! ```
//!
//! so the stick of a sample is set by what was shown up to the one before (the model has no
//! direct feed-through), and a caller computes the true errors of sample `k` from the vehicle's
//! response to `stick[k]`. The remnant `n` of each axis is its own seeded stream
//! ([`crate::seed::remnant_stream`]): a run is reproduced bit for bit from the parameters and
//! the seed.

use crate::filter::{DiscreteAxis, DualAxisStep};
use crate::loop_analysis::Axis;
use crate::params::PilotParams;
use crate::remnant::Remnant;
use crate::seed;
use crate::task::DelayLine;
use nalgebra::Vector3;

/// What one axis's stick is made of at a sample.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StickSample {
    /// Pilot-model stick before the remnant and the travel limit.
    pub model: f64,
    /// Remnant added to it.
    pub remnant: f64,
    /// The stick, `clamp(model + remnant, −1, 1)`.
    pub stick: f64,
}

/// What the display shows one axis at a sample (after the display delay), SI.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Displayed {
    /// Demand `r`, rad.
    pub demand: f64,
    /// Error `e`, rad.
    pub error: f64,
    /// Error rate `ė`, rad/s.
    pub error_rate: f64,
}

/// The two-axis pilot stepped one sample at a time (module docs); lane 0 pitch, lane 1 roll.
#[derive(Debug, Clone)]
pub struct PilotStepper {
    pilots: DualAxisStep,
    remnant: [Remnant; 2],
    delay: [DelayLine; 2],
    feedforward: bool,
}

impl PilotStepper {
    /// The pilot of `params` at sample time `dt_s`, showing its display `display_delay_s` late,
    /// with (`feedforward`) or without the demand on its feed-forward path, remnant from
    /// `seed`; state zero (the pilot starts with the stick centred and nothing shown).
    pub fn new(
        params: &PilotParams,
        dt_s: f64,
        display_delay_s: f64,
        feedforward: bool,
        seed: u64,
    ) -> Self {
        let remnant = |var: f64, axis: Axis| {
            Remnant::new(
                var,
                params.remnant.filter_tau_s,
                dt_s,
                seed,
                seed::remnant_stream(axis),
            )
        };
        Self {
            pilots: DualAxisStep::new(
                &DiscreteAxis::new(&params.pitch, dt_s),
                &DiscreteAxis::new(&params.roll, dt_s),
            ),
            remnant: [
                remnant(params.remnant.pitch_variance, Axis::Pitch),
                remnant(params.remnant.roll_variance, Axis::Roll),
            ],
            delay: [
                DelayLine::new(display_delay_s, dt_s),
                DelayLine::new(display_delay_s, dt_s),
            ],
            feedforward,
        }
    }

    /// The sticks `[pitch, roll]` of this sample (draws this sample's remnant: call once per
    /// sample, before [`Self::show`]).
    #[inline]
    pub fn stick(&mut self) -> [StickSample; 2] {
        let m = self.pilots.output();
        std::array::from_fn(|i| {
            let n = self.remnant[i].next_sample();
            StickSample {
                model: m[i],
                remnant: n,
                stick: (m[i] + n).clamp(-1.0, 1.0),
            }
        })
    }

    /// Show the true `[r, e, ė]` of each axis of this sample: the display delays them, the
    /// pilot's state advances on what it shows, which is returned.
    #[inline]
    pub fn show(&mut self, truth: [Displayed; 2]) -> [Displayed; 2] {
        let mut u = [[0.0; 2]; 3];
        let shown: [Displayed; 2] = std::array::from_fn(|i| {
            let t = truth[i];
            let s = self.delay[i].push(Vector3::new(t.demand, t.error, t.error_rate));
            for (u, v) in u.iter_mut().zip(s.iter()) {
                u[i] = *v;
            }
            Displayed {
                demand: s[0],
                error: s[1],
                error_rate: s[2],
            }
        });
        if self.feedforward {
            self.pilots.advance::<true>(u);
        } else {
            self.pilots.advance::<false>(u);
        }
        shown
    }
}
