//! The general world's time series: a drive's `target_file` (`t_s, value`) and a kinematic
//! body's `trajectory_file` (`t_s, x, y, z, qx, qy, qz, qw`), read and checked once, then
//! sampled at any time (linear in between, held outside).

use rapier3d_f64::glamx::{DQuat, DVec3};
use sandhopper_scene::SceneError;
use std::path::Path;

/// Rows `(t_s, values)` with times strictly increasing.
#[derive(Debug, Clone, PartialEq)]
pub struct Series<const N: usize> {
    pub rows: Vec<(f64, [f64; N])>,
}

/// Read a CSV of `1 + N` numbers a row (a first line that is not numbers is a header; `#`
/// lines are comments). `key` names the scene key in messages.
pub fn read_series<const N: usize>(
    scene: &Path,
    key: &str,
    file: &Path,
) -> Result<Series<N>, SceneError> {
    let bad = |reason: String| SceneError::Terrain {
        scene: scene.to_path_buf(),
        key: key.to_string(),
        file: file.to_path_buf(),
        reason,
    };
    let text = std::fs::read_to_string(file).map_err(|e| bad(format!("cannot read it: {e}")))?;
    let mut rows: Vec<(f64, [f64; N])> = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let l = line.trim();
        if l.is_empty() || l.starts_with('#') {
            continue;
        }
        let cells: Vec<&str> = l.split(',').map(str::trim).collect();
        let nums: Result<Vec<f64>, _> = cells.iter().map(|c| c.parse::<f64>()).collect();
        let Ok(nums) = nums else {
            if rows.is_empty()
                && i == text
                    .lines()
                    .position(|l| !l.trim().is_empty() && !l.trim().starts_with('#'))
                    .unwrap_or(0)
            {
                continue; // the header
            }
            return Err(bad(format!(
                "line {}: `{l}` is not {} numbers",
                i + 1,
                N + 1
            )));
        };
        if nums.len() != N + 1 {
            return Err(bad(format!(
                "line {}: {} numbers; allowed: {} a row (t_s and {N} values)",
                i + 1,
                nums.len(),
                N + 1
            )));
        }
        if let Some(k) = nums.iter().position(|x| !x.is_finite()) {
            return Err(bad(format!(
                "line {}: entry {} is not finite",
                i + 1,
                k + 1
            )));
        }
        let t = nums[0];
        if let Some((t_prev, _)) = rows.last()
            && t <= *t_prev
        {
            return Err(bad(format!(
                "line {}: time {t} s after {t_prev} s; allowed: times strictly increasing",
                i + 1
            )));
        }
        let mut v = [0.0; N];
        v.copy_from_slice(&nums[1..]);
        rows.push((t, v));
    }
    if rows.is_empty() {
        return Err(bad(
            "no rows; allowed: at least one row `t_s, value...`".into()
        ));
    }
    Ok(Series { rows })
}

impl<const N: usize> Series<N> {
    /// The row pair around `t_s` and the fraction between them (held outside the rows).
    fn bracket(&self, t_s: f64) -> (usize, usize, f64) {
        let r = &self.rows;
        let last = r.len() - 1;
        if t_s <= r[0].0 {
            return (0, 0, 0.0);
        }
        if t_s >= r[last].0 {
            return (last, last, 0.0);
        }
        let k = r.partition_point(|(t, _)| *t <= t_s);
        let (t0, t1) = (r[k - 1].0, r[k].0);
        (k - 1, k, (t_s - t0) / (t1 - t0))
    }

    /// The values at `t_s`, linear in between.
    pub fn at(&self, t_s: f64) -> [f64; N] {
        let (a, b, f) = self.bracket(t_s);
        let (va, vb) = (self.rows[a].1, self.rows[b].1);
        std::array::from_fn(|i| va[i] + f * (vb[i] - va[i]))
    }
}

/// A kinematic body's pose at `t_s` from a trajectory (position linear, rotation by shortest
/// arc spherical interpolation).
pub fn pose_at(tr: &Series<7>, t_s: f64) -> (DVec3, DQuat) {
    let (a, b, f) = tr.bracket(t_s);
    let q = |k: usize| {
        let v = tr.rows[k].1;
        DQuat::from_xyzw(v[3], v[4], v[5], v[6]).normalize()
    };
    let p = |k: usize| {
        let v = tr.rows[k].1;
        DVec3::new(v[0], v[1], v[2])
    };
    (p(a).lerp(p(b), f), q(a).slerp(q(b), f))
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    #[test]
    fn a_series_is_linear_between_rows_and_held_outside() {
        let dir = tempfile::tempdir().unwrap();
        let f = dir.path().join("t.csv");
        std::fs::write(&f, "t_s,value\n0,1\n1,3\n3,3\n").unwrap();
        let s: Series<1> = read_series(Path::new("s.toml"), "drive.w.target_file", &f).unwrap();
        assert_eq!(s.at(-1.0), [1.0]);
        assert_eq!(s.at(0.5), [2.0]);
        assert_eq!(s.at(2.0), [3.0]);
        assert_eq!(s.at(9.0), [3.0]);
        std::fs::write(&f, "0,1\n0,2\n").unwrap();
        let e = read_series::<1>(Path::new("s.toml"), "drive.w.target_file", &f).unwrap_err();
        assert!(e.to_string().contains("strictly increasing"), "{e}");
    }
}
