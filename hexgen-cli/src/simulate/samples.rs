//! A run as `hexgen identify`'s samples: what a robot's sensors record while its controller tracks.
//!
//! One line per sample `t_k`: the plant's state, its acceleration under the
//! commanded forces (the plant's DDM at `t_k`: under the zero-order hold the
//! forces hold from `t_k`, so the plant's IDM gives them back exactly), and
//! the forces as a force sensor reads them, with noise of a given standard
//! deviation (uniform, seeded: the same run writes the same file).

use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::Path;

use hexgen::Engine;
use hexgen::simulate::Run;
use hexgen::state::{DdmInput, IdmInput};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

/// The noise's seed.
const SEED: u64 = 1;

/// One line: `eval.md`'s `idm` keys and the measured `forces`.
#[derive(Serialize)]
struct Sample {
    #[serde(flatten)]
    motion: IdmInput,
    forces: [f64; 6],
}

/// Writes `run`'s samples to `path`, the accelerations by `plant`, the
/// forces with noise of standard deviation `noise`.
pub fn write(run: &Run, plant: &dyn Engine, noise: f64, path: &Path) -> io::Result<()> {
    let mut out = BufWriter::new(File::create(path)?);
    let mut rng = ChaCha8Rng::seed_from_u64(SEED);
    // Uniform on [−√3 σ, √3 σ]: standard deviation σ.
    let half_width = 3f64.sqrt() * noise;
    for sample in &run.samples {
        let input = DdmInput {
            state: sample.state,
            forces: sample.forces,
        };
        // A state the plant refused ends the run before it is recorded.
        let Ok(ddm) = plant.ddm(&input) else { continue };
        let line = Sample {
            motion: IdmInput {
                state: sample.state,
                accel: ddm.accel,
            },
            forces: sample
                .forces
                .map(|f| f + half_width * (2.0 * rng.random::<f64>() - 1.0)),
        };
        serde_json::to_writer(&mut out, &line).map_err(io::Error::from)?;
        out.write_all(b"\n")?;
    }
    out.flush()
}
