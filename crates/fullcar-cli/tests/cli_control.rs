//! Controlled suspensions on the command line: `--control` and its settings in `simulate`,
//! `params` and the linear-only commands, the actuators' report, and the refusals.

mod common;

use common::{assert_refused_without_output, fullcar};

fn json(path: &std::path::Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn simulate_json(dir: &std::path::Path, extra: &[&str]) -> serde_json::Value {
    let output = fullcar(dir)
        .args(["simulate", "--road", "iso8608", "--metrics", "m.json"])
        .args(extra)
        .output()
        .unwrap();
    assert!(
        output.status.success(),
        "{extra:?}: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    json(&dir.join("m.json"))
}

#[test]
fn controlled_cars_report_their_actuators() {
    // Semi-active dampers only take energy out: every corner's mean power is negative. The
    // active suspension's regulator weighs the body's accelerations, so on the class C road it
    // rides better than the passive car; the passive car has no actuators to report.
    let dir = tempfile::tempdir().unwrap();
    let passive = simulate_json(dir.path(), &[]);
    assert!(passive.get("actuators").is_none());
    let skyhook = simulate_json(dir.path(), &["--control", "skyhook"]);
    let powers = skyhook["actuators"]["power_mean_w"].as_array().unwrap();
    assert_eq!(powers.len(), 4);
    assert!(
        powers.iter().all(|p| p.as_f64().unwrap() < 0.0),
        "{powers:?}"
    );
    assert!(
        skyhook["model"]["elements"]
            .as_str()
            .unwrap()
            .contains("skyhook semi-active dampers")
    );
    let active = simulate_json(dir.path(), &["--control", "lqr"]);
    assert!(
        active["actuators"]["kind"]
            .as_str()
            .unwrap()
            .starts_with("active suspension")
    );
    let rms = |v: &serde_json::Value| v["comfort"]["seat_z"]["a_w_rms"].as_f64().unwrap();
    assert!(
        rms(&active) < rms(&passive),
        "{} against {}",
        rms(&active),
        rms(&passive)
    );
    let forces = active["actuators"]["force_peak_n"].as_array().unwrap();
    assert!(forces.iter().all(|f| f.as_f64().unwrap() > 0.0));
}

#[test]
fn a_controlled_car_written_by_params_runs_as_its_flags_do() {
    // The settings of each control, printed as a parameter file and loaded back, give the same
    // run, byte for byte, as the flags that made them.
    let dir = tempfile::tempdir().unwrap();
    for flags in [
        vec!["--control", "lqr", "--set", "lqr_travel=1000"],
        vec![
            "--control",
            "hybrid",
            "--set",
            "alpha_w1z=0.3",
            "--set",
            "c_wz_max=2500",
        ],
        vec![
            "--control",
            "skyhook",
            "--set",
            "c_wz_hook=5000",
            "--set",
            "c_w2z_min=500",
        ],
    ] {
        let printed = fullcar(dir.path())
            .arg("params")
            .args(&flags)
            .output()
            .unwrap();
        assert!(printed.status.success());
        std::fs::write(dir.path().join("car.toml"), &printed.stdout).unwrap();
        let again = fullcar(dir.path())
            .args(["params", "--config", "car.toml"])
            .output()
            .unwrap();
        assert_eq!(again.stdout, printed.stdout, "{flags:?}");
        let run = |extra: &[&str], out: &str| {
            let output = fullcar(dir.path())
                .args(["simulate", "--duration", "2", "--out", out])
                .args(extra)
                .output()
                .unwrap();
            assert!(
                output.status.success(),
                "{}",
                String::from_utf8_lossy(&output.stderr)
            );
            std::fs::read(dir.path().join(out)).unwrap()
        };
        assert_eq!(
            run(&flags, "flags.csv"),
            run(&["--config", "car.toml"], "file.csv"),
            "{flags:?}"
        );
    }
}

#[test]
fn the_linear_commands_describe_the_lqr_closed_loop_and_note_what_they_leave_out() {
    let dir = tempfile::tempdir().unwrap();
    let run = |args: &[&str]| {
        let output = fullcar(dir.path()).args(args).output().unwrap();
        assert!(output.status.success(), "{args:?}");
        (
            String::from_utf8(output.stdout).unwrap(),
            String::from_utf8(output.stderr).unwrap(),
        )
    };
    // The active suspension is linear: its closed loop's modes and matrices are not the
    // passive car's.
    for command in ["modes", "matrices"] {
        let (passive, quiet) = run(&[command]);
        let (active, note) = run(&[command, "--control", "lqr"]);
        assert!(quiet.is_empty(), "{quiet}");
        assert_ne!(passive, active, "{command}: the loop is closed");
        assert!(
            note.contains("closed loop of the active suspension (LQR)"),
            "{note}"
        );
    }
    // A semi-active car has no linear model of its own: the passive one, said so.
    let (_, note) = run(&["modes", "--control", "groundhook"]);
    assert!(
        note.contains("it leaves out: groundhook semi-active dampers"),
        "{note}"
    );
    let (_, note) = run(&["equations", "--control", "lqr"]);
    assert!(
        note.contains("it leaves out: an active suspension (LQR)"),
        "{note}"
    );
}

#[test]
fn bad_controls_are_refused() {
    let simulate = |args: &[&'static str]| [&["simulate"][..], args].concat();
    for (args, needle) in [
        (simulate(&["--control", "magic"]), "'magic'"),
        (
            simulate(&["--control", "lqr", "--set", "lqr_force=0"]),
            "lqr_force = 0",
        ),
        (simulate(&["--set", "lqr_travel=-1"]), "lqr_travel = -1"),
        (
            simulate(&["--control", "hybrid", "--set", "alpha_wz=2"]),
            "alpha_w1z = 2",
        ),
        (
            simulate(&["--control", "skyhook", "--set", "c_w3z_min=5000"]),
            "c_w3z_min = 5000",
        ),
        // A gain does not choose a control, and what does not act is refused, not ignored.
        (
            simulate(&["--set", "c_wz_hook=5000"]),
            "c_w1z_hook does not act on this car: it needs a semi-active control",
        ),
        (
            simulate(&["--control", "skyhook", "--set", "alpha_wz=0.5"]),
            "alpha_w1z does not act on this car: it needs control = hybrid",
        ),
        (
            simulate(&["--control", "skyhook", "--set", "lqr_travel=1000"]),
            "lqr_travel does not act on this car: it needs control = lqr",
        ),
        (
            simulate(&["--control", "groundhook", "--set", "c_w2z_rebound=3000"]),
            "c_w2z_rebound does not act on this car",
        ),
        (simulate(&["--set", "c_wz_hook=-1"]), "c_w1z_hook = -1"),
        (
            simulate(&["--control", "skyhook", "--method", "rk4"]),
            "exact",
        ),
    ] {
        assert_refused_without_output(&args, needle);
    }
}

#[test]
fn controlled_cars_write_their_corner_forces_in_the_time_history() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let run = |extra: &[&str], csv: &str| {
        let output = fullcar(d)
            .args([
                "simulate",
                "--duration",
                "2",
                "--out",
                csv,
                "--metrics",
                "m.json",
            ])
            .args(extra)
            .output()
            .unwrap();
        assert!(output.status.success(), "{output:?}");
        common::read_csv(&d.join(csv))
    };
    // The paper's passive car: the history's columns are the same as ever.
    let (header, _) = run(&[], "paper.csv");
    assert!(
        !header
            .iter()
            .any(|h| h.starts_with("damper_force_w") || h.starts_with("actuator_force_w")),
        "{header:?}"
    );
    // An active car: the dampers' and actuators' forces; the largest actuator force in the
    // CSV is the peak the metrics report. Both files hold the same double; serde_json's
    // default parser (without `float_roundtrip`) may read it one ulp off, hence 1e-15.
    for (control, columns) in [("lqr", "actuator_force_w"), ("skyhook", "damper_force_w")] {
        let (header, rows) = run(&["--control", control], &format!("{control}.csv"));
        let metrics = json(&d.join("m.json"));
        for w in 1..=4 {
            let k = header
                .iter()
                .position(|h| *h == format!("{columns}{w}"))
                .unwrap_or_else(|| panic!("{control}: no {columns}{w} in {header:?}"));
            let peak = rows.iter().map(|r| r[k].abs()).fold(0.0, f64::max);
            let reported = metrics["actuators"]["force_peak_n"][w - 1]
                .as_f64()
                .unwrap();
            assert!(
                (peak - reported).abs() <= 1e-15 * peak,
                "{control} corner {w}: {peak} against {reported}"
            );
        }
    }
}
