//! The re-arm drive of the general world (`[[rearm]]`): after a spring lock on a `prismatic`
//! joint (`joint.lock_at_rest`) a servo drives the joint back to its start, compressing the
//! spring by `rest` again, lets go, and the spring fires again, `cycles` times (run by the sim
//! crate's `assembly/rearm.rs`; checked against its joint in `assembly_check.rs`). A rearm is
//! named by its joint, as a drive: messages and `--set` say `rearm.JOINT.key`.

use super::declare::section;
use super::schema::{Allowed, Bounds};

section! {
    /// A re-arm drive on a joint with a spring lock.
    pub struct Rearm in "rearm" {
        pub joint: String = required {
            unit: "-",
            allowed: Allowed::Text,
            meaning: "the `prismatic` joint with a spring and `lock_at_rest` it re-arms (one rearm per joint, outside the hopper mechanism, whose traverse is `[traverse]`); `--set rearm.JOINT.key` names the rearm by it",
        }
        pub cycles: usize = 1 {
            unit: "-",
            allowed: Allowed::Whole { min: 1, max: 1000 },
            meaning: "re-arms after the first lock: each waits `after_s` from a lock, drives the joint back to its start (position 0, the spring compressed by `rest`) over `time_s`, lets go, and the spring fires to the next lock",
        }
        pub after_s: f64 = 0.1 {
            unit: "s",
            allowed: Allowed::Number(Bounds::within(0.0, 1e4)),
            meaning: "time from a lock to the start of the re-arm that follows it",
        }
        pub time_s: f64 = 0.2 {
            unit: "s",
            allowed: Allowed::Number(Bounds::within(1e-3, 1e3)),
            meaning: "time over which the drive's target goes from the locked position to 0 on a half cosine (at rest at both ends); then the drive lets go",
        }
        pub stiffness_n_per_m: f64 = 1e6 {
            unit: "N/m",
            allowed: Allowed::Number(Bounds::within(1.0, 1e9)),
            meaning: "the drive's position servo along the joint (implicit, critically damped with the lock's effective mass `mu`, `2 sqrt(K mu)`, its target's velocity fed forward); it lets go within `k rest / (K + k)` of 0, its give against the joint's spring `k`",
        }
    }
}
