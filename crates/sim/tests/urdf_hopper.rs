//! The seed paper's hopper written as a URDF (`scenes/paper_hopper_urdf.toml`: the links
//! `stepper` and `body` and the prismatic joint `spring` of
//! `scenes/robots/paper_hopper/paper_hopper.urdf`, the spring, its precompression and the lock
//! given to the joint by `[robot_joint.spring]`) is the built-in hopper
//! (`scenes/paper_vertical.toml`): the same hop at every Table 2 angle.

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::{assert_rises_match, shipped_path};
use sandhopper_scene::scene::load_general;

/// At every Table 2 angle and for each of `rft`, `rft3d` and `paper`, the URDF hopper rises
/// as high as the built-in one, to 1e-6 relative: the same masses, plate, spring and lock,
/// the natural length `0.043 + 0.037` m (the URDF's joint origin plus the precompression) a
/// round-off from the built-in's 0.08 m, and the stepper's inertia the URDF's (a uniform box,
/// which the vertical guide keeps from acting).
#[test]
fn the_urdf_hopper_rises_as_the_built_in_at_every_table2_angle() {
    assert_rises_match(
        "paper_hopper_urdf.toml",
        "robot_link.stepper.slope_deg",
        1e-6,
        |p| assert!(p.robot),
    );
}

/// A spring given to a joint the URDF does not have exits with a message naming the table
/// and the URDF's joints; so does a key the URDF decides (the joint's axis).
#[test]
fn a_spring_on_a_joint_the_urdf_lacks_is_refused_naming_it() {
    let text = std::fs::read_to_string(shipped_path("paper_hopper_urdf.toml")).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let robots = shipped_path("robots");
    let path = dir.path().join("scene.toml");
    let text = text.replace(
        "urdf = \"robots/",
        &format!("urdf = \"{}/", robots.display()),
    );
    std::fs::write(
        &path,
        text.replace("[robot_joint.spring]", "[robot_joint.sprung]"),
    )
    .unwrap();
    let e = load_general(&path, &[]).unwrap_err().to_string();
    assert!(e.contains("robot_joint.sprung"), "{e}");
    assert!(e.contains("spring"), "{e}");
    let e = load_general(
        &shipped_path("paper_hopper_urdf.toml"),
        &["robot_joint.spring.axis=[1, 0, 0]".into()],
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("axis") && e.contains("URDF"), "{e}");
    let e = load_general(
        &shipped_path("paper_hopper_urdf.toml"),
        &["robot_link.foot.sinkage_m=0.002".into()],
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("robot_link.foot"), "{e}");
}
