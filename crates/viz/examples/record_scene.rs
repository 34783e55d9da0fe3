//! Runs a scene and records it to an `.rrd` file, without the command line crate:
//!
//! ```text
//! cargo run --release -p sandhopper-viz --example record_scene -- scenes/paper_vertical.toml run.rrd [KEY=VALUE ...]
//! ```

use sandhopper_sim::recorder::{BodyInfo, Recorder, Snapshot};
use sandhopper_sim::run::RunOptions;
use sandhopper_viz::{RerunRecorder, Sink};
use std::path::PathBuf;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let (Some(scene), Some(out)) = (args.next(), args.next()) else {
        return Err("usage: record_scene SCENE.toml OUT.rrd [KEY=VALUE ...]".into());
    };
    let overrides: Vec<String> = args.collect();
    let ls = sandhopper_scene::scene::load(std::path::Path::new(&scene), &overrides)?;
    let name = if ls.scene.scene.name.is_empty() {
        scene.clone()
    } else {
        ls.scene.scene.name.clone()
    };
    let mut rec = Counting {
        inner: RerunRecorder::new(&name, Sink::File(PathBuf::from(&out)), None)?,
        frames: 0,
        max_facet_force_n: 0.0,
    };
    let t0 = std::time::Instant::now();
    let result = sandhopper_sim::run::run(
        &ls,
        RunOptions {
            recorder: Some(&mut rec),
            ..Default::default()
        },
    )?;
    let (frames, max_force) = (rec.frames, rec.max_facet_force_n);
    rec.inner.close()?;
    let bytes = std::fs::metadata(&out)?.len();
    eprintln!(
        "{} steps, {:.3} s simulated in {:.2} s; {frames} frames, largest facet force {max_force:.3} N; {out}: {bytes} bytes",
        result.summary.steps,
        result.summary.end_time_s,
        t0.elapsed().as_secs_f64()
    );
    if let Some(e) = result.error {
        return Err(e.into());
    }
    Ok(())
}

/// Forwards to the Rerun recorder and counts what it saw.
struct Counting {
    inner: RerunRecorder,
    frames: usize,
    max_facet_force_n: f64,
}

impl Recorder for Counting {
    fn begin(&mut self, surface_z_m: f64, bodies: &[BodyInfo]) {
        self.inner.begin(surface_z_m, bodies);
    }
    fn terrain(&mut self, mesh: &sandhopper_sim::terrain_mesh::TerrainMesh) {
        self.inner.terrain(mesh);
    }
    fn snapshot(&mut self, frame: &Snapshot<'_>) {
        self.frames += 1;
        for l in frame.facet_loads.iter().flatten() {
            let f = l.force_n;
            let m = (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt();
            self.max_facet_force_n = self.max_facet_force_n.max(m);
        }
        self.inner.snapshot(frame);
    }
    fn end(&mut self) {
        self.inner.end();
    }
}
