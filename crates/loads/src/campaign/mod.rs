//! Monte Carlo pilot-in-the-loop campaigns (docs/pipeline.md, paper Sec. VI, Figs. 15–16): N
//! flights of one reference trajectory, each by a pilot drawn from an identified population
//! ([`population`]) with its own remnant and, optionally, turbulence; per sample the peaks and
//! troughs of every load at every station ([`samples`]); across samples the worst case,
//! percentiles and exceedances ([`reduce`]).
//!
//! * **Deterministic**: sample `i`'s draws depend only on the campaign seed and `i`
//!   ([`SampleSeeds::of`]), never on thread count, order or shard layout.
//! * **Streaming**: a finished sample is one row on disk; memory holds the rows in flight.
//! * **Resumable**: rows are appended and flushed as samples finish (`samples.csv`); running
//!   the same campaign into the same folder skips the finished ones (the folder's
//!   `identity.json` must be this campaign's), a killed run loses the samples in flight only.
//! * **Shardable**: [`Shard`] `i/n` runs the indices `≡ i (mod n)`; [`merge`] joins the
//!   folders of all `n` shards into what one run gives;
//! * against the loads envelope: exceedance counts and probabilities per station
//!   ([`exceedance`]).

pub mod error;
pub mod exceedance;
pub mod outputs;
pub mod population;
pub mod reduce;
pub mod samples;

pub use error::CampaignError;
pub use outputs::{merge, write_outputs, CampaignSummary};
pub use population::PilotPopulation;

use pilot::seed::split_mix64;
use pvs::{FlySetup, StationInfo};
use rayon::prelude::*;
use samples::{RowLayout, SampleRow, SampleStore};
use serde::{Deserialize, Serialize};
use std::path::Path;
use std::sync::atomic::{AtomicU64, Ordering};

/// A shard `index/count` of a campaign: the samples `i ≡ index (mod count)`, `0 ≤ index < count`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// This shard (0-based).
    pub index: u64,
    /// Number of shards.
    pub count: u64,
}

impl Shard {
    /// The whole campaign.
    pub const ALL: Shard = Shard { index: 0, count: 1 };

    /// Parse `i/n` (`0 ≤ i < n`, `1 ≤ n ≤ 100000`).
    pub fn parse(s: &str) -> Result<Self, CampaignError> {
        let bad = || CampaignError::Setting {
            field: "--shard",
            value: s.to_string(),
            allowed: "i/n with 0 <= i < n <= 100000 (e.g. 0/4 .. 3/4)".into(),
        };
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let (index, count): (u64, u64) = (
            i.trim().parse().map_err(|_| bad())?,
            n.trim().parse().map_err(|_| bad())?,
        );
        if count == 0 || count > 100_000 || index >= count {
            return Err(bad());
        }
        Ok(Self { index, count })
    }

    /// Whether sample `i` is this shard's.
    pub fn holds(&self, i: u64) -> bool {
        i % self.count == self.index
    }

    /// Number of this shard's samples among `0..n`.
    pub fn len(&self, n: u64) -> u64 {
        if n > self.index {
            (n - self.index - 1) / self.count + 1
        } else {
            0
        }
    }

    /// Whether the shard holds no samples of `0..n`.
    pub fn is_empty(&self, n: u64) -> bool {
        self.len(n) == 0
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// The seeds of sample `i` of a campaign with seed `s`: `k = split_mix64(split_mix64(s) ⊕
/// split_mix64(i + 1))`, then the pilot draw `split_mix64(k ⊕ 1)`, the remnant (and FCS sensor
/// noise) `split_mix64(k ⊕ 2)`, the turbulence `split_mix64(k ⊕ 3)` (registered in
/// `pilot::seed`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SampleSeeds {
    /// Seed of the pilot-parameter draw.
    pub pilot: u64,
    /// Seed of the remnant.
    pub remnant: u64,
    /// Seed of the turbulence.
    pub turbulence: u64,
}

impl SampleSeeds {
    /// The seeds of sample `i` of the campaign seeded `seed`.
    pub fn of(seed: u64, i: u64) -> Self {
        let k = split_mix64(split_mix64(seed) ^ split_mix64(i.wrapping_add(1)));
        Self {
            pilot: split_mix64(k ^ 1),
            remnant: split_mix64(k ^ 2),
            turbulence: split_mix64(k ^ 3),
        }
    }
}

/// What makes two campaign folders results of the same campaign (`identity.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CampaignIdentity {
    /// Task name.
    pub task: String,
    /// Campaign seed.
    pub seed: u64,
    /// Number of samples.
    pub samples: u64,
    /// FNV-1a hash of the population's statistics and base pilot as drawn.
    pub population_hash: String,
    /// FNV-1a hash of the reference trajectory's samples.
    pub reference_hash: String,
    /// The flight settings (turbulence, guidance, throttle, delays).
    pub fly_options: pvs::FlyOptions,
    /// The program build (version and executable hash), from the caller.
    pub build: String,
}

/// FNV-1a 64 of `bytes`, as 16 hex digits (a stable fingerprint, not a cryptographic hash).
pub fn fingerprint(bytes: &[u8]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in bytes {
        h ^= u64::from(*b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("{h:016x}")
}

impl CampaignIdentity {
    /// The identity of a campaign of `samples` samples seeded `seed` of `setup` and
    /// `population`, built by `build`.
    pub fn new(
        setup: &FlySetup,
        population: &PilotPopulation,
        samples: u64,
        seed: u64,
        build: &str,
    ) -> Self {
        let pop = format!("{:?}|{:?}", population.drawn, population.base);
        let mut bits = Vec::with_capacity(setup.reference.samples.len() * 88);
        for s in &setup.reference.samples {
            for v in s.values() {
                bits.extend_from_slice(&v.to_bits().to_le_bytes());
            }
        }
        Self {
            task: setup.reference.name.clone(),
            seed,
            samples,
            population_hash: fingerprint(pop.as_bytes()),
            reference_hash: fingerprint(&bits),
            fly_options: setup.options,
            build: build.to_string(),
        }
    }
}

/// A campaign to run: the shared flight setup, the population, the identity and the shard.
pub struct Campaign<'a> {
    /// The flights' shared setup.
    pub setup: &'a FlySetup,
    /// The pilots.
    pub population: &'a PilotPopulation,
    /// Its identity (seed, samples, …).
    pub identity: CampaignIdentity,
    /// The shard this run does.
    pub shard: Shard,
}

/// What `identity.json` holds: the campaign, the shard of the folder, and the columns of its
/// rows (the drawn values and the load stations).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FolderIdentity {
    /// The campaign.
    pub campaign: CampaignIdentity,
    /// The folder's shard.
    pub shard: Shard,
    /// Columns of the drawn pilot values.
    pub params: Vec<String>,
    /// The load stations.
    pub stations: Vec<StationInfo>,
}

impl FolderIdentity {
    /// The row layout of the folder's `samples.csv`.
    pub fn layout(&self) -> RowLayout {
        let names: Vec<String> = self.stations.iter().map(|s| s.name.clone()).collect();
        RowLayout::new(&self.params, &names)
    }
}

/// Counts of one invocation of [`run`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct RunCounts {
    /// Samples of the shard.
    pub shard_samples: u64,
    /// Finished before this run (resumed).
    pub resumed: u64,
    /// Flown by this run.
    pub flown: u64,
    /// Of those, failed.
    pub failed: u64,
}

impl Campaign<'_> {
    /// The identity of this campaign's folder.
    pub fn folder_identity(&self) -> Result<FolderIdentity, CampaignError> {
        Ok(FolderIdentity {
            campaign: self.identity.clone(),
            shard: self.shard,
            params: self.population.columns(),
            stations: self.setup.stations()?,
        })
    }

    /// Fly sample `i` into its row (a flight that fails is a failed row with the reason).
    pub fn sample(&self, i: u64) -> SampleRow {
        let seeds = SampleSeeds::of(self.identity.seed, i);
        let pilot = self.population.draw(seeds.pilot);
        let params = self.population.values(&pilot);
        let base = SampleRow {
            index: i,
            failure: None,
            remnant_seed: seeds.remnant,
            turbulence_seed: seeds.turbulence,
            params,
            metrics: vec![],
            loads: vec![],
        };
        match pvs::fly(self.setup, &pilot, seeds.remnant, seeds.turbulence, None) {
            Ok(f) => SampleRow {
                metrics: samples::metrics(&f.summary).to_vec(),
                loads: f
                    .extremes
                    .iter()
                    .flat_map(|q| q.iter().flat_map(|e| [e.max, e.t_max_s, e.min, e.t_min_s]))
                    .collect(),
                ..base
            },
            Err(e) => SampleRow {
                failure: Some(e.to_string()),
                ..base
            },
        }
    }
}

/// Run (or resume) `campaign` into `dir`: the shard's samples not yet in `dir/samples.csv`,
/// in parallel (rayon), each row appended as it finishes; `progress(done, total)` after each.
/// Errors if `dir` holds another campaign or shard, or on I/O; a failing flight is a failed
/// row, not an error.
pub fn run(
    campaign: &Campaign<'_>,
    dir: &Path,
    progress: &(dyn Fn(u64, u64) + Sync),
) -> Result<RunCounts, CampaignError> {
    std::fs::create_dir_all(dir).map_err(|e| CampaignError::io(dir, e))?;
    let id = campaign.folder_identity()?;
    let id_path = dir.join("identity.json");
    if id_path.exists() {
        let text = std::fs::read_to_string(&id_path).map_err(|e| CampaignError::io(&id_path, e))?;
        let old: FolderIdentity =
            serde_json::from_str(&text).map_err(|e| CampaignError::Results {
                file: id_path.display().to_string(),
                message: e.to_string(),
            })?;
        if old != id {
            return Err(CampaignError::Mismatch(format!(
                "{} holds results of another campaign or shard ({}); use another --out",
                dir.display(),
                outputs::difference(&old, &id)
            )));
        }
    } else {
        outputs::write_atomic(&id_path, &serde_json::to_vec_pretty(&id).expect("json"))?;
    }
    let (store, done) = SampleStore::open(&dir.join("samples.csv"), &id.layout())?;
    let n = campaign.identity.samples;
    let shard = campaign.shard;
    let pending: Vec<u64> = (0..n)
        .filter(|&i| shard.holds(i) && !done.contains(&i))
        .collect();
    let total = shard.len(n);
    let resumed = total - pending.len() as u64;
    let finished = AtomicU64::new(resumed);
    let failed = AtomicU64::new(0);
    progress(resumed, total);
    pending.par_iter().try_for_each(|&i| {
        let row = campaign.sample(i);
        if row.failure.is_some() {
            failed.fetch_add(1, Ordering::Relaxed);
        }
        store.append(&row)?;
        let d = finished.fetch_add(1, Ordering::Relaxed) + 1;
        progress(d, total);
        Ok::<(), CampaignError>(())
    })?;
    Ok(RunCounts {
        shard_samples: total,
        resumed,
        flown: pending.len() as u64,
        failed: failed.into_inner(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_partition_the_samples_and_bad_specs_are_named() {
        let n = 10;
        let shards: Vec<Shard> = (0..4)
            .map(|i| Shard::parse(&format!("{i}/4")).unwrap())
            .collect();
        for i in 0..n {
            assert_eq!(shards.iter().filter(|s| s.holds(i)).count(), 1);
        }
        assert_eq!(shards.iter().map(|s| s.len(n)).sum::<u64>(), n);
        assert_eq!(shards[2].len(n), 2);
        for bad in ["5/4", "4/4", "1/0", "x", "1/", "-1/4"] {
            let e = Shard::parse(bad).unwrap_err().to_string();
            assert!(e.contains("--shard") && e.contains(bad), "{e}");
        }
    }

    #[test]
    fn sample_seeds_depend_on_seed_and_index_only() {
        assert_eq!(SampleSeeds::of(7, 3), SampleSeeds::of(7, 3));
        assert_ne!(SampleSeeds::of(7, 3), SampleSeeds::of(7, 4));
        assert_ne!(SampleSeeds::of(7, 3), SampleSeeds::of(8, 3));
        let s = SampleSeeds::of(1, 0);
        assert!(s.pilot != s.remnant && s.remnant != s.turbulence);
        assert_eq!(fingerprint(b""), "cbf29ce484222325");
        assert_eq!(fingerprint(b"a"), "af63dc4c8601ec8c");
    }
}
