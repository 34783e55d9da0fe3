//! Entity paths of a recording: where each thing is logged (the table in the crate docs);
//! `layout.rs` shows them.

/// Group of the body-height series.
pub(crate) const PLOT_HEIGHT: &str = "/plots/height_m";
/// Group of the stepper depth and spring deflection series.
pub(crate) const PLOT_STEPPER: &str = "/plots/stepper_m";
/// Group of the sand-force series.
pub(crate) const PLOT_FORCE: &str = "/plots/sand_force_n";
/// Group of the energy series.
pub(crate) const PLOT_ENERGY: &str = "/plots/energy_j";
/// Group of the mount force series (`output.foot_loads`).
pub(crate) const PLOT_MOUNT_FORCE: &str = "/plots/mount_n";
/// Group of the mount moment series (`output.foot_loads`).
pub(crate) const PLOT_MOUNT_MOMENT: &str = "/plots/mount_n_m";

/// Entity names under `world/<prefix>` that are not bodies.
pub(crate) const RESERVED: [&str; 5] = ["sand", "stress", "submerged", "trajectory", "landings"];

/// A safe entity name for body `k`.
pub(crate) fn entity_name(name: &str, k: usize) -> String {
    let base = if name.trim().is_empty() {
        format!("body_{k}")
    } else {
        name.trim().to_string()
    };
    if RESERVED.contains(&base.as_str()) {
        format!("{base}_body")
    } else {
        base
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reserved_names_are_renamed() {
        assert_eq!(entity_name("stepper", 0), "stepper");
        assert_eq!(entity_name("stress", 1), "stress_body");
        assert_eq!(entity_name(" ", 2), "body_2");
    }
}
