//! `sweep` and `fit`: many cases of a scene through the sweep and fit crates (`sandhopper
//! sweep`, `sandhopper fit`), in case order whatever the number of threads.

use crate::errors;
use crate::scene::Scene;
use crate::values;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyFloat, PyString};
use sandhopper_fit::{FitOptions, Method, Problem, ProblemSpec, Progress};
use sandhopper_sweep::{self as sweep, CaseRow, Cell, Engine, Metrics, SweepPlan, Vary};
use std::path::PathBuf;

fn engine_of(name: &str) -> PyResult<Engine> {
    match name {
        "3d" => Ok(Engine::Sandbox),
        "reduced" => Ok(Engine::Reduced),
        other => Err(errors::input(format!(
            "engine `{other}`: allowed: 3d, reduced"
        ))),
    }
}

fn cell<'py>(py: Python<'py>, c: Cell) -> PyResult<Bound<'py, PyAny>> {
    Ok(match c {
        Cell::Number(v) => v.into_pyobject(py)?.into_any(),
        Cell::Missing => py.None().into_bound(py),
        Cell::Bool(b) => pyo3::types::PyBool::new(py, b).to_owned().into_any(),
        Cell::Text(t) => t.into_pyobject(py)?.into_any(),
    })
}

/// One varied key: a range or list as text (`"0.03:0.037:0.007"`, as `--vary` takes it), or a
/// list of Python values, each the key's value as it is (`crate::values`). Returns the plan's
/// entry and the values to show in the table.
fn vary_of<'py>(
    py: Python<'py>,
    key: &str,
    v: &Bound<'py, PyAny>,
) -> PyResult<(Vary, Vec<Bound<'py, PyAny>>)> {
    sweep::check_key("vary", key).map_err(|e| errors::sweep(&e))?;
    if let Ok(spec) = v.extract::<String>() {
        let vary = sweep::parse_vary(&format!("{key}={spec}")).map_err(|e| errors::sweep(&e))?;
        let shown = vary
            .values
            .iter()
            .map(|x| match x.parse::<f64>() {
                Ok(f) => PyFloat::new(py, f).into_any(),
                Err(_) => PyString::new(py, x).into_any(),
            })
            .collect();
        return Ok((vary, shown));
    }
    let items: Vec<Bound<'py, PyAny>> = match v.call_method0("tolist") {
        Ok(list) if v.hasattr("shape")? => list.try_iter()?.collect::<PyResult<_>>()?,
        _ => v
            .try_iter()
            .map_err(|_| {
                errors::input(format!(
                    "vary {key}: a list of values or a range \"START:STOP:STEP\""
                ))
            })?
            .collect::<PyResult<_>>()?,
    };
    if items.is_empty() {
        return Err(errors::input(format!("vary {key}: no values")));
    }
    let values = items
        .iter()
        .map(|x| values::value_text(key, x))
        .collect::<PyResult<Vec<String>>>()?;
    let vary = Vary {
        key: key.to_string(),
        spec: values.join(","),
        values,
    };
    Ok((vary, items))
}

/// The cases of `scene` with each `vary` (key, then a list or a range; the first varying
/// slowest), evaluated by `engine` on `jobs` threads (0: all cores). Returns the column names
/// (`case`, the varied keys, the metrics, `failure`) and one list of values per case.
#[pyfunction]
#[pyo3(signature = (scene, vary, jobs = 0, engine = "3d"))]
#[allow(clippy::type_complexity)]
pub fn sweep_raw<'py>(
    py: Python<'py>,
    scene: &Scene,
    vary: Vec<(String, Bound<'py, PyAny>)>,
    jobs: usize,
    engine: &str,
) -> PyResult<(Vec<String>, Vec<Vec<Bound<'py, PyAny>>>)> {
    let engine = engine_of(engine)?;
    if vary.is_empty() {
        return Err(errors::input(
            "vary: at least one key (e.g. {\"stepper.slope_deg\": [30, 60, 90]})",
        ));
    }
    let mut varies = Vec::with_capacity(vary.len());
    let mut shown = Vec::with_capacity(vary.len());
    for (key, v) in &vary {
        let key = key.trim();
        if let Some(set) = scene
            .sets
            .iter()
            .find(|s| s.split_once('=').map_or(s.as_str(), |(k, _)| k).trim() == key)
        {
            return Err(errors::input(format!(
                "vary {key}: the scene was loaded with set {set}; a key is either set or \
                 varied: load the scene without it, or vary another key"
            )));
        }
        let (vy, objs) = vary_of(py, key, v)?;
        varies.push(vy);
        shown.push(objs);
    }
    let keys: Vec<String> = varies.iter().map(|v| v.key.clone()).collect();
    let plan = SweepPlan::new(scene.path.clone(), varies, scene.sets.clone(), None)
        .map_err(|e| errors::sweep(&e))?
        .with_engine(engine);
    let outcomes = py
        .detach(|| sweep::evaluate_plan(&plan, engine, jobs))
        .map_err(|e| errors::sweep(&e))?;
    let mut columns = vec!["case".to_string()];
    columns.extend(keys);
    columns.extend(Metrics::names().iter().map(|s| s.to_string()));
    columns.push("failure".into());
    let mut rows = Vec::with_capacity(outcomes.len());
    for (index, outcome) in outcomes {
        let values = plan.values_of(index);
        let mut out: Vec<Bound<'py, PyAny>> = vec![index.into_pyobject(py)?.into_any()];
        for (k, text) in values.iter().enumerate() {
            let vy = &plan.varies[k];
            let at = vy.values.iter().position(|x| x == text).unwrap_or(0);
            out.push(match shown[k].get(at) {
                Some(o) => o.clone(),
                None => text.into_pyobject(py)?.into_any(),
            });
        }
        let row = CaseRow::from_outcome(index, values, outcome);
        for (_, c) in row.metrics.cells() {
            out.push(cell(py, c)?);
        }
        out.push(match &row.failure {
            Some(f) => f.message.clone().into_pyobject(py)?.into_any(),
            None => py.None().into_bound(py),
        });
        rows.push(out);
    }
    Ok((columns, rows))
}

/// Fit scene keys to measurements (`sandhopper fit`); returns the report as JSON (the text of
/// `fit --json`). See the stub for the arguments.
#[pyfunction]
#[pyo3(signature = (
    scene, fit, data = None, match_spec = None, measure = None, sd = None, unweighted = false,
    exclude = Vec::new(), engine = "3d", method = "lm", max_evals = None, loo = true, jobs = 0,
    progress = None,
))]
#[allow(clippy::too_many_arguments)]
pub fn fit_raw(
    py: Python<'_>,
    scene: &Scene,
    fit: Vec<String>,
    data: Option<PathBuf>,
    match_spec: Option<String>,
    measure: Option<String>,
    sd: Option<String>,
    unweighted: bool,
    exclude: Vec<String>,
    engine: &str,
    method: &str,
    max_evals: Option<usize>,
    loo: bool,
    jobs: usize,
    progress: Option<Py<PyAny>>,
) -> PyResult<String> {
    let spec = ProblemSpec {
        scene: scene.path.clone(),
        sets: scene.sets.clone(),
        fits: fit,
        data,
        match_spec,
        measure,
        sd,
        unweighted,
        exclude,
        engine: engine_of(engine)?,
    };
    let method = match method {
        "lm" => Method::LevenbergMarquardt,
        "nelder-mead" => Method::NelderMead,
        other => {
            return Err(errors::input(format!(
                "method `{other}`: allowed: lm, nelder-mead"
            )));
        }
    };
    let defaults = FitOptions::default();
    if max_evals == Some(0) {
        return Err(errors::input("max_evals must be > 0"));
    }
    let opts = FitOptions {
        method,
        max_evals: max_evals.unwrap_or(defaults.max_evals),
        loo,
        jobs,
        ..defaults
    };
    let problem = Problem::new(&spec).map_err(|e| errors::fit(&e))?;
    let report = py.detach(|| {
        sandhopper_fit::fit(&problem, &opts, |p: &Progress<'_>| {
            if let Some(cb) = &progress {
                Python::attach(|py| {
                    let d = PyDict::new(py);
                    let _ = d.set_item("phase", p.phase);
                    let _ = d.set_item("evaluations", p.evaluations);
                    let _ = d.set_item("cases", p.cases);
                    let _ = d.set_item("best_rms_m", p.best_rms_m);
                    let _ = d.set_item("best", p.best.to_vec());
                    if let Err(e) = cb.call1(py, (d,)) {
                        e.print(py);
                    }
                });
            }
        })
    });
    let report = report.map_err(|e| errors::fit(&e))?;
    serde_json::to_string(&report).map_err(|e| errors::other(&e))
}
