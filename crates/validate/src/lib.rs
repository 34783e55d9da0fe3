//! `sandhopper validate`: cases that run the sandbox against measured sand experiments.
//!
//! A case ([`case::Case`]) is a scene plus a data file; it runs, compares, and returns a
//! [`case::CaseResult`] (a markdown section, headline errors against the measurement, beside
//! the published anchor's where there is one, figures and a JSON record). [`cases`] lists
//! every built-in case in report order; [`all_cases`] adds the cases users write as TOML
//! files (`validation/*/case.toml`, [`user`]), which need no Rust. [`report`] writes
//! `report.md`, `report.json` and a PNG per figure.
//!
//! | module | what |
//! |---|---|
//! | [`case`] | the interface: [`Case`], [`Ctx`], [`CaseResult`], [`Headline`], [`Figure`] |
//! | [`data`] | CSV data files read by column name |
//! | [`stats`] | RMS, bias, correlation, interpolation, peaks |
//! | [`plate`] | plate insertion: the sand calibrated from one plate push |
//! | [`footpad`] | the Apollo footpad impact, four laws |
//! | [`li2013`] | Li et al. 2013's identities and the seed paper's Table 2 |
//! | [`user`] | a case from a TOML file: a scene, a data file, the columns, the tolerance |
//! | [`report`] | running the cases, `report.md`, `report.json`, the figures |

pub mod case;
pub mod data;
pub mod error;
pub mod footpad;
pub mod li2013;
pub mod plate;
pub mod report;
pub mod stats;
pub mod user;
pub mod wheel;

pub use case::{Case, CaseResult, Ctx, Figure, Headline, Series};
pub use error::ValidateError;

/// Every built-in case, in the order of the report.
pub fn cases() -> Vec<Box<dyn Case>> {
    vec![
        Box::new(plate::PlateInsertion),
        Box::new(footpad::Footpad),
        Box::new(li2013::Identities),
        Box::new(li2013::Table2),
        Box::new(wheel::WheelPrescribedSinkage),
        Box::new(wheel::WheelFreeSinkage),
    ]
}

/// The built-in cases, then every user case under `root/validation/` (sorted by path).
pub fn all_cases(root: &std::path::Path) -> Result<Vec<Box<dyn Case>>, ValidateError> {
    let mut all = cases();
    for c in user::discover(root)? {
        all.push(Box::new(c));
    }
    Ok(all)
}
