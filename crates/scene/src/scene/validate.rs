//! [`Scene::validate`]: every key against its declared range (from [`schema`](super::schema)),
//! then the checks that tie keys together, which no single key's declaration can say.

use std::path::Path;

use super::limits::MAX_DISTANCE_M;
use super::{Guide, Scene, Shape};
use crate::SceneError;

impl Scene {
    /// Check every value against its allowed range, and the keys that depend on each other.
    pub fn validate(&self, path: &Path) -> Result<(), SceneError> {
        let err = |key: &str, value: String, allowed: &str| SceneError::SceneValue {
            path: path.to_path_buf(),
            key: key.to_string(),
            value,
            allowed: allowed.to_string(),
        };
        self.scene.check_keys(path)?;
        self.world.check_keys(path)?;
        self.medium.check_keys(path)?;
        self.coefficients(path)?;
        self.terrain.check_keys(path)?;
        self.check_terrain_keys(path)?;
        if let Some(b) = &self.body {
            b.check_keys(path)?;
        }
        let s = &self.stepper;
        s.check_keys(path)?;
        s.check_mass_keys(path)?;
        match (s.shape, &s.mesh_file) {
            (Shape::Mesh, None) => {
                return Err(err(
                    "stepper.mesh_file",
                    "(missing)".into(),
                    "a path to an .stl or .obj file, relative to the scene, when shape = \"mesh\"",
                ));
            }
            (shape, Some(f)) if shape != Shape::Mesh => {
                return Err(err(
                    "stepper.mesh_file",
                    format!("{f:?}"),
                    "no mesh_file with a generated shape (set shape = \"mesh\" to use it)",
                ));
            }
            _ => {}
        }
        if s.shape != Shape::Mesh && s.shape != Shape::Plate {
            crate::shapes::stepper_shape_mesh(s).map_err(|e| SceneError::SceneValue {
                path: path.to_path_buf(),
                key: e.key,
                value: e.value,
                allowed: e.allowed,
            })?;
        }
        match (&self.hopper, &self.body) {
            (Some(_), None) => {
                return Err(err(
                    "body",
                    "(missing)".into(),
                    "a [body] table with mass_kg when [hopper] is present",
                ));
            }
            (None, Some(_)) => {
                return Err(err(
                    "hopper",
                    "(missing)".into(),
                    "a [hopper] table joining [body] to the stepper",
                ));
            }
            _ => {}
        }
        if let Some(h) = &self.hopper {
            h.check_keys(path)?;
            if h.precompression_m >= h.natural_length_m {
                return Err(err(
                    "hopper.precompression_m",
                    h.precompression_m.to_string(),
                    &format!("less than hopper.natural_length_m = {}", h.natural_length_m),
                ));
            }
            if h.guide == Guide::Vertical && h.launch_tilt_deg != 0.0 {
                return Err(err(
                    "hopper.guide",
                    "\"vertical\"".into(),
                    "\"free\" when hopper.launch_tilt_deg is not 0 (a vertical guide cannot hold a tilted hopper)",
                ));
            }
            if self.motion.is_some() {
                return Err(err(
                    "motion",
                    "(present)".into(),
                    "no [motion] together with [hopper]: prescribed motion is for a lone stepper",
                ));
            }
        }
        if let Some(mo) = &self.motion {
            mo.check_keys(path)?;
            if mo.average_from_s >= self.stop.t_max_s {
                return Err(err(
                    "motion.average_from_s",
                    mo.average_from_s.to_string(),
                    &format!(
                        "less than stop.t_max_s = {} s, the run's length: the mean sand force is taken over [average_from_s, end]",
                        self.stop.t_max_s
                    ),
                ));
            }
            let speed = mo
                .velocity_m_per_s
                .iter()
                .map(|v| v * v)
                .sum::<f64>()
                .sqrt();
            let travel = speed * self.stop.t_max_s;
            if travel > MAX_DISTANCE_M {
                return Err(err(
                    "stop.t_max_s",
                    self.stop.t_max_s.to_string(),
                    &format!(
                        "at most {} s with motion.velocity_m_per_s of {speed} m/s: the motion would carry the stepper {travel:.4e} m, beyond the run's limit of {MAX_DISTANCE_M} m",
                        MAX_DISTANCE_M / speed
                    ),
                ));
            }
        }
        if let Some(tr) = &self.traverse {
            tr.check_keys(path)?;
            if let Some(j) = &tr.joint {
                return Err(err(
                    "traverse.joint",
                    format!("{j:?}"),
                    "none in a hopper scene (its traverse re-arms the [hopper] spring; a general scene's names its joint with `lock_at_rest`)",
                ));
            }
            if self.hopper.is_none() {
                return Err(err(
                    "traverse",
                    "(present)".into(),
                    "a [traverse] only with a [hopper] (and [body]): it re-arms the hopper's spring",
                ));
            }
            if self.stop.at != super::StopAt::Settle {
                return Err(err(
                    "stop.at",
                    toml::Value::try_from(self.stop.at)
                        .map(|v| v.to_string())
                        .unwrap_or_default(),
                    "\"settle\" with [traverse]: the traverse ends when its last hop has settled",
                ));
            }
        }
        self.solver.check_keys(path)?;
        self.stop.check_keys(path)?;
        self.output.check_keys(path)?;
        Ok(())
    }

    /// The heightfield's keys: given with a file, and only then; the PNG scale with a PNG.
    fn check_terrain_keys(&self, path: &Path) -> Result<(), SceneError> {
        let t = &self.terrain;
        let err = |key: &str, value: String, allowed: &str| SceneError::SceneValue {
            path: path.to_path_buf(),
            key: format!("terrain.{key}"),
            value,
            allowed: allowed.to_string(),
        };
        self.check_footprint_keys(path)?;
        let Some(file) = &t.heightfield_file else {
            let extra = [
                ("cell_size_m", t.cell_size_m.is_some()),
                ("origin_m", t.origin_m.is_some()),
                ("png_height_scale_m", t.png_height_scale_m.is_some()),
            ];
            if let Some((k, _)) = extra.iter().find(|(_, given)| *given) {
                return Err(err(
                    k,
                    "(present)".into(),
                    "only together with terrain.heightfield_file",
                ));
            }
            return Ok(());
        };
        let ext = Path::new(file)
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        let png = match ext.as_deref() {
            Some("png") => true,
            Some("csv") => false,
            _ => {
                return Err(err(
                    "heightfield_file",
                    format!("{file:?}"),
                    "a path ending in .csv (heights in metres) or .png (16-bit grayscale)",
                ));
            }
        };
        if t.cell_size_m.is_none() {
            return Err(err(
                "cell_size_m",
                "(missing)".into(),
                "the spacing of the heightfield's nodes, a finite number > 0 (m), with terrain.heightfield_file",
            ));
        }
        match (png, t.png_height_scale_m) {
            (true, None) => Err(err(
                "png_height_scale_m",
                "(missing)".into(),
                "the height of the PNG value 65535 above 0, a finite number > 0 (m), with a .png heightfield_file",
            )),
            (false, Some(v)) => Err(err(
                "png_height_scale_m",
                v.to_string(),
                "no png_height_scale_m with a .csv heightfield_file (its heights are in metres)",
            )),
            _ => Ok(()),
        }
    }

    /// The footprint keys: `footprints` only with a traverse; the carried grid's keys only with
    /// footprints on a plane, and a grid of at most [`crate::heightfield_io::MAX_NODES`].
    fn check_footprint_keys(&self, path: &Path) -> Result<(), SceneError> {
        let t = &self.terrain;
        let err = |key: &str, value: String, allowed: &str| SceneError::SceneValue {
            path: path.to_path_buf(),
            key: format!("terrain.{key}"),
            value,
            allowed: allowed.to_string(),
        };
        let grid_keys = [
            ("footprint_cell_m", t.footprint_cell_m),
            ("footprint_half_size_m", t.footprint_half_size_m),
        ];
        let given = grid_keys.iter().find(|(_, v)| v.is_some());
        if !t.footprints {
            if let Some((k, Some(v))) = given {
                return Err(err(
                    k,
                    v.to_string(),
                    "only together with terrain.footprints = true",
                ));
            }
            return Ok(());
        }
        if self.traverse.is_none() {
            return Err(err(
                "footprints",
                "true".into(),
                "true only with a [traverse]: a crater is left when a hop has settled, for the next hop to start in (false without one)",
            ));
        }
        if t.heightfield_file.is_some() {
            if let Some((k, Some(v))) = given {
                return Err(err(
                    k,
                    v.to_string(),
                    "not with terrain.heightfield_file: the file's grid carries the footprints (this key sizes the grid carried over a plane)",
                ));
            }
            return Ok(());
        }
        let n = t.footprint_nodes();
        if n * n > crate::heightfield_io::MAX_NODES as f64 {
            return Err(err(
                "footprint_cell_m",
                format!(
                    "{} (with footprint_half_size_m = {})",
                    t.footprint_cell(),
                    t.footprint_half_size()
                ),
                &format!(
                    "a grid of at most 4096 x 4096 nodes: footprint_half_size_m / footprint_cell_m at most 2047 (this is {n} nodes a side)"
                ),
            ));
        }
        Ok(())
    }

    /// The coefficient set named by `medium.coefficients`.
    pub fn coefficients(&self, path: &Path) -> Result<sandhopper_rft::Coefficients, SceneError> {
        let m = &self.medium;
        let err = |key: &str, value: String, allowed: &str| SceneError::SceneValue {
            path: path.to_path_buf(),
            key: key.into(),
            value,
            allowed: allowed.into(),
        };
        if m.coefficients == "custom" {
            let v = m.custom_coefficients.as_ref().ok_or_else(|| {
                err(
                    "medium.coefficients",
                    "\"custom\"".into(),
                    "\"custom\" only together with medium.custom_coefficients = [nine numbers, N/cm^3], or a named set: generic, lp-poppy, cp-poppy",
                )
            })?;
            let arr: [f64; 9] = v.as_slice().try_into().map_err(|_| {
                err(
                    "medium.custom_coefficients",
                    format!("{} numbers", v.len()),
                    "nine numbers: A00 A10 B11 B01 B-11 C11 C01 C-11 D10 (N/cm^3)",
                )
            })?;
            sandhopper_rft::Coefficients::from_array(arr).map_err(|e| {
                err(
                    "medium.custom_coefficients",
                    format!("{v:?}"),
                    &e.to_string(),
                )
            })
        } else {
            if m.custom_coefficients.is_some() {
                return Err(err(
                    "medium.custom_coefficients",
                    "(present)".into(),
                    "only with medium.coefficients = \"custom\"",
                ));
            }
            m.coefficients
                .parse::<sandhopper_rft::CoefficientSet>()
                .map(|s| s.coefficients())
                .map_err(|_| {
                    err(
                        "medium.coefficients",
                        format!("{:?}", m.coefficients),
                        "generic, lp-poppy, cp-poppy or custom",
                    )
                })
        }
    }
}
