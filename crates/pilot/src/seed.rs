//! The seed and stream registry: which random stream draws what, in the whole program.
//!
//! Every random draw in flightloads comes from a ChaCha8 generator `ChaCha8Rng(seed, stream)`
//! (docs/pipeline.md §Conventions, Determinism). Two draws that share both the seed *and* the
//! stream read the same random words and are therefore correlated (identical bits, scaled
//! differently); two draws of the same seed on different streams are independent. This module is
//! the one place that assigns streams and derives seeds, so such a collision can be seen (and is
//! tested) here.
//!
//! | what is drawn | seed | stream | where |
//! |---|---|---|---|
//! | pilot remnant, pitch / roll | the task's seed ([`crate::TaskSpec::seed`]) | [`REMNANT_STREAMS`] = 0 / 1 | [`crate::task`] |
//! | target sine phases, pitch / roll | the run's seed | [`TARGET_STREAMS`] = 10 / 11 | [`crate::ForcingConfig::target_signal`] |
//! | disturbance sine phases, pitch / roll | the run's seed | [`DISTURBANCE_STREAMS`] = 20 / 21 | [`crate::ForcingConfig::attitude_disturbance`] |
//! | panel: Latin-hypercube permutations | [`panel_subject_seed`]`(panel, usize::MAX)` | 0 | [`crate::panel::latin_levels`] |
//! | panel: subject `s`'s remnant-variance factors | [`panel_subject_seed`]`(panel, s)` | 0 | [`crate::panel::subject`] |
//! | panel: run `r` of task `t` (phases and remnant, by the rows above) | [`panel_run_seed`]`(panel, s, t, r)` | as above | [`crate::panel::simulate_run`] |
//! | panel: identification optimiser of that run | [`panel_identify_seed`]`(panel, s, t, r)` | 0 (optim's DE) | [`crate::panel::run_panel`] |
//! | `flightloads run`: stage seeds | [`stage_seed`]`(master, stage name)` | — | the command line's scenario |
//! | trajectory optimiser (DE), identification optimiser | the caller's seed | 0 | crate `optim` |
//! | turbulence u / v / w | the caller's seed | 0 / 1 / 2 | crate `atmos` (`axis_rngs`) |
//! | FCS sensor noise (gyros p/q/r, accelerometer, attitudes, β vane, airspeed) | the FCS's seed (`FlightControlSystem::new`) | the flight-control file's `stream` × 16 + the sensor's axis | crate `aircraft` (`fcs::system`) |
//! | rig: forcing phases of run `r` | the session's seed + r − 1 | as a pilot run's | crate `rig` |
//! | campaign sample `i`: pilot-parameter draw, remnant, turbulence | `loads::campaign::SampleSeeds::of(seed, i)`: three SplitMix64 seeds of (campaign seed, i) | 0 (draw); remnant streams; turbulence u/v/w | crate `loads` (`campaign`) |
//! | pilot-in-the-loop flight: FCS sensor noise | [`split_mix64`]`(remnant seed ⊕ pvs::fly::SENSOR_SEED_SALT)` | as the FCS's | crate `pvs` (`fly`) |
//!
//! The remnant, target and disturbance streams of a run all share the run's seed and differ by
//! stream only; [`ALL_RUN_STREAMS`] lists them and a test checks they are distinct. Before this
//! registry the panel drew its disturbance phases on streams 0/1 — the remnant's — so a panel
//! run's pitch phases and pitch remnant came from the same random words.
//!
//! Seeds are derived with SplitMix64 ([`split_mix64`], Steele, Lea & Flood, "Fast splittable
//! pseudorandom number generators", OOPSLA 2014), the finaliser that decorrelates nearby inputs
//! (seed 1, 2, 3 … or subject 0, 1, 2 …). It is written once, here: the pilot crate is the
//! lowest crate whose draws need derived seeds (the trajectory and atmos crates take one seed
//! and use fixed streams, optim takes one seed), and the command line above uses it for the
//! stage seeds of `flightloads run`.

use crate::loop_analysis::Axis;

/// Remnant streams, `[pitch, roll]`.
pub const REMNANT_STREAMS: [u64; 2] = [0, 1];

/// Target-sine phase streams, `[pitch, roll]`.
pub const TARGET_STREAMS: [u64; 2] = [10, 11];

/// Disturbance-sine phase streams, `[pitch, roll]`.
pub const DISTURBANCE_STREAMS: [u64; 2] = [20, 21];

/// Every stream a run draws from its seed (remnant, target, disturbance; pitch then roll).
pub const ALL_RUN_STREAMS: [u64; 6] = [
    REMNANT_STREAMS[0],
    REMNANT_STREAMS[1],
    TARGET_STREAMS[0],
    TARGET_STREAMS[1],
    DISTURBANCE_STREAMS[0],
    DISTURBANCE_STREAMS[1],
];

fn axis_index(axis: Axis) -> usize {
    match axis {
        Axis::Pitch => 0,
        Axis::Roll => 1,
    }
}

/// Remnant stream of `axis`.
pub fn remnant_stream(axis: Axis) -> u64 {
    REMNANT_STREAMS[axis_index(axis)]
}

/// Target-phase stream of `axis`.
pub fn target_stream(axis: Axis) -> u64 {
    TARGET_STREAMS[axis_index(axis)]
}

/// Disturbance-phase stream of `axis`.
pub fn disturbance_stream(axis: Axis) -> u64 {
    DISTURBANCE_STREAMS[axis_index(axis)]
}

/// The SplitMix64 output function: a bijective mix of `z` (add the golden-ratio increment,
/// then two xor-shift-multiply rounds).
pub fn split_mix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Seed of subject `s` of a panel (`usize::MAX`: the panel's design itself).
pub fn panel_subject_seed(panel: u64, s: usize) -> u64 {
    panel_seed(panel, s, u64::MAX)
}

/// Seed of run `r` (0-based) of subject `s` on task `t` of a panel.
pub fn panel_run_seed(panel: u64, s: usize, t: usize, r: usize) -> u64 {
    panel_seed(panel, s, run_index(t, r))
}

/// Seed of the identification of run `r` of subject `s` on task `t` of a panel.
pub fn panel_identify_seed(panel: u64, s: usize, t: usize, r: usize) -> u64 {
    panel_seed(panel, s, run_index(t, r) + 1_000_000)
}

/// `mix(mix(mix(panel) ^ s) ^ index)`.
fn panel_seed(panel: u64, s: usize, index: u64) -> u64 {
    split_mix64(split_mix64(split_mix64(panel) ^ s as u64) ^ index)
}

/// Index of run `r` of task `t` (task 0 keeps the plain run index; up to 10 000 runs a task).
fn run_index(t: usize, r: usize) -> u64 {
    (t * 10_000 + r) as u64
}

/// Seed of a named stage of `flightloads run`: the master seed folded with the stage name's
/// bytes, `h = master ^ 0x9E37…; h = mix(h ^ byte)` per byte, so each stage's draws are fixed by
/// the scenario alone and a stage reproduces on its own.
pub fn stage_seed(master: u64, stage: &str) -> u64 {
    let mut h = master ^ 0x9E37_79B9_7F4A_7C15;
    for b in stage.bytes() {
        h = split_mix64(h ^ u64::from(b));
    }
    h
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn run_streams_are_distinct() {
        for (i, a) in ALL_RUN_STREAMS.iter().enumerate() {
            for b in &ALL_RUN_STREAMS[i + 1..] {
                assert_ne!(a, b);
            }
        }
    }

    #[test]
    fn split_mix_matches_the_reference_values() {
        // First outputs of the reference SplitMix64 generator seeded with 0 (state += golden
        // ratio before each output): mix(0), mix(golden).
        assert_eq!(split_mix64(0), 0xE220_A839_7B1D_CDAF);
        assert_eq!(split_mix64(0x9E37_79B9_7F4A_7C15), 0x6E78_9E6A_A1B9_65F4);
    }

    #[test]
    fn stage_seeds_differ_and_are_stable() {
        assert_ne!(stage_seed(1, "trajectory/a"), stage_seed(1, "trajectory/b"));
        assert_ne!(stage_seed(1, "pilot/panel"), stage_seed(2, "pilot/panel"));
        assert_eq!(stage_seed(1, "pilot/panel"), stage_seed(1, "pilot/panel"));
    }
}
