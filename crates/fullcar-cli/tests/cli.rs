//! Black-box tests of the built `fullcar` binary: what it writes, and how it refuses bad input.

use std::process::Output;

mod common;

use common::fullcar;

fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

#[test]
fn simulate_writes_the_documented_csv() {
    let dir = tempfile::tempdir().unwrap();
    let output = fullcar(dir.path())
        .args(["simulate", "--out", "run.csv"])
        .output()
        .unwrap();
    assert!(output.status.success(), "{}", stderr(&output));
    let mut reader = csv::Reader::from_path(dir.path().join("run.csv")).unwrap();
    let header: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
    let coordinates = [
        "r_dz", "r_dy", "r_cz", "r_cy", "theta_cy", "theta_cx", "r_w1z", "r_w2z", "r_w3z", "r_w4z",
        "r_w1y", "r_w2y", "r_w3y", "r_w4y",
    ];
    let mut expected: Vec<String> = ["t", "x", "r_1", "r_2", "r_3", "r_4"]
        .map(String::from)
        .into();
    for q in coordinates {
        expected.extend([q.to_string(), format!("{q}_dot"), format!("{q}_ddot")]);
    }
    expected.extend(
        [
            "a_wz",
            "a_wy",
            "tyre_load_w1",
            "tyre_load_w2",
            "tyre_load_w3",
            "tyre_load_w4",
            "tyre_force_w1",
            "tyre_force_w2",
            "tyre_force_w3",
            "tyre_force_w4",
        ]
        .map(String::from),
    );
    assert_eq!(header, expected);
    let rows: Vec<Vec<f64>> = reader
        .records()
        .map(|r| r.unwrap().iter().map(|v| v.parse().unwrap()).collect())
        .collect();
    // 6.25 s at 1 ms, both ends included.
    assert_eq!(rows.len(), 6251);
    let last = rows.last().unwrap();
    assert_eq!(last[0], 6.25);
    assert!((last[1] - 125.0).abs() < 1e-9, "x = v t");
    assert!(
        rows.iter()
            .all(|r| r.len() == 58 && r.iter().all(|v| v.is_finite()))
    );
    // The total tyre forces are the dynamic loads plus the static ones, which carry the car's
    // weight: (100 + 2000 + 4·45) kg times the standard gravity the model uses, to rounding.
    let (load, force) = (header.len() - 8, header.len() - 4);
    let statics: Vec<f64> = (0..4)
        .map(|w| rows[0][force + w] - rows[0][load + w])
        .collect();
    for r in &rows {
        for w in 0..4 {
            let difference = r[force + w] - r[load + w];
            assert!(
                (difference - statics[w]).abs() < 1e-9 * statics[w],
                "{difference}"
            );
        }
    }
    let weight = (100.0 + 2000.0 + 4.0 * 45.0) * fullcar::model::GRAVITY;
    let total: f64 = statics.iter().sum();
    assert!(
        (total - weight).abs() < 1e-9 * weight,
        "{total} against {weight}"
    );
    // Standard output: a header line, a column line and one line per coordinate.
    let stdout = String::from_utf8(output.stdout).unwrap();
    for q in coordinates {
        assert!(
            stdout.lines().any(|l| l.starts_with(&format!("{q} "))),
            "{q} in\n{stdout}"
        );
    }
}

#[test]
fn simulate_prints_and_writes_the_comfort_and_road_holding_metrics() {
    let dir = tempfile::tempdir().unwrap();
    let output = fullcar(dir.path())
        .args([
            "simulate",
            "--set",
            "m_c=500",
            "--metrics",
            "m.json",
            "--out",
            "run.csv",
        ])
        .output()
        .unwrap();
    assert!(output.status.success(), "{}", stderr(&output));
    let text = String::from_utf8(output.stdout).unwrap();
    assert!(text.contains("(Wk) a_w ="), "{text}");
    assert!(
        text.contains("leaves the road"),
        "the light car's wheels lift: {text}"
    );
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("m.json")).unwrap()).unwrap();
    let rms = json["comfort"]["seat_z"]["a_w_rms"].as_f64().unwrap();
    // The JSON's r.m.s. is the r.m.s. of the CSV's a_wz column.
    let mut reader = csv::Reader::from_path(dir.path().join("run.csv")).unwrap();
    let column = reader
        .headers()
        .unwrap()
        .iter()
        .position(|h| h == "a_wz")
        .unwrap();
    let values: Vec<f64> = reader
        .records()
        .map(|r| r.unwrap()[column].parse().unwrap())
        .collect();
    let from_csv = (values.iter().map(|a| a * a).sum::<f64>() / values.len() as f64).sqrt();
    assert!((rms / from_csv - 1.0).abs() < 1e-12, "{rms} vs {from_csv}");
    assert!(
        json["road_holding"]["leaves_road"]["wheel"]
            .as_u64()
            .is_some()
    );
    let loads: Vec<f64> = json["road_holding"]["static_load_n"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    assert!(
        (loads.iter().sum::<f64>() - 780.0 * 9.80665).abs() < 1e-6,
        "{loads:?}"
    );
}

#[test]
fn a_short_run_has_one_row_per_sample_including_both_ends() {
    let dir = tempfile::tempdir().unwrap();
    fullcar(dir.path())
        .args([
            "simulate",
            "--duration",
            "1",
            "--dt",
            "0.01",
            "--speed",
            "7",
            "--out",
            "a.csv",
        ])
        .assert()
        .success();
    let text = std::fs::read_to_string(dir.path().join("a.csv")).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 1 + 101);
    assert!(lines[101].starts_with("1.0,7.0,"), "{}", lines[101]);
}

#[test]
fn methods_config_and_overrides_change_the_run() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("car.toml"), "m_c = 500\nk_wz = 30000.0\n").unwrap();
    let run = |args: &[&str]| {
        let output = fullcar(dir.path())
            .arg("simulate")
            .args(args)
            .output()
            .unwrap();
        assert!(output.status.success(), "{args:?}: {}", stderr(&output));
        String::from_utf8(output.stdout).unwrap()
    };
    let base = run(&[]);
    let from_file = run(&["--config", "car.toml"]);
    let from_set = run(&["--set", "m_c=500", "--set", "k_wz=30000"]);
    assert_ne!(base, from_file);
    assert_eq!(
        from_file, from_set,
        "a file and the same overrides give the same run"
    );
    assert_ne!(run(&["--method", "euler"]), base);
    assert_ne!(run(&["--method", "rk4"]), base);
}

#[test]
fn params_prints_toml_that_loads_back_unchanged() {
    let dir = tempfile::tempdir().unwrap();
    let first = fullcar(dir.path())
        .args([
            "params",
            "--set",
            "m_c=1234.5",
            "--set",
            "k_r=160000",
            "--set",
            "e=-0.25",
        ])
        .output()
        .unwrap();
    assert!(first.status.success());
    std::fs::write(dir.path().join("p.toml"), &first.stdout).unwrap();
    let second = fullcar(dir.path())
        .args(["params", "--config", "p.toml"])
        .output()
        .unwrap();
    assert_eq!(
        String::from_utf8(second.stdout).unwrap(),
        String::from_utf8(first.stdout.clone()).unwrap()
    );
    let text = String::from_utf8(first.stdout).unwrap();
    assert!(
        text.contains("m_c = 1234.5") && text.contains("k_r4 = 160000.0"),
        "{text}"
    );
}

#[test]
fn help_has_examples_and_version_works() {
    let dir = tempfile::tempdir().unwrap();
    for command in ["simulate", "params"] {
        let output = fullcar(dir.path())
            .args([command, "--help"])
            .output()
            .unwrap();
        assert!(output.status.success());
        let help = String::from_utf8(output.stdout).unwrap();
        assert!(help.contains("Example"), "{command} --help:\n{help}");
    }
    let output = fullcar(dir.path()).arg("--version").output().unwrap();
    assert!(output.status.success());
    assert!(
        String::from_utf8(output.stdout)
            .unwrap()
            .starts_with("fullcar ")
    );
}

/// Each bad input: exit code 2, one line on standard error that contains `needle`, and no
/// output file, whether or not one was there before.
fn assert_refused(args: &[&str], needle: &str) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("bad.toml"), "m_c = 1000\nk_dz = = 3\n").unwrap();
    std::fs::write(dir.path().join("old.csv"), "precious").unwrap();
    for out in ["new.csv", "old.csv"] {
        let output = fullcar(dir.path())
            .arg("simulate")
            .args(args)
            .args(["--out", out])
            .output()
            .unwrap();
        let message = stderr(&output);
        assert_eq!(output.status.code(), Some(2), "{args:?}: {message}");
        assert_eq!(
            message.trim_end().lines().count(),
            1,
            "{args:?}: one line, got\n{message}"
        );
        assert!(
            message.contains(needle),
            "{args:?}: `{needle}` not in {message}"
        );
        assert!(
            !dir.path().join("new.csv").exists(),
            "{args:?} left an output file"
        );
        let old = std::fs::read_to_string(dir.path().join("old.csv")).unwrap();
        assert_eq!(old, "precious", "{args:?} overwrote a file");
        let left: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
        assert_eq!(left.len(), 2, "{args:?} left a temporary file behind");
    }
}

#[test]
fn bad_parameters_are_refused() {
    assert_refused(&["--set", "m_c=-500"], "m_c = -500");
    assert_refused(&["--set", "m_d=0"], "m_d = 0");
    assert_refused(&["--set", "I_cx=nan"], "I_cx = NaN");
    assert_refused(&["--set", "m_w=inf"], "m_w = inf");
    assert_refused(&["--set", "k_w3z=-1"], "k_w3z = -1");
    assert_refused(&["--set", "c_wy=-5"], "c_w1y = -5");
    assert_refused(&["--set", "k_w1=3"], "did you mean `k_w1z`");
    assert_refused(&["--set", "mass=3"], "unknown parameter `mass`");
    assert_refused(&["--set", "k_dz"], "NAME=VALUE");
    assert_refused(
        &["--set", "k_dz=soft"],
        "`k_dz` must be a number, found the word `soft`",
    );
    assert_refused(
        &["--config", "bad.toml"],
        "bad.toml is not valid TOML (line 2)",
    );
    assert_refused(&["--road-set", "lambda=0"], "lambda = 0");
    assert_refused(
        &["--road-set", "wavelength=5"],
        "unknown setting `wavelength`",
    );
}

#[test]
fn bad_run_settings_are_refused() {
    assert_refused(&["--dt", "0"], "--dt 0");
    assert_refused(&["--dt", "-0.001"], "--dt -0.001");
    assert_refused(&["--duration", "0"], "--duration 0");
    assert_refused(&["--duration", "-2"], "--duration -2");
    assert_refused(&["--dt", "nan"], "--dt NaN");
    assert_refused(&["--duration", "1", "--dt", "2"], "larger than --duration");
    assert_refused(&["--duration", "1", "--dt", "0.3"], "not a whole number");
    assert_refused(&["--speed", "-20"], "--speed -20");
    assert_refused(&["--k-z", "-1"], "--k-z -1");
    assert_refused(&["--k-y", "nan"], "--k-y NaN");
    assert_refused(&["--window", "7"], "--window 7");
    assert_refused(&["--window", "0"], "--window 0");
    assert_refused(&["--dt", "abc"], "'abc'");
    assert_refused(&["--method", "heun"], "'heun'");
    assert_refused(&["--duration", "1e6", "--dt", "1e-5"], "more than");
}

#[test]
fn euler_beyond_its_stability_limit_is_refused_with_the_limit() {
    assert_refused(
        &["--method", "euler", "--dt", "0.007", "--duration", "7"],
        "stability limit of 0.0057",
    );
}

#[test]
fn a_parameter_file_that_cannot_be_read_is_a_failure_to_read() {
    let dir = tempfile::tempdir().unwrap();
    let output = fullcar(dir.path())
        .args(["simulate", "--config", "missing.toml", "--out", "x.csv"])
        .output()
        .unwrap();
    let message = stderr(&output);
    assert_eq!(output.status.code(), Some(1), "{message}");
    assert_eq!(message.trim_end().lines().count(), 1, "{message}");
    assert!(message.contains("cannot read missing.toml"), "{message}");
    assert!(!dir.path().join("x.csv").exists());
}

#[test]
fn an_output_path_that_cannot_be_written_is_a_failure_to_write() {
    // Not bad input but a failed write: exit code 1, one line naming the path.
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("locked")).unwrap();
    for (out, needle) in [
        ("no/such/dir/run.csv", "no/such/dir/run.csv"),
        (".", "directory"),
        ("locked", "directory"),
    ] {
        let output = fullcar(dir.path())
            .args(["simulate", "--out", out])
            .output()
            .unwrap();
        let message = stderr(&output);
        assert_eq!(output.status.code(), Some(1), "{out}: {message}");
        assert_eq!(message.trim_end().lines().count(), 1, "{out}: {message}");
        assert!(message.contains(needle), "{out}: {message}");
    }
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        1,
        "nothing written"
    );
}

#[test]
fn simulate_plot_draws_the_run() {
    let dir = tempfile::tempdir().unwrap();
    common::fullcar(dir.path())
        .args([
            "simulate",
            "--contact",
            "unilateral",
            "--duration",
            "2",
            "--plot",
            "run",
        ])
        .assert()
        .success();
    let png = std::fs::read(dir.path().join("run.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    let svg = std::fs::read_to_string(dir.path().join("run.svg")).unwrap();
    assert!(
        svg.contains("One run: the paper"),
        "the title names the road"
    );
    assert!(
        svg.contains("dynamic tyre load (kN)"),
        "the tyre panel in kN"
    );
    // A stem that is a directory is refused before the run, nothing written.
    std::fs::create_dir(dir.path().join("d.png")).unwrap();
    let output = common::fullcar(dir.path())
        .args(["simulate", "--plot", "d"])
        .output()
        .unwrap();
    assert_ne!(output.status.code(), Some(0));
    assert!(!dir.path().join("d.svg").exists());
}

#[test]
fn completions_and_manual_pages_come_from_the_command_definitions() {
    use clap::CommandFactory;
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let commands: Vec<String> = fullcar_cli::cli::Cli::command()
        .get_subcommands()
        .map(|c| c.get_name().to_string())
        .collect();
    for shell in ["bash", "zsh", "fish", "elvish", "powershell"] {
        let output = common::fullcar(d)
            .args(["completions", shell])
            .output()
            .unwrap();
        assert!(output.status.success(), "{shell}");
        let text = String::from_utf8(output.stdout).unwrap();
        // Every command, and a flag of each kind, completes.
        for name in commands
            .iter()
            .chain(&["speeds".to_string(), "out-dir".to_string()])
        {
            assert!(text.contains(name.as_str()), "{shell}: {name}");
        }
    }
    let output = common::fullcar(d)
        .args(["completions", "tcsh"])
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(2));
    let output = common::fullcar(d).arg("man").output().unwrap();
    let roff = String::from_utf8(output.stdout).unwrap();
    assert!(roff.contains(".TH fullcar 1"), "{roff}");
    common::fullcar(d)
        .args(["man", "--out-dir", "man"])
        .assert()
        .success();
    for name in &commands {
        let page = std::fs::read_to_string(d.join(format!("man/fullcar-{name}.1"))).unwrap();
        assert!(page.contains(&format!(".TH fullcar-{name} 1")), "{name}");
    }
    let sweep = std::fs::read_to_string(d.join("man/fullcar-sweep.1")).unwrap();
    assert!(
        sweep.contains(r"\-\-speeds"),
        "the sweep's page names its flags"
    );
}

#[test]
fn quiet_is_taken_by_every_command_before_or_after_its_name() {
    let dir = tempfile::tempdir().unwrap();
    for args in [
        &["--quiet", "simulate", "--duration", "0.1"][..],
        &["sweep", "--speeds", "10,20", "--duration", "0.1", "--quiet"],
        &["params", "--quiet"],
    ] {
        let output = fullcar(dir.path()).args(args).output().unwrap();
        assert!(output.status.success(), "{args:?}: {output:?}");
        assert!(output.stderr.is_empty(), "{args:?}");
    }
}
