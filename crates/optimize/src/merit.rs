//! What the search compares: each evaluated point's objective costs and constraint violation,
//! folded into one number per stage (the feasibility rule and the scalarisation), and the
//! Pareto front.
//!
//! **Feasibility rule** (Deb 2000, "An efficient constraint handling method for genetic
//! algorithms", as a static scalar the optimisers can compare): with `v` the sum of the
//! relative violations of the constraints ([`crate::spec::Constraint::violation`]),
//!
//! ```text
//! merit = s(f)                         feasible (v = 0): the stage's scalar of the objectives
//! merit = INFEASIBLE (1 + min(v, 1e200))   infeasible: ranked by violation alone
//! merit = FAILED                       the case failed (numerically, a panic) or a metric is missing
//! ```
//!
//! with `INFEASIBLE = 1e30` above any physical objective (a feasible point always beats an
//! infeasible one) and `FAILED = 1e300` above every infeasible one. The optimisers thus move
//! first towards less violation, and among feasible points by the objective.
//!
//! **Scalarisation** (two objectives): a stage with weights `w` minimises the augmented
//! Chebyshev (Tchebycheff) scalar of the normalised costs `g_i = (f_i - z_i) / (n_i - z_i)`
//! (`z` the ideal, `n` the nadir of the feasible points of the two single-objective stages):
//! `s = max_i w_i g_i + 1e-3 sum_i g_i`. Unlike a weighted sum it reaches points on concave
//! parts of the front. A single objective is its own scalar (`s = f`).

/// The merit of an infeasible point with zero violation (see the module docs).
pub const INFEASIBLE: f64 = 1e30;
/// The merit of a failed case.
pub const FAILED: f64 = 1e300;

/// One evaluated point as the search sees it.
#[derive(Debug, Clone, PartialEq)]
pub enum Score {
    /// The costs of the objectives (lower is better) and the total relative violation.
    Evaluated { costs: Vec<f64>, violation: f64 },
    /// The case failed or a needed metric is missing.
    Failed,
}

impl Score {
    pub fn is_feasible(&self) -> bool {
        matches!(self, Score::Evaluated { violation, .. } if *violation == 0.0)
    }

    /// The costs of a feasible point.
    pub fn feasible_costs(&self) -> Option<&[f64]> {
        match self {
            Score::Evaluated { costs, violation } if *violation == 0.0 => Some(costs),
            _ => None,
        }
    }
}

/// How one stage folds the objective costs into one number.
#[derive(Debug, Clone, PartialEq)]
pub enum Scalar {
    /// The cost of objective `i` alone.
    Single(usize),
    /// The augmented Chebyshev scalar with weights `w`, ideal `z` and nadir `n`.
    Chebyshev {
        w: Vec<f64>,
        ideal: Vec<f64>,
        nadir: Vec<f64>,
    },
}

impl Scalar {
    /// The stage's scalar of feasible costs.
    pub fn of(&self, costs: &[f64]) -> f64 {
        match self {
            Scalar::Single(i) => costs[*i],
            Scalar::Chebyshev { w, ideal, nadir } => {
                let g = |i: usize| {
                    let span = nadir[i] - ideal[i];
                    let span = if span > 0.0 { span } else { 1.0 };
                    (costs[i] - ideal[i]) / span
                };
                let n = costs.len();
                let max = (0..n)
                    .map(|i| w[i] * g(i))
                    .fold(f64::NEG_INFINITY, f64::max);
                max + 1e-3 * (0..n).map(g).sum::<f64>()
            }
        }
    }

    /// The merit of a point (the feasibility rule of the module docs).
    pub fn merit(&self, s: &Score) -> f64 {
        match s {
            Score::Failed => FAILED,
            Score::Evaluated { costs, violation } if *violation == 0.0 => {
                let m = self.of(costs);
                if m.is_nan() { FAILED } else { m }
            }
            Score::Evaluated { violation, .. } => INFEASIBLE * (1.0 + violation.min(1e200)),
        }
    }
}

/// The ideal (least) and nadir (largest) cost of each objective over the feasible points;
/// `None` when none is feasible.
pub fn ideal_nadir(scores: &[Score]) -> Option<(Vec<f64>, Vec<f64>)> {
    let mut out: Option<(Vec<f64>, Vec<f64>)> = None;
    for c in scores.iter().filter_map(Score::feasible_costs) {
        match &mut out {
            None => out = Some((c.to_vec(), c.to_vec())),
            Some((z, n)) => {
                for i in 0..c.len() {
                    z[i] = z[i].min(c[i]);
                    n[i] = n[i].max(c[i]);
                }
            }
        }
    }
    out
}

/// Whether costs `a` dominate `b` (no worse in all, better in one).
pub fn dominates(a: &[f64], b: &[f64]) -> bool {
    a.iter().zip(b).all(|(x, y)| x <= y) && a.iter().zip(b).any(|(x, y)| x < y)
}

/// The indices of the non-dominated feasible points, sorted by the first cost (then the
/// index); of equal cost vectors the first evaluated is kept.
pub fn pareto_front(scores: &[Score]) -> Vec<usize> {
    let feasible: Vec<(usize, &[f64])> = scores
        .iter()
        .enumerate()
        .filter_map(|(i, s)| s.feasible_costs().map(|c| (i, c)))
        .filter(|(_, c)| c.iter().all(|x| x.is_finite()))
        .collect();
    let mut front: Vec<(usize, &[f64])> = feasible
        .iter()
        .filter(|(i, c)| {
            !feasible
                .iter()
                .any(|(j, d)| dominates(d, c) || (d == c && j < i))
        })
        .copied()
        .collect();
    front.sort_by(|a, b| a.1[0].total_cmp(&b.1[0]).then(a.0.cmp(&b.0)));
    front.into_iter().map(|(i, _)| i).collect()
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used)]
    use super::*;

    fn ev(costs: &[f64], violation: f64) -> Score {
        Score::Evaluated {
            costs: costs.to_vec(),
            violation,
        }
    }

    /// Feasible beats infeasible beats failed; infeasible points rank by violation.
    #[test]
    fn feasibility_rule_orders_points() {
        let s = Scalar::Single(0);
        let feasible_bad = s.merit(&ev(&[1e20], 0.0));
        let slightly = s.merit(&ev(&[-1e20], 1e-9));
        let very = s.merit(&ev(&[-1e20], 3.0));
        let failed = s.merit(&Score::Failed);
        assert!(feasible_bad < slightly && slightly < very && very < failed);
        assert_eq!(s.merit(&ev(&[f64::NAN], 0.0)), FAILED);
    }

    /// On the front of f1 = x^2, f2 = (x - 1)^2 (x in [0, 1]), the Chebyshev scalar with
    /// weights (w, 1 - w), ideal 0 and nadir 1 is least where w x^2 = (1 - w)(1 - x)^2, i.e.
    /// x = sqrt(1 - w) / (sqrt(w) + sqrt(1 - w)) (the 1e-3 augmentation moves it by < 1e-3).
    #[test]
    fn chebyshev_reaches_the_weighted_point() {
        for w in [0.25, 0.5, 0.75] {
            let s = Scalar::Chebyshev {
                w: vec![w, 1.0 - w],
                ideal: vec![0.0, 0.0],
                nadir: vec![1.0, 1.0],
            };
            let best = (0..=100_000)
                .map(|k| k as f64 / 100_000.0)
                .min_by(|a, b| {
                    s.of(&[a * a, (a - 1.0).powi(2)])
                        .total_cmp(&s.of(&[b * b, (b - 1.0).powi(2)]))
                })
                .unwrap();
            let want = (1.0 - w).sqrt() / (w.sqrt() + (1.0 - w).sqrt());
            assert!((best - want).abs() < 2e-3, "w {w}: {best} vs {want}");
        }
    }

    #[test]
    fn front_is_the_non_dominated_feasible_set() {
        let scores = vec![
            ev(&[1.0, 5.0], 0.0), // 0: front
            ev(&[2.0, 2.0], 0.0), // 1: front
            ev(&[3.0, 3.0], 0.0), // 2: dominated by 1
            ev(&[0.5, 0.5], 0.1), // 3: infeasible
            Score::Failed,        // 4
            ev(&[5.0, 1.0], 0.0), // 5: front
            ev(&[2.0, 2.0], 0.0), // 6: equal to 1, later
        ];
        assert_eq!(pareto_front(&scores), vec![0, 1, 5]);
        let (z, n) = ideal_nadir(&scores).unwrap();
        assert_eq!((z, n), (vec![1.0, 1.0], vec![5.0, 5.0]));
        assert!(ideal_nadir(&[Score::Failed]).is_none());
    }
}
