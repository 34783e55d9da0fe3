//! The search: argmin's particle swarm (global stage) and Nelder-Mead (local polish) in the
//! unit cube of the parameters (`x_j = (theta_j - lo_j) / (hi_j - lo_j)`), with every swarm
//! generation evaluated as one batch.
//!
//! **Why these.** Both are derivative-free and kept in a crate the workspace already builds
//! (argmin 0.11, which `fit` uses for Nelder-Mead), so the search adds one small crate
//! (`rand_xoshiro`, already in argmin's tree) and no new solver code. The particle swarm is
//! SPSO 2011 (Zambrano-Bigiarini et al. 2013: inertia `1/(2 ln 2)`, both accelerations
//! `0.5 + ln 2`, positions clamped to the box); its generation loop calls the cost function's
//! `bulk_cost` with all particles at once, which [`Ledger`] answers with one parallel batch
//! of cases (the sweep crate's `evaluate`). A CMA-ES crate would batch generations too, and
//! adapts its sampling better on long narrow valleys; it would be a new solver dependency
//! (not evaluated here), while for the few (1-6) keys of a foot a swarm of 4-20 particles is
//! a sound global stage and argmin is already kept and reviewed in the workspace.
//! Nelder-Mead then polishes the best point: its steps depend on each other (reflect, then
//! expand or contract), so it evaluates one point at a time (the first simplex is one batch);
//! it gets the last ~30 % of the budget.
//!
//! **Budget.** One objective: swarm size `S = clamp(B/8, max(4, k+2), 20)` (at most `B`),
//! `G = max(1, floor(0.7 B / S))` generations (the first is the random start), then
//! Nelder-Mead from the best point with a first simplex of steps 0.1 (towards the inside) until
//! the budget is spent or the best merit improved by less than 1e-9 (relative) over
//! `5 (k + 1)` iterations. Points outside the box (Nelder-Mead's reflections) are evaluated at
//! their projection onto the box, with the merit raised by `d (1 + |merit|)`, `d` the
//! distance to the box, which leads the simplex back inside. An evaluation is a distinct point:
//! a point asked for again costs nothing.
//!
//! **Two objectives**: five scalarised stages of `B/5` evaluations each (the remainder to
//! the last), each a swarm and a polish as above: objective 1 alone, objective 2 alone, then
//! the augmented Chebyshev scalar ([`crate::merit`]) with weights (0.75, 0.25), (0.5, 0.5),
//! (0.25, 0.75), normalised by the ideal and nadir of the feasible points found by the first
//! two. The front is the non-dominated feasible set of all evaluations (not an NSGA archive).
//!
//! **Deterministic.** The swarm's generator is `Xoshiro256PlusPlus` seeded with
//! `seed + stage * 0x9E3779B97F4A7C15`; everything runs on the calling thread except the
//! cases, which come back in order for any number of threads; so the same seed gives the same
//! points, bit for bit.

use crate::merit::{Scalar, Score, ideal_nadir};
use argmin::core::{
    CostFunction, Error as ArgminError, Executor, IterState, KV, Problem, Solver, SyncAlias,
    TerminationReason, TerminationStatus,
};
use argmin::solver::neldermead::NelderMead;
use argmin::solver::particleswarm::ParticleSwarm;
use rand_xoshiro::Xoshiro256PlusPlus;
use rand_xoshiro::rand_core::SeedableRng;
use std::cell::RefCell;
use std::collections::HashMap;
use std::fmt;

/// A batch of fresh points (unit coordinates) to scores, in order.
pub type BatchFn<'f, E> = dyn FnMut(&[Vec<f64>]) -> Result<Vec<Score>, E> + 'f;

/// The evaluations of a search: the batch function behind a cache and a budget, every
/// evaluation in the order asked for, and the first error (which stops the search).
pub struct Ledger<'f, E> {
    batch: RefCell<Box<BatchFn<'f, E>>>,
    budget: usize,
    seen: RefCell<HashMap<Vec<u64>, usize>>,
    history: RefCell<Vec<(Vec<f64>, Score)>>,
    error: RefCell<Option<E>>,
}

impl<E> fmt::Debug for Ledger<'_, E> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Ledger")
            .field("budget", &self.budget)
            .field("used", &self.used())
            .finish()
    }
}

fn key(x: &[f64]) -> Vec<u64> {
    x.iter().map(|v| v.to_bits()).collect()
}

impl<'f, E> Ledger<'f, E> {
    pub fn new(budget: usize, batch: Box<BatchFn<'f, E>>) -> Self {
        Ledger {
            batch: RefCell::new(batch),
            budget,
            seen: RefCell::new(HashMap::new()),
            history: RefCell::new(Vec::new()),
            error: RefCell::new(None),
        }
    }

    /// Distinct points evaluated.
    pub fn used(&self) -> usize {
        self.history.borrow().len()
    }

    pub fn exhausted(&self) -> bool {
        self.used() >= self.budget || self.error.borrow().is_some()
    }

    /// The scores of `xs`: the new distinct points (up to the budget) in one batch, the others
    /// from the cache; `None` for a point past the budget or after an error.
    pub fn score(&self, xs: &[Vec<f64>]) -> Vec<Option<Score>> {
        let mut fresh: Vec<Vec<f64>> = Vec::new();
        {
            let seen = self.seen.borrow();
            for x in xs {
                let k = key(x);
                if !seen.contains_key(&k)
                    && !fresh.iter().any(|f| key(f) == k)
                    && self.used() + fresh.len() < self.budget
                {
                    fresh.push(x.clone());
                }
            }
        }
        if !fresh.is_empty() && self.error.borrow().is_none() {
            let r = (self.batch.borrow_mut())(&fresh);
            match r {
                Ok(scores) => {
                    let mut h = self.history.borrow_mut();
                    let mut seen = self.seen.borrow_mut();
                    for (x, s) in fresh.into_iter().zip(scores) {
                        seen.insert(key(&x), h.len());
                        h.push((x, s));
                    }
                }
                Err(e) => *self.error.borrow_mut() = Some(e),
            }
        }
        let seen = self.seen.borrow();
        let h = self.history.borrow();
        xs.iter()
            .map(|x| seen.get(&key(x)).map(|&i| h[i].1.clone()))
            .collect()
    }

    /// Every evaluation so far, in order.
    pub fn history(&self) -> Vec<(Vec<f64>, Score)> {
        self.history.borrow().clone()
    }

    /// The first error of the batch function.
    pub fn take_error(&self) -> Option<E> {
        self.error.borrow_mut().take()
    }

    /// The evaluation of least merit under `scalar` (the first of equals).
    pub fn best(&self, scalar: &Scalar) -> Option<usize> {
        let h = self.history.borrow();
        let mut best: Option<(usize, f64)> = None;
        for (i, (_, s)) in h.iter().enumerate() {
            let m = scalar.merit(s);
            if best.is_none_or(|(_, b)| m < b) {
                best = Some((i, m));
            }
        }
        best.map(|(i, _)| i)
    }
}

/// The search's settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SearchOptions {
    /// Most evaluations (distinct points).
    pub budget: usize,
    pub seed: u64,
}

/// One stage's cost: the merit of a point under the stage's scalar.
struct StageCost<'l, 'f, E> {
    ledger: &'l Ledger<'f, E>,
    scalar: &'l Scalar,
}

impl<E> StageCost<'_, '_, E> {
    fn merits(&self, xs: &[Vec<f64>]) -> Vec<f64> {
        let proj: Vec<Vec<f64>> = xs
            .iter()
            .map(|x| x.iter().map(|v| v.clamp(0.0, 1.0)).collect())
            .collect();
        let scores = self.ledger.score(&proj);
        xs.iter()
            .zip(&proj)
            .zip(scores)
            .map(|((x, p), s)| {
                let Some(s) = s else {
                    return f64::INFINITY;
                };
                let m = self.scalar.merit(&s);
                let d = x
                    .iter()
                    .zip(p)
                    .map(|(a, b)| (a - b) * (a - b))
                    .sum::<f64>()
                    .sqrt();
                if d > 0.0 { m + d * (1.0 + m.abs()) } else { m }
            })
            .collect()
    }
}

impl<E> CostFunction for StageCost<'_, '_, E> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, x: &Vec<f64>) -> Result<f64, ArgminError> {
        Ok(self.merits(std::slice::from_ref(x))[0])
    }

    /// The whole generation in one batch.
    fn bulk_cost<P>(&self, params: &[P]) -> Result<Vec<f64>, ArgminError>
    where
        P: std::borrow::Borrow<Vec<f64>> + SyncAlias,
        f64: argmin::core::SendAlias,
        Self: SyncAlias,
    {
        let xs: Vec<Vec<f64>> = params.iter().map(|p| p.borrow().clone()).collect();
        Ok(self.merits(&xs))
    }
}

type NmState = IterState<Vec<f64>, (), (), (), (), f64>;

/// Nelder-Mead that also stops at the stage's end and on a stall of the best merit.
struct Polish<'l, 'f, E> {
    inner: NelderMead<Vec<f64>, f64>,
    ledger: &'l Ledger<'f, E>,
    end: usize,
    best: Vec<f64>,
    window: usize,
}

impl<'l, 'f, E> Solver<StageCost<'l, 'f, E>, NmState> for Polish<'l, 'f, E> {
    fn name(&self) -> &str {
        "Nelder-Mead (argmin) with a budget and a stall test"
    }
    fn init(
        &mut self,
        problem: &mut Problem<StageCost<'l, 'f, E>>,
        state: NmState,
    ) -> Result<(NmState, Option<KV>), ArgminError> {
        self.inner.init(problem, state)
    }
    fn next_iter(
        &mut self,
        problem: &mut Problem<StageCost<'l, 'f, E>>,
        state: NmState,
    ) -> Result<(NmState, Option<KV>), ArgminError> {
        self.inner.next_iter(problem, state)
    }
    fn terminate(&mut self, state: &NmState) -> TerminationStatus {
        let inner = <NelderMead<Vec<f64>, f64> as Solver<StageCost<'l, 'f, E>, NmState>>::terminate(
            &mut self.inner,
            state,
        );
        if inner.terminated() {
            return inner;
        }
        if self.ledger.exhausted() || self.ledger.used() >= self.end {
            return TerminationStatus::Terminated(TerminationReason::SolverExit("budget".into()));
        }
        let c = state.get_best_cost();
        self.best.push(c);
        let n = self.best.len();
        if n > self.window && self.best[n - 1 - self.window] - c <= 1e-9 * c.abs() {
            return TerminationStatus::Terminated(TerminationReason::SolverExit("stall".into()));
        }
        TerminationStatus::NotTerminated
    }
}

fn optimiser_error(e: ArgminError) -> String {
    e.to_string()
}

/// One stage: a swarm over `budget` evaluations' worth of generations, then a polish until the
/// stage has used `budget` evaluations. Errors are argmin's own (a usage error).
fn stage<E>(
    ledger: &Ledger<'_, E>,
    k: usize,
    scalar: &Scalar,
    budget: usize,
    seed: u64,
) -> Result<(), String> {
    if budget == 0 || ledger.exhausted() {
        return Ok(());
    }
    let end = ledger.used() + budget;
    let s = (budget / 8).clamp(4.max(k + 2), 20).min(budget);
    let g = ((7 * budget) / (10 * s)).max(1);
    let pso: ParticleSwarm<Vec<f64>, f64, Xoshiro256PlusPlus> =
        ParticleSwarm::new((vec![0.0; k], vec![1.0; k]), s)
            .with_rng_generator(Xoshiro256PlusPlus::seed_from_u64(seed));
    Executor::new(StageCost { ledger, scalar }, pso)
        .configure(|st| st.max_iters(g as u64 - 1))
        .run()
        .map_err(optimiser_error)?;
    if ledger.exhausted() || ledger.used() >= end {
        return Ok(());
    }
    let Some(b) = ledger.best(scalar) else {
        return Ok(());
    };
    let x0 = ledger.history()[b].0.clone();
    let mut simplex = vec![x0.clone()];
    for j in 0..k {
        let mut x = x0.clone();
        x[j] += if x[j] + 0.1 <= 1.0 { 0.1 } else { -0.1 };
        simplex.push(x);
    }
    let cost = StageCost { ledger, scalar };
    cost.merits(&simplex);
    let nm = NelderMead::new(simplex)
        .with_sd_tolerance(0.0)
        .map_err(optimiser_error)?;
    let polish = Polish {
        inner: nm,
        ledger,
        end,
        best: Vec::new(),
        window: 5 * (k + 1),
    };
    Executor::new(cost, polish)
        .configure(|st| st.max_iters(budget as u64))
        .run()
        .map_err(optimiser_error)?;
    Ok(())
}

/// Run the search over `k` parameters and `objectives` (1 or 2) objectives on `ledger` (see
/// the module docs). The result is the ledger's history; an error is argmin's (a bug) or the
/// batch function's (in the ledger).
pub fn search<E>(
    ledger: &Ledger<'_, E>,
    k: usize,
    objectives: usize,
    opts: &SearchOptions,
) -> Result<(), String> {
    let seed_of = |stage: u64| {
        opts.seed
            .wrapping_add(stage.wrapping_mul(0x9E37_79B9_7F4A_7C15))
    };
    if objectives <= 1 {
        return stage(ledger, k, &Scalar::Single(0), opts.budget, seed_of(0));
    }
    let weights = [0.75, 0.5, 0.25];
    let stages = 2 + weights.len();
    let share = |done: usize| {
        let left = opts.budget.saturating_sub(ledger.used());
        left / (stages - done)
    };
    for i in 0..2 {
        stage(ledger, k, &Scalar::Single(i), share(i), seed_of(i as u64))?;
    }
    let scores: Vec<Score> = ledger.history().into_iter().map(|(_, s)| s).collect();
    let (ideal, nadir) = ideal_nadir(&scores).unwrap_or((vec![0.0; 2], vec![1.0; 2]));
    for (j, w) in weights.iter().enumerate() {
        let scalar = Scalar::Chebyshev {
            w: vec![*w, 1.0 - w],
            ideal: ideal.clone(),
            nadir: nadir.clone(),
        };
        let done = 2 + j;
        stage(ledger, k, &scalar, share(done), seed_of(done as u64))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used)]
    use super::*;
    use crate::merit::pareto_front;

    fn run(
        budget: usize,
        seed: u64,
        objectives: usize,
        f: impl Fn(&[f64]) -> Score + 'static,
        k: usize,
    ) -> Vec<(Vec<f64>, Score)> {
        let ledger: Ledger<'_, ()> = Ledger::new(
            budget,
            Box::new(move |xs: &[Vec<f64>]| Ok(xs.iter().map(|x| f(x)).collect())),
        );
        search(&ledger, k, objectives, &SearchOptions { budget, seed }).unwrap();
        ledger.history()
    }

    fn single(c: f64) -> Score {
        Score::Evaluated {
            costs: vec![c],
            violation: 0.0,
        }
    }

    fn best_of(h: &[(Vec<f64>, Score)]) -> Vec<f64> {
        let s = Scalar::Single(0);
        h.iter()
            .min_by(|a, b| s.merit(&a.1).total_cmp(&s.merit(&b.1)))
            .unwrap()
            .0
            .clone()
    }

    /// A quadratic bowl with its minimum at (0.3, 0.7), condition number 10: found to 1e-3
    /// within 200 evaluations, never more than the budget, the same bits for the same seed.
    #[test]
    fn finds_the_minimum_of_a_bowl_within_the_budget() {
        let bowl = |x: &[f64]| single((x[0] - 0.3).powi(2) + 10.0 * (x[1] - 0.7).powi(2));
        let h = run(200, 7, 1, bowl, 2);
        assert!(h.len() <= 200, "{}", h.len());
        let b = best_of(&h);
        assert!(
            (b[0] - 0.3).abs() < 1e-3 && (b[1] - 0.7).abs() < 1e-3,
            "{b:?}"
        );
        let again = run(200, 7, 1, bowl, 2);
        assert_eq!(h, again);
        let other = run(200, 8, 1, bowl, 2);
        assert_ne!(h[0].0, other[0].0, "the seed changes the swarm");
    }

    /// A minimum on the boundary of the box (x = 0 in the first key) is reached, and the
    /// budget is a hard cap even when it is tiny.
    #[test]
    fn boundary_minimum_and_small_budgets() {
        let ramp = |x: &[f64]| single(x[0] + (x[1] - 0.5).powi(2));
        let b = best_of(&run(120, 1, 1, ramp, 2));
        assert!(b[0] < 1e-3 && (b[1] - 0.5).abs() < 2e-2, "{b:?}");
        for budget in [1, 3, 7] {
            assert_eq!(run(budget, 1, 1, ramp, 2).len(), budget);
        }
    }

    /// Minimise x subject to x >= 0.4 (violation (0.4 - x)/0.4): the optimum is on the
    /// constraint, approached from the feasible side.
    #[test]
    fn constrained_minimum_is_on_the_constraint() {
        let f = |x: &[f64]| Score::Evaluated {
            costs: vec![x[0]],
            violation: ((0.4 - x[0]) / 0.4).max(0.0),
        };
        let h = run(80, 3, 1, f, 1);
        let b = best_of(&h);
        assert!(b[0] >= 0.4 && b[0] - 0.4 < 1e-3, "{b:?}");
    }

    /// f1 = u^2, f2 = (u - 1)^2 with u = 3x - 1 in [-1, 2]: the front is u in [0, 1]. Every
    /// front point lies there, and the five stages spread it over most of that interval.
    #[test]
    fn two_objectives_give_the_front() {
        let f = |x: &[f64]| {
            let u = 3.0 * x[0] - 1.0;
            Score::Evaluated {
                costs: vec![u * u, (u - 1.0).powi(2)],
                violation: 0.0,
            }
        };
        let h = run(150, 5, 2, f, 1);
        assert!(h.len() <= 150);
        let scores: Vec<Score> = h.iter().map(|(_, s)| s.clone()).collect();
        let front = pareto_front(&scores);
        let us: Vec<f64> = front.iter().map(|&i| 3.0 * h[i].0[0] - 1.0).collect();
        assert!(us.len() >= 5, "{us:?}");
        assert!(
            us.iter().all(|u| (-1e-9..=1.0 + 1e-9).contains(u)),
            "{us:?}"
        );
        let lo = us.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = us.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        assert!(lo < 0.05 && hi > 0.95, "front spans [{lo}, {hi}]");
    }

    /// An error of the batch function stops the search and is kept.
    #[test]
    fn batch_errors_stop_the_search() {
        let ledger: Ledger<'_, String> =
            Ledger::new(50, Box::new(|_xs: &[Vec<f64>]| Err("boom".to_string())));
        search(
            &ledger,
            2,
            1,
            &SearchOptions {
                budget: 50,
                seed: 0,
            },
        )
        .unwrap();
        assert_eq!(ledger.used(), 0);
        assert_eq!(ledger.take_error().as_deref(), Some("boom"));
    }
}
