//! `sandhopper validate`: cases that run the sandbox against measured sand experiments.
//!
//! A case ([`case::Case`]) is a scene plus a data file; it runs, compares, and returns a
//! [`case::CaseResult`] (a markdown section, headline errors against the measurement, beside
//! the published anchor's where there is one, figures and a JSON record). [`cases`] lists
//! every case in report order.

pub mod case;
pub mod error;
pub mod wheel;

pub use case::{Case, CaseResult, Ctx, Figure, Headline, Series};
pub use error::ValidateError;

/// Every case, in the order of the report.
pub fn cases() -> Vec<Box<dyn Case>> {
    vec![
        Box::new(wheel::WheelPrescribedSinkage),
        Box::new(wheel::WheelFreeSinkage),
    ]
}
