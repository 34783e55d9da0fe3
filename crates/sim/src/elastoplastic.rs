//! Elasto-plastic RFT (EP-RFT): the resistive laws with elastic unloading
//! (`medium.recoverable_fraction = r`; design study in
//! `docs/physics/elastoplastic-study.md`, sections 3, 6 and 8).
//!
//! Quasi-static RFT (Li et al. 2013) is perfectly plastic: all the work a body does against the
//! sand is lost. Real sand gives some of it back when the load is removed. The structure used
//! here is the one of "Elastic resistive force theory" (Yilmaz, Douglas, Perron & Kamrin, Soft
//! Matter 2026): an elastic domain inside the RFT yield stress, with plastic flow by RFT at
//! yield. The elastic line is tied to the work actually stored, not to a stiffness, so that it
//! can never give back more than it took (physics.md section 5: the sand is passive).
//!
//! **State, per body** (the study's per-element state collapsed to the body, along its
//! direction of loading; exact for the guided hops, which only translate):
//!
//! | symbol | meaning | unit |
//! |---|---|---|
//! | `W` | work stored by loading, `sum -F . dx` over the plastic loading steps | J |
//! | `E` | recoverable energy left in the elastic branch (`r W` at the peak) | J |
//! | `F_m` | sand force at the last plastic point (its direction `u = F_m / |F_m|` is the loading direction) | N (vector) |
//! | `x_m` | body centre of mass at the last plastic point | m (vector) |
//! | `K` | unloading stiffness `|F_m|^2 / (2 E)`, set at the peak | N/m |
//!
//! **Branches.** With the retreat `s = (x - x_m) . u` (how far the body has moved back out
//! along the force that loaded it) and `delta = 2 r W / |F_m| = |F_m| / K`:
//!
//! * *Plastic* (no store, or beyond the peak, `s < 0`, or at it, `s = 0`, moving in,
//!   `v . u < 0`): the sand force is exactly
//!   the resistive RFT law (the implicit motor caps of [`crate::coupling`], unchanged). A step
//!   whose sand force `F` (what acted: motor impulses over `dt` plus the explicit part) pushes
//!   the body out of the sand (`F_z > 0`) and resisted its displacement loads the sand:
//!   `dW = -F . dx > 0`, `E += r dW`, `x_m = x`, `K = |F_m|^2 / (2 E)`, with `F_m` along the
//!   force that acted and as large as the RFT resistance of the step's motion along it (the
//!   yield force: the force that acted is smaller in the step where the motor stops the body,
//!   and would leave a longer, softer line holding the same energy; the direction is the acted
//!   force's because RFT's direction is ill-defined for a body nearly at rest).
//! * *Elastic* (`0 < s < delta`, or at the peak and not moving in): an explicit force along
//!   the loading direction replaces the translational RFT,
//!
//!   ```text
//!   F = F_m (1 - s / delta) = u sqrt(2 K E),        0 <= s < delta,
//!   ```
//!
//!   the two forms being equal on the line `E = K (delta - s)^2 / 2`. The branch is integrated
//!   in its energy form: every step `E -= F dt . (v_0 + v_1) / 2` (the same measure as the
//!   books, [`crate::run::books`]), so the work given back over the whole branch is exactly the
//!   `r W` that was stored (up to the last step's `K ds^2 / 2`). Reloading before separation
//!   retraces the line (`E` grows back, no loss) until `s = 0`; then plastic loading resumes.
//! * *Separated* (`s >= delta`, or `E <= 0`, or the body out of the sand): the sand has refilled
//!   behind the body. `W`, `E`, `F_m` are reset (what is left of `E` is dissipated) and the body
//!   feels plain RFT again.
//!
//! **Energy.** Of the loading work `dW`, `r dW` is stored and `(1 - r) dW` dissipated; the
//! elastic branch is conservative; a reset only forfeits energy. So the sand's work on the body
//! satisfies `-W_sand = D_sand + E >= E >= 0` at every instant, whatever the loading curve (the
//! stored-work tie, not a secant `F_m / x_m`, which can return more than was stored: study
//! section 3).
//!
//! **Signs.** `F = |F| u` with `|F| >= 0` and `u . z > 0` (`F_m` pushed the body out of the
//! sand): the elastic force never points from the body into the sand, `F . u >= 0`: the sand
//! never pulls a body in.
//!
//! **Rotation.** The state is a translation: the elastic force acts at the centre of mass on
//! the translation only, and the rotational axes keep the resistive RFT treatment in every
//! branch. For a guided hop (translation only) this is the study's per-element law summed
//! over the plate; for a free body that turns it is an approximation (the per-element state of
//! the study would be needed). On the elastic branch the whole translational sand force is the
//! elastic one: faces that lead on the way out (the top of a buried plate) are not loaded
//! separately.
//!
//! **The off limit.** `r = 0` builds no state at all ([`Elastoplastic::new`] returns `None`):
//! the run is the resistive law's, bit for bit.

use sandhopper_rft::vec3::{dot, norm};

/// Below this speed along the loading direction (m/s) a body is not moving in.
pub const MOVING_IN_SPEED_M_PER_S: f64 = 1e-5;

/// Which branch a body is on for the coming step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Branch {
    /// Resistive RFT (the implicit motor caps).
    #[default]
    Plastic,
    /// The explicit elastic force [`EpBody::force_n`] replaces the translational RFT.
    Elastic,
}

/// The elasto-plastic state of one body (see the module docs for the symbols).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct EpBody {
    /// `W`, J.
    pub stored_work_j: f64,
    /// `E`, J.
    pub recoverable_j: f64,
    /// `F_m`, N.
    pub peak_force_n: [f64; 3],
    /// `x_m`, m.
    pub peak_position_m: [f64; 3],
    /// `K`, N/m.
    pub stiffness_n_per_m: f64,
    /// The branch of the coming (or last) step.
    pub branch: Branch,
    /// The elastic force of the coming (or last) step, N (zero on the plastic branch).
    pub force_n: [f64; 3],
    /// Energy forfeited by resets at the start of the step, J.
    pub forfeited_j: f64,
    /// The RFT resistance of the coming step's motion on the free translation axes, N (set by
    /// the coupling before [`EpBody::plan`]): the yield force that a loading step leaves as
    /// `F_m` (the force that acted can be smaller in the step that stops the body).
    pub yield_force_n: [f64; 3],
}

impl EpBody {
    /// The loading direction `u` (zero without a store).
    pub fn direction(&self) -> [f64; 3] {
        let f = norm(self.peak_force_n);
        if f > 0.0 {
            self.peak_force_n.map(|c| c / f)
        } else {
            [0.0; 3]
        }
    }

    /// Whether an elastic branch exists.
    pub fn has_store(&self) -> bool {
        self.recoverable_j > 0.0 && self.stiffness_n_per_m > 0.0 && norm(self.peak_force_n) > 0.0
    }

    /// Retreat `s = (x - x_m) . u` from the last plastic point, m.
    pub fn retreat_m(&self, x_m: [f64; 3]) -> f64 {
        let d = [
            x_m[0] - self.peak_position_m[0],
            x_m[1] - self.peak_position_m[1],
            x_m[2] - self.peak_position_m[2],
        ];
        dot(d, self.direction())
    }

    /// Length of the elastic branch `delta = |F_m| / K = 2 E_peak / |F_m|`, m.
    pub fn branch_length_m(&self) -> f64 {
        norm(self.peak_force_n) / self.stiffness_n_per_m
    }

    /// Forget the store (the sand refills); returns the energy forfeited, J.
    pub fn reset(&mut self) -> f64 {
        let e = self.recoverable_j;
        let y = self.yield_force_n;
        *self = EpBody::default();
        self.yield_force_n = y;
        e
    }

    /// Choose the branch for the coming step from the centre of mass `x` and velocity `v`;
    /// `in_sand` false separates. `mass_kg` and `dt_s` bound the step's elastic work (see
    /// [`step_cap_n`]).
    pub fn plan(
        &mut self,
        x: [f64; 3],
        v: [f64; 3],
        in_sand: bool,
        mass_kg: f64,
        dt_s: f64,
    ) -> Branch {
        self.forfeited_j = 0.0;
        self.force_n = [0.0; 3];
        self.branch = Branch::Plastic;
        if !self.has_store() || !in_sand {
            if self.recoverable_j != 0.0 || self.stored_work_j != 0.0 {
                self.forfeited_j = self.reset();
            }
            return self.branch;
        }
        let s = self.retreat_m(x);
        if s >= self.branch_length_m() {
            self.forfeited_j = self.reset();
            return self.branch;
        }
        let u = self.direction();
        if s < 0.0 || (s == 0.0 && dot(v, u) < -MOVING_IN_SPEED_M_PER_S) {
            return self.branch;
        }
        let mag = (2.0 * self.stiffness_n_per_m * self.recoverable_j)
            .sqrt()
            .min(norm(self.peak_force_n))
            .min(step_cap_n(self.recoverable_j, dot(v, u), mass_kg, dt_s));
        self.force_n = u.map(|c| c * mag);
        self.branch = Branch::Elastic;
        self.branch
    }

    /// Book the step that just ended: the translational sand force `f` that acted, its work
    /// `work_j` (`f dt . (v_0 + v_1) / 2`), the elastic force's part of it `elastic_work_j`,
    /// and the centre of mass `x1` at the end. `r` is the recoverable fraction.
    pub fn after(&mut self, r: f64, f: [f64; 3], work_j: f64, elastic_work_j: f64, x1: [f64; 3]) {
        match self.branch {
            Branch::Elastic => {
                self.recoverable_j -= elastic_work_j;
                if self.recoverable_j <= 0.0 {
                    // The (at most one step's) overshoot is booked as a negative forfeit.
                    self.forfeited_j += self.reset();
                }
            }
            Branch::Plastic => {
                let dw = -work_j;
                if dw > 0.0 && f[2] > 0.0 {
                    // Direction: the force that acted; magnitude: at least the yield force
                    // along it.
                    let nf = norm(f);
                    let along = dot(self.yield_force_n, f) / nf;
                    let peak = f.map(|c| c * along.max(nf) / nf);
                    self.stored_work_j += dw;
                    self.recoverable_j += r * dw;
                    self.peak_force_n = peak;
                    self.peak_position_m = x1;
                    self.stiffness_n_per_m = dot(peak, peak) / (2.0 * self.recoverable_j);
                }
            }
        }
    }
}

/// Largest elastic force whose work over one step cannot exceed the store `e_j`: the body
/// (mass `m`, speed `v_u` along `u`) moves out by about `ds = v_u+ dt + F dt^2 / m` under it,
/// and `F ds <= E` gives `F <= (-v_u+ dt + sqrt(v_u+^2 dt^2 + 4 E dt^2 / m)) m / (2 dt^2)`.
/// Without it a store too stiff for the step (`K dt^2 / m >> 1`, a tiny store at a large peak
/// force) would be overshot in one step and give back more than it holds. With it such a store
/// holds less than its peak until loading has made it large enough: a one-off settling of
/// nanometres, study section 8 step 4.
pub fn step_cap_n(e_j: f64, v_u: f64, mass_kg: f64, dt_s: f64) -> f64 {
    if !(mass_kg > 0.0 && dt_s > 0.0) {
        return f64::INFINITY;
    }
    let a = dt_s * dt_s / mass_kg;
    let b = v_u.max(0.0) * dt_s;
    // The root in its cancellation-free form.
    let e = e_j.max(0.0);
    let d = b + (b * b + 4.0 * a * e).sqrt();
    if d > 0.0 { 2.0 * e / d } else { 0.0 }
}

/// The elasto-plastic option of a run: the fraction `r` and one state per body.
#[derive(Debug, Clone)]
pub struct Elastoplastic {
    pub r: f64,
    pub bodies: Vec<EpBody>,
}

impl Elastoplastic {
    /// `None` (no state, the resistive law bit for bit) unless `0 < r <= 1`.
    pub fn new(r: f64, n_bodies: usize) -> Option<Self> {
        (r > 0.0 && r <= 1.0).then(|| Elastoplastic {
            r,
            bodies: vec![EpBody::default(); n_bodies],
        })
    }

    /// Plan body `k` (centre of mass `x`, velocity `v`, RFT force `yield_n` of its motion on
    /// the free axes, mass, contact step): the elastic force replacing its translational RFT,
    /// or `None` on the plastic branch.
    #[allow(clippy::too_many_arguments)]
    pub fn plan(
        &mut self,
        k: usize,
        x: [f64; 3],
        v: [f64; 3],
        in_sand: bool,
        yield_n: [f64; 3],
        mass_kg: f64,
        dt_s: f64,
    ) -> Option<[f64; 3]> {
        let e = self.bodies.get_mut(k)?;
        e.yield_force_n = yield_n;
        (e.plan(x, v, in_sand, mass_kg, dt_s) == Branch::Elastic).then_some(e.force_n)
    }

    /// Book body `k`'s step (sand force `f` that acted, velocities `v0`, `v1` at its start and
    /// end, centre of mass `x1` at its end): returns the store `E` and the elastic force's
    /// work `F_e dt . (v0 + v1) / 2`, J.
    pub fn after(
        &mut self,
        k: usize,
        f: [f64; 3],
        v0: [f64; 3],
        v1: [f64; 3],
        dt_s: f64,
        x1: [f64; 3],
    ) -> (f64, f64) {
        let r = self.r;
        let Some(e) = self.bodies.get_mut(k) else {
            return (0.0, 0.0);
        };
        let mid = [0, 1, 2].map(|i| 0.5 * dt_s * (v0[i] + v1[i]));
        let (work, elastic) = (dot(f, mid), dot(e.force_n, mid));
        e.after(r, f, work, elastic, x1);
        (e.recoverable_j, elastic)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Load a point body linearly, `F = k z` with k = 1e4 N/m, from z = 0 to 10 mm in steps of
    /// 1 um: `W = k z^2 / 2 = 0.5 J`, `F_m = 100 N`. Returns the state and the step.
    fn loaded(r: f64) -> (EpBody, f64) {
        let (k, dz) = (1e4, 1e-6);
        let mut b = EpBody::default();
        let mut z = 0.0;
        for _ in 0..10_000 {
            let x0 = [0.0, 0.0, -z];
            b.plan(x0, [0.0, 0.0, -1.0], true, 0.0, 0.0);
            assert_eq!(b.branch, Branch::Plastic);
            z += dz;
            let f = k * (z - dz / 2.0);
            b.after(r, [0.0, 0.0, f], -f * dz, 0.0, [0.0, 0.0, -z]);
        }
        (b, dz)
    }

    /// Loading stores `W = k z^2 / 2` (0.5 J) and keeps the recoverable `r W`; the peak is the
    /// last force, 100 N up, at the deepest point.
    #[test]
    fn loading_stores_the_work() {
        let (b, _) = loaded(0.5);
        assert!((b.stored_work_j - 0.5).abs() < 1e-9, "{}", b.stored_work_j);
        assert!((b.recoverable_j - 0.25).abs() < 1e-9);
        assert!((b.peak_force_n[2] - 100.0).abs() < 1e-2);
        assert!((b.branch_length_m() - 2.0 * 0.25 / 100.0).abs() < 1e-6);
    }

    /// Retreating out along `u` in steps `ds` returns `sum F ds = r W` (to `K ds^2 / 2`), the
    /// force falls on the line `F_m (1 - s / delta)` and is never negative; then the store is
    /// gone and the body is plastic again. For r = 1 and linear loading the line is `F = k z`.
    #[test]
    fn unloading_returns_exactly_r_w_and_never_pulls() {
        for r in [0.25, 0.5, 1.0] {
            let (mut b, ds) = loaded(r);
            let (fm, delta, x_m) = (b.peak_force_n[2], b.branch_length_m(), b.peak_position_m[2]);
            let mut returned = 0.0;
            let mut z = x_m;
            for _ in 0..2_000_000 {
                if b.plan([0.0, 0.0, z], [0.0, 0.0, 1.0], true, 0.0, 0.0) == Branch::Plastic {
                    break;
                }
                let f = b.force_n[2];
                assert!(f >= 0.0 && b.force_n[0] == 0.0, "pulls: {f}");
                let s = z - x_m;
                let line = fm * (1.0 - s / delta);
                assert!((f - line).abs() < 2e-3 * fm, "r {r} s {s}: {f} vs {line}");
                if r == 1.0 {
                    assert!((f - 1e4 * -z).abs() < 2e-3 * fm, "not k z: {f} at {z}");
                }
                returned += f * ds;
                b.after(r, b.force_n, f * ds, f * ds, [0.0, 0.0, z + ds]);
                z += ds;
            }
            let want = r * 0.5;
            assert!(
                (returned - want).abs() < 1e-6 * want,
                "r {r}: {returned} vs {want}"
            );
            assert!(!b.has_store());
            assert!(
                (z - x_m - delta).abs() < 5e-3 * delta,
                "separated at {}",
                z - x_m
            );
        }
    }

    /// Half way out and back in again: the reload retraces the same line with no loss (the
    /// store is back to `r W`), and at the peak moving in the body is plastic again.
    #[test]
    fn reload_retraces_the_line() {
        let (mut b, ds) = loaded(0.5);
        let e0 = b.recoverable_j;
        let x_m = b.peak_position_m[2];
        let n = (0.5 * b.branch_length_m() / ds) as usize;
        let mut z = x_m;
        let mut out = Vec::new();
        for _ in 0..n {
            b.plan([0.0, 0.0, z], [0.0, 0.0, 1.0], true, 0.0, 0.0);
            // Midpoint of the step's force, as the books measure it for a constant speed.
            let f = b.force_n[2];
            out.push(f);
            b.after(0.5, b.force_n, f * ds, f * ds, [0.0, 0.0, z + ds]);
            z += ds;
        }
        for k in (0..n).rev() {
            b.plan([0.0, 0.0, z], [0.0, 0.0, -1.0], true, 0.0, 0.0);
            assert_eq!(b.branch, Branch::Elastic);
            let f = b.force_n[2];
            assert!((f - out[k]).abs() < 1e-3 * out[0], "{f} vs {}", out[k]);
            b.after(0.5, b.force_n, -f * ds, -f * ds, [0.0, 0.0, z - ds]);
            z -= ds;
        }
        assert!(
            (b.recoverable_j - e0).abs() < 1e-3 * e0,
            "{} vs {e0}",
            b.recoverable_j
        );
        b.plan([0.0, 0.0, z - 1e-9], [0.0, 0.0, -1.0], true, 0.0, 0.0);
        assert_eq!(b.branch, Branch::Plastic);
    }

    /// At rest at the peak the body is on its elastic branch with the full peak force (the
    /// sand holds the load it was loaded with); out of the sand the store is forfeited.
    #[test]
    fn rest_at_the_peak_and_separation() {
        let (mut b, _) = loaded(0.5);
        let x = b.peak_position_m;
        assert_eq!(b.plan(x, [0.0; 3], true, 0.0, 0.0), Branch::Elastic);
        assert!((b.force_n[2] - b.peak_force_n[2]).abs() < 1e-9 * b.peak_force_n[2]);
        assert_eq!(b.plan(x, [0.0; 3], false, 0.0, 0.0), Branch::Plastic);
        assert!((b.forfeited_j - 0.25).abs() < 1e-9);
        assert!(!b.has_store());
    }

    /// One step under the capped force from rest (`ds = F dt^2 / m`) gives back exactly the
    /// store when it is tiny: 1e-12 J with m = 0.016 kg and dt = 1e-5 s.
    #[test]
    fn the_step_cap_never_overshoots_the_store() {
        let (e, m, dt) = (1e-12, 0.016, 1e-5);
        let f = step_cap_n(e, 0.0, m, dt);
        assert!((f * f * dt * dt / m - e).abs() < 1e-9 * e, "{f}");
        let f2 = step_cap_n(e, 0.1, m, dt);
        assert!((f2 * (0.1 * dt + f2 * dt * dt / m) - e).abs() < 1e-9 * e);
        assert_eq!(step_cap_n(e, 0.0, 0.0, dt), f64::INFINITY);
    }

    /// Extraction (the sand force pointing down, into the sand) stores nothing, and `r = 0`
    /// builds no state.
    #[test]
    fn extraction_stores_nothing_and_r_zero_is_off() {
        let mut b = EpBody::default();
        b.plan([0.0; 3], [0.0, 0.0, 1.0], true, 0.0, 0.0);
        b.after(1.0, [0.0, 0.0, -10.0], -1e-3, 0.0, [0.0, 0.0, 1e-4]);
        assert!(!b.has_store());
        assert!(Elastoplastic::new(0.0, 2).is_none());
        assert!(Elastoplastic::new(0.5, 2).is_some());
    }
}
