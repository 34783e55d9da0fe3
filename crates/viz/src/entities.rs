//! Entity paths and the default layout of a recording: where each thing is logged (the table
//! in the crate docs) and the blueprint that shows it.

use rerun::blueprint::components::PanelState;
use rerun::blueprint::{
    Blueprint, Horizontal, SelectionPanel, Spatial3DView, TimePanel, TimeSeriesView, Vertical,
};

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

/// The layout a stream carries from its opening, until its first recorder sends the run's own
/// ([`crate::layout`]): the 3-D world on the left, the four groups of `plots/` every run has on
/// the right, `sim_time` selected.
pub(crate) fn default_blueprint() -> Blueprint {
    let plots = Vertical::new(
        crate::layout::PANELS[..4]
            .iter()
            .map(|p| TimeSeriesView::new(p.title).with_origin(p.group).into()),
    );
    let root = Horizontal::new([
        Spatial3DView::new("world").with_origin("/world").into(),
        plots.into(),
    ])
    .with_column_shares([3.0, 2.0]);
    Blueprint::new(root)
        .with_time_panel(TimePanel::new().with_timeline("sim_time"))
        .with_selection_panel(SelectionPanel::new().with_state(PanelState::Collapsed))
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
