//! The single-wheel testbed's run (`[wheel_testbed]`, `sandhopper_scene::scene::wheel_testbed`):
//! the lowered general world built ([`build_general`]), the wheel's generated mesh put in
//! for the entry's stand-in box, the carriage's and the rim's drive targets held at zero for
//! `settle_s` and ramped up over `RAMP_S`, then the world stepped by [`GeneralRun`] to
//! `stop.t_max_s`, with the sand's force on the wheel and the motion averaged (time-weighted)
//! over `[average_from_s, t_max_s]`.

use super::build::{GeneralWorld, Target};
use super::files::Series;
use super::hopper::build_general;
use super::report::GeneralResult;
use super::run::GeneralRun;
use crate::SimError;
use rapier3d_f64::glamx::DVec3;
use sandhopper_rft::kernel::FacetMesh;
use sandhopper_scene::scene::wheel_testbed::{LoadedWheel, RAMP_S};
use serde::Serialize;

/// The testbed's summary: averages over the steady window.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct WheelSummary {
    pub scene: String,
    pub law: String,
    /// The sand's force on the wheel along the travel (`+x`), N (positive forward).
    pub drawbar_n: f64,
    /// The sand's horizontal force across the travel (`+y`), N.
    pub side_force_n: f64,
    /// The sand's vertical force on the wheel, N.
    pub load_n: f64,
    /// The wheel's lowest point below the undisturbed surface, m.
    pub sinkage_m: f64,
    /// `(omega r - v) / max(omega r, v)` from the axle's and the rail's measured velocities.
    pub slip: f64,
    /// The sand's force along the wheel's heading `(cos a, -sin a, 0)`, N (the frame a
    /// steered testbed's force sensor turns with).
    pub longitudinal_force_n: f64,
    /// The sand's force along the wheel's axle `(sin a, cos a, 0)`, N.
    pub lateral_force_n: f64,
    /// The sand's torque on the wheel about its axle, N m.
    pub axle_torque_n_m: f64,
    /// Measured mean carriage speed and rim speed, m/s.
    pub carriage_speed_m_per_s: f64,
    pub rim_speed_m_per_s: f64,
    /// The averaging window, s.
    pub average_from_s: f64,
    pub end_time_s: f64,
    pub steps: u64,
    /// Facets of the wheel's mesh.
    pub wheel_facets: usize,
}

/// Indices of the testbed's parts and joints in the built world.
struct Rig {
    wheel: usize,
    /// The kinematic body that travels: the carriage, or the wheel when it is held.
    mover: usize,
    /// The driven axle (the wheel free to sink).
    axle: Option<usize>,
}

fn find<T>(items: &[T], name: impl Fn(&T) -> bool, what: &str) -> Result<usize, SimError> {
    items
        .iter()
        .position(name)
        .ok_or_else(|| SimError::Numerical {
            t_s: 0.0,
            body: what.to_string(),
            quantity: "missing from the lowered testbed".into(),
            hint: "a bug: the testbed lowers to it".into(),
        })
}

fn rig_of(gw: &GeneralWorld) -> Result<Rig, SimError> {
    let wheel = find(&gw.parts, |p| p.name == "wheel", "body `wheel`")?;
    let axle = gw.joints.iter().position(|j| j.name == "axle");
    let mover = match axle {
        Some(_) => find(&gw.parts, |p| p.name == "carriage", "body `carriage`")?,
        None => wheel,
    };
    Ok(Rig { wheel, mover, axle })
}

/// The share of the full speeds at `t_s`: 0 until `settle_s`, then linear to 1 over `RAMP_S`.
pub fn ramp(settle_s: f64, t_s: f64) -> f64 {
    ((t_s - settle_s) / RAMP_S).clamp(0.0, 1.0)
}

/// Build the testbed's world (the lowered scene, the wheel's mesh, the ramped axle drive).
pub fn build_wheel(lw: &LoadedWheel) -> Result<GeneralWorld, SimError> {
    let mut gw = build_general(&lw.general)?;
    let wt = &lw.testbed;
    let rig = rig_of(&gw)?;
    let mesh = wt.mesh();
    let facets = FacetMesh::from_trimesh(&mesh);
    let part = &mut gw.parts[rig.wheel];
    if let Some(s) = part.sand {
        gw.world.bodies[s].mesh = mesh.clone();
        gw.world.bodies[s].facets = facets.clone();
    }
    part.mesh = mesh;
    part.facets = facets;
    let t1 = wt.settle_s;
    let t2 = t1 + RAMP_S;
    if let Some(d) = rig.axle.and_then(|k| gw.joints[k].drive.as_mut()) {
        let full = d.target.at(0.0);
        let mut rows = vec![(0.0, [0.0])];
        if t1 > 0.0 {
            rows.push((t1, [0.0]));
        }
        rows.push((t2, [full]));
        d.target = Target::Series(Series { rows });
    }
    Ok(gw)
}

/// Run the testbed to `stop.t_max_s` and average over the steady window.
pub fn run_wheel(lw: &LoadedWheel) -> Result<WheelSummary, SimError> {
    run_wheel_recorded(lw, false).map(|(s, _)| s)
}

/// [`run_wheel`], with the general world's summary and, when `record_history`, its history
/// rows (every `output.history_dt_s`), as `sandhopper run --out` writes them.
pub fn run_wheel_recorded(
    lw: &LoadedWheel,
    record_history: bool,
) -> Result<(WheelSummary, GeneralResult), SimError> {
    let gw = build_wheel(lw)?;
    let rig = rig_of(&gw)?;
    let wheel_facets = gw.parts[rig.wheel].mesh.triangles.len();
    let mut run = GeneralRun::of(gw);
    let columns = run.columns();
    let sample_s = run.world.world.inputs.sampling.contact_s;
    let mut rows = Vec::new();
    if record_history {
        rows.push(run.row());
    }
    let mut next_sample = sample_s;
    let wt = &lw.testbed;
    let t_max = lw.general.scene.stop.t_max_s;
    let from = wt.average_from_s;
    let (heading, axle) = wt.heading_and_axle();
    let r = wt.radius_m;
    let mut acc = [0.0f64; 9];
    let mut window = 0.0;
    let (rim, v_set) = wt.speeds_m_per_s();
    let omega = rim / r;
    while run.t_s < t_max {
        let rest = t_max - run.t_s;
        let dt = run.step_size();
        let last = rest <= dt * (1.0 + 1e-9);
        let h = if last { rest } else { dt };
        // The kinematic mover's velocity (and a held wheel's spin) at the step's end.
        let k = ramp(wt.settle_s, run.t_s + h);
        let held = rig.axle.is_none();
        let gw = &mut run.world;
        if let Some(rb) = gw.world.phys.bodies.get_mut(gw.parts[rig.mover].handle) {
            rb.set_linvel(DVec3::new(k * v_set, 0.0, 0.0), true);
            if held {
                rb.set_angvel(DVec3::from_array(axle) * (k * omega), true);
            }
        }
        run.step(h);
        if last {
            run.t_s = t_max;
        }
        let gw = &run.world;
        let Some(rb) = gw.world.phys.bodies.get(gw.parts[rig.wheel].handle) else {
            break;
        };
        if !(rb.translation().is_finite() && rb.linvel().is_finite()) {
            return Err(SimError::Numerical {
                t_s: run.t_s,
                body: "body `wheel`".into(),
                quantity: "position or velocity is not finite".into(),
                hint: "a smaller solver.dt_contact_s".into(),
            });
        }
        if record_history && (run.t_s + 1e-12 >= next_sample || last) {
            rows.push(run.row());
            next_sample = run.t_s + sample_s;
        }
        if run.t_s <= from + 1e-12 {
            continue;
        }
        let l = run.sand_load(rig.wheel);
        let f = l.force_n;
        // The coupling's depth of the lowest vertex when in the sand (the same number).
        let deepest = if l.in_sand {
            l.depth_m
        } else {
            super::state::deepest_m(gw, &gw.parts[rig.wheel])
        };
        let Some(mover) = gw.world.phys.bodies.get(gw.parts[rig.mover].handle) else {
            break;
        };
        let v = mover.linvel().x;
        let w = match rig.axle {
            Some(k) => run.joint_state(k).1,
            None => rb.angvel().dot(DVec3::from_array(axle)),
        };
        let tq = l.torque_n_m;
        let vals = [
            f[0],
            f[1],
            f[2],
            deepest,
            v,
            w * r,
            f[0] * heading[0] + f[1] * heading[1],
            f[0] * axle[0] + f[1] * axle[1],
            tq[0] * axle[0] + tq[1] * axle[1],
        ];
        for (a, x) in acc.iter_mut().zip(vals) {
            *a += x * h;
        }
        window += h;
    }
    let m = acc.map(|a| a / window.max(f64::MIN_POSITIVE));
    let (v, u) = (m[4], m[5]);
    let top = u.abs().max(v.abs());
    let slip = if top > 0.0 { (u - v) / top } else { 0.0 };
    let name = if lw.general.scene.scene.name.is_empty() {
        lw.general
            .path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default()
    } else {
        lw.general.scene.scene.name.clone()
    };
    let general = GeneralResult {
        summary: run.summary(&name, "time"),
        columns,
        rows,
    };
    let s = WheelSummary {
        scene: name,
        law: lw.general.scene.medium.law.name().to_string(),
        drawbar_n: m[0],
        side_force_n: m[1],
        load_n: m[2],
        sinkage_m: m[3],
        slip,
        longitudinal_force_n: m[6],
        lateral_force_n: m[7],
        axle_torque_n_m: m[8],
        carriage_speed_m_per_s: v,
        rim_speed_m_per_s: u,
        average_from_s: from,
        end_time_s: run.t_s,
        steps: run.steps,
        wheel_facets,
    };
    Ok((s, general))
}
