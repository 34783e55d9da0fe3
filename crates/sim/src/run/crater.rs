//! Footprints that persist (`terrain.footprints = true`): over each hop of a traverse, from its
//! launch to its rest, the lowest the bodies' surfaces came above each node of the carried
//! heightfield ([`Imprint`]); when the hop has settled (recorded, before the re-arm) the
//! surface is lowered to that floor where it was below the surface and the volume heaped into a
//! rim ([`sandhopper_rft::crater::dig`]); the world's terrain is replaced by the new field.
//!
//! Why at rest and not as the foot goes in: RFT's depth of an intruder is counted from the free
//! surface the intrusion started from (the coefficients were measured so, with the sand the
//! intruder itself heaps and displaces inside them); lowering the surface under a foot as it
//! sinks would count its own hole against it (its depth, and its resistance, would stay near
//! zero). A hop's loading ends when the hopper has come to rest; the next loading (the re-arm's
//! weight, the launch) starts from the surface as that hop left it: the crater. The argument
//! and its limits are in `docs/physics/terrain.md`, section 5.
//!
//! Pressing: after every step, each body in the sand whose pose moved by more than
//! [`PRESS_MOVE_M`] (at any vertex, bounded by the translation plus the turn times its reach)
//! since it was last pressed has its downward-facing facets (world normal `z < 0`; for a closed
//! mesh the lowest surface over any point is one of them) pressed onto the grid's interior
//! nodes. The floor is thus the lower envelope of the swept bodies to within that distance.

use super::hop::HopRecord;
use crate::SimError;
use crate::coupling::SandLoad;
use crate::recorder::Recorder;
use crate::terrain_mesh::terrain_mesh;
use crate::world::{SimWorld, a3, v3};
use rapier3d_f64::glamx::DQuat;
use rapier3d_f64::glamx::DVec3;
use sandhopper_rft::crater::{Crater, Imprint, dig};
use sandhopper_rft::terrain::{Heightfield, Terrain};

/// A body is pressed again once a vertex may have moved this far since its last press, m.
pub const PRESS_MOVE_M: f64 = 1e-6;

/// Footprints in progress.
#[derive(Debug, Clone)]
pub struct Footprints {
    /// The surface as it is now.
    field: Heightfield,
    imprint: Imprint,
    repose_rad: f64,
    /// Per body: the pose of its last press.
    last: Vec<Option<(DVec3, DQuat)>>,
    /// Per body: the largest distance of a mesh vertex from the body origin, m.
    reach_m: Vec<f64>,
    /// World vertices (scratch).
    world: Vec<[f64; 3]>,
    /// Hops dug so far.
    pub dug: usize,
}

impl Footprints {
    /// With `terrain.footprints` and a traverse; `None` otherwise.
    pub fn start(w: &SimWorld) -> Option<Footprints> {
        let f = w.inputs.footprints.as_ref()?;
        w.inputs.traverse?;
        let field = (*f.grid).clone();
        let reach_m = w
            .bodies
            .iter()
            .map(|b| {
                b.mesh
                    .vertices
                    .iter()
                    .map(|p| v3(*p).length())
                    .fold(0.0, f64::max)
            })
            .collect();
        Some(Footprints {
            imprint: Imprint::new(&field),
            field,
            repose_rad: f.repose_rad,
            last: vec![None; w.bodies.len()],
            reach_m,
            world: Vec::new(),
            dug: 0,
        })
    }

    /// The surface as it is now.
    pub fn field(&self) -> &Heightfield {
        &self.field
    }

    /// After a step: press every body in the sand that moved since its last press.
    pub fn press(&mut self, w: &SimWorld, loads: &[SandLoad]) {
        for (k, b) in w.bodies.iter().enumerate() {
            if !loads.get(k).is_some_and(|l| l.in_sand) {
                continue;
            }
            let Some(rb) = w.phys.bodies.get(b.handle) else {
                continue;
            };
            let pos = rb.position();
            let (t, q) = (pos.translation, pos.rotation);
            if let Some((t0, q0)) = self.last[k] {
                let moved = (t - t0).length() + q.angle_between(q0) * self.reach_m[k];
                if moved <= PRESS_MOVE_M {
                    continue;
                }
            }
            self.last[k] = Some((t, q));
            self.world.clear();
            self.world
                .extend(b.mesh.vertices.iter().map(|p| a3(pos * v3(*p))));
            for tri in &b.mesh.triangles {
                let [a, bb, c] = tri.map(|i| self.world[i as usize]);
                let down = (bb[0] - a[0]) * (c[1] - a[1]) - (bb[1] - a[1]) * (c[0] - a[0]) < 0.0;
                if down {
                    self.imprint.press_triangle(a, bb, c);
                }
            }
        }
    }

    /// After a step ending at `t_s`, with the traverse's `hops` recorded so far: press the
    /// bodies; if a hop was recorded since the last dig, dig its crater, note its depth on the
    /// hop and show the recorder the new surface. An error (a bug) ends the run as numerical.
    pub fn after_step(
        &mut self,
        w: &mut SimWorld,
        loads: &[SandLoad],
        hops: &mut [HopRecord],
        t_s: f64,
        recorder: Option<&mut (dyn Recorder + '_)>,
    ) -> Result<(), SimError> {
        self.press(w, loads);
        if hops.len() <= self.dug {
            return Ok(());
        }
        let c = self.dig(w).map_err(|e| SimError::Numerical {
            t_s,
            body: "terrain".into(),
            quantity: format!("footprint: {e}"),
            hint: "report this scene as a bug".into(),
        })?;
        if let Some(h) = hops.last_mut() {
            h.crater_depth_m = Some(c.depth_m);
        }
        if let (Some(r), true) = (recorder, c.depth_m > 0.0)
            && let Some(m) = terrain_mesh(&w.inputs.terrain, [0.0; 2], 1.0)
        {
            r.terrain_update(&m);
        }
        Ok(())
    }

    /// A hop has been recorded: dig its crater, put the new surface into the world, and start
    /// the next hop's imprint. The crater (`depth_m` 0 when nothing was below the surface).
    pub fn dig(&mut self, w: &mut SimWorld) -> Result<Crater, String> {
        let (field, crater) =
            dig(&self.field, &self.imprint, self.repose_rad).map_err(|e| e.to_string())?;
        self.imprint.clear();
        self.last.iter_mut().for_each(|l| *l = None);
        self.dug += 1;
        if let Some(f) = field {
            w.inputs.terrain = Terrain::heightfield(f.clone());
            self.field = f;
        }
        Ok(crater)
    }
}
