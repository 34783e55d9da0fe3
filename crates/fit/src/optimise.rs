//! The optimisers, both from crates, both in the bounded variables `u` of [`crate::spec`]:
//!
//! | method | crate | per iteration | stops when |
//! |---|---|---|---|
//! | [`Method::LevenbergMarquardt`] (default) | `levenberg-marquardt` 0.15 (MINPACK's `lmder`, trust region) | the residuals, and a forward-difference Jacobian of `k` points in one batch | MINPACK's `ftol` = `xtol` = `rtol`, or `max_evals` |
//! | [`Method::NelderMead`] | `argmin` 0.11 `NelderMead` | 1-2 points (a shrink: `k`), the first simplex of `k+1` points in one batch | the standard deviation of the simplex costs is below `tol_m2`, or the best cost improved by less than `rtol` (relative) over the last `5 (k+1)` iterations, or `max_evals` |
//!
//! **Why Levenberg-Marquardt is the default** (measured on Table 2, `--fit
//! medium.zeta=0.5:600 --exclude 20`, both engines, laws `rft` and `paper`): both methods reach
//! the same optimum (to 4 digits in zeta, the same rms), and Levenberg-Marquardt needs 3-4 times
//! fewer evaluations (fit and leave-one-out: 32-54 against 123-171), because a least-squares
//! problem with few parameters converges in a few Gauss-Newton steps, and its Jacobian points run
//! in one parallel batch. Nelder-Mead stays for problems where derivatives mislead: a rugged
//! objective (the elastic `paper` law's rise jumps with zeta), noisy steps, or a Jacobian point
//! that fails (Levenberg-Marquardt then stops at the best point so far, Nelder-Mead just sees
//! a high cost). With three parameters on the 3-D engine neither is clearly better (see the
//! README).
//!
//! Whatever the optimiser reports, the result is the best point it evaluated (its cost is
//! cached, so it is exact), with the optimiser's termination as a sentence.

use crate::error::FitError;
use crate::objective::{Evaluator, PENALTY_M, cost_of};
use argmin::core::{
    CostFunction, Executor, IterState, KV, Problem, Solver, State, TerminationReason,
    TerminationStatus,
};
use argmin::solver::neldermead::NelderMead;
use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt};
use nalgebra_lm::{DMatrix, DVector, Dyn, U1, VecStorage};
use serde::Serialize;
use std::cell::{Cell, RefCell};

/// Which optimiser (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
pub enum Method {
    #[serde(rename = "nelder-mead")]
    NelderMead,
    #[default]
    #[serde(rename = "lm")]
    LevenbergMarquardt,
}

impl Method {
    pub fn name(self) -> &'static str {
        match self {
            Method::NelderMead => "nelder-mead",
            Method::LevenbergMarquardt => "lm",
        }
    }
}

/// How a fit is run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitOptions {
    pub method: Method,
    /// Largest number of objective evaluations of one minimisation (the fit, and each
    /// leave-one-out refit).
    pub max_evals: usize,
    /// Nelder-Mead: stop when the standard deviation of the simplex costs is below this, m^2.
    pub tol_m2: f64,
    /// Relative tolerance (see the module docs).
    pub rtol: f64,
    /// Nelder-Mead: the first simplex's step in `u` (the leave-one-out refits use a fifth).
    pub simplex_step: f64,
    /// Run the leave-one-out refits.
    pub loo: bool,
    /// The relative tolerance of the leave-one-out refits (they start at the optimum and
    /// only need the prediction of one row).
    pub loo_rtol: f64,
    /// The budget of each leave-one-out refit.
    pub loo_max_evals: usize,
    /// Cases run at once (0: all cores).
    pub jobs: usize,
}

impl Default for FitOptions {
    fn default() -> Self {
        FitOptions {
            method: Method::LevenbergMarquardt,
            max_evals: 200,
            tol_m2: 1e-12,
            rtol: 1e-6,
            simplex_step: 0.5,
            loo: true,
            loo_rtol: 1e-3,
            loo_max_evals: 60,
            jobs: 0,
        }
    }
}

/// The result of one minimisation.
#[derive(Debug, Clone, PartialEq)]
pub struct Minimum {
    pub theta: Vec<f64>,
    pub cost_m2: f64,
    /// Objective evaluations of this minimisation (cached points included).
    pub evaluations: usize,
    pub converged: bool,
    pub termination: String,
}

/// One minimisation over some rows: the evaluations, the best point, the budget.
struct Phase<'a, 'p> {
    ev: &'a Evaluator<'p>,
    name: &'a str,
    rows: &'a [usize],
    weights: Vec<f64>,
    calls: Cell<usize>,
    budget: usize,
    best: RefCell<(f64, Vec<f64>)>,
    error: RefCell<Option<FitError>>,
}

impl Phase<'_, '_> {
    fn theta(&self, u: &[f64]) -> Vec<f64> {
        self.ev
            .problem
            .params
            .iter()
            .zip(u)
            .map(|(p, u)| p.theta(*u))
            .collect()
    }

    fn exhausted(&self) -> bool {
        self.calls.get() >= self.budget || self.error.borrow().is_some()
    }

    fn fail(&self, e: FitError) {
        self.error.borrow_mut().get_or_insert(e);
    }

    /// The residuals at `u` (`None` once the budget is spent or after an error).
    fn residuals(&self, u: &[f64]) -> Option<Vec<f64>> {
        if self.exhausted() {
            return None;
        }
        self.calls.set(self.calls.get() + 1);
        let theta = self.theta(u);
        let before = self.ev.failure_count();
        match self.ev.residuals(&theta, self.rows, &self.weights) {
            Ok(r) => {
                let c = cost_of(&r);
                let mut best = self.best.borrow_mut();
                if c < best.0 {
                    *best = (c, theta);
                }
                self.ev.report(self.name, best.0, &best.1, before);
                Some(r)
            }
            Err(e) => {
                self.fail(e);
                None
            }
        }
    }

    /// Evaluate several points in one batch (they are then cached).
    fn prefetch(&self, us: &[Vec<f64>]) {
        let thetas: Vec<Vec<f64>> = us.iter().map(|u| self.theta(u)).collect();
        let req: Vec<(&[f64], &[usize])> =
            thetas.iter().map(|t| (t.as_slice(), self.rows)).collect();
        if let Err(e) = self.ev.predict(&req) {
            self.fail(e);
        }
    }

    /// `d r_i / d u_j = sqrt(w_i) J_ij d theta_j / d u_j` (forward differences).
    fn jacobian_u(&self, u: &[f64]) -> Option<DMatrix<f64>> {
        if self.exhausted() {
            return None;
        }
        let theta = self.theta(u);
        self.calls.set(self.calls.get() + theta.len());
        let j = match self.ev.jacobian(&theta, self.rows, false) {
            Ok(j) => j?,
            Err(e) => {
                self.fail(e);
                return None;
            }
        };
        let params = &self.ev.problem.params;
        Some(DMatrix::from_fn(self.rows.len(), theta.len(), |i, k| {
            self.weights[i].sqrt() * j[i][k] * params[k].dtheta_du(theta[k])
        }))
    }
}

/// Minimise the cost over `rows` from `theta0` with `opts.method`; the first simplex's step
/// in `u` is `step`.
pub(crate) fn minimise(
    ev: &Evaluator<'_>,
    name: &str,
    rows: &[usize],
    theta0: &[f64],
    step: f64,
    opts: &FitOptions,
) -> Result<Minimum, FitError> {
    let params = &ev.problem.params;
    let u0: Vec<f64> = params
        .iter()
        .zip(theta0)
        .map(|(p, t)| p.u(p.start(*t)))
        .collect();
    let phase = Phase {
        ev,
        name,
        rows,
        weights: ev.problem.weights(rows),
        calls: Cell::new(0),
        budget: opts.max_evals.max(1),
        best: RefCell::new((f64::INFINITY, Vec::new())),
        error: RefCell::new(None),
    };
    let (converged, termination) = match opts.method {
        Method::NelderMead => nelder_mead(&phase, &u0, step, opts)?,
        Method::LevenbergMarquardt => levenberg_marquardt(&phase, &u0, opts),
    };
    if let Some(e) = phase.error.borrow_mut().take() {
        return Err(e);
    }
    let (cost_m2, theta) = phase.best.borrow().clone();
    // An optimum with a failed case (every point was infeasible) is an error.
    let pred = ev.predict(&[(&theta, rows)])?;
    if let Some((r, msg)) = rows
        .iter()
        .zip(pred.first().into_iter().flatten())
        .find_map(|(r, p)| match p {
            crate::objective::Prediction::Failed { message, kind } => {
                Some((*r, (message.clone(), *kind)))
            }
            _ => None,
        })
    {
        return Err(FitError::Case {
            assignment: ev.problem.assignment(&theta, r),
            message: format!(
                "no parameter vector tried by the fit ran every case; {}",
                msg.0
            ),
            kind: msg.1,
        });
    }
    debug_assert!(cost_m2 < PENALTY_M * PENALTY_M);
    let exhausted = phase.calls.get() >= phase.budget;
    Ok(Minimum {
        theta,
        cost_m2,
        evaluations: phase.calls.get(),
        converged: converged && !exhausted,
        termination: if exhausted && !converged {
            format!(
                "budget of {} evaluations reached (--max-evals)",
                phase.budget
            )
        } else {
            termination
        },
    })
}

struct NmCost<'b, 'a, 'p>(&'b Phase<'a, 'p>);

impl CostFunction for NmCost<'_, '_, '_> {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, u: &Vec<f64>) -> Result<f64, argmin::core::Error> {
        // Never an error: argmin's Nelder-Mead unwraps the costs of its first simplex.
        Ok(self.0.residuals(u).map_or(f64::INFINITY, |r| cost_of(&r)))
    }
}

type NmState = IterState<Vec<f64>, (), (), (), (), f64>;

/// Nelder-Mead with two more ways to stop: the budget, and a stall of the best cost.
struct Stoppable<'b, 'a, 'p> {
    inner: NelderMead<Vec<f64>, f64>,
    phase: &'b Phase<'a, 'p>,
    best: Vec<f64>,
    window: usize,
    rtol: f64,
}

impl<'b, 'a, 'p> Solver<NmCost<'b, 'a, 'p>, NmState> for Stoppable<'b, 'a, 'p> {
    fn name(&self) -> &str {
        "Nelder-Mead (argmin) with a budget and a stall test"
    }
    fn init(
        &mut self,
        problem: &mut Problem<NmCost<'b, 'a, 'p>>,
        state: NmState,
    ) -> Result<(NmState, Option<KV>), argmin::core::Error> {
        self.inner.init(problem, state)
    }
    fn next_iter(
        &mut self,
        problem: &mut Problem<NmCost<'b, 'a, 'p>>,
        state: NmState,
    ) -> Result<(NmState, Option<KV>), argmin::core::Error> {
        self.inner.next_iter(problem, state)
    }
    fn terminate(&mut self, state: &NmState) -> TerminationStatus {
        let inner = <NelderMead<Vec<f64>, f64> as Solver<NmCost<'b, 'a, 'p>, NmState>>::terminate(
            &mut self.inner,
            state,
        );
        if inner.terminated() {
            return inner;
        }
        if self.phase.exhausted() {
            return TerminationStatus::Terminated(TerminationReason::SolverExit(
                "budget or error".into(),
            ));
        }
        let c = state.get_best_cost();
        self.best.push(c);
        let n = self.best.len();
        if n > self.window && self.best[n - 1 - self.window] - c <= self.rtol * c.abs() {
            return TerminationStatus::Terminated(TerminationReason::SolverExit(format!(
                "best cost improved by less than {} (relative) in {} iterations",
                self.rtol, self.window
            )));
        }
        TerminationStatus::NotTerminated
    }
}

fn nelder_mead(
    phase: &Phase<'_, '_>,
    u0: &[f64],
    step: f64,
    opts: &FitOptions,
) -> Result<(bool, String), FitError> {
    let k = u0.len();
    let mut simplex = vec![u0.to_vec()];
    for j in 0..k {
        let mut u = u0.to_vec();
        u[j] += step;
        simplex.push(u);
    }
    phase.prefetch(&simplex);
    let bad = |e: argmin::core::Error| FitError::Optimiser {
        reason: e.to_string(),
    };
    let nm = NelderMead::new(simplex)
        .with_sd_tolerance(opts.tol_m2)
        .map_err(bad)?;
    let solver = Stoppable {
        inner: nm,
        phase,
        best: Vec::new(),
        window: 5 * (k + 1),
        rtol: opts.rtol,
    };
    let res = Executor::new(NmCost(phase), solver)
        .configure(|s| s.max_iters(opts.max_evals as u64))
        .run()
        .map_err(bad)?;
    let reason = res.state().get_termination_reason().cloned();
    Ok(match reason {
        Some(TerminationReason::SolverConverged) => (
            true,
            format!("simplex cost spread below {} m^2", opts.tol_m2),
        ),
        Some(TerminationReason::SolverExit(s)) if s.starts_with("best cost") => (true, s),
        Some(r) => (false, r.text().to_string()),
        None => (false, "not terminated".into()),
    })
}

struct LmProblem<'b, 'a, 'p> {
    phase: &'b Phase<'a, 'p>,
    u: DVector<f64>,
}

impl LeastSquaresProblem<f64, Dyn, Dyn> for LmProblem<'_, '_, '_> {
    type ResidualStorage = VecStorage<f64, Dyn, U1>;
    type JacobianStorage = VecStorage<f64, Dyn, Dyn>;
    type ParameterStorage = VecStorage<f64, Dyn, U1>;
    fn set_params(&mut self, x: &DVector<f64>) {
        self.u.copy_from(x);
    }
    fn params(&self) -> DVector<f64> {
        self.u.clone()
    }
    fn residuals(&self) -> Option<DVector<f64>> {
        self.phase
            .residuals(self.u.as_slice())
            .map(DVector::from_vec)
    }
    fn jacobian(&self) -> Option<DMatrix<f64>> {
        self.phase.jacobian_u(self.u.as_slice())
    }
}

fn levenberg_marquardt(phase: &Phase<'_, '_>, u0: &[f64], opts: &FitOptions) -> (bool, String) {
    let k = u0.len();
    let lm = LevenbergMarquardt::new()
        .with_ftol(opts.rtol)
        .with_xtol(opts.rtol)
        .with_patience((opts.max_evals / (k + 1)).max(1));
    let problem = LmProblem {
        phase,
        u: DVector::from_column_slice(u0),
    };
    let (_, report) = lm.minimize(problem);
    (
        report.termination.was_successful(),
        lm_termination_text(&report.termination, opts.rtol),
    )
}

/// Why Levenberg-Marquardt stopped, as a sentence (`rtol` is its ftol and xtol).
fn lm_termination_text(t: &levenberg_marquardt::TerminationReason, rtol: f64) -> String {
    use levenberg_marquardt::TerminationReason as T;
    match t {
        T::Converged {
            ftol: true,
            xtol: true,
        } => format!(
            "converged: the cost's relative decrease and the step's relative size both below {rtol} (--rtol)"
        ),
        T::Converged { ftol: true, .. } => {
            format!("converged: the cost's relative decrease below {rtol} (--rtol)")
        }
        T::Converged { .. } => {
            format!("converged: the step's relative size below {rtol} (--rtol)")
        }
        T::ResidualsZero => "converged: every residual is zero".into(),
        T::Orthogonal => {
            "converged: the residuals are orthogonal to every direction of the Jacobian".into()
        }
        T::LostPatience => "stopped: the evaluation budget (--max-evals) is spent".into(),
        T::NoImprovementPossible(what) => format!(
            "stopped: no further improvement possible at machine precision ({what}); raise --rtol"
        ),
        T::User(what) | T::Numerical(what) | T::WrongDimensions(what) => {
            format!("stopped: the residuals or the Jacobian could not be computed ({what})")
        }
        T::NoParameters => "stopped: no parameters to fit".into(),
        T::NoResiduals => "stopped: no rows to fit".into(),
    }
}
