//! What a run will cost, estimated from the scene before anything is built: the stepper's
//! facets, the memory they take, and the time of a step in the sand.
//!
//! `check` prints the estimate, and `run` and `check` print it before building a world of more
//! than [`LARGE_FACETS`] facets (such a world takes seconds and gigabytes to build: the scene
//! key `stepper.subdivisions` allows a plate of 16 million facets).
//!
//! [`run_estimate`] estimates a whole run (steps and wall time, [`RunEstimate`]): `check` prints
//! it, `run` prints it when it is above [`TELL_WALL_S`], and a run (or a sweep's cases together,
//! `+`) beyond [`CONFIRM_STEPS`] steps or [`CONFIRM_WALL_S`] of wall time
//! starts only with `--yes` ([`RunEstimate::beyond_limit`]).
//!
//! The figures are measured on the project's reference machine (2 cores, Sapphire Rapids class,
//! release build; BENCHMARKS.md, "Large meshes"), so they are estimates, not bounds:
//!
//! | quantity | value | from |
//! |---|---|---|
//! | memory per facet of a built world | [`BYTES_PER_FACET`] = 216 B | peak resident size of `check` at 1 M and 4 M facets (slope) |
//! | kernel time per facet and step, the body only translates (guided hopper) | [`TRANSLATING_S_PER_FACET`] = 4.5 ns | a 1 M-facet guided hop, 500 steps in the sand |
//! | kernel time per facet and step, general motion | [`GENERAL_S_PER_FACET`] = 10 ns | the kernel benchmark's 101 120-facet plate, one thread |
//! | the rest of a step (rapier, coupling, books) | [`STEP_OVERHEAD_S`] = 5 us | the 880-facet paper hop: 46 ms for 5 602 steps |
//!
//! Where the memory goes (per facet; a closed mesh has about half as many vertices as
//! facets): the mesh kept for viewers (12 B of indices, 12 B of vertices), the kernel's copy
//! ([`sandhopper_rft::kernel::FacetMesh`]: corners 72 B, per-facet normals 24 B, the f32 lead
//! columns 24 B, area 8 B, class 4 B, indices 12 B, vertices twice 24 B) and the generator's or
//! importer's mesh while the world is built.

use sandhopper_scene::scene::{Guide, LoadedScene, Shape, StopAt};
use sandhopper_scene::shapes::stepper_facet_count;

/// Memory per facet of a built world, bytes (module docs).
pub const BYTES_PER_FACET: f64 = 216.0;
/// Kernel time per facet and step for a body that only translates, s (module docs).
pub const TRANSLATING_S_PER_FACET: f64 = 4.5e-9;
/// Kernel time per facet and step for a body that turns, s (module docs).
pub const GENERAL_S_PER_FACET: f64 = 1.0e-8;
/// Time of a step besides the kernel (rapier's step, the coupling, the books), s: the 45-deg
/// paper hop's 46 ms over its 5 602 steps less its kernel share.
pub const STEP_OVERHEAD_S: f64 = 5e-6;
/// Above this many facets `run` and `check` tell the estimate before they build the world.
pub const LARGE_FACETS: u64 = 1_000_000;

/// The estimated cost of a scene's stepper.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate {
    /// Triangles of the stepper mesh (counted without building it).
    pub stepper_facets: u64,
    /// Memory of the built world's facets, bytes.
    pub memory_bytes: f64,
    /// Time of one step with the stepper in the sand, s (the kernel on one core, plus the
    /// rest of the step).
    pub s_per_step: f64,
    /// The contact step, s (`solver.dt_contact_s`).
    pub dt_contact_s: f64,
}

impl Estimate {
    /// Wall time of `sand_s` seconds of simulated time in the sand at the contact step, s.
    pub fn s_for(&self, sand_s: f64) -> f64 {
        (sand_s / self.dt_contact_s).ceil() * self.s_per_step
    }

    /// One line for a terminal: facets, memory, time per step and per 0.1 s in the sand.
    pub fn describe(&self) -> String {
        format!(
            "{} stepper facets: about {} of memory, {} per step in the sand, {} per 0.1 s in the sand at dt_contact_s = {:e} s (estimates for a 2-core machine of the reference kind)",
            self.stepper_facets,
            bytes(self.memory_bytes),
            seconds(self.s_per_step),
            seconds(self.s_for(0.1)),
            self.dt_contact_s
        )
    }
}

/// The estimate for a scene's generated stepper, or `None` for a mesh file (its size is known
/// once it is read) or shape keys that do not fit together (building reports those).
pub fn estimate(ls: &LoadedScene) -> Option<Estimate> {
    let s = &ls.scene.stepper;
    if s.shape == Shape::Mesh {
        return None;
    }
    let facets = stepper_facet_count(s).ok().flatten()?;
    Some(estimate_for(ls, facets))
}

/// The estimate for a stepper of `facets` facets in the scene `ls`.
pub fn estimate_for(ls: &LoadedScene, facets: u64) -> Estimate {
    let translating = ls
        .scene
        .hopper
        .as_ref()
        .is_some_and(|h| h.guide == Guide::Vertical);
    let per_facet = if translating {
        TRANSLATING_S_PER_FACET
    } else {
        GENERAL_S_PER_FACET
    };
    Estimate {
        stepper_facets: facets,
        memory_bytes: BYTES_PER_FACET * facets as f64,
        s_per_step: STEP_OVERHEAD_S + per_facet * facets as f64,
        dt_contact_s: ls.scene.solver.dt_contact_s,
    }
}

/// Simulated time in the sand per hop of a hopper whose run ends at an event (apex, landing,
/// settling), s: above the stance, the landing and the 50 ms at rest of the shipped hops.
pub const CONTACT_PER_HOP_S: f64 = 0.2;
/// Beyond this many estimated steps a run (or a sweep's cases together) asks for `--yes`.
pub const CONFIRM_STEPS: f64 = 1e8;
/// Beyond this estimated wall time a run (or a sweep's cases together) asks for `--yes`, s.
pub const CONFIRM_WALL_S: f64 = 1800.0;
/// Above this estimated wall time `run` prints its estimate before it starts, s.
pub const TELL_WALL_S: f64 = 10.0;

/// What a whole run will take: steps and wall time, from the scene's stop rule and steps.
///
/// The run lasts `stop.t_max_s` when it stops at `"time"`, or is a lone stepper (no hopper),
/// all of it at the contact step (a body in the sand). A hopper that stops at an event spends
/// [`CONTACT_PER_HOP_S`] per hop in the sand (a traverse also its `rearm_time_s` at
/// `dt_rest_s` and its `settle_max_s`), at most `t_max_s` in all, and the rest of `t_max_s` at
/// most in flight at the flight step. An estimate for a 2-core machine of the reference kind,
/// not a bound: a hop that reaches its event early takes fewer steps.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RunEstimate {
    /// Steps, all phases.
    pub steps: f64,
    /// Wall time, s (one core for the stepper's facets).
    pub wall_s: f64,
    /// Simulated time, s.
    pub simulated_s: f64,
}

impl RunEstimate {
    /// `n` runs like this one.
    pub fn times(self, n: f64) -> RunEstimate {
        RunEstimate {
            steps: self.steps * n,
            wall_s: self.wall_s * n,
            simulated_s: self.simulated_s * n,
        }
    }

    /// One line: steps, simulated and wall time.
    pub fn describe(&self) -> String {
        format!(
            "about {:.2e} steps over {} simulated, about {} of wall time (estimates for a 2-core machine of the reference kind)",
            self.steps,
            seconds(self.simulated_s),
            seconds(self.wall_s)
        )
    }

    /// Why the job needs the user's `--yes`: beyond [`CONFIRM_STEPS`] steps or
    /// [`CONFIRM_WALL_S`] of wall time; `None` within both.
    pub fn beyond_limit(&self) -> Option<String> {
        if self.steps.is_nan() || self.steps > CONFIRM_STEPS {
            Some(format!(
                "{:.2e} steps is beyond the limit of {CONFIRM_STEPS:.0e} steps",
                self.steps
            ))
        } else if self.wall_s.is_nan() || self.wall_s > CONFIRM_WALL_S {
            Some(format!(
                "{} of wall time is beyond the limit of {}",
                seconds(self.wall_s),
                seconds(CONFIRM_WALL_S)
            ))
        } else {
            None
        }
    }
}

/// Several runs together (a sweep's cases): steps, wall and simulated time add up.
impl std::ops::Add for RunEstimate {
    type Output = RunEstimate;
    fn add(self, other: RunEstimate) -> RunEstimate {
        RunEstimate {
            steps: self.steps + other.steps,
            wall_s: self.wall_s + other.wall_s,
            simulated_s: self.simulated_s + other.simulated_s,
        }
    }
}

/// The estimate of a whole run of `ls` with a stepper of `facets` facets ([`RunEstimate`]).
pub fn run_estimate(ls: &LoadedScene, facets: u64) -> RunEstimate {
    let sc = &ls.scene;
    let per_step = estimate_for(ls, facets).s_per_step;
    let t_max = sc.stop.t_max_s;
    let dt_contact = sc.solver.dt_contact_s;
    let dt_flight = crate::inputs::flight_step_s(sc.solver.dt_flight_s, sc.world.gravity_m_per_s2);
    let all_in_sand = sc.hopper.is_none() || sc.stop.at == StopAt::Time;
    let (contact_s, rest_s, rest_dt) = match (&sc.traverse, all_in_sand) {
        (_, true) => (t_max, 0.0, dt_contact),
        (Some(tr), false) => {
            let hops = tr.hops as f64;
            let contact = (hops * (CONTACT_PER_HOP_S + tr.settle_max_s)).min(t_max);
            let rest = (hops * tr.rearm_time_s).min(t_max - contact);
            (contact, rest, tr.dt_rest_s)
        }
        (None, false) => (CONTACT_PER_HOP_S.min(t_max), 0.0, dt_contact),
    };
    let flight_s = (t_max - contact_s - rest_s).max(0.0);
    let sand_steps = (contact_s / dt_contact).ceil() + (rest_s / rest_dt).ceil();
    let flight_steps = (flight_s / dt_flight).ceil();
    RunEstimate {
        steps: sand_steps + flight_steps,
        wall_s: sand_steps * per_step + flight_steps * STEP_OVERHEAD_S,
        simulated_s: t_max,
    }
}

fn bytes(b: f64) -> String {
    if b >= 1e9 {
        format!("{:.1} GB", b / 1e9)
    } else if b >= 1e6 {
        format!("{:.0} MB", b / 1e6)
    } else {
        format!("{:.0} kB", b / 1e3)
    }
}

fn seconds(s: f64) -> String {
    if s >= 3600.0 {
        format!("{:.1} h", s / 3600.0)
    } else if s >= 60.0 {
        format!("{:.1} min", s / 60.0)
    } else if s >= 1.0 {
        format!("{s:.1} s")
    } else if s >= 1e-3 {
        format!("{:.1} ms", s * 1e3)
    } else {
        format!("{:.0} us", s * 1e6)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use sandhopper_scene::scene;

    fn scene_with(sets: &[&str]) -> LoadedScene {
        let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        scene::parse(
            crate::run::test_support::PAPER_VERTICAL,
            std::path::Path::new("t.toml"),
            &sets,
        )
        .expect("scene")
    }

    /// The counted facets are those of the world that is then built.
    #[test]
    fn counted_facets_are_the_built_ones() {
        for set in [
            &["stepper.subdivisions=[40,30]"][..],
            &["stepper.shape=\"cylinder\"", "stepper.segments=17"][..],
            &["stepper.shape=\"prongs\""][..],
        ] {
            let ls = scene_with(set);
            let e = estimate(&ls).expect("a generated stepper");
            let (w, _) = crate::world::build(&ls).expect("world");
            assert_eq!(
                e.stepper_facets,
                w.bodies[0].mesh.triangles.len() as u64,
                "{set:?}"
            );
        }
    }

    /// A 2000 x 2000 plate: 4 (2000 * 2000 + 2000 + 2000) = 16 016 000 facets, counted in no
    /// time and without memory; time scales with the facets and the contact step.
    #[test]
    fn the_largest_plate_is_counted_not_built() {
        let ls = scene_with(&["stepper.subdivisions=[2000,2000]"]);
        let e = estimate(&ls).expect("plate");
        assert_eq!(e.stepper_facets, 16_016_000);
        assert!((e.memory_bytes - 216.0 * 16_016_000.0).abs() < 1.0);
        let guided = e.s_per_step;
        let want = STEP_OVERHEAD_S + TRANSLATING_S_PER_FACET * 16_016_000.0;
        assert!((guided - want).abs() < 1e-12);
        assert!((e.s_for(0.1) - 1e4 * guided).abs() < 1e-9 * guided * 1e4);
        let free = estimate(&scene_with(&[
            "stepper.subdivisions=[2000,2000]",
            "hopper.guide=\"free\"",
        ]))
        .expect("plate");
        assert!(free.s_per_step > guided);
    }

    /// A run to `t_max_s = 1e4` s at a step of 1e-8 s everywhere is 1e4 / 1e-8 = 1e12 steps:
    /// beyond the limit. The paper's hop stops at its apex: at most 0.2 s in the sand at 1e-5 s
    /// and the rest of its 3 s in flight at 2e-4 s, 2e4 + 1.4e4 steps, well within.
    #[test]
    fn a_trillion_step_run_is_beyond_the_limit_and_the_paper_hop_within() {
        let huge = scene_with(&[
            "solver.dt_contact_s=1e-8",
            "solver.dt_flight_s=1e-8",
            "stop.at=\"time\"",
            "stop.t_max_s=1e4",
        ]);
        let e = run_estimate(&huge, 880);
        assert!((e.steps - 1e12).abs() < 1e12 * 1e-9, "{e:?}");
        assert!(e.beyond_limit().expect("beyond").contains("steps"));
        let hop = run_estimate(&scene_with(&[]), 880);
        let want = 0.2 / 1e-5 + (3.0 - 0.2) / 2e-4;
        assert!((hop.steps - want).abs() <= 2.0, "{hop:?} vs {want}");
        assert!(hop.beyond_limit().is_none(), "{hop:?}");
        // A sweep's cases add up: 1e4 such hops are beyond the limit of 1e8 steps.
        assert!(hop.times(1e4).beyond_limit().is_some());
        assert_eq!(hop + hop, hop.times(2.0));
    }

    /// A mesh file's size is known only once it is read.
    #[test]
    fn a_mesh_file_has_no_estimate_before_it_is_read() {
        let ls = scene_with(&["stepper.shape=\"mesh\"", "stepper.mesh_file=\"x.stl\""]);
        assert!(estimate(&ls).is_none());
    }
}
