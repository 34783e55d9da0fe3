//! [`optimize`]: the search on a [`Problem`], every batch of points through the sweep crate's
//! `evaluate` (in parallel, in order), journaled when there is an output directory; the
//! [`Report`] and the files of `--out`.
//!
//! | file in `--out` | what |
//! |---|---|
//! | `optimize.json` | the command ([`crate::journal::Manifest`]) |
//! | `evaluations.jsonl` | the journal: one line per evaluation (resume) |
//! | `evaluations.csv` | every evaluation in the order the search asked for it: `case` (its number), the keys, every metric |
//! | `result.json` | the [`Report`] (what `--json` prints) |
//! | `search.png` | one objective: each feasible evaluation's objective and the best so far against the evaluation number; two: the feasible evaluations and the front |

use crate::error::OptimizeError;
use crate::journal::{Journal, MANIFEST_FORMAT, Manifest};
use crate::merit::{Scalar, Score, ideal_nadir, pareto_front};
use crate::problem::Problem;
use crate::search::{Ledger, SearchOptions, search};
use sandhopper_plot::{Line, LinePlot, Markers, line_plot};
use sandhopper_sweep::{CaseRow, FailureKind, evaluate, results_csv};
use serde::Serialize;
use std::cell::{Cell, RefCell};
use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};

pub const RESULT_JSON: &str = "result.json";
pub const EVALUATIONS_CSV: &str = "evaluations.csv";
pub const SEARCH_PNG: &str = "search.png";

/// How an optimisation runs.
#[derive(Debug, Clone, PartialEq)]
pub struct OptimizeOptions {
    pub budget: usize,
    pub seed: u64,
    /// Cases run at once (0: all cores).
    pub jobs: usize,
    /// The output directory (journal, CSV, plot, report).
    pub out: Option<PathBuf>,
}

/// What the progress callback is told after each batch.
#[derive(Debug, Clone, PartialEq)]
pub struct Progress {
    pub evaluations: usize,
    /// Evaluations taken from the journal so far.
    pub resumed: usize,
    pub batch: usize,
    pub feasible: usize,
}

/// One point of the front.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrontPoint {
    pub evaluation: usize,
    pub params: BTreeMap<String, f64>,
    pub objectives: BTreeMap<String, f64>,
}

/// The result of an optimisation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Report {
    pub scene: String,
    pub engine: String,
    pub sets: Vec<String>,
    pub params: Vec<(String, f64, f64)>,
    /// `METRIC:max` or `METRIC:min`.
    pub objectives: Vec<String>,
    pub constraints: Vec<String>,
    pub seed: u64,
    pub budget: usize,
    /// The best feasible evaluation's key values (two objectives: the front point of least
    /// equal-weight Chebyshev scalar).
    pub best: BTreeMap<String, f64>,
    /// The best evaluation's objective: a number (one objective) or `{metric: value}` (two).
    pub objective: serde_json::Value,
    /// The best evaluation's objective and constraint metrics.
    pub best_metrics: BTreeMap<String, f64>,
    pub best_evaluation: usize,
    /// Evaluations (distinct points) of the search.
    pub evaluations: usize,
    /// Of these, taken from the journal (not run again).
    pub resumed: usize,
    pub feasible: usize,
    pub failed: usize,
    /// Two objectives: the non-dominated feasible evaluations, by the first objective.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub front: Option<Vec<FrontPoint>>,
    /// `sandhopper run SCENE --set ...` for the best point.
    pub reproduce: String,
    #[serde(skip)]
    pub rows: Vec<CaseRow>,
    #[serde(skip)]
    pub keys: Vec<String>,
}

fn score(problem: &Problem, row: &CaseRow) -> Score {
    if row.failure.is_some() || !row.metrics.complete {
        return Score::Failed;
    }
    let mut costs = Vec::new();
    for o in &problem.objectives {
        match row.metric(&o.metric).filter(|v| !v.is_nan()) {
            Some(v) => costs.push(o.cost(v)),
            None => return Score::Failed,
        }
    }
    let mut violation = 0.0;
    for c in &problem.constraints {
        match row.metric(&c.metric) {
            Some(v) => violation += c.violation(v),
            None => return Score::Failed,
        }
    }
    Score::Evaluated { costs, violation }
}

/// Run the search on `problem` (see [`crate::search`]); `progress` is called after each batch.
pub fn optimize(
    problem: &Problem,
    opts: &OptimizeOptions,
    mut progress: impl FnMut(&Progress),
) -> Result<Report, OptimizeError> {
    if opts.budget == 0 {
        return Err(OptimizeError::flag("--budget", "0", "must be at least 1"));
    }
    let manifest = Manifest {
        format: MANIFEST_FORMAT.into(),
        scene: problem.scene_path.display().to_string(),
        scene_digest: match &opts.out {
            Some(_) => Some(sandhopper_sweep::digest::scene_file_digest(
                &problem.scene_path,
                &problem.sets,
            )?),
            None => None,
        },
        sets: problem.sets.clone(),
        params: problem
            .params
            .iter()
            .map(|p| (p.key.clone(), p.lo, p.hi))
            .collect(),
        objectives: problem.objectives.clone(),
        constraints: problem.constraints.clone(),
        engine: problem.engine.to_string(),
        seed: opts.seed,
    };
    let journal = match &opts.out {
        Some(dir) => Some(Journal::open(dir, &manifest)?),
        None => None,
    };
    let known: HashMap<Vec<String>, CaseRow> = journal
        .as_ref()
        .map(|j| {
            j.rows
                .iter()
                .map(|r| (r.values.clone(), r.clone()))
                .collect()
        })
        .unwrap_or_default();
    let journal = RefCell::new(journal);
    let rows: RefCell<Vec<CaseRow>> = RefCell::new(Vec::new());
    let resumed = Cell::new(0usize);
    let feasible = Cell::new(0usize);
    let batch = |xs: &[Vec<f64>]| -> Result<Vec<Score>, OptimizeError> {
        let start = rows.borrow().len();
        let mut out: Vec<Option<CaseRow>> = vec![None; xs.len()];
        let mut run: Vec<usize> = Vec::new();
        let mut scenes = Vec::new();
        for (i, x) in xs.iter().enumerate() {
            let values = problem.values(x);
            if let Some(r) = known.get(&values) {
                let mut r = r.clone();
                r.index = start + i;
                out[i] = Some(r);
                resumed.set(resumed.get() + 1);
                continue;
            }
            let ls = problem.scene_at(x).map_err(|e| OptimizeError::Case {
                assignment: problem.assignment(x),
                message: e.to_string(),
            })?;
            scenes.push(ls);
            run.push(i);
        }
        let outcomes = evaluate(&scenes, problem.engine, opts.jobs)?;
        let mut fresh = Vec::new();
        for (&i, outcome) in run.iter().zip(outcomes) {
            if let Err(e) = &outcome
                && e.failure.kind == FailureKind::Input
            {
                return Err(OptimizeError::Case {
                    assignment: problem.assignment(&xs[i]),
                    message: e.failure.message.clone(),
                });
            }
            let r = CaseRow::from_outcome(start + i, problem.values(&xs[i]), outcome);
            fresh.push(r.clone());
            out[i] = Some(r);
        }
        if let Some(j) = journal.borrow_mut().as_mut() {
            j.append(&fresh)?;
        }
        let done: Vec<CaseRow> = out.into_iter().flatten().collect();
        let scores: Vec<Score> = done.iter().map(|r| score(problem, r)).collect();
        feasible.set(feasible.get() + scores.iter().filter(|s| s.is_feasible()).count());
        rows.borrow_mut().extend(done);
        progress(&Progress {
            evaluations: rows.borrow().len(),
            resumed: resumed.get(),
            batch: xs.len(),
            feasible: feasible.get(),
        });
        Ok(scores)
    };
    let ledger = Ledger::new(opts.budget, Box::new(batch));
    let k = problem.params.len();
    search(
        &ledger,
        k,
        problem.objectives.len(),
        &SearchOptions {
            budget: opts.budget,
            seed: opts.seed,
        },
    )
    .map_err(|reason| OptimizeError::Optimiser { reason })?;
    if let Some(e) = ledger.take_error() {
        return Err(e);
    }
    let history = ledger.history();
    drop(ledger);
    let rows = rows.into_inner();
    let scores: Vec<Score> = history.iter().map(|(_, s)| s.clone()).collect();
    let report = summarise(problem, opts, &history, &scores, rows, resumed.get())?;
    if let Some(dir) = &opts.out {
        write_outputs(&report, problem, dir)?;
    }
    Ok(report)
}

fn summarise(
    problem: &Problem,
    opts: &OptimizeOptions,
    history: &[(Vec<f64>, Score)],
    scores: &[Score],
    rows: Vec<CaseRow>,
    resumed: usize,
) -> Result<Report, OptimizeError> {
    let n = history.len();
    for o in &problem.objectives {
        if !rows.iter().any(|r| r.metric(&o.metric).is_some()) {
            return Err(OptimizeError::Infeasible {
                flag: "--objective",
                reason: format!(
                    "no evaluation of {n} gave a value of `{}` (the {} engine does not compute it for this scene, or every case failed)",
                    o.metric, problem.engine
                ),
            });
        }
    }
    for c in &problem.constraints {
        if !rows.iter().any(|r| r.metric(&c.metric).is_some()) {
            return Err(OptimizeError::Infeasible {
                flag: "--constraint",
                reason: format!(
                    "{}: no evaluation of {n} gave a value of `{}` (the {} engine does not compute it for this scene)",
                    c.text(),
                    c.metric,
                    problem.engine
                ),
            });
        }
    }
    let failed = scores.iter().filter(|s| matches!(s, Score::Failed)).count();
    let feasible = scores.iter().filter(|s| s.is_feasible()).count();
    if feasible == 0 {
        if failed == n {
            let first = rows
                .iter()
                .find_map(|r| r.failure.as_ref().map(|f| f.message.clone()))
                .unwrap_or_default();
            return Err(OptimizeError::Infeasible {
                flag: "--param",
                reason: format!("all {n} evaluations failed (first: {first})"),
            });
        }
        let least = scores
            .iter()
            .enumerate()
            .filter_map(|(i, s)| match s {
                Score::Evaluated { violation, .. } => Some((i, *violation)),
                Score::Failed => None,
            })
            .min_by(|a, b| a.1.total_cmp(&b.1));
        let at = least
            .map(|(i, _)| {
                let vals: Vec<String> = problem
                    .constraints
                    .iter()
                    .map(|c| {
                        format!(
                            "{}={}",
                            c.metric,
                            rows[i].metric(&c.metric).unwrap_or(f64::NAN)
                        )
                    })
                    .collect();
                format!(
                    "; the least violating point ({}) has {}",
                    problem.assignment(&history[i].0),
                    vals.join(", ")
                )
            })
            .unwrap_or_default();
        let cs: Vec<String> = problem.constraints.iter().map(|c| c.text()).collect();
        return Err(OptimizeError::Infeasible {
            flag: "--constraint",
            reason: format!(
                "impossible within the budget: none of {n} evaluations meets {}{at}",
                cs.join(" and ")
            ),
        });
    }
    let (best_i, front) = if problem.objectives.len() == 1 {
        let s = Scalar::Single(0);
        let i = (0..n)
            .filter(|&i| scores[i].is_feasible())
            .min_by(|&a, &b| {
                s.merit(&scores[a])
                    .total_cmp(&s.merit(&scores[b]))
                    .then(a.cmp(&b))
            })
            .unwrap_or(0);
        (i, None)
    } else {
        let front = pareto_front(scores);
        let (ideal, nadir) = ideal_nadir(scores).unwrap_or((vec![0.0; 2], vec![1.0; 2]));
        let s = Scalar::Chebyshev {
            w: vec![0.5, 0.5],
            ideal,
            nadir,
        };
        let i = front
            .iter()
            .copied()
            .min_by(|&a, &b| {
                s.merit(&scores[a])
                    .total_cmp(&s.merit(&scores[b]))
                    .then(a.cmp(&b))
            })
            .unwrap_or(0);
        let points = front
            .iter()
            .map(|&j| FrontPoint {
                evaluation: j,
                params: params_map(problem, &history[j].0),
                objectives: problem
                    .objectives
                    .iter()
                    .map(|o| {
                        (
                            o.metric.clone(),
                            rows[j].metric(&o.metric).unwrap_or(f64::NAN),
                        )
                    })
                    .collect(),
            })
            .collect();
        (i, Some(points))
    };
    let x = &history[best_i].0;
    let objective = if problem.objectives.len() == 1 {
        serde_json::json!(rows[best_i].metric(&problem.objectives[0].metric))
    } else {
        serde_json::json!(
            problem
                .objectives
                .iter()
                .map(|o| (o.metric.clone(), rows[best_i].metric(&o.metric)))
                .collect::<BTreeMap<_, _>>()
        )
    };
    let best_metrics = problem
        .objectives
        .iter()
        .map(|o| &o.metric)
        .chain(problem.constraints.iter().map(|c| &c.metric))
        .filter_map(|m| rows[best_i].metric(m).map(|v| (m.clone(), v)))
        .collect();
    let reproduce = format!(
        "sandhopper run {} {}",
        problem.scene_path.display(),
        problem
            .overrides(x)
            .iter()
            .map(|s| format!("--set {s}"))
            .collect::<Vec<_>>()
            .join(" ")
    );
    Ok(Report {
        scene: problem.scene_path.display().to_string(),
        engine: problem.engine.to_string(),
        sets: problem.sets.clone(),
        params: problem
            .params
            .iter()
            .map(|p| (p.key.clone(), p.lo, p.hi))
            .collect(),
        objectives: problem
            .objectives
            .iter()
            .map(|o| format!("{}:{}", o.metric, o.sense()))
            .collect(),
        constraints: problem.constraints.iter().map(|c| c.text()).collect(),
        seed: opts.seed,
        budget: opts.budget,
        best: params_map(problem, x),
        objective,
        best_metrics,
        best_evaluation: best_i,
        evaluations: n,
        resumed,
        feasible,
        failed,
        front,
        reproduce,
        rows,
        keys: problem.keys(),
    })
}

fn params_map(problem: &Problem, x: &[f64]) -> BTreeMap<String, f64> {
    problem.keys().into_iter().zip(problem.theta(x)).collect()
}

fn out_err(what: &'static str, path: &Path, e: impl std::fmt::Display) -> OptimizeError {
    OptimizeError::Output {
        what,
        path: path.to_path_buf(),
        reason: e.to_string(),
    }
}

/// Write `evaluations.csv`, `result.json` and `search.png` in `dir`.
pub fn write_outputs(report: &Report, problem: &Problem, dir: &Path) -> Result<(), OptimizeError> {
    let csv = dir.join(EVALUATIONS_CSV);
    sandhopper_sim::output::write_atomic(&csv, results_csv(&report.keys, &report.rows).as_bytes())
        .map_err(|e| out_err("--out", &csv, e))?;
    let json = dir.join(RESULT_JSON);
    let text = serde_json::to_string_pretty(report).map_err(|e| out_err("--out", &json, e))?;
    sandhopper_sim::output::write_atomic(&json, format!("{text}\n").as_bytes())
        .map_err(|e| out_err("--out", &json, e))?;
    plot(report, problem, &dir.join(SEARCH_PNG))
}

/// The figure of the search (see the module docs).
pub fn plot(report: &Report, problem: &Problem, path: &Path) -> Result<(), OptimizeError> {
    let feasible: Vec<&CaseRow> = report
        .rows
        .iter()
        .filter(|r| score(problem, r).is_feasible())
        .collect();
    let o = &problem.objectives;
    let figure = if o.len() == 1 {
        let m = &o[0].metric;
        let pts: Vec<(f64, f64, f64)> = feasible
            .iter()
            .filter_map(|r| r.metric(m).map(|v| (r.index as f64, v, 0.0)))
            .filter(|p| p.1.is_finite())
            .collect();
        let mut best: Option<f64> = None;
        let line: Vec<(f64, f64)> = pts
            .iter()
            .map(|&(x, y, _)| {
                let b = match best {
                    None => y,
                    Some(b) if o[0].minimize => b.min(y),
                    Some(b) => b.max(y),
                };
                best = Some(b);
                (x, b)
            })
            .collect();
        LinePlot {
            title: format!("optimize {} ({}), {}", m, o[0].sense(), report.scene),
            x_label: "evaluation".into(),
            y_label: m.clone(),
            lines: vec![Line {
                name: "best so far".into(),
                points: line,
            }],
            markers: vec![Markers {
                name: "feasible evaluations".into(),
                points: pts,
            }],
            ..LinePlot::default()
        }
    } else {
        let (a, b) = (&o[0].metric, &o[1].metric);
        let pts: Vec<(f64, f64, f64)> = feasible
            .iter()
            .filter_map(|r| Some((r.metric(a)?, r.metric(b)?, 0.0)))
            .filter(|p| p.0.is_finite() && p.1.is_finite())
            .collect();
        let front: Vec<(f64, f64)> = report
            .front
            .iter()
            .flatten()
            .map(|f| (f.objectives[a], f.objectives[b]))
            .collect();
        LinePlot {
            title: format!("Pareto front, {}", report.scene),
            x_label: format!("{a} ({})", o[0].sense()),
            y_label: format!("{b} ({})", o[1].sense()),
            lines: vec![Line {
                name: "front".into(),
                points: front,
            }],
            markers: vec![Markers {
                name: "feasible evaluations".into(),
                points: pts,
            }],
            ..LinePlot::default()
        }
    };
    line_plot(path, &figure).map_err(|e| out_err("plot", path, e))
}
