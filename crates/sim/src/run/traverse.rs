//! Hop after hop (`[traverse]`): the hop cycle, its records and when the traverse ends.
//!
//! A hop runs from its launch (t = 0 for the first, precompressed by the scene; the drive's
//! release for the others) through the lock, the flight and the landing, to rest in the sand:
//!
//! | phase | from | to |
//! |---|---|---|
//! | `hop` | launch | the first touch of the sand after the hopper left it |
//! | `settling` | touchdown | at rest (`stop.settle_speed_m_per_s` for 50 ms) or `settle_max_s` later |
//! | `rearm` | settled (the hop is recorded, the next lean chosen) | `rearm_time_s` later: the drive lets go, the next hop's launch |
//!
//! In flight (spring locked, no body in the sand) the attitude actuator ([`super::attitude`])
//! turns the hopper to the commanded lean, which it lands with and launches the next hop along;
//! the heading controller picks the lean when a hop has settled, so a correction acts one hop
//! later. On the sand the actuator is off: turning a buried plate takes the sand's resistance
//! to rotation (of order 1 N m for the paper's plate 1 cm deep, `zeta` 2 N/cm^3 times depth
//! times `w h^2 / 4`), beyond a small reaction wheel, and the explicit torque against the
//! implicit holding made the resting hopper creep (measured: the books drifted by 3 % of the
//! energy put in over 10 hops). The re-arm drive is [`super::rearm`].
//!
//! The traverse ends (the stop reason) when `hops` hops have settled (`hops done`), when a
//! settled hop took the body `max_distance_m` from its start (`distance reached`), when a hop
//! came to rest without leaving the sand, or stayed in it `settle_max_s` after its lock
//! (`stuck`), or when the body's axis leaned beyond
//! `topple_tilt_deg` (`toppled`, at once, in any phase), or when a body's bounding box left a
//! heightfield's extent (`left the terrain`, at once, as without a traverse: the surface beyond
//! is unknown; the hop in progress is recorded as far as it got).
//!
//! While the hopper re-arms, at rest in the sand, the step is `traverse.dt_rest_s`: there the
//! sand's resistance, the spring-damper and the drive are implicit motors (stable at any step),
//! the attitude actuator is off, and the motion is the drive's slow stroke (0.19 m/s for 37 mm
//! in 0.2 s). Settling takes the same step once every body is below [`STILL_SPEED_M_PER_S`]:
//! with `solver.joint_sweeps` >= 3 the resting hopper is at rest (below 1e-11 m/s; with one
//! sweep it crept, and its books drifted). The landing before that, the impact and the rocking
//! after it, takes the contact step doubled as long as no point of the bodies travels more than
//! `traverse.settle_travel_m` per step ([`super::step_size::settle_step_s`]). The convergence
//! against both steps is in BENCHMARKS.md.
//!
//! | record | unit | meaning |
//! |---|---|---|
//! | `rise_m` | m | highest body centre of mass in the hop minus at its launch |
//! | `distance_m` | m | horizontal distance of the body's centre of mass from launch to touchdown |
//! | `max_sinkage_m` | m | deepest the stepper's lowest point went below the surface in the hop (launch to rest) |
//! | `flight_time_s` | s | from leaving the sand (no body in it, spring locked) to touchdown |
//! | `energy_in_j` | J | energy put in for the hop: the spring's at t = 0 for the first, the drive's for the others, plus the attitude actuator's positive work (from the re-arm before it to its rest) |

use super::attitude::{Attitude, leaning_axis, pursuit_azimuth};
use super::books::Books;
use super::clock::Clock;
use super::plugin::{Entered, Plugin};
use super::rearm::Rearm;
use super::step_size::{self, StepChoice};
use super::stop::SETTLE_TIME_S;
use super::summary::{StopReason, Summary, TraverseSummary};
use crate::coupling::SandLoad;
use crate::inputs::TraverseInputs;
use crate::world::{SimWorld, a3};
use rapier3d_f64::glamx::DVec3;

pub use super::hop::HopRecord;

/// Below this speed (every body's centre of mass) a settling hopper gets the rest step, m/s:
/// ten times the sand coupling's rest speed, so the kick a change of step gives the resting body
/// on its joint (~2e-5 m/s) does not take it back.
pub const STILL_SPEED_M_PER_S: f64 = 1e-4;

/// The phase of the hop cycle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Phase {
    Hop,
    Settling { since_s: f64 },
    Rearm(Rearm),
}

impl Phase {
    pub fn name(&self) -> &'static str {
        match self {
            Phase::Hop => "hop",
            Phase::Settling { .. } => "settling",
            Phase::Rearm(_) => "re-arm",
        }
    }
}

/// The hop in progress.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Current {
    launch_t_s: f64,
    launch_m: DVec3,
    max_z_m: f64,
    max_sinkage_m: f64,
    left_sand_s: Option<f64>,
    /// When the spring locked in this hop, s.
    locked_s: Option<f64>,
    landing: Option<(f64, DVec3, DVec3)>,
    /// Actuator work booked in so far when the hop's energy count began, J.
    actuator_in0_j: f64,
    /// Energy put in for the hop besides the actuators' (the first hop's spring), J.
    extra_in_j: f64,
    moved: bool,
}

/// A traverse in progress.
#[derive(Debug, Clone)]
pub struct Traverse {
    pub cfg: TraverseInputs,
    pub phase: Phase,
    pub attitude: Attitude,
    pub hops: Vec<HopRecord>,
    cur: Current,
    start_m: DVec3,
    rest_since_s: Option<f64>,
    /// Settling, every body has been below [`STILL_SPEED_M_PER_S`] since the landing's
    /// transient: the rest step from then on.
    still: bool,
    pub end: Option<StopReason>,
    pub stuck: bool,
    /// A body was in the sand at the end of the last step.
    in_sand: bool,
}

fn body_com(w: &SimWorld) -> Option<DVec3> {
    let b = w.bodies.get(1)?;
    w.phys
        .bodies
        .get(b.handle)
        .map(|rb| rb.position() * crate::world::v3(b.local_com_m))
}

fn body_axis(w: &SimWorld) -> Option<DVec3> {
    let b = w.bodies.get(1)?;
    w.phys
        .bodies
        .get(b.handle)
        .map(|rb| *rb.rotation() * DVec3::Z)
}

impl Traverse {
    /// Start at t = 0 with the scene's launch (`None` without a traverse or a body).
    pub fn start(w: &SimWorld, books: &Books) -> Option<Traverse> {
        let cfg = w.inputs.traverse?;
        let com = body_com(w)?;
        let axis = body_axis(w)?;
        Some(Traverse {
            cfg,
            phase: Phase::Hop,
            attitude: Attitude::new(
                cfg.attitude_stiffness_n_m_per_rad,
                cfg.attitude_damping_n_m_s_per_rad,
                cfg.attitude_max_torque_n_m,
                axis,
            ),
            hops: Vec::new(),
            cur: Current {
                launch_t_s: 0.0,
                launch_m: com,
                max_z_m: com.z,
                max_sinkage_m: f64::NEG_INFINITY,
                left_sand_s: None,
                locked_s: None,
                landing: None,
                actuator_in0_j: books.now.actuator_in_j.unwrap_or(0.0),
                extra_in_j: books.now.spring_j,
                moved: false,
            },
            start_m: com,
            rest_since_s: None,
            still: false,
            end: None,
            stuck: false,
            in_sand: false,
        })
    }

    /// Whether the coming step is the rest step: while re-arming, and while settling once every
    /// body is below the settle speed.
    pub fn resting(&self) -> bool {
        match self.phase {
            Phase::Rearm(_) => true,
            Phase::Settling { .. } => self.still,
            Phase::Hop => false,
        }
    }

    /// Whether the hopper is settling after a landing and not yet still (the landing's
    /// travel-limited step, [`super::step_size::settle_step_s`]).
    pub fn landing(&self) -> bool {
        matches!(self.phase, Phase::Settling { .. }) && !self.still
    }

    /// Before rapier's step from `t_s` (after the sand hook set its forces; a body in the sand
    /// at the end of the last step: `in_sand`): the attitude torque in flight and the drive's
    /// target.
    pub fn before_step(&mut self, w: &mut SimWorld, in_sand: bool, t_s: f64, dt_s: f64) {
        let locked = w.spring.as_ref().is_some_and(|s| s.locked);
        let flying = matches!(self.phase, Phase::Hop) && locked && !in_sand;
        if flying {
            self.attitude.apply(w);
        } else {
            self.attitude.idle();
        }
        if let Phase::Rearm(r) = &mut self.phase {
            r.before_step(w, t_s, dt_s);
        }
    }

    /// Book the actuators' work over the step that just ended.
    pub fn book_actuators(&self, w: &SimWorld, books: &mut Books, dt_s: f64) {
        books.book_actuator(self.attitude.work_j(w, dt_s));
        if let Phase::Rearm(r) = &self.phase {
            books.book_actuator(r.work_j(w));
        }
    }

    /// Follow the cycle after the step that ended at `t_s`. Returns the phase it entered, if
    /// it changed. `None` in the outer option: the bodies are gone.
    pub fn observe(
        &mut self,
        w: &mut SimWorld,
        books: &mut Books,
        t_s: f64,
        loads: &[SandLoad],
        settle_speed_m_per_s: f64,
    ) -> Option<Option<Phase>> {
        let com = body_com(w)?;
        let axis = body_axis(w)?;
        if axis.z.clamp(-1.0, 1.0).acos() > self.cfg.topple_tilt_rad {
            if self.end.is_none() && !matches!(self.phase, Phase::Rearm(_)) {
                // The hop it toppled in is recorded as far as it got.
                self.record(books);
            }
            self.end.get_or_insert(StopReason::Toppled);
            return Some(None);
        }
        let c = &mut self.cur;
        c.max_z_m = c.max_z_m.max(com.z);
        c.max_sinkage_m = c.max_sinkage_m.max(loads[0].depth_m);
        let speed = w.top_speed_m_per_s();
        if speed >= settle_speed_m_per_s {
            c.moved = true;
            self.rest_since_s = None;
        } else if c.moved {
            self.rest_since_s.get_or_insert(t_s);
        }
        if speed >= settle_speed_m_per_s || !matches!(self.phase, Phase::Settling { .. }) {
            self.still = false;
        } else if speed <= STILL_SPEED_M_PER_S {
            self.still = true;
        }
        let at_rest = self
            .rest_since_s
            .is_some_and(|s0| t_s - s0 >= SETTLE_TIME_S);
        let in_sand = loads.iter().any(|l| l.in_sand);
        let locked = w.spring.as_ref().is_some_and(|s| s.locked);
        match self.phase {
            Phase::Hop => {
                if c.left_sand_s.is_none() && locked && !in_sand {
                    c.left_sand_s = Some(t_s);
                }
                if c.left_sand_s.is_some() && in_sand {
                    let step = w.phys.bodies.get(w.bodies[0].handle)?;
                    let spot = step.position() * crate::world::v3(w.bodies[0].local_com_m);
                    let spot = DVec3::new(spot.x, spot.y, w.inputs.surface_z_at([spot.x, spot.y]));
                    c.landing = Some((t_s, com, spot));
                    self.phase = Phase::Settling { since_s: t_s };
                    return Some(Some(self.phase));
                }
                if locked {
                    c.locked_s.get_or_insert(t_s);
                }
                // Locked for `settle_max_s` (a hop that leaves the sand does so within ms of
                // its lock), or at rest, and never out of the sand: the hop failed.
                let held = c
                    .locked_s
                    .is_some_and(|t0| t_s - t0 >= self.cfg.settle_max_s);
                if c.left_sand_s.is_none() && (at_rest || held) {
                    self.stuck = true;
                    self.record(books);
                    self.end = Some(StopReason::Stuck);
                }
                Some(None)
            }
            Phase::Settling { since_s } => {
                if at_rest || t_s - since_s >= self.cfg.settle_max_s {
                    self.record(books);
                    if let Some(r) = self.finished(com) {
                        self.end = Some(r);
                        return Some(None);
                    }
                    let az = pursuit_azimuth(
                        [self.start_m.x, self.start_m.y],
                        [com.x, com.y],
                        self.cfg.heading_rad,
                        self.cfg.lookahead_m,
                    );
                    self.attitude.target_axis = leaning_axis(self.cfg.tilt_rad, az);
                    let cfg = self.cfg;
                    let r = Rearm::start(
                        w,
                        books,
                        t_s,
                        cfg.precompression_m,
                        cfg.rearm_time_s,
                        cfg.drive_stiffness_n_per_m,
                    )?;
                    self.phase = Phase::Rearm(r);
                    return Some(Some(self.phase));
                }
                Some(None)
            }
            Phase::Rearm(r) => {
                if r.done(t_s) {
                    r.release(w);
                    self.cur = Current {
                        launch_t_s: t_s,
                        launch_m: com,
                        max_z_m: com.z,
                        max_sinkage_m: loads[0].depth_m,
                        left_sand_s: None,
                        locked_s: None,
                        landing: None,
                        actuator_in0_j: self.cur.actuator_in0_j,
                        extra_in_j: 0.0,
                        moved: false,
                    };
                    self.rest_since_s = None;
                    self.phase = Phase::Hop;
                    return Some(Some(self.phase));
                }
                Some(None)
            }
        }
    }

    /// A body left the heightfield's extent (the tracker saw it): end the traverse there,
    /// `left the terrain`, with the hop in progress recorded as far as it got (as a topple's;
    /// one that had not landed has no landing: its distance is 0). Once only.
    pub fn left_terrain(&mut self, books: &Books) {
        if self.end.is_some() {
            return;
        }
        if !matches!(self.phase, Phase::Rearm(_)) {
            self.record(books);
        }
        self.end = Some(StopReason::LeftTerrain);
    }

    /// Record the hop in progress (at its rest), and start the energy count of the next.
    fn record(&mut self, books: &Books) {
        let c = self.cur;
        let a_in = books.now.actuator_in_j.unwrap_or(0.0);
        let (landing_t, landing, spot) = match c.landing {
            Some((t, l, s)) => (Some(t), l, s),
            None => (None, c.launch_m, c.launch_m),
        };
        let dx = landing - c.launch_m;
        self.hops.push(HopRecord {
            rise_m: c.max_z_m - c.launch_m.z,
            distance_m: (dx.x * dx.x + dx.y * dx.y).sqrt(),
            max_sinkage_m: c.max_sinkage_m,
            flight_time_s: match (c.left_sand_s, landing_t) {
                (Some(a), Some(b)) => b - a,
                _ => 0.0,
            },
            energy_in_j: a_in - c.actuator_in0_j + c.extra_in_j,
            launch_m: a3(c.launch_m),
            landing_m: a3(landing),
            landing_spot_m: [spot.x, spot.y, spot.z],
            launch_time_s: c.launch_t_s,
            landing_time_s: landing_t,
            crater_depth_m: None,
        });
        self.cur.actuator_in0_j = a_in;
    }

    /// Whether the traverse is over after a recorded hop, with the body at `com`.
    fn finished(&self, com: DVec3) -> Option<StopReason> {
        if self.hops.len() >= self.cfg.hops {
            return Some(StopReason::HopsDone);
        }
        let d = com - self.start_m;
        let travelled = (d.x * d.x + d.y * d.y).sqrt();
        if self.cfg.max_distance_m.is_some_and(|m| travelled >= m) {
            return Some(StopReason::DistanceReached);
        }
        None
    }

    /// Horizontal distance of the body's centre of mass from its start, m.
    pub fn travelled_m(&self, w: &SimWorld) -> f64 {
        body_com(w)
            .map(|c| {
                let d = c - self.start_m;
                (d.x * d.x + d.y * d.y).sqrt()
            })
            .unwrap_or(0.0)
    }
}

/// The traverse as a plug-in ([`super::plugin`]): the hop cycle's step, stop rule, actuators,
/// lock gate, cycle and summary. Its attitude torque turns the hopper in flight and leaves its
/// centre of mass ballistic, and the re-arm drive acts in the sand, on contact steps: it does
/// not [`Plugin::drives`], and the flight-lag correction stays.
impl Plugin for Traverse {
    fn name(&self) -> &'static str {
        "traverse"
    }
    /// The rest step while the hopper rests in the sand; on landing, near the sand, the contact
    /// step doubled as long as no point travels more than `settle_travel_m`.
    fn override_step(&self, w: &SimWorld, choice: StepChoice) -> Option<f64> {
        if self.resting() {
            Some(self.cfg.dt_rest_s)
        } else if self.landing() && choice.near {
            let (travel, rest) = (self.cfg.settle_travel_m, self.cfg.dt_rest_s);
            let settle = step_size::settle_step_s(w, travel, choice.dt_s, rest);
            Some(choice.dt_s.max(settle))
        } else {
            None
        }
    }
    /// Its own end, else `stop.t_max_s`.
    fn stop_rule(&self, w: &SimWorld, clock: Clock) -> Option<Option<StopReason>> {
        let timed = clock.t_s >= w.inputs.stop.t_max_s - 1e-12;
        Some(self.end.or(timed.then_some(StopReason::TimeLimit)))
    }
    fn actuate(&mut self, w: &mut SimWorld, clock: Clock, dt_s: f64) {
        let in_sand = self.in_sand;
        self.before_step(w, in_sand, clock.t_s, dt_s);
    }
    fn after_rapier(&mut self, _w: &SimWorld, loads: &[SandLoad], _clock: Clock, _dt_s: f64) {
        self.in_sand = loads.iter().any(|l| l.in_sand);
    }
    fn book(&mut self, w: &SimWorld, books: &mut Books, dt_s: f64) {
        self.book_actuators(w, books, dt_s);
    }
    /// No lock watch while a re-arm compresses the spring.
    fn gates_lock(&self) -> bool {
        matches!(self.phase, Phase::Rearm(_))
    }
    fn track_cycle(
        &mut self,
        w: &mut SimWorld,
        books: &mut Books,
        clock: Clock,
        loads: &[SandLoad],
        left_terrain: bool,
    ) -> Option<Option<Entered>> {
        let settle = w.inputs.stop.settle_speed_m_per_s;
        let entered = self.observe(w, books, clock.t_s, loads, settle)?;
        if left_terrain {
            self.left_terrain(books);
        }
        Some(entered.map(|phase| Entered {
            name: phase.name(),
            hop_starts: matches!(phase, Phase::Hop),
            recorded: matches!(phase, Phase::Rearm(_)),
            planned: self.cfg.hops,
        }))
    }
    fn hops_mut(&mut self) -> Option<&mut Vec<HopRecord>> {
        Some(&mut self.hops)
    }
    fn summarize(&self, w: &SimWorld, books: &Books, summary: &mut Summary) {
        let d = self.travelled_m(w);
        let m: f64 = w.bodies.iter().map(|b| b.mass_kg).sum();
        let mgd = m * w.inputs.gravity_m_per_s2 * d;
        summary.traverse = Some(TraverseSummary {
            hops: self.hops.clone(),
            total_distance_m: d,
            cost_of_transport: (mgd > 0.0).then(|| books.now.energy_in_j() / mgd),
            stuck: self.stuck,
        });
    }
}
