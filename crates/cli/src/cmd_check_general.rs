//! `sandhopper check SCENE` for a general scene (`[[body]]`, `[[joint]]`, `[[drive]]`): load
//! and check it, build its world (every mesh imported, every body's mass properties, every
//! joint), and print what was built, without running it; a `[robot]`'s links and joints by
//! their URDF names and lines first.

use crate::cmd_check::{CheckArgs, law_name};
use anyhow::Result;
use sandhopper_sim::SimError;
use sandhopper_sim::assembly::build_general;

/// Whether `a.scene` is a general scene (an unreadable file is not: the hopper's check says
/// why).
pub fn is_general(a: &CheckArgs) -> bool {
    std::fs::read_to_string(&a.scene).is_ok_and(|t| sandhopper_scene::scene::is_general(&t))
}

pub fn run(a: &CheckArgs) -> Result<()> {
    let lg = sandhopper_scene::scene::load_general(&a.scene, &a.set).map_err(SimError::from)?;
    let gw = build_general(&lg)?;
    let sc = &lg.scene;
    println!(
        "scene {} ({}): valid, a general scene of {} bodies, {} joints, {} drives",
        a.scene.display(),
        sc.scene.name,
        sc.body.len(),
        sc.joint.len(),
        sc.drive.len()
    );
    println!(
        "law {}, zeta {} N/cm^3, surface at z = {} m",
        law_name(sc.medium.law),
        sc.medium.zeta,
        sc.medium.surface_z_m
    );
    if let Some(r) = &lg.robot {
        print_robot(r);
    }
    for p in &gw.parts {
        let c = p.mass.center_of_mass_m;
        let i = p.mass.inertia_about_com_kg_m2;
        println!(
            "body {}: {}, {} facets, sand {}, mass {} kg, volume {:e} m^3, centre of mass [{:e}, {:e}, {:e}] m (body frame), inertia diagonal [{:e}, {:e}, {:e}] kg m^2",
            p.name,
            format!("{:?}", p.kind).to_lowercase(),
            p.mesh.triangles.len(),
            if p.sand.is_some() { "yes" } else { "no" },
            p.mass.mass_kg,
            p.mass.volume_m3,
            c[0],
            c[1],
            c[2],
            i[0][0],
            i[1][1],
            i[2][2]
        );
    }
    for j in &gw.joints {
        let parent = j.parent.map_or("world", |k| gw.parts[k].name.as_str());
        println!(
            "joint {}: {}, {} -> {}",
            j.name,
            format!("{:?}", j.kind).to_lowercase(),
            parent,
            gw.parts[j.child].name
        );
    }
    Ok(())
}

/// A `[robot]`'s URDF: each link (its line, collisions, sand, fixed), each joint (type,
/// limits, whether it was built), and the notes (what was ignored or capped).
fn print_robot(r: &sandhopper_scene::scene::robot::RobotModel) {
    println!(
        "robot {} from {}: {} links, {} joints{}",
        r.name,
        r.urdf.display(),
        r.links.len(),
        r.joints.len(),
        if r.prefix.is_empty() {
            String::new()
        } else {
            format!(", names prefixed `{}`", r.prefix)
        }
    );
    for l in &r.links {
        println!(
            "link {} (line {}): body {}{}, {} collision geometries, sand {}{}",
            l.name,
            l.line,
            r.prefix,
            l.name,
            l.collisions,
            if l.sand { "yes" } else { "no" },
            if l.fixed { ", fixed (the base)" } else { "" }
        );
    }
    for j in &r.joints {
        let caps = match (j.effort > 0.0, j.velocity > 0.0) {
            (false, false) => String::new(),
            _ => format!(", effort {} velocity {}", j.effort, j.velocity),
        };
        println!(
            "urdf joint {} (line {}): {}{}{}",
            j.name,
            j.line,
            j.urdf_type,
            caps,
            if j.built {
                ""
            } else {
                ", welded inside the fixed base (no joint)"
            }
        );
    }
    for n in &r.notes {
        println!("note: {n}");
    }
}
