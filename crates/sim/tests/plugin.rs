//! A controller from outside, through the public API: one type implementing
//! `run::plugin::Plugin` and one `Run::register` line. It lightens the hopper in flight (an
//! upward force `m_i g / 2` on each body once the spring has locked, its work booked), so the
//! flight out of the sand to the apex is the ballistic one under `g / 2`: twice as high.

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::shipped_path;
use rapier3d_f64::glamx::DVec3;
use sandhopper_scene::scene;
use sandhopper_sim::coupling::SandLoad;
use sandhopper_sim::run::books::Books;
use sandhopper_sim::run::plugin::Plugin;
use sandhopper_sim::run::{Clock, Run, RunOptions, coupling_of};
use sandhopper_sim::world::{self, SimWorld, com_of};
use std::ops::ControlFlow;
use std::sync::{Arc, Mutex};

/// Half of gravity taken off every body after the lock.
#[derive(Debug, Default)]
struct Lighten {
    /// The bodies' centres of mass at the step's start, while acting.
    start: Option<Vec<DVec3>>,
    /// The body's centre of mass and vertical velocity at the first state after the lock with
    /// both bodies out of the sand (shared with the test: the run owns the plug-in).
    at_lock: Arc<Mutex<Option<(f64, f64)>>>,
}

fn locked(w: &SimWorld) -> bool {
    w.spring.as_ref().is_some_and(|s| s.locked)
}

fn coms(w: &SimWorld) -> Vec<DVec3> {
    w.bodies
        .iter()
        .map(|b| com_of(w.phys.bodies.get(b.handle).unwrap()))
        .collect()
}

impl Plugin for Lighten {
    fn name(&self) -> &'static str {
        "lighten"
    }
    fn drives(&self) -> bool {
        self.start.is_some()
    }
    fn actuate(&mut self, w: &mut SimWorld, _clock: Clock, _dt_s: f64) {
        if !locked(w) {
            return;
        }
        let g = w.inputs.gravity_m_per_s2;
        for b in &w.bodies {
            let rb = w.phys.bodies.get_mut(b.handle).unwrap();
            rb.add_force(DVec3::new(0.0, 0.0, 0.5 * b.mass_kg * g), true);
        }
        self.start = Some(coms(w));
    }
    fn after_rapier(&mut self, w: &SimWorld, loads: &[SandLoad], _clock: Clock, _dt_s: f64) {
        if self.start.is_some()
            && self.at_lock.lock().is_ok_and(|v| v.is_none())
            && loads.iter().all(|l| !l.in_sand)
        {
            let rb = w.phys.bodies.get(w.bodies[1].handle).unwrap();
            if let Ok(mut v) = self.at_lock.lock() {
                *v = Some((com_of(rb).z, rb.linvel().z));
            }
        }
    }
    fn book(&mut self, w: &SimWorld, books: &mut Books, _dt_s: f64) {
        let Some(start) = &self.start else { return };
        let g = w.inputs.gravity_m_per_s2;
        let work: f64 = w
            .bodies
            .iter()
            .zip(coms(w).iter().zip(start))
            .map(|(b, (c1, c0))| 0.5 * b.mass_kg * g * (c1.z - c0.z))
            .sum();
        books.book_drive_work(w, work);
    }
}

fn hop(lighten: bool) -> (f64, Option<(f64, f64)>, f64) {
    let ls = scene::load(&shipped_path("paper_vertical.toml"), &[]).unwrap();
    let (w, _) = world::build(&ls).unwrap();
    let g = w.inputs.gravity_m_per_s2;
    let coupling = coupling_of(&w);
    let mut run = Run::start(w, coupling, &mut RunOptions::default()).unwrap();
    let seen = Arc::new(Mutex::new(None));
    if lighten {
        run.register(Box::new(Lighten {
            start: None,
            at_lock: seen.clone(),
        }));
    }
    while let ControlFlow::Continue(()) = run.advance(None) {}
    assert!(run.error().is_none(), "{:?}", run.error());
    let apex_z = run.tracker.start_com_m.z + run.tracker.max_rise_m;
    let at_lock = seen.lock().ok().and_then(|v| *v);
    (apex_z, at_lock, g)
}

#[test]
fn a_registered_controller_changes_the_hop_as_its_physics_says() {
    let (plain_apex, none, _) = hop(false);
    assert!(none.is_none());
    let (apex, at_lock, g) = hop(true);
    let (z, vz) = at_lock.expect("the spring locked");
    assert!(vz > 0.5, "{vz}");
    // Ballistic under g / 2 from the first state out of the sand (rapier's semi-implicit Euler
    // step, uncorrected under a force, is off by about `v dt / 2` of the flight).
    let want = z + vz * vz / (2.0 * 0.5 * g);
    let rel = (apex - want).abs() / (want - z);
    assert!(rel < 2e-3, "apex {apex} vs {want} ({rel:e} of the flight)");
    // And measurably not the plain hop: the flight above the lock about doubled.
    assert!(
        apex - z > 1.9 * (plain_apex - z),
        "{apex} vs plain {plain_apex}"
    );
}
