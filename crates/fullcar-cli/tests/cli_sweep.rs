//! Black-box tests of `fullcar sweep`.

mod common;

use common::{fullcar, read_csv};

#[test]
fn the_paper_s_speed_sweep_has_471_rows_and_the_documented_columns() {
    let dir = tempfile::tempdir().unwrap();
    let output = fullcar(dir.path())
        .args([
            "sweep", "--param", "speed", "--from", "3", "--to", "50", "--step", "0.1",
        ])
        .args(["--duration", "0.2", "--out", "speed.csv"])
        .output()
        .unwrap();
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    assert!(output.stderr.is_empty(), "no progress noise off a terminal");
    let (header, rows) = read_csv(&dir.path().join("speed.csv"));
    // The swept name, 28 peaks, then 50 metrics: 9 of comfort, 5 × 4 + 1 of road holding, 12
    // of the working space, 4 × 2 of the stops.
    assert_eq!(header.len(), 1 + 28 + 9 + 21 + 12 + 8);
    for name in [
        "a_wz_rms",
        "tyre_load_rms_w3",
        "leaves_road",
        "airborne_w1",
        "lift_offs_w4",
        "stop_force_peak_w2",
    ] {
        assert!(header.contains(&name.to_string()), "{name}");
    }
    assert_eq!(header[..3], ["speed", "max_abs_r_dz", "max_abs_r_dz_ddot"]);
    assert_eq!(header[28], "max_abs_r_w4y_ddot");
    assert_eq!(rows.len(), 471);
    assert_eq!(rows[0][0], 3.0);
    assert_eq!(rows[70][0], 10.0);
    assert_eq!(rows[470][0], 50.0);
}

#[test]
fn a_sweep_row_equals_the_peaks_of_a_separate_simulate_run() {
    let dir = tempfile::tempdir().unwrap();
    fullcar(dir.path())
        .args([
            "sweep", "--param", "m_c", "--values", "700,1500", "--speed", "12",
        ])
        .args(["--set", "h=0.4", "--out", "mass.csv"])
        .assert()
        .success();
    fullcar(dir.path())
        .args([
            "simulate", "--set", "m_c=1500", "--speed", "12", "--set", "h=0.4",
        ])
        .args(["--out", "run.csv"])
        .assert()
        .success();
    let (sweep_header, sweep_rows) = read_csv(&dir.path().join("mass.csv"));
    let (run_header, run_rows) = read_csv(&dir.path().join("run.csv"));
    let row = &sweep_rows[1];
    assert_eq!(row[0], 1500.0);
    for (column, name) in sweep_header.iter().enumerate().skip(1) {
        let Some(signal) = name.strip_prefix("max_abs_") else {
            continue; // the metric columns are checked against the library in tests/sweep.rs
        };
        let index = run_header.iter().position(|h| h == signal).unwrap();
        let peak = run_rows.iter().map(|r| r[index].abs()).fold(0.0, f64::max);
        // Both files hold shortest round-trip floats of the same computation.
        assert_eq!(row[column], peak, "{name}");
    }
}

#[test]
fn a_list_may_start_with_a_negative_value() {
    let dir = tempfile::tempdir().unwrap();
    fullcar(dir.path())
        .args([
            "sweep",
            "--param",
            "h",
            "--values",
            "-0.5,0,0.5",
            "--duration",
            "0.5",
        ])
        .assert()
        .success();
}

#[test]
fn bad_sweeps_are_refused() {
    let assert_refused = |args: &[&str], needle: &str| {
        let mut full = vec!["sweep"];
        full.extend_from_slice(args);
        common::assert_refused_without_output(&full, needle);
    };
    assert_refused(
        &["--param", "mass", "--values", "1"],
        "unknown parameter `mass`",
    );
    assert_refused(
        &["--param", "k_w1", "--values", "1"],
        "did you mean `k_w1z`",
    );
    assert_refused(
        &[
            "--param", "speed", "--from", "3", "--to", "5", "--step", "0",
        ],
        "--step 0",
    );
    assert_refused(
        &[
            "--param", "speed", "--from", "5", "--to", "3", "--step", "0.5",
        ],
        "wrong way",
    );
    assert_refused(&["--param", "speed", "--from", "3", "--to", "5"], "--step");
    assert_refused(&["--param", "speed", "--values", ""], "");
    assert_refused(&["--param", "m_c", "--values", "500,-1"], "m_c = -1");
    assert_refused(
        &[
            "--param", "c_wz", "--from", "1000", "--to", "-1000", "--step", "-500",
        ],
        "c_w1z = -500",
    );
    assert_refused(&["--param", "speed", "--values", "10,-3"], "-3");
    assert_refused(
        &["--param", "speed", "--values", "10", "--distance", "-5"],
        "--distance -5",
    );
    assert_refused(
        &["--param", "speed", "--values", "10", "--dt", "0"],
        "--dt 0",
    );
    assert_refused(&["--param", "m_c"], "--values");
    assert_refused(&["--param", "h", "--values", "-0.5,abc"], "'abc'");
}

#[test]
fn speeds_is_the_speed_sweep_spelled_as_optimise_and_frf_spell_it() {
    // `--speeds A:B:S` and `--speeds v1,v2` are `--param speed` with a range or a list: the
    // same files byte for byte.
    let dir = tempfile::tempdir().unwrap();
    let csv = |args: &[&str], file: &str| {
        let output = fullcar(dir.path())
            .arg("sweep")
            .args(args)
            .args(["--duration", "0.2", "--outputs", "peaks", "--out", file])
            .output()
            .unwrap();
        assert!(output.status.success(), "{args:?}: {output:?}");
        std::fs::read_to_string(dir.path().join(file)).unwrap()
    };
    let range = csv(&["--speeds", "3:5:0.5"], "a.csv");
    assert_eq!(range.lines().count(), 6);
    assert_eq!(
        range,
        csv(
            &[
                "--param", "speed", "--from", "3", "--to", "5", "--step", "0.5"
            ],
            "b.csv"
        )
    );
    assert_eq!(
        csv(&["--speeds", "10,20"], "c.csv"),
        csv(&["--param", "speed", "--values", "10,20"], "d.csv")
    );
    for (args, needle) in [
        (&["--speeds", "3:50:0"][..], "'3:50:0'"),
        (&["--speeds", "3:50"], "FROM:TO:STEP"),
        (&["--speeds", "10,x"], "`x` is not a number"),
        (&["--speeds", "10", "--param", "m_c"], "cannot be used with"),
        (&["--speeds", "10", "--speed", "20"], "cannot be used with"),
    ] {
        let output = fullcar(dir.path())
            .arg("sweep")
            .args(args)
            .output()
            .unwrap();
        let message = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{args:?}: {message}");
        assert_eq!(message.trim_end().lines().count(), 1, "{args:?}: {message}");
        assert!(message.contains(needle), "{args:?}: {message}");
    }
}
