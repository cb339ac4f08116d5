//! The exit-status policy of README ("Errors and exit status"), shared with sneak-gen through
//! `sneak-cli`: 0 done, 1 failed after parsing (with an `error:` report), 2 unparsable command line.

use crate::sneak_train_status as sneak_train;

#[test]
fn failures_exit_1_with_a_report_and_usage_errors_exit_2() {
    let (code, err) = sneak_train(&["info", "--model", "small"]);
    assert_eq!(code, Some(0), "{err}");
    let (code, err) = sneak_train(&[
        "baselines",
        "--data",
        "/nonexistent/sneak-dataset",
        "--test-room",
        "r",
        "--subsample",
        "1",
    ]);
    assert_eq!(code, Some(1), "{err}");
    assert!(err.starts_with("error: "), "{err}");
    assert!(err.contains("/nonexistent/sneak-dataset"), "{err}");
    let (code, err) = sneak_train(&["pretrain", "--no-such-flag"]);
    assert_eq!(code, Some(2), "{err}");
}
