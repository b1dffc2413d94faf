//! `fullcar optimise` end to end: the optimised car written as a parameter file that
//! `simulate --config` runs to the reported objective, and bad input refused.

mod common;

use common::fullcar;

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
    // On a random road a linear car's r.m.s. objective is judged on the road's statistics:
    // the optimum's spectral response, computed again, is what the search reported.
    assert!(text.contains("judged on the road's statistics"), "{text}");
    let run = fullcar(dir.path())
        .args([
            "spectral",
            "--config",
            "best.toml",
            "--speed",
            "20",
            "--out",
            "s.csv",
        ])
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let (header, rows) = common::read_csv(&dir.path().join("s.csv"));
    let again = rows[0][header.iter().position(|h| h == "a_wz_rms").unwrap()];
    // The report prints six significant digits.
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
        assert_search_refused(dir.path(), &args, needle);
    }
    // The front's refusals (the helper above adds --out x.csv, which a search refuses: a
    // parameter file is TOML).
    for (args, needle) in [
        (
            optimise(&[
                "--vary",
                "c_wz=500:4000",
                "--minimise",
                "a_v",
                "--pareto",
                "--grid",
                "1",
            ]),
            "2 or more points",
        ),
        (
            optimise(&[
                "--vary",
                "c_wz=500:4000",
                "--minimise",
                "a_v",
                "--grid",
                "5",
            ]),
            "--pareto",
        ),
        (
            optimise(&[
                "--vary",
                "c_wz=500:4000",
                "--minimise",
                "a_v",
                "--pareto",
                "--history",
                "h.csv",
            ]),
            "cannot be used with",
        ),
    ] {
        let mut args = args.clone();
        args.extend(["--out".to_string(), "front.csv".to_string()]);
        let output = fullcar(dir.path()).args(&args).output().unwrap();
        let message = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{args:?}: {message}");
        assert_eq!(message.trim_end().lines().count(), 1, "{args:?}: {message}");
        assert!(
            message.contains(needle),
            "{args:?}: `{needle}` not in {message}"
        );
        assert!(
            !dir.path().join("front.csv").exists(),
            "{args:?} wrote output"
        );
    }
}

#[test]
fn the_front_file_marks_the_designs_no_feasible_design_betters() {
    // Two parameters on a 5 × 5 grid with a working-space constraint: the CSV holds the base
    // car and the 25 designs; its on_front flags are recomputed here from its own numbers by
    // the definition, and the figure is drawn both ways.
    let dir = tempfile::tempdir().unwrap();
    let output = fullcar(dir.path())
        .args([
            "optimise",
            "--pareto",
            "--vary",
            "c_wz=500:4000",
            "--vary",
            "k_wz=15000:40000",
            "--grid",
            "5",
            "--minimise",
            "a_wz_rms",
            "--constraint",
            "deflection_peak_w1<0.03",
            "--road",
            "iso8608",
            "--duration",
            "2",
            "--out",
            "front.csv",
            "--plot",
            "front_2.5",
        ])
        .output()
        .unwrap();
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let text = std::fs::read_to_string(dir.path().join("front.csv")).unwrap();
    let rows: Vec<Vec<String>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect();
    assert_eq!(
        text.lines().next().unwrap(),
        "design,c_wz,k_wz,a_wz_rms,tyre_load_rms,feasible,on_front"
    );
    assert_eq!(rows.len(), 1 + 25);
    assert_eq!(rows[0][0], "base");
    let grid = &rows[1..];
    let value = |r: &Vec<String>, k: usize| r[k].parse::<f64>().unwrap();
    let feasible = |r: &Vec<String>| r[5] == "1";
    let mut fronts = 0;
    for r in grid {
        let dominated = grid.iter().any(|o| {
            feasible(o)
                && value(o, 3) <= value(r, 3)
                && value(o, 4) <= value(r, 4)
                && (value(o, 3) < value(r, 3) || value(o, 4) < value(r, 4))
        });
        let on = feasible(r) && !dominated;
        assert_eq!(r[6] == "1", on, "{r:?}");
        fronts += usize::from(on);
    }
    assert!(fronts >= 1);
    assert!(
        grid.iter().any(|r| !feasible(r)),
        "the constraint binds somewhere"
    );
    for name in ["front_2.5.png", "front_2.5.svg"] {
        let size = std::fs::metadata(dir.path().join(name)).unwrap().len();
        assert!(size > 10_000, "{name}: {size} bytes");
    }
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(
        stdout.contains(&format!("{fronts} on the front")),
        "{stdout}"
    );
}

#[test]
fn the_design_report_compares_the_four_cars_as_separate_runs_do() {
    // optimise --report: five files; the CSV's base-car rows equal separate `simulate` runs
    // (on the sine one, on class C the mean of eight), the LQR's actuators work and the
    // passive cars have none, and the optimised car's file loads.
    let dir = tempfile::tempdir().unwrap();
    let output = fullcar(dir.path())
        .args([
            "optimise",
            "--vary",
            "c_wz=500:4000",
            "--minimise",
            "a_wz_rms",
            "--duration",
            "2",
            "--particles",
            "4",
            "--iterations",
            "2",
            "--report",
            "design",
        ])
        .output()
        .unwrap();
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    for name in [
        "report.md",
        "report.csv",
        "report.png",
        "report.svg",
        "best.toml",
    ] {
        assert!(dir.path().join("design").join(name).exists(), "{name}");
    }
    let csv = std::fs::read_to_string(dir.path().join("design/report.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let rows: Vec<Vec<&str>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(rows.len(), 8, "{csv}");
    let row = |road: &str, design: &str| {
        rows.iter()
            .find(|r| r[0] == road && r[1] == design)
            .unwrap_or_else(|| panic!("{design} on {road} in {csv}"))
    };
    let number = |r: &Vec<&str>, name: &str| r[col(name)].parse::<f64>().unwrap();
    let base = row("ISO 8608 class C", "passive; base car");
    let lqr = row("ISO 8608 class C", "LQR");
    assert_eq!(
        base[col("actuator_force_rms")],
        "NaN",
        "a passive car has no actuator"
    );
    assert!(number(lqr, "actuator_force_rms") > 0.0);
    // On the sine, one run: what `simulate` gives for the same car and duration.
    let seat = |args: &[&str]| {
        let run = fullcar(dir.path())
            .args(["simulate", "--metrics", "m.json"])
            .args(args)
            .output()
            .unwrap();
        assert!(run.status.success(), "{run:?}");
        let metrics: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.path().join("m.json")).unwrap())
                .unwrap();
        metrics["comfort"]["seat_z"]["a_w_rms"].as_f64().unwrap()
    };
    let sine = row("the paper's sine", "passive; base car");
    assert_eq!(number(sine, "a_wz_rms"), seat(&["--duration", "2"]));
    assert_eq!(number(sine, "runs"), 1.0);
    // On class C: the mean and standard error over eight 500 m roads (25 s at 20 m/s) of
    // seeds 1 to 8 (after seed 0, the search's road) of 200 cosines, each run as `simulate`
    // runs it.
    let values: Vec<f64> = (1..=8)
        .map(|seed| {
            seat(&[
                "--road",
                "iso8608",
                "--seed",
                &seed.to_string(),
                "--duration",
                "25",
            ])
        })
        .collect();
    let mean = values.iter().sum::<f64>() / 8.0;
    let se = (values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / 7.0).sqrt() / 8f64.sqrt();
    assert_eq!(number(base, "runs"), 8.0);
    assert!((number(base, "a_wz_rms") - mean).abs() <= 1e-12 * mean);
    assert!((number(base, "a_wz_rms_se") - se).abs() <= 1e-9 * mean);
    // And its exact stationary value (the spectral response) lies within three standard
    // errors of that mean (a 0.3 % chance of failing by chance for a normal mean; this one is
    // fixed by its seeds, so it either holds or does not).
    let exact = number(base, "a_wz_rms_exact");
    assert!(
        (exact - mean).abs() <= 3.0 * se,
        "{exact} against {mean} ± {se}"
    );
    let again = fullcar(dir.path())
        .args([
            "simulate",
            "--config",
            "design/best.toml",
            "--duration",
            "1",
        ])
        .output()
        .unwrap();
    assert!(again.status.success());
    let md = std::fs::read_to_string(dir.path().join("design/report.md")).unwrap();
    assert!(md.contains("## On ISO 8608 class C, 20 m/s") && md.contains("| LQR |"));
}

/// A search refused in one line, exit 2, its parameter file (`--out best.toml`) not written.
fn assert_search_refused(dir: &std::path::Path, args: &[&str], needle: &str) {
    let output = fullcar(dir)
        .args(args)
        .args(["--out", "best.toml"])
        .output()
        .unwrap();
    let message = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{args:?}: {message}");
    assert_eq!(message.trim_end().lines().count(), 1, "{args:?}: {message}");
    assert!(
        message.contains(needle),
        "{args:?}: `{needle}` not in {message}"
    );
    assert!(!dir.join("best.toml").exists(), "{args:?} wrote output");
}

#[test]
fn the_old_and_new_spellings_of_the_outputs() {
    let dir = tempfile::tempdir().unwrap();
    let base = ["optimise", "--vary", "c_wz=500:4000", "--minimise", "a_v"];
    // A search's --out is a parameter file: a .csv name is refused before any work.
    let output = fullcar(dir.path())
        .args(base)
        .args(["--out", "best.csv"])
        .output()
        .unwrap();
    let message = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{message}");
    assert!(message.contains("--out best.csv"), "{message}");
    assert!(message.contains("--pareto"), "{message}");
    assert!(!dir.path().join("best.csv").exists());
    // The front's old --csv still works, with a note naming --out; the same front either way.
    let front = |flag: &str, file: &str| {
        let output = fullcar(dir.path())
            .args(base)
            .args(["--pareto", "--grid", "3", "--duration", "1", flag, file])
            .output()
            .unwrap();
        assert!(output.status.success(), "{output:?}");
        (
            String::from_utf8_lossy(&output.stderr).to_string(),
            std::fs::read_to_string(dir.path().join(file)).unwrap(),
        )
    };
    let (note, old) = front("--csv", "old.csv");
    assert!(note.contains("--csv is now --out"), "{note}");
    let (quiet, new) = front("--out", "new.csv");
    assert!(!quiet.contains("note"), "{quiet}");
    assert_eq!(old, new);
    // Both names at once is refused.
    let output = fullcar(dir.path())
        .args(base)
        .args(["--pareto", "--out", "a.csv", "--csv", "b.csv"])
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&output.stderr).contains("give --out alone"));
}

#[test]
fn a_search_no_design_of_which_is_feasible_exits_3_and_writes_no_car() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let output = fullcar(d)
        .args(["optimise", "--vary", "c_wz=500:4000", "--minimise", "a_v"])
        .args([
            "--constraint",
            "a_v<=0.001",
            "--particles",
            "4",
            "--iterations",
            "2",
        ])
        .args(["--duration", "1", "--out", "best.toml", "--report", "rep"])
        .output()
        .unwrap();
    let message = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(3), "{message}");
    assert_eq!(message.trim_end().lines().count(), 1, "{message}");
    assert!(message.contains("no design within the bounds"), "{message}");
    assert!(!d.join("best.toml").exists() && !d.join("rep").exists());
    // Its report still says what was found and by how much each constraint is missed; `<=`
    // is read as `<`.
    let said = String::from_utf8_lossy(&output.stdout);
    assert!(said.contains("constraint a_v<0.001"), "{said}");
    assert!(said.contains("NOT met"), "{said}");
}

#[test]
fn an_optimum_on_a_bound_is_flagged() {
    // On the paper's road the softest spring of the range is best for comfort.
    let dir = tempfile::tempdir().unwrap();
    let output = fullcar(dir.path())
        .args([
            "optimise",
            "--vary",
            "k_wz=15000:40000",
            "--minimise",
            "a_wz_rms",
        ])
        .args(["--particles", "6", "--iterations", "4", "--duration", "2"])
        .output()
        .unwrap();
    assert!(output.status.success(), "{output:?}");
    let said = String::from_utf8_lossy(&output.stdout);
    assert!(said.contains("on its lower bound"), "{said}");
}

#[test]
fn an_optimum_whose_linear_tyres_let_go_of_the_road_is_warned_of() {
    // Class E at 30 m/s: the tyres' dynamic load r.m.s. is about half their static load, so
    // the linear model's tyres pull on the road; class C at 20 m/s: under a third, no warning.
    let dir = tempfile::tempdir().unwrap();
    let run = |class: &str, speed: &str| {
        let output = fullcar(dir.path())
            .args([
                "optimise",
                "--vary",
                "c_wz=500:4000",
                "--minimise",
                "a_wz_rms",
                "--road",
                "iso8608",
                "--road-set",
                class,
                "--speed",
                speed,
                "--particles",
                "4",
                "--iterations",
                "1",
            ])
            .output()
            .unwrap();
        assert!(output.status.success(), "{output:?}");
        String::from_utf8_lossy(&output.stderr).to_string()
    };
    let rough = run("class=E", "30");
    assert!(
        rough
            .contains("warning: at 30 m/s the optimum's wheels 1, 2, 3, 4 have dynamic tyre loads"),
        "{rough}"
    );
    let smooth = run("class=C", "20");
    assert!(!smooth.contains("warning"), "{smooth}");
}
