//! `fullcar optimise` end to end: the optimised car written as a parameter file that
//! `simulate --config` runs to the reported objective, and bad input refused.

mod common;

use common::{assert_refused_in, fullcar};

#[test]
fn the_optimised_car_runs_again_to_the_reported_objective() {
    let dir = tempfile::tempdir().unwrap();
    let output = fullcar(dir.path())
        .args([
            "optimise",
            "--vary",
            "c_wz=500:4000",
            "--minimise",
            "a_wz_rms",
            "--road",
            "iso8608",
            "--seed",
            "2",
            "--duration",
            "2",
            "--particles",
            "6",
            "--iterations",
            "6",
            "--out",
            "best.toml",
            "--history",
            "history.csv",
        ])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&output.stdout);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let reported: f64 = text
        .lines()
        .find_map(|l| l.trim().strip_prefix("a_wz_rms = "))
        .and_then(|rest| rest.split_whitespace().next())
        .unwrap()
        .parse()
        .unwrap();
    let history = std::fs::read_to_string(dir.path().join("history.csv")).unwrap();
    assert_eq!(history.lines().count(), 1 + 7, "{history}");
    let run = fullcar(dir.path())
        .args([
            "simulate",
            "--config",
            "best.toml",
            "--road",
            "iso8608",
            "--seed",
            "2",
            "--duration",
            "2",
            "--metrics",
            "m.json",
        ])
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let metrics: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("m.json")).unwrap()).unwrap();
    let again = metrics["comfort"]["seat_z"]["a_w_rms"].as_f64().unwrap();
    // The report prints six decimals.
    assert!(
        (again - reported).abs() <= 5e-7,
        "{again} against {reported}"
    );
}

#[test]
fn bad_optimisations_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let optimise = |extra: &[&str]| {
        let mut args = vec!["optimise", "--duration", "1"];
        args.extend_from_slice(extra);
        args.iter().map(|s| s.to_string()).collect::<Vec<_>>()
    };
    for (args, needle) in [
        (
            optimise(&["--vary", "c_wz=4000:500", "--minimise", "a_wz_rms"]),
            "not a range",
        ),
        (
            optimise(&["--vary", "c_wz=-5:500", "--minimise", "a_wz_rms"]),
            "c_w1z = -5",
        ),
        (
            optimise(&["--vary", "c_wq=5:500", "--minimise", "a_wz_rms"]),
            "c_wq",
        ),
        (
            optimise(&["--vary", "c_wz=5..500", "--minimise", "a_wz_rms"]),
            "NAME=LO:HI",
        ),
        (
            optimise(&["--vary", "c_wz=500:4000", "--minimise", "comfort"]),
            "`comfort` is not a column",
        ),
        (
            optimise(&[
                "--vary",
                "c_wz=500:4000",
                "--minimise",
                "a_v",
                "--constraint",
                "lift<1",
            ]),
            "`lift` is not a column",
        ),
        (
            optimise(&[
                "--vary",
                "c_wz=500:4000",
                "--minimise",
                "a_v",
                "--constraint",
                "a_v=1",
            ]),
            "COLUMN<LIMIT",
        ),
        (
            optimise(&[
                "--vary",
                "c_wz=500:4000",
                "--minimise",
                "a_v",
                "--particles",
                "2",
            ]),
            "4 particles",
        ),
    ] {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        assert_refused_in(dir.path(), &args, needle);
    }
}
