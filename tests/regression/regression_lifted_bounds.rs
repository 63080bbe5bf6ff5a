//! Regression (N2): `lifted --horizon 1000000000000` and `lifted --points 1000000000 --horizon
//! 50` aborted (an allocation of terabytes, exit 134), 2^64 − 1 panicked on a capacity overflow
//! (exit 101), and each left the output folder's lock and a staging folder behind. Every count is
//! now checked against its bound before the output folder is touched.

use crate::common;
use common::{mj_ilc, stderr};

/// Exit 2 with a one-line error naming the flag and its bound, no panic, and nothing beside the
/// output folder: no staging folder, no lock, no output.
fn refused(args: &[&str], needles: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    let mut a = vec!["lifted", "--no-measure"];
    a.extend_from_slice(args);
    a.extend(["--out", "out"]);
    let o = mj_ilc(dir.path(), &a);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    for n in needles {
        assert!(err.contains(n), "{args:?}: should say {n}: {err}");
    }
    assert_eq!(err.lines().count(), 1, "{err}");
    let left: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert!(left.is_empty(), "{args:?} left {left:?}");
}

#[test]
fn n2_a_huge_horizon_is_refused_before_anything_is_allocated() {
    refused(&["--horizon", "1000000000000"], &["--horizon", "1000000"]);
    refused(
        &["--horizon", "18446744073709551615"],
        &["--horizon", "1000000"],
    );
}

#[test]
fn n2_a_huge_number_of_points_is_refused() {
    refused(
        &["--points", "1000000000", "--horizon", "50"],
        &["--points", "1000"],
    );
    refused(&["--points", "18446744073709551615"], &["--points", "1000"]);
}

#[test]
fn n2_too_many_or_too_long_leads_are_refused() {
    let many: Vec<String> = (0..=100).map(|l| l.to_string()).collect();
    refused(&["--leads", &many.join(",")], &["--leads", "100"]);
    refused(&["--leads", "4001"], &["--leads 4001", "4000 steps"]);
}
