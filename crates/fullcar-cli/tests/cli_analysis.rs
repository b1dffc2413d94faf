//! Black-box tests of `fullcar modes`, `fullcar frf` and `fullcar equations`.

use std::path::Path;

mod common;

use common::{assert_refused_without_output as assert_refused, fullcar};

fn stdout(dir: &Path, args: &[&str]) -> String {
    let output = fullcar(dir).args(args).output().unwrap();
    assert!(
        output.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    String::from_utf8(output.stdout).unwrap()
}

#[test]
fn modes_in_every_format() {
    let dir = tempfile::tempdir().unwrap();
    let table = stdout(dir.path(), &["modes"]);
    assert!(table.contains("rigid-body"), "{table}");
    assert!(table.contains("body bounce"), "{table}");
    let json: serde_json::Value =
        serde_json::from_str(&stdout(dir.path(), &["modes", "--format", "json"])).unwrap();
    let modes = json["modes"].as_array().unwrap();
    assert_eq!(modes.iter().filter(|m| m["kind"] == "undamped").count(), 14);
    assert_eq!(json["coordinates"].as_array().unwrap().len(), 14);
    let csv = stdout(dir.path(), &["modes", "--format", "csv"]);
    assert_eq!(csv.lines().count(), 1 + modes.len());
    assert!(csv.lines().next().unwrap().ends_with("share_r_w4y"));
    // The road's half-wavelength sets the speed column: v = 2 λ f.
    let roll = |text: &str| -> f64 {
        let line = text
            .lines()
            .find(|l| l.contains("body roll"))
            .unwrap()
            .to_string();
        line.split_whitespace().nth(2).unwrap().parse().unwrap()
    };
    let (v5, v10) = (
        roll(&table),
        roll(&stdout(dir.path(), &["modes", "--lambda", "10"])),
    );
    assert!((v10 / v5 - 2.0).abs() < 0.02, "{v5} {v10}");
}

#[test]
fn frf_writes_its_data_and_figure() {
    let dir = tempfile::tempdir().unwrap();
    stdout(
        dir.path(),
        &[
            "frf",
            "--output",
            "r_dz_ddot",
            "--points",
            "50",
            "--out",
            "h.csv",
            "--plot",
            "h",
        ],
    );
    let csv = std::fs::read_to_string(dir.path().join("h.csv")).unwrap();
    assert_eq!(csv.lines().next().unwrap(), "f_hz,magnitude,phase_deg");
    assert_eq!(csv.lines().count(), 51);
    assert!(
        std::fs::read(dir.path().join("h.png"))
            .unwrap()
            .starts_with(b"\x89PNG")
    );
    assert!(
        std::fs::read_to_string(dir.path().join("h.svg"))
            .unwrap()
            .contains("<svg")
    );
    stdout(
        dir.path(),
        &[
            "frf",
            "--response",
            "theta_cx",
            "--speeds",
            "5:15:1",
            "--out",
            "v.csv",
        ],
    );
    let csv = std::fs::read_to_string(dir.path().join("v.csv")).unwrap();
    assert_eq!(
        csv.lines().next().unwrap(),
        "speed,steady_amplitude,transient_peak"
    );
    assert_eq!(csv.lines().count(), 12);
    stdout(
        dir.path(),
        &[
            "frf",
            "--response",
            "r_cy",
            "--input",
            "paper-road",
            "--speed",
            "9",
        ],
    );
}

#[test]
fn bad_frf_input_is_refused() {
    assert_refused(
        &["frf", "--response", "r_dz_acc"],
        "unknown response `r_dz_acc`",
    );
    // The wheels' inputs are the paper's r_1..r_4; the names of earlier versions are refused
    // with the list.
    assert_refused(
        &["frf", "--response", "r_dz", "--input", "wheel1"],
        "r_1, r_2, r_3, r_4, in-phase, paper-road",
    );
    assert_refused(&["frf", "--response", "r_dz", "--freqs", "0:30"], "'0:30'");
    assert_refused(&["frf", "--response", "r_dz", "--freqs", "5:2"], "'5:2'");
    assert_refused(
        &["frf", "--response", "r_dz", "--freqs", "-1:2"],
        "0 < LO < HI",
    );
    assert_refused(&["frf", "--response", "r_dz", "--freqs", "0.1"], "LO:HI");
    assert_refused(
        &["frf", "--response", "r_dz", "--points", "1"],
        "--points 1",
    );
    assert_refused(
        &[
            "frf",
            "--response",
            "r_dz",
            "--input",
            "paper-road",
            "--speed",
            "0",
        ],
        "--speed 0",
    );
    assert_refused(
        &["frf", "--response", "r_dz", "--speeds", "3:50:0"],
        "'3:50:0'",
    );
    assert_refused(
        &[
            "frf",
            "--response",
            "r_dz",
            "--speeds",
            "3:50:0.1",
            "--freqs",
            "1:2",
        ],
        "--freqs",
    );
    assert_refused(&["modes", "--lambda", "0", "--set", "m_c=1"], "--lambda");
}

#[test]
fn equations_print_in_both_formats_and_compare_with_the_paper() {
    let dir = tempfile::tempdir().unwrap();
    let markdown = stdout(dir.path(), &["equations", "--compare-paper"]);
    assert!(
        markdown.contains("(11) body roll, `theta_cx`"),
        "{markdown}"
    );
    assert!(
        markdown.contains("- eq. 11 (theta_cx): the printed equation leaves out"),
        "{markdown}"
    );
    let latex = stdout(dir.path(), &["equations", "--format", "latex"]);
    assert!(
        latex.contains("\\begin{align*}") && latex.contains("\\tag{19}"),
        "{latex}"
    );
    let printed = stdout(dir.path(), &["equations", "--model", "paper-printed"]);
    assert_ne!(printed, stdout(dir.path(), &["equations"]));
    // The variant runs in simulate and sweep too, and changes the roll response.
    let energy = stdout(dir.path(), &["simulate", "--duration", "1"]);
    let paper = stdout(
        dir.path(),
        &["simulate", "--duration", "1", "--model", "paper-printed"],
    );
    let roll = |t: &str| {
        t.lines()
            .find(|l| l.starts_with("theta_cx"))
            .unwrap()
            .to_string()
    };
    assert_ne!(roll(&energy), roll(&paper));
    stdout(
        dir.path(),
        &[
            "sweep",
            "--param",
            "speed",
            "--values",
            "10",
            "--model",
            "paper-printed",
            "--duration",
            "1",
        ],
    );
}

#[test]
fn matrices_are_exported_with_named_rows_and_read_back_as_the_model() {
    // The long CSV read back: every entry of the library's matrices, named, to the last digit
    // (shortest round-trip floats); and the JSON has the same matrices.
    let dir = tempfile::tempdir().unwrap();
    let output = fullcar(dir.path())
        .args(["matrices", "--set", "m_c=500", "--out", "m.csv"])
        .output()
        .unwrap();
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let mut params = fullcar::model::Params::default();
    params.set("m_c", 500.0).unwrap();
    let car = fullcar::model::FullCar::new(&params).unwrap();
    let matrices = fullcar::analysis::model_matrices(&car);
    let text = std::fs::read_to_string(dir.path().join("m.csv")).unwrap();
    let mut rows = 0;
    for line in text.lines().skip(1) {
        let fields: Vec<&str> = line.split(',').collect();
        let m = matrices.iter().find(|m| m.name == fields[0]).unwrap();
        let i = m.rows.iter().position(|r| r == fields[1]).unwrap();
        let j = m.columns.iter().position(|c| c == fields[2]).unwrap();
        assert_eq!(fields[3].parse::<f64>().unwrap(), m.values[i][j], "{line}");
        rows += 1;
    }
    let expected: usize = matrices
        .iter()
        .map(|m| m.rows.len() * m.columns.len())
        .sum();
    assert_eq!(rows, expected);
    let json = fullcar(dir.path())
        .args(["matrices", "--format", "json"])
        .output()
        .unwrap();
    let document: serde_json::Value = serde_json::from_slice(&json.stdout).unwrap();
    for name in ["M", "C", "K", "F", "A", "B", "C_y", "D_y"] {
        assert!(document[name]["values"].is_array(), "{name}");
    }
}
