//! The run's limits are rapier's: the scene's speed bound (the guard's) is below rapier's clamp
//! of linear speeds, so that the guard stops a run before rapier silently slows a body (the
//! scene crate knows no rapier, so the tie is checked here), and the guard uses the scene's
//! constants, not its own.

use sandhopper_scene::scene::limits::{
    MAX_DEPTH_M, MAX_DISTANCE_M, MAX_SPEED_M_PER_S, RAPIER_MAX_SPEED_M_PER_S,
};

// The guard's speed is below rapier's clamp (checked when the scene crate compiles:
// `limits.rs`); here rapier's clamp is the one the scene crate names.

#[test]
fn max_speed_is_below_rapiers() {
    let p = rapier3d_f64::prelude::IntegrationParameters::default();
    assert_eq!(p.max_linear_velocity(), RAPIER_MAX_SPEED_M_PER_S);
}

#[test]
fn the_guard_and_the_keys_share_one_limit() {
    use sandhopper_sim::run::stop;
    assert_eq!(stop::MAX_SPEED_M_PER_S, MAX_SPEED_M_PER_S);
    assert_eq!(stop::MAX_DEPTH_M, MAX_DEPTH_M);
    assert_eq!(stop::MAX_DISTANCE_M, MAX_DISTANCE_M);
    let allowed = |section: &str, key: &str| {
        sandhopper_scene::scene::allowed_of(section, key).expect("a declared key")
    };
    assert!(allowed("stepper", "initial_velocity_m_per_s").contains("300"));
    assert!(allowed("stepper", "initial_sinkage_m").contains("10"));
}
