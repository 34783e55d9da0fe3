//! What a case yields: its [`Metrics`] (declared once, as a serde struct whose field order is
//! the column order of `results.csv` and `results.json`), and its [`CaseRow`] (the case
//! number, its varied values, the metrics and why it failed, if it did).
//!
//! | metric | unit | from the 3-D sandbox | from the reduced model |
//! |---|---|---|---|
//! | `max_body_rise_m` | m | highest rise of the body's centre of mass | the paper's hop height |
//! | `apex_time_s` | s | time of that rise (none without an apex) | same |
//! | `release_time_s` | s | time of the lock (none if never locked) | same |
//! | `max_sinkage_m` | m | deepest point of the stepper below the surface | same |
//! | `horizontal_displacement_m` | m | body's horizontal travel at the apex | none (1-D model) |
//! | `body_tilt_at_apex_deg` | deg | body axis from the vertical at the apex | none (1-D model) |
//! | `energy_*_j` | J | the run's energy books (`crates/sim/src/run.rs`) | the model's books (`spring_now` is its `spring_end`) |
//! | `mean_drag_force_n` | N | prescribed motion only: mean force against the motion | none |
//! | `total_distance_m` | m | `[traverse]` only: the body's horizontal travel from its start | none |
//! | `cost_of_transport` | - | `[traverse]` only: energy put in over `m g total_distance_m` | none |
//! | `footprint_area_m2` | m^2 | the stepper's shadow on the horizontal plane of the hopper frame, mounted at the slope (`sandhopper_sim::footprint`; the plate: `w (h sin(phi) + t cos(phi))`) | the same, of its plate |
//! | `peak_pressure_pa` | Pa | `output.foot_loads` only: highest compressive pressure on a facet | none |
//! | `peak_mount_force_n` | N | `output.foot_loads` only: largest force the mount carries | none |
//! | `peak_mount_moment_n_m` | N m | `output.foot_loads` only: largest moment about the mount | none |
//! | `complete` | | the run finished without error | the model finished |
//! | `stop_reason` | | why it stopped (`apex`, `t_max_s reached`, `error: ...`) | same |

use crate::cells::{Cell, fields_of};
use sandhopper_sim::run::Summary;
use serde::{Deserialize, Serialize};
use std::sync::OnceLock;

/// One cell of a row (a metric's value).
pub type Value = Cell;

/// The metrics of one case. A number is `None` where the case has no value (a failed case, an
/// apex never reached, a quantity the engine does not model).
///
/// Declared once: the column names and order of the result files ([`Metrics::names`]), the
/// cells ([`Metrics::cells`]) and the stored form in `cases.jsonl` all derive from this struct.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Metrics {
    pub max_body_rise_m: Option<f64>,
    pub apex_time_s: Option<f64>,
    pub release_time_s: Option<f64>,
    pub max_sinkage_m: Option<f64>,
    pub horizontal_displacement_m: Option<f64>,
    pub body_tilt_at_apex_deg: Option<f64>,
    pub energy_spring_j: Option<f64>,
    pub energy_kinetic_j: Option<f64>,
    pub energy_potential_j: Option<f64>,
    pub energy_spring_now_j: Option<f64>,
    pub energy_damper_j: Option<f64>,
    pub energy_sand_work_j: Option<f64>,
    pub energy_lock_loss_j: Option<f64>,
    pub energy_residual_j: Option<f64>,
    pub mean_drag_force_n: Option<f64>,
    pub total_distance_m: Option<f64>,
    pub cost_of_transport: Option<f64>,
    /// The stepper's footprint, m^2 (filled by the engine from the scene; see the table).
    pub footprint_area_m2: Option<f64>,
    pub peak_pressure_pa: Option<f64>,
    pub peak_mount_force_n: Option<f64>,
    pub peak_mount_moment_n_m: Option<f64>,
    pub complete: bool,
    pub stop_reason: String,
}

impl Metrics {
    /// The metrics of a 3-D run's summary; `complete` only when the run also had no error.
    /// The footprint is not in the summary: the engine adds it from the scene.
    pub fn from_summary(s: &Summary, failed: bool) -> Metrics {
        let e = &s.energy;
        Metrics {
            max_body_rise_m: Some(s.max_body_rise_m),
            apex_time_s: s.apex_time_s,
            release_time_s: s.release_time_s,
            max_sinkage_m: Some(s.max_sinkage_m),
            horizontal_displacement_m: Some(s.horizontal_displacement_m),
            body_tilt_at_apex_deg: Some(s.body_tilt_at_apex_deg),
            energy_spring_j: Some(e.spring_j),
            energy_kinetic_j: Some(e.kinetic_j),
            energy_potential_j: Some(e.potential_j),
            energy_spring_now_j: Some(e.spring_now_j),
            energy_damper_j: Some(e.damper_j),
            energy_sand_work_j: Some(e.sand_work_j),
            energy_lock_loss_j: Some(e.lock_loss_j),
            energy_residual_j: Some(e.residual_j),
            mean_drag_force_n: s.mean_drag_force_n,
            total_distance_m: s.traverse.as_ref().map(|t| t.total_distance_m),
            cost_of_transport: s.traverse.as_ref().and_then(|t| t.cost_of_transport),
            footprint_area_m2: None,
            peak_pressure_pa: s.peak_pressure_pa,
            peak_mount_force_n: s.peak_mount_force_n,
            peak_mount_moment_n_m: s.peak_mount_moment_n_m,
            complete: s.complete && !failed,
            stop_reason: s.stop_reason.to_string(),
        }
    }

    /// The metrics of a case that produced none: every number missing, not complete, the stop
    /// reason `error: MESSAGE`.
    pub fn failed(message: &str) -> Metrics {
        Metrics {
            complete: false,
            stop_reason: format!("error: {message}"),
            ..Metrics::default()
        }
    }

    /// The column names, in order (the field names of the struct).
    pub fn names() -> &'static [&'static str] {
        static NAMES: OnceLock<Vec<&'static str>> = OnceLock::new();
        NAMES.get_or_init(|| {
            fields_of(&Metrics::default())
                .map(|f| f.into_iter().map(|(name, _)| name).collect())
                .unwrap_or_default()
        })
    }

    /// Whether `name` is a numeric metric.
    pub fn is_numeric(name: &str) -> bool {
        // Numbers are the `Option<f64>` fields: missing in the default value, unlike the flag
        // and the text.
        fields_of(&Metrics::default()).is_ok_and(|f| {
            f.iter()
                .any(|(n, c)| *n == name && matches!(c, Cell::Missing))
        })
    }

    /// The metrics as cells, in column order.
    pub fn cells(&self) -> Vec<(&'static str, Cell)> {
        let cells = fields_of(self);
        debug_assert!(cells.is_ok(), "Metrics is a struct of scalars");
        cells.unwrap_or_default()
    }

    /// A numeric metric by name (`None` when missing, not numeric or unknown).
    pub fn get(&self, name: &str) -> Option<f64> {
        self.cells()
            .into_iter()
            .find(|(n, _)| *n == name)
            .and_then(|(_, c)| match c {
                Cell::Number(v) => Some(v),
                _ => None,
            })
    }
}

/// What kind of run a scene is, and so which metrics tell its cases apart: the columns of the
/// `sweep` console table and the metrics its `--plot` draws (`results.csv` has them all).
///
/// | kind | scene | metrics |
/// |---|---|---|
/// | [`RunKind::Hop`] | a hopper without `[traverse]` | `max_body_rise_m`, `max_sinkage_m`, `horizontal_displacement_m` |
/// | [`RunKind::Traverse`] | `[traverse]` | `total_distance_m`, `cost_of_transport`, `max_sinkage_m` |
/// | [`RunKind::Drag`] | prescribed `[motion]` | `mean_drag_force_n`, `max_sinkage_m` |
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RunKind {
    Hop,
    Traverse,
    Drag,
}

/// A metric shown for a [`RunKind`]: its name, a short column heading, an axis label.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shown {
    pub metric: &'static str,
    pub heading: &'static str,
    pub label: &'static str,
}

impl RunKind {
    /// The kind of a scene's run.
    pub fn of_scene(scene: &sandhopper_scene::scene::Scene) -> RunKind {
        if scene.motion.is_some() {
            RunKind::Drag
        } else if scene.traverse.is_some() {
            RunKind::Traverse
        } else {
            RunKind::Hop
        }
    }

    /// The kind told by the metrics the rows carry (when no scene is at hand, e.g. merged
    /// shards): a distance is a traverse's, a drag force a drag's.
    pub fn of_rows<'a>(rows: impl IntoIterator<Item = &'a CaseRow>) -> RunKind {
        let mut kind = RunKind::Hop;
        for r in rows {
            if r.metrics.total_distance_m.is_some() {
                return RunKind::Traverse;
            }
            if r.metrics.mean_drag_force_n.is_some() {
                kind = RunKind::Drag;
            }
        }
        kind
    }

    /// The metrics that matter for this kind, in the order shown.
    pub fn shown(self) -> &'static [Shown] {
        const SINKAGE: Shown = Shown {
            metric: "max_sinkage_m",
            heading: "sinkage m",
            label: "maximum stepper sinkage [m]",
        };
        match self {
            RunKind::Hop => &[
                Shown {
                    metric: "max_body_rise_m",
                    heading: "rise m",
                    label: "maximum body rise [m]",
                },
                SINKAGE,
                Shown {
                    metric: "horizontal_displacement_m",
                    heading: "horiz m",
                    label: "horizontal displacement at apex [m]",
                },
            ],
            RunKind::Traverse => &[
                Shown {
                    metric: "total_distance_m",
                    heading: "distance m",
                    label: "distance travelled [m]",
                },
                Shown {
                    metric: "cost_of_transport",
                    heading: "cost of transp.",
                    label: "cost of transport [-]",
                },
                SINKAGE,
            ],
            RunKind::Drag => &[
                Shown {
                    metric: "mean_drag_force_n",
                    heading: "drag force N",
                    label: "mean drag force [N]",
                },
                SINKAGE,
            ],
        }
    }
}

/// Why a case failed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FailureKind {
    /// The run went numerically wrong (partial summary kept).
    Numerical,
    /// The case's scene could not be built (e.g. a mesh).
    Input,
    /// The run panicked.
    Panic,
    Other,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Failure {
    pub kind: FailureKind,
    pub message: String,
}

/// The result of one case.
#[derive(Debug, Clone, PartialEq)]
pub struct CaseRow {
    pub index: usize,
    pub values: Vec<String>,
    pub metrics: Metrics,
    pub failure: Option<Failure>,
}

impl CaseRow {
    /// The row of a 3-D run's summary (`failure`: the error the run stopped on).
    pub fn from_summary(
        index: usize,
        values: Vec<String>,
        s: &Summary,
        failure: Option<Failure>,
    ) -> CaseRow {
        CaseRow {
            index,
            values,
            metrics: Metrics::from_summary(s, failure.is_some()),
            failure,
        }
    }

    /// The row of an evaluated case: its metrics, or the partial metrics of a failed run, or
    /// none.
    pub fn from_outcome(index: usize, values: Vec<String>, outcome: crate::Outcome) -> CaseRow {
        match outcome {
            Ok(metrics) => CaseRow {
                index,
                values,
                metrics,
                failure: None,
            },
            Err(e) => match e.partial {
                Some(metrics) => CaseRow {
                    index,
                    values,
                    metrics: *metrics,
                    failure: Some(e.failure),
                },
                None => CaseRow::failed(index, values, e.failure),
            },
        }
    }

    /// A case that produced no summary.
    pub fn failed(index: usize, values: Vec<String>, failure: Failure) -> CaseRow {
        CaseRow {
            index,
            values,
            metrics: Metrics::failed(&failure.message),
            failure: Some(failure),
        }
    }

    /// A numeric metric by name (`None` when missing, not numeric or unknown).
    pub fn metric(&self, name: &str) -> Option<f64> {
        self.metrics.get(name)
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used)]
    use super::*;

    #[test]
    fn names_are_the_fields_in_order() {
        let n = Metrics::names();
        assert_eq!(n.len(), 23);
        assert_eq!(n[0], "max_body_rise_m");
        assert_eq!(n[14], "mean_drag_force_n");
        assert_eq!(&n[15..17], ["total_distance_m", "cost_of_transport"]);
        assert_eq!(
            &n[17..21],
            [
                "footprint_area_m2",
                "peak_pressure_pa",
                "peak_mount_force_n",
                "peak_mount_moment_n_m"
            ]
        );
        assert_eq!(&n[21..], ["complete", "stop_reason"]);
        assert!(Metrics::is_numeric("footprint_area_m2"));
        assert!(Metrics::is_numeric("peak_mount_moment_n_m"));
        assert!(Metrics::is_numeric("total_distance_m"));
        assert!(Metrics::is_numeric("apex_time_s"));
        assert!(!Metrics::is_numeric("stop_reason"));
        assert!(!Metrics::is_numeric("complete"));
        assert!(!Metrics::is_numeric("nope"));
    }

    #[test]
    fn cells_keep_nan_and_text() {
        let m = Metrics {
            max_body_rise_m: Some(f64::NAN),
            apex_time_s: Some(0.25),
            complete: true,
            stop_reason: "apex".into(),
            ..Metrics::default()
        };
        let c = m.cells();
        assert!(matches!(c[0].1, Cell::Number(x) if x.is_nan()));
        assert_eq!(c[1].1, Cell::Number(0.25));
        assert_eq!(c[2].1, Cell::Missing);
        assert_eq!(c[21].1, Cell::Bool(true));
        assert_eq!(c[22].1, Cell::Text("apex".into()));
        assert_eq!(m.get("apex_time_s"), Some(0.25));
        assert_eq!(m.get("release_time_s"), None);
        assert_eq!(m.get("stop_reason"), None);
        let f = Metrics::failed("boom");
        assert_eq!(f.stop_reason, "error: boom");
        assert!(!f.complete);
    }
}
