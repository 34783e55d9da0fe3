//! The wheel cases on their fast subset: every trial runs, the same for any thread count, and
//! the data's frames hold (the side force resists the sideways slip in the measurement and in
//! the prediction alike). `cargo test --release -p sandhopper-validate --test wheel -- --ignored
//! --nocapture` runs all 190 trials of both modes and prints the report's sections.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use sandhopper_validate::wheel::{Mode, compare, data::read_trials, run_trials};
use sandhopper_validate::{Ctx, cases};
use std::path::PathBuf;

fn ctx(fast: bool, threads: usize) -> Ctx {
    Ctx {
        root: PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../.."),
        fast,
        threads,
    }
}

#[test]
fn both_cases_are_registered() {
    let names: Vec<&str> = cases().iter().map(|c| c.name()).collect();
    assert!(names.contains(&"wheel-prescribed-sinkage"));
    assert!(names.contains(&"wheel-free-sinkage"));
}

#[test]
fn the_data_has_190_trials_at_seven_slip_angles() {
    let t = read_trials(&ctx(false, 1).root.join(sandhopper_validate::wheel::DATA)).unwrap();
    assert_eq!(t.len(), 190);
    let mut a: Vec<i64> = t.iter().map(|t| t.slip_angle_deg as i64).collect();
    a.sort();
    a.dedup();
    assert_eq!(a, vec![0, 15, 30, 45, 60, 75, 90]);
    // The sensor's frame turns with the wheel: dragged sideways and not turning (90 deg,
    // slip -1) the force across the wheel is the large one.
    for t in t
        .iter()
        .filter(|t| t.slip_angle_deg == 90.0 && t.slip == -1.0)
    {
        assert!(t.side_force_n.abs() > 4.0 * t.drawbar_n.abs(), "{t:?}");
    }
}

#[test]
fn fast_subset_is_the_same_on_one_and_two_threads_and_side_forces_agree_in_sign() {
    for mode in [Mode::Prescribed, Mode::Free] {
        let one = run_trials(&ctx(true, 1), mode).unwrap();
        let two = run_trials(&ctx(true, 2), mode).unwrap();
        assert!(one.len() >= 7);
        assert_eq!(
            serde_json::to_string(&compare(mode, "t", &one).details).unwrap(),
            serde_json::to_string(&compare(mode, "t", &two).details).unwrap()
        );
        for (t, s) in &one {
            assert!(
                s.slip.is_finite() && (s.slip - t.slip).abs() < 0.02,
                "{t:?} {s:?}"
            );
            if t.slip_angle_deg >= 15.0 {
                assert!(
                    t.side_force_n < 0.0 && s.lateral_force_n < 0.0,
                    "{t:?} {s:?}"
                );
            }
            if mode == Mode::Free {
                // The sand carries the weight less the sink joint's damper: at small slip the
                // wheel has reached its rolling sinkage by the window; at slip 0.9 it is still
                // digging in, at 2.3 mm/s at 2.5 s (measured, falling to 0.7 mm/s at 5 s), so
                // the damper (100 N s/m per kg, 265 N s/m here) holds 0.6 N, 2.4 % of 26 N.
                let share = if t.slip < 0.5 { 0.01 } else { 0.03 };
                assert!(s.load_n <= t.load_n * 1.001, "{t:?} {s:?}");
                assert!(
                    (s.load_n - t.load_n).abs() < share * t.load_n,
                    "{t:?} {s:?}"
                );
            }
        }
    }
}

#[test]
#[ignore = "all 190 trials of both modes: a few minutes"]
fn whole_190() {
    for case in cases() {
        let t0 = std::time::Instant::now();
        let r = case.run(&ctx(false, 2)).unwrap();
        println!("{}", r.markdown);
        for h in &r.headlines {
            println!(
                "{} {}: rms {:.4} bias {:.4} corr {:?} anchor {:?} n {}",
                case.name(),
                h.quantity,
                h.rms,
                h.bias,
                h.correlation,
                h.anchor_rms,
                h.n
            );
        }
        println!("{}: {:.1} s wall", case.name(), t0.elapsed().as_secs_f64());
    }
}
