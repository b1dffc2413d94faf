//! `fullcar plot` on every kind of CSV the tool writes, and `sweep --plot`.

mod common;

use common::fullcar;

/// Runs `fullcar ARGS` in `dir`, which must succeed.
fn ok(dir: &std::path::Path, args: &[&str]) -> String {
    let output = fullcar(dir).args(args).output().unwrap();
    assert!(
        output.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    String::from_utf8_lossy(&output.stdout).into_owned()
}

/// A PNG file (its signature) and an SVG file beside it.
fn assert_figure(dir: &std::path::Path, stem: &str) {
    let png = std::fs::read(dir.join(format!("{stem}.png"))).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n", "{stem}.png");
    let svg = std::fs::read_to_string(dir.join(format!("{stem}.svg"))).unwrap();
    assert!(svg.contains("<svg"), "{stem}.svg");
}

#[test]
fn every_csv_the_tool_writes_can_be_drawn() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let short = ["--duration", "0.5"];
    // Each command that writes a CSV, and the file it writes.
    let kinds: Vec<(Vec<&str>, &str)> = vec![
        (vec!["simulate", "--out", "run.csv"], "run.csv"),
        (
            vec![
                "simulate",
                "--contact",
                "unilateral",
                "--control",
                "skyhook",
                "--out",
                "sky.csv",
            ],
            "sky.csv",
        ),
        (
            vec!["sweep", "--speeds", "5:15:5", "--out", "sweep.csv"],
            "sweep.csv",
        ),
        (
            vec![
                "sweep",
                "--speeds",
                "10,20",
                "--road",
                "iso8608",
                "--seeds",
                "2",
                "--out",
                "seeds.csv",
            ],
            "seeds.csv",
        ),
        (
            vec!["road", "--road", "bump", "--out", "road.csv"],
            "road.csv",
        ),
        (
            vec![
                "road",
                "--road",
                "iso8608",
                "--distance",
                "50",
                "--psd",
                "psd",
            ],
            "psd.csv",
        ),
        (
            vec!["frf", "--response", "r_dz_ddot", "--out", "frf.csv"],
            "frf.csv",
        ),
        (
            vec![
                "frf",
                "--response",
                "r_dz",
                "--speeds",
                "5:10:1",
                "--out",
                "frfv.csv",
            ],
            "frfv.csv",
        ),
        (vec!["matrices", "--out", "matrices.csv"], "matrices.csv"),
        (
            vec!["modes", "--format", "csv", "--out", "modes.csv"],
            "modes.csv",
        ),
        (
            vec![
                "optimise",
                "--vary",
                "c_wz=500:4000",
                "--minimise",
                "a_v",
                "--particles",
                "4",
                "--iterations",
                "2",
                "--history",
                "history.csv",
            ],
            "history.csv",
        ),
        (
            vec![
                "optimise",
                "--pareto",
                "--vary",
                "c_wz=500:4000",
                "--minimise",
                "a_v",
                "--grid",
                "3",
                "--out",
                "front.csv",
            ],
            "front.csv",
        ),
    ];
    for (args, file) in &kinds {
        let mut args = args.clone();
        if ["simulate", "sweep", "optimise"].contains(&args[0]) {
            args.extend(short);
        }
        ok(d, &args);
        let said = ok(d, &["plot", file]);
        let stem = file.trim_end_matches(".csv");
        assert!(said.contains(&format!("{stem}.png")), "{said}");
        assert_figure(d, stem);
    }
    // Named columns, several panels, log axes, another stem.
    ok(
        d,
        &[
            "plot",
            "run.csv",
            "--x",
            "x",
            "--y",
            "r_dz_ddot,r_cz_ddot",
            "--y",
            "tyre_load_w1",
            "--y",
            "theta_cx",
            "--plot",
            "named",
        ],
    );
    assert_figure(d, "named");
    ok(
        d,
        &[
            "plot",
            "frf.csv",
            "--y",
            "magnitude",
            "--log-x",
            "--log-y",
            "--plot",
            "loglog",
        ],
    );
    assert_figure(d, "loglog");
}

#[test]
fn what_cannot_be_drawn_is_refused_in_one_line() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    ok(d, &["simulate", "--duration", "0.2", "--out", "run.csv"]);
    ok(d, &["matrices", "--out", "m.csv"]);
    std::fs::write(d.join("empty.csv"), "a,b\n").unwrap();
    std::fs::write(d.join("binary.csv"), b"\xff\xfe\x00").unwrap();
    for (args, code, needle) in [
        (
            &["plot", "run.csv", "--y", "r_zz"][..],
            2,
            "no column `r_zz`",
        ),
        (&["plot", "run.csv", "--x", "nope"], 2, "no column `nope`"),
        (&["plot", "m.csv", "--y", "matrix"], 2, "holds text"),
        (&["plot", "empty.csv"], 2, "no rows"),
        (&["plot", "binary.csv"], 2, "not UTF-8"),
        (
            &[
                "plot", "run.csv", "--y", "t", "--y", "t", "--y", "t", "--y", "t", "--y", "t",
            ],
            2,
            "at most 4",
        ),
        (&["plot", "missing.csv"], 1, "cannot read missing.csv"),
    ] {
        let output = fullcar(d).args(args).output().unwrap();
        let message = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(code), "{args:?}: {message}");
        assert_eq!(message.trim_end().lines().count(), 1, "{args:?}: {message}");
        assert!(message.contains(needle), "{args:?}: {message}");
    }
    for stem in ["run", "m", "empty", "binary", "missing"] {
        assert!(
            !d.join(format!("{stem}.png")).exists(),
            "{stem}.png written"
        );
    }
    assert!(
        std::fs::read_to_string(d.join("run.csv"))
            .unwrap()
            .starts_with("t,x,")
    );
}

#[test]
fn a_sweep_draws_what_it_writes() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let said = ok(
        d,
        &[
            "sweep",
            "--speeds",
            "5:20:5",
            "--duration",
            "0.5",
            "--out",
            "s.csv",
            "--plot",
            "s",
        ],
    );
    assert!(said.contains("figure written to s.png"), "{said}");
    assert_figure(d, "s");
    // A sweep of the peaks alone draws only the peaks' panels.
    ok(
        d,
        &[
            "sweep",
            "--speeds",
            "5:20:5",
            "--duration",
            "0.5",
            "--outputs",
            "peaks",
            "--plot",
            "p",
        ],
    );
    assert_figure(d, "p");
}

#[test]
fn simulate_draws_the_signals_asked_for() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    ok(
        d,
        &[
            "simulate",
            "--control",
            "skyhook",
            "--duration",
            "1",
            "--plot",
            "s",
            "--plot-signals",
            "r_dz_ddot,a_wz",
            "--plot-signals",
            "damper_force_w1,damper_force_w3",
        ],
    );
    assert_figure(d, "s");
    let svg = std::fs::read_to_string(d.join("s.svg")).unwrap();
    assert!(
        svg.contains("damper_force_w3"),
        "the legend names the columns"
    );
    let output = fullcar(d)
        .args([
            "simulate",
            "--duration",
            "1",
            "--plot",
            "t",
            "--plot-signals",
            "damper_force_w1",
        ])
        .output()
        .unwrap();
    let message = String::from_utf8_lossy(&output.stderr);
    // The paper's passive car has no damper-force column.
    assert_eq!(output.status.code(), Some(2), "{message}");
    assert!(message.contains("no column `damper_force_w1`"), "{message}");
    assert!(!d.join("t.png").exists());
}
