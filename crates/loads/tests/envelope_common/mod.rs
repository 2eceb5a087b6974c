//! Shared set-up of the envelope tests (included with `mod envelope_common;`).
#![allow(dead_code)]

use aircraft::fcs::config::ActuatorsFile;
use aircraft::fcs::FcsConfig;
use aircraft::model::{Aircraft, ModelOptions};
use aircraft::AircraftConfig;
use loads::envelope::point::{prepare, PreparedPoint};
use loads::envelope::GridPoint;
use std::sync::{Arc, OnceLock};

pub struct Setup {
    pub base: Arc<Aircraft>,
    pub fcs: FcsConfig,
    pub acts: ActuatorsFile,
    pub table1: PreparedPoint,
}

/// The default aircraft, FCS and the Table 1 point (M 0.6, 12 000 ft, 290 t) trimmed.
pub fn setup() -> &'static Setup {
    static S: OnceLock<Setup> = OnceLock::new();
    S.get_or_init(|| {
        let opts = ModelOptions::default();
        let base = Arc::new(
            Aircraft::new(&AircraftConfig::default_aircraft(), 0.6, opts.clone()).unwrap(),
        );
        let fcs = FcsConfig::default_file();
        let acts = ActuatorsFile::default_file();
        let p = GridPoint::new("table1", 0.6, 12_000.0, 290_000.0);
        let table1 = prepare(&base, &opts, 0, &p, &fcs, &acts).unwrap();
        Setup {
            base,
            fcs,
            acts,
            table1,
        }
    })
}
