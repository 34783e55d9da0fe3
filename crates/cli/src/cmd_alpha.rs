//! `sandhopper alpha`: the RFT stress per depth of a coefficient set (Li et al. 2013, Eq. 3,
//! extended to all angles), as numbers or as maps over the fitted square.

use crate::exit::input;
use anyhow::Result;
use clap::Args;
use sandhopper_plot::{Heatmap, HeatmapFigure};
use sandhopper_rft::CoefficientSet;
use std::path::PathBuf;

#[derive(Debug, Args)]
pub struct AlphaArgs {
    /// Attack angle beta, degrees (plate against the horizontal). Any finite value, reduced
    /// by whole turns exactly.
    #[arg(long, allow_negative_numbers = true, required_unless_present = "map")]
    pub beta_deg: Option<f64>,
    /// Intrusion angle gamma, degrees (velocity against the horizontal, +90 = straight down).
    /// Any finite value, reduced by whole turns exactly.
    #[arg(long, allow_negative_numbers = true, required_unless_present = "map")]
    pub gamma_deg: Option<f64>,
    /// Coefficient set: generic, lp-poppy or cp-poppy.
    #[arg(long, default_value = "generic")]
    pub coefficients: String,
    /// Print JSON (keys alpha_x_n_per_cm3, alpha_z_n_per_cm3).
    #[arg(long)]
    pub json: bool,
    /// Draw the alpha_z and alpha_x maps over beta, gamma in [-90, 90] deg to FILE (.png or .svg).
    #[arg(long, value_name = "FILE")]
    pub map: Option<PathBuf>,
}

pub fn run(a: &AlphaArgs) -> Result<()> {
    let set: CoefficientSet = a
        .coefficients
        .parse()
        .map_err(|e| input(format!("--coefficients: {e}")))?;
    let c = set.coefficients();
    if let Some(path) = &a.map {
        let n = 181;
        let mut az = vec![vec![0.0; n]; n];
        let mut ax = vec![vec![0.0; n]; n];
        for (j, (row_z, row_x)) in az.iter_mut().zip(ax.iter_mut()).enumerate() {
            let g = -90.0 + 180.0 * j as f64 / (n - 1) as f64;
            for i in 0..n {
                let b = -90.0 + 180.0 * i as f64 / (n - 1) as f64;
                let al = c.alpha_deg(b, g);
                row_z[i] = al.z;
                row_x[i] = al.x;
            }
        }
        let panel = |title: &str, values| Heatmap {
            title: title.to_string(),
            x_label: "attack angle beta [deg]".into(),
            y_label: "intrusion angle gamma [deg]".into(),
            // Ranges are the outer cell edges: half a 1-deg step beyond the samples.
            x_range: (-90.5, 90.5),
            y_range: (-90.5, 90.5),
            values,
            colorbar_label: "N/cm^3".into(),
        };
        let fig = HeatmapFigure {
            title: format!("RFT stress per depth, {set} coefficients (Li et al. 2013)"),
            panels: vec![
                panel("alpha_z (up > 0)", az),
                panel("alpha_x (opposing > 0)", ax),
            ],
        };
        sandhopper_plot::heatmaps(path, &fig)?;
        eprintln!("wrote {}", path.display());
    }
    if let (Some(b), Some(g)) = (a.beta_deg, a.gamma_deg) {
        for (flag, v) in [("--beta-deg", b), ("--gamma-deg", g)] {
            if !v.is_finite() {
                return Err(input(format!(
                    "{flag} {v}: allowed: a finite number of degrees (of any size: it is reduced by whole turns exactly)"
                )));
            }
        }
        let al = c.alpha_deg(b, g);
        if a.json {
            let v = serde_json::json!({
                "beta_deg": b,
                "gamma_deg": g,
                "coefficients": set.name(),
                "alpha_x_n_per_cm3": al.x,
                "alpha_z_n_per_cm3": al.z,
            });
            println!("{}", serde_json::to_string_pretty(&v)?);
        } else {
            println!("coefficients  {set}");
            println!("beta          {b} deg");
            println!("gamma         {g} deg");
            println!(
                "alpha_x       {:.9} N/cm^3  (> 0 opposes the horizontal motion)",
                al.x
            );
            println!("alpha_z       {:.9} N/cm^3  (> 0 pushes up)", al.z);
            println!("multiply by zeta for the medium, by 1e6 for N/m^3");
        }
    }
    Ok(())
}
