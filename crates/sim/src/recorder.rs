//! The interface a viewer implements to watch a run. The simulation knows nothing of any viewer:
//! `sandhopper-viz` implements [`Recorder`] for Rerun.

use crate::foot_loads::FootLoadsResult;
use crate::history::HistoryRow;
pub use crate::run::hop::HopRecord;
use sandhopper_rft::kernel::FacetLoad;

/// A body as drawn: its mesh once.
#[derive(Debug, Clone)]
pub struct BodyInfo {
    /// `stepper` or `body`.
    pub name: String,
    /// Vertices in the body frame, m.
    pub vertices: Vec<[f64; 3]>,
    pub triangles: Vec<[u32; 3]>,
}

/// The pose of a body in one snapshot.
#[derive(Debug, Clone, Copy)]
pub struct BodyPose {
    /// Translation of `world_from_body`, m.
    pub translation_m: [f64; 3],
    /// Rotation of `world_from_body` as a unit quaternion `[x, y, z, w]`.
    pub rotation_xyzw: [f64; 4],
    /// Centre of mass in the world, m.
    pub com_m: [f64; 3],
}

/// The state of all bodies at one instant, as a viewer logs it (the kernel's body-frame
/// kinematics are `BodyKinematics`, a different thing).
#[derive(Debug, Clone)]
pub struct Snapshot<'a> {
    pub step: u64,
    pub t_s: f64,
    /// Same order as [`BodyInfo`]s.
    pub poses: &'a [BodyPose],
    /// Per body: the load of each loaded facet (world).
    pub facet_loads: &'a [Vec<FacetLoad>],
    /// The time-series row of this instant.
    pub row: &'a HistoryRow,
}

/// Receives a run as it happens. Snapshots come decimated (dense near the sand, sparse in
/// flight).
pub trait Recorder {
    /// Called once before the first snapshot.
    fn begin(&mut self, surface_z_m: f64, bodies: &[BodyInfo]);
    /// Called once after [`Recorder::begin`] when the surface is not the flat bed (a hillside
    /// or a heightfield), with its mesh to draw instead of the flat surface at `surface_z_m`.
    fn terrain(&mut self, _mesh: &crate::terrain_mesh::TerrainMesh) {}
    /// Instead of [`Recorder::terrain`] when the surface changes during the run
    /// (`terrain.footprints`): called after [`Recorder::begin`] with the surface at the start,
    /// and again whenever a hop's crater changed it (each mesh replaces the last from the time
    /// of the latest snapshot on).
    fn terrain_update(&mut self, _mesh: &crate::terrain_mesh::TerrainMesh) {}
    /// Called for every logged snapshot.
    fn snapshot(&mut self, snapshot: &Snapshot<'_>);
    /// Called once after the last snapshot, before [`Recorder::end`], with the loads on the
    /// foot when the run computed them (`output.foot_loads = true`).
    fn foot_loads(&mut self, _loads: &FootLoadsResult) {}

    /// Called when a traverse's hop has come to rest, with its record (launch, landing spot,
    /// trajectory ends); the trajectory itself is the snapshots' centres of mass.
    fn hop(&mut self, _hop: &HopRecord) {}
    /// Called once at the end (also after a failed run).
    fn end(&mut self) {}
}

/// Receives a traverse's progress (for a progress bar): the hop number (from 1), the number of
/// hops asked for, the phase entered (`hop`, `settling`, `re-arm`, or `done`) and the hop just
/// recorded, if one was.
///
/// Every run (a traverse or not) also reports each step: the simulated time reached and the
/// steps taken (for a bar of a long run).
pub trait Progress {
    fn phase(&mut self, hop: usize, of: usize, phase: &str, recorded: Option<&HopRecord>);
    /// Called after every step with the simulated time `t_s` and the steps taken so far.
    fn step(&mut self, _t_s: f64, _steps: u64) {}
    /// Asked after every step (after [`Progress::step`]): `true` ends the run there, and
    /// [`run_built`](crate::run::run_built) returns [`SimError::Interrupted`](crate::SimError)
    /// (for a caller that owns the signals, as Python owns Ctrl-C).
    fn interrupted(&mut self) -> bool {
        false
    }
}
