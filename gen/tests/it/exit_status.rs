//! The exit-status policy of README ("Errors and exit status"), shared with sneak-train through
//! `sneak-cli`: 0 done, 1 failed after parsing (with an `error:` report), 2 unparsable command line.

use std::process::Command;

fn sneak_gen(args: &[&str]) -> (Option<i32>, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_sneak-gen"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn failures_exit_1_with_a_report_and_usage_errors_exit_2() {
    let (code, err) = sneak_gen(&["layouts"]);
    assert_eq!(code, Some(0), "{err}");
    let (code, err) = sneak_gen(&["inspect", "/nonexistent/sneak-dataset"]);
    assert_eq!(code, Some(1), "{err}");
    assert!(err.starts_with("error: "), "{err}");
    assert!(err.contains("/nonexistent/sneak-dataset"), "{err}");
    let (code, err) = sneak_gen(&["generate", "--no-such-flag"]);
    assert_eq!(code, Some(2), "{err}");
}
