//! `sandhopper alpha`: angles of any size give the numbers of their remainder by a turn, and a
//! non-finite angle is refused naming its flag.

use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_sandhopper");

fn alpha(args: &[&str]) -> Output {
    match Command::new(BIN).arg("alpha").args(args).output() {
        Ok(o) => o,
        Err(e) => panic!("cannot start {BIN}: {e}"),
    }
}

/// The two alpha lines of the text output.
fn alpha_lines(o: &Output) -> Vec<String> {
    assert!(o.status.success(), "{o:?}");
    String::from_utf8_lossy(&o.stdout)
        .lines()
        .filter(|l| l.starts_with("alpha_"))
        .map(str::to_owned)
        .collect()
}

/// `30 + 360 x 2^40` deg is exact in `f64` and is 30 deg; `-45 - 360 x 2^40` is -45 deg.
#[test]
fn a_huge_angle_is_its_remainder_by_a_turn() {
    let k = 360.0 * 2f64.powi(40);
    let far = alpha(&[
        "--beta-deg",
        &format!("{:?}", 30.0 + k),
        "--gamma-deg",
        &format!("{:?}", -45.0 - k),
    ]);
    let near = alpha(&["--beta-deg", "30", "--gamma-deg", "-45"]);
    assert_eq!(alpha_lines(&far), alpha_lines(&near));
}

#[test]
fn a_non_finite_angle_is_refused_naming_its_flag() {
    for (flag, other) in [("--beta-deg", "--gamma-deg"), ("--gamma-deg", "--beta-deg")] {
        let o = alpha(&[flag, "inf", other, "10"]);
        assert_eq!(o.status.code(), Some(2), "{o:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            err.contains(&format!("{flag} inf: allowed: a finite number of degrees")),
            "{err}"
        );
    }
}
