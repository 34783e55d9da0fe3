//! The CI subset (`--fast`) of every case on the repository's own data: each case runs, each
//! headline with a stated tolerance keeps it, and the report is written whole. The tolerances
//! are the cases' own, each from the measurement (the trials' scatter, the published range,
//! the published decimals), never from what the sandbox printed.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use sandhopper_validate::{Ctx, all_cases, plate, report, stats};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

#[test]
fn fast_subset_keeps_every_stated_tolerance() {
    let cases = all_cases(&root()).unwrap();
    let names: Vec<&str> = cases.iter().map(|c| c.name()).collect();
    for want in [
        "plate-insertion",
        "footpad",
        "li2013-identities",
        "table2",
        "plate-push",
    ] {
        assert!(names.contains(&want), "{want} missing from {names:?}");
    }
    let ctx = Ctx {
        root: root(),
        fast: true,
        threads: 2,
    };
    let rep = report::run(&cases, &ctx, |_, _, _| {});
    for c in &rep.cases {
        assert!(c.error.is_none(), "{}: {:?}", c.name, c.error);
        let r = c.result.as_ref().unwrap();
        for h in &r.headlines {
            assert!(
                stats::within(h),
                "{}: {} rms {} beyond tolerance {:?}",
                c.name,
                h.quantity,
                h.rms,
                h.tolerance
            );
        }
    }
    assert!(rep.passed());

    // The plate's calibrated zeta is the mean of the five published slopes within their
    // standard error, and the force at 5 cm lies in the published 69-84 N.
    let slopes = plate::trial_slopes(&root()).unwrap();
    let n = slopes.len() as f64;
    let mean = slopes.iter().sum::<f64>() / n;
    let se = (slopes.iter().map(|s| (s - mean).powi(2)).sum::<f64>() / (n - 1.0) / n).sqrt();
    let p = rep
        .cases
        .iter()
        .find(|c| c.name == "plate-insertion")
        .unwrap();
    let d = &p.result.as_ref().unwrap().details;
    let zeta = d["rft"]["zeta"].as_f64().unwrap();
    assert!(
        (zeta - mean).abs() < se,
        "zeta {zeta} vs slopes {mean} +- {se}"
    );
    let f5 = zeta * 1e6 * plate::PLATE_AREA_M2 * 0.05;
    assert!((69.0..=84.0).contains(&f5), "{f5} N at 5 cm");

    // The footpad's law stops the pad short of the measured 0.105 m: the miss the report
    // explains (RFT's stiffness from rho g f(mu) is several times the loose scoria's).
    let f = rep.cases.iter().find(|c| c.name == "footpad").unwrap();
    let fd = &f.result.as_ref().unwrap().details;
    let pen = fd["rft3d"]["penetration_90ms_m"].as_f64().unwrap();
    assert!(pen > 0.0 && pen < 0.105, "rft3d penetration {pen} m");

    // The report: markdown with a row per headline, JSON that reads back, one PNG per figure.
    let dir = tempfile::tempdir().unwrap();
    report::write(&rep, dir.path()).unwrap();
    let md = std::fs::read_to_string(dir.path().join("report.md")).unwrap();
    for c in &rep.cases {
        for h in &c.result.as_ref().unwrap().headlines {
            assert!(md.contains(&h.quantity), "{} not in report.md", h.quantity);
        }
        for fig in &c.result.as_ref().unwrap().figures {
            let png = dir.path().join(format!("{}.png", fig.name));
            assert!(
                std::fs::metadata(&png).unwrap().len() > 1000,
                "{}",
                png.display()
            );
        }
    }
    let js: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("report.json")).unwrap())
            .unwrap();
    assert_eq!(js["cases"].as_array().unwrap().len(), rep.cases.len());
}
