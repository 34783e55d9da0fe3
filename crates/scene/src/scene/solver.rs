//! The `[solver]` section: the steps near the sand and in flight, and rapier's solve (its
//! sweeps and passes), which the books and the convergence tables of BENCHMARKS.md measure.

use super::SandHold;
use super::declare::section;
use super::schema::{Allowed, Bounds};

section! {
    default:
    pub struct Solver in "solver" {
        /// Step while a body is in or near the sand or the spring is free, s.
        pub dt_contact_s: f64 = 1e-5 {
            unit: "s",
            allowed: Allowed::Number(Bounds::within(1e-8, 1e-2)),
            meaning: "step near the sand, with the spring free, or under prescribed motion",
        }
        /// Step in free flight (gravity only, spring locked), s.
        pub dt_flight_s: f64 = 2e-4 {
            unit: "s",
            allowed: Allowed::Number(Bounds::within(1e-8, 1e-1)),
            meaning: "step in free flight under Earth's 9.81 m/s^2; under gravity `g` the flight step is `dt_flight_s * sqrt(9.81 / g)` (at most 100 times `dt_flight_s`), the step of the gravity scaling law (docs/physics/gravity-scaling.md)",
        }
        /// Distance above the surface within which a body counts as near the sand, m.
        pub flight_margin_m: f64 = 0.005 {
            unit: "m",
            allowed: Allowed::Number(Bounds::NON_NEGATIVE),
            meaning: "height above the surface below which a body approaching the sand counts as near it (gets `dt_contact_s`); a body rising clear of the sand gets `dt_flight_s` once it is clear",
        }
        /// Longest step while every body rests held by the sand, s.
        pub dt_held_s: f64 = 1e-3 {
            unit: "s",
            allowed: Allowed::Number(Bounds::within(1e-8, 1e-1)),
            meaning: "while a lone body (no hopper) is at rest (below 1e-5 m/s) and the sand's implicit resistance holds it with no motor at its cap (no drive), the step doubles each step up to this; it drops back to the contact step at once when anything moves (`crates/sim/src/run/step_size.rs`)",
        }
        /// The free spring's force from the pose at the start of each step (its damper implicit).
        pub spring_at_start_pose: bool = false {
            unit: "-",
            allowed: Allowed::Bool,
            meaning: "`true`: each step the free spring's motor damping is `cs - ks dt` (at least 0), so rapier's implicit motor applies `-ks x0 - cs v1`, the spring at the start pose (symplectic Euler, `crates/sim/src/run/sand.rs`); the hop's rise is then within 0.5 % of its dt -> 0 limit at `dt_contact_s` 1.6e-4 for `rft3d` and `paper` (BENCHMARKS.md, the convergence table); `false`: the whole motor implicit (backward Euler: a first-order loss of about `ks dt / cs` of the damper's dissipation)",
        }
        /// Rapier solver substeps per step: 1 (see the meaning).
        pub iterations: usize = 1 {
            unit: "-",
            allowed: Allowed::Whole { min: 1, max: 1 },
            note: "the coupling and the books read one substep; for a finer step lower dt_contact_s",
            meaning: "rapier's solver substeps per step; 1, the only value the sand coupling and the books hold for: they read the joints' and motors' impulses of one substep, so with 2 a hop's books missed 27 % of the energy put in and its lock was missed (measured on `paper_vertical.toml`); for a finer step lower `dt_contact_s`",
        }
        /// Which axes of a body in resistive sand are held at their probe resistance.
        pub sand_hold: SandHold = (SandHold::PerAxis) {
            unit: "-",
            allowed: Allowed::Choice(&["per-axis", "at-rest"]),
            meaning: "resistive laws: `at-rest` holds (each axis capped at the sand's resistance to a unit motion along it) only a body at rest on all six axes, and a body moving on any axis gets on every axis the law's wrench for its actual motion; `per-axis` also holds each axis at rest while the body moves on others, a stiction quasi-static RFT does not have (docs/physics/terrain.md, section 6)",
        }
        /// Gauss-Seidel sweeps over the joints in each solver iteration (rapier's internal PGS
        /// iterations).
        pub joint_sweeps: usize = 4 {
            unit: "-",
            allowed: Allowed::Whole { min: 1, max: 64 },
            meaning: "Gauss-Seidel sweeps over the joints per solver iteration; the hopper's weight reaches the sand through two joints in series (the spring, the sand joint), which one sweep leaves unconverged: a free, tilted hopper resting in sand then creeps upwards and its books drift (3 sweeps and more hold it at rest; BENCHMARKS.md, Traverse)",
        }
        /// Rapier's relaxation sweeps per step: the joints solved again without their position
        /// correction after the positions are integrated.
        pub stabilization_sweeps: usize = 1 {
            unit: "-",
            allowed: Allowed::Whole { min: 0, max: 64 },
            meaning: "sweeps of rapier's relaxation pass (its `num_internal_stabilization_iterations`): after the positions are integrated, the joints are solved again without the bias that corrects their position error, and that bias velocity is taken out of the bodies; the position it moved them by stays, so the correction does work the books do not see. 0: no relaxation, the correction stays in the velocities and the books see it (the hexapod's books close to 0.002 % with 0, to 0.66 % with 1: BENCHMARKS.md, the joint solve)",
        }
    }
}
