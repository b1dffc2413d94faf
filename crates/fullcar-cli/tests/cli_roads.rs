//! Roads on the command line: refusals that name the value or line, road files that print and
//! load back, and sweeps over several random roads.

mod common;

#[test]
fn bad_roads_are_refused_with_the_value_or_line() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("one.csv"), "x,r,l\n0,0,0\n").unwrap();
    std::fs::write(dir.path().join("text.csv"), "x,r,l\n0,0,0\n1,zero,0\n").unwrap();
    std::fs::write(
        dir.path().join("road.toml"),
        "type = \"bump\"\nheight = -0.1\n",
    )
    .unwrap();
    let cases: [(&[&str], &str); 8] = [
        (&["--road", "iso8608", "--road-set", "class=J"], "class `J`"),
        (
            &["--road", "bump", "--road-set", "length=-1"],
            "length = -1",
        ),
        (
            &["--road", "bump", "--road-set", "height=-0.1"],
            "height = -0.1",
        ),
        (
            &["--road", "pothole", "--road-set", "depth=abc"],
            "depth = \"abc\" is not allowed: expected a number",
        ),
        (
            &["--road", "measured", "--road-csv", "one.csv"],
            "at least two rows",
        ),
        (
            &["--road", "measured", "--road-csv", "text.csv"],
            "line 3: `zero`",
        ),
        (&["--road-file", "road.toml"], "height = -0.1"),
        (&["--road", "speedbump"], "unknown road `speedbump`"),
    ];
    for (args, needle) in cases {
        common::assert_refused_in(dir.path(), &[&["simulate"], args].concat(), needle);
    }
}

#[test]
fn road_settings_print_as_a_file_that_loads_back() {
    let dir = tempfile::tempdir().unwrap();
    let first = common::fullcar(dir.path())
        .args([
            "road",
            "--road",
            "iso8608",
            "--road-set",
            "class=E",
            "--seed",
            "9",
        ])
        .output()
        .unwrap();
    assert!(first.status.success());
    std::fs::write(dir.path().join("r.toml"), &first.stdout).unwrap();
    let second = common::fullcar(dir.path())
        .args(["road", "--road-file", "r.toml"])
        .output()
        .unwrap();
    assert_eq!(first.stdout, second.stdout);
    assert!(
        String::from_utf8(second.stdout)
            .unwrap()
            .contains("class = \"E\"")
    );
    // The sine prints its settings and, as a comment, the lags that follow from λ and a + b.
    let sine = common::fullcar(dir.path())
        .args(["road", "--road-set", "lambda=2"])
        .output()
        .unwrap();
    let text = String::from_utf8(sine.stdout).unwrap();
    assert!(text.contains("lambda = 2.0"), "{text}");
    assert!(text.contains("s_2 = 1, s_3 = 3.1"), "{text}");
    assert!(!text.lines().any(|l| l.starts_with("s_2")), "{text}");
}

#[test]
fn a_sweep_over_random_roads_reports_the_mean_and_spread_over_seeds() {
    let dir = tempfile::tempdir().unwrap();
    let run = |args: &[&str]| {
        let output = common::fullcar(dir.path())
            .arg("sweep")
            .args(args)
            .output()
            .unwrap();
        assert!(
            output.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&output.stderr)
        );
    };
    let base = [
        "--param",
        "speed",
        "--values",
        "10,20",
        "--duration",
        "2",
        "--road",
        "iso8608",
    ];
    run(&[
        &base[..],
        &["--seeds", "3", "--seed", "4", "--out", "all.csv"],
    ]
    .concat());
    for seed in ["4", "5", "6"] {
        run(&[
            &base[..],
            &["--seed", seed, "--out", &format!("s{seed}.csv")],
        ]
        .concat());
    }
    // The road's seed given as a road setting starts the ensemble as --seed does.
    run(&[
        &base[..],
        &["--seeds", "3", "--road-set", "seed=4", "--out", "set.csv"],
    ]
    .concat());
    let read = |name: &str| common::read_csv(&dir.path().join(name));
    assert_eq!(read("set.csv"), read("all.csv"));
    let (header, all) = read("all.csv");
    assert_eq!(header[1], "max_abs_r_dz_mean");
    assert_eq!(header[2], "max_abs_r_dz_std");
    assert_eq!(header[3], "max_abs_r_dz_se");
    let singles: Vec<Vec<Vec<f64>>> = ["s4.csv", "s5.csv", "s6.csv"]
        .iter()
        .map(|f| read(f).1)
        .collect();
    for (row, values) in all.iter().enumerate() {
        // Column 1 of a single sweep is max_abs_r_dz; its mean and sample deviation by hand.
        let x: Vec<f64> = singles.iter().map(|s| s[row][1]).collect();
        let mean = x.iter().sum::<f64>() / 3.0;
        let std = (x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / 2.0).sqrt();
        assert!(
            (values[1] - mean).abs() <= 1e-12 * mean,
            "mean {} vs {mean}",
            values[1]
        );
        assert!(
            (values[2] - std).abs() <= 1e-9 * mean,
            "std {} vs {std}",
            values[2]
        );
        assert!(
            (values[3] - std / 3f64.sqrt()).abs() <= 1e-9 * mean,
            "standard error {} vs {}",
            values[3],
            std / 3f64.sqrt()
        );
        assert!(std > 0.0, "different roads give different peaks");
    }
    let output = common::fullcar(dir.path())
        .args([
            "sweep", "--param", "speed", "--values", "10", "--seeds", "2",
        ])
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&output.stderr).contains("--seeds needs --road iso8608"));
}

#[test]
fn road_psd_lies_on_the_class_the_road_was_drawn_from() {
    let dir = tempfile::tempdir().unwrap();
    let output = common::fullcar(dir.path())
        .args([
            "road",
            "--road",
            "iso8608",
            "--road-set",
            "class=E",
            "--seed",
            "4",
            "--distance",
            "500",
            "--psd",
            "p",
        ])
        .output()
        .unwrap();
    assert!(output.status.success(), "{output:?}");
    // The road file printed grades both tracks as class E, and still loads back as the road.
    let text = String::from_utf8(output.stdout).unwrap();
    for track in ["right track (r_1)", "left track (r_2)"] {
        let line = text
            .lines()
            .find(|l| l.starts_with(&format!("# {track}: ISO 8608 class ")))
            .unwrap_or_else(|| panic!("{track} graded in {text}"));
        assert!(
            line.contains("class E (") && line.contains("m/km"),
            "{line}"
        );
    }
    std::fs::write(dir.path().join("graded.toml"), &text).unwrap();
    common::fullcar(dir.path())
        .args(["road", "--road-file", "graded.toml", "--distance", "5"])
        .assert()
        .success();
    for extension in ["png", "svg"] {
        assert!(dir.path().join(format!("p.{extension}")).exists());
    }
    let svg = std::fs::read_to_string(dir.path().join("p.svg")).unwrap();
    assert!(
        svg.contains("ISO 8608 class E, seed 4"),
        "the title names class and seed"
    );
    let csv = std::fs::read_to_string(dir.path().join("p.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("n,gd_right,gd_left"));
    // Class E's line, Gd(n0) = 16e-6 · 4⁴ m³ at n0 = 0.1 cycles/m, falling as n⁻²: the
    // band-averaged estimate within a factor 2 of it in every band above 0.1 cycles/m (a
    // band's scatter over 500 m is some 10 %; a class away is a factor 4).
    let mut checked = 0;
    for line in lines {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        if v[0] < 0.1 {
            continue;
        }
        let class = 16e-6 * 256.0 * (v[0] / 0.1).powi(-2);
        for g in &v[1..] {
            let ratio = g / class;
            assert!((0.5..2.0).contains(&ratio), "n = {}: {ratio}", v[0]);
        }
        checked += 1;
    }
    assert!(checked > 30, "{checked} bands");
    // Too short a road for a PSD is refused in one line, nothing written.
    let output = common::fullcar(dir.path())
        .args(["road", "--distance", "1", "--psd", "q"])
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(2));
    assert!(!dir.path().join("q.png").exists());
}

/// The OpenCRG samples of the repository.
fn crg_sample(name: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples/roads/crg")
        .join(name)
}

#[test]
fn opencrg_files_that_cannot_be_driven_are_refused_in_one_line() {
    let dir = tempfile::tempdir().unwrap();
    let straight = std::fs::read_to_string(crg_sample("handmade_straight.crg")).unwrap();
    // A binary file that lost bytes, as a line-end conversion loses them.
    let mut damaged = std::fs::read(crg_sample("belgian_block.crg")).unwrap();
    damaged.drain(200_000..200_005);
    std::fs::write(dir.path().join("damaged.crg"), damaged).unwrap();
    let cut: Vec<&str> = straight.lines().collect();
    std::fs::write(dir.path().join("cut.crg"), cut[..cut.len() - 3].join("\n")).unwrap();
    let kept = straight.replace(
        "$KD_Definition",
        "$ROAD_CRG_MODS\nGRID_NAN_MODE = 0\n$KD_Definition",
    );
    std::fs::write(dir.path().join("kept.crg"), kept).unwrap();
    let mut bad_header = std::fs::read(crg_sample("belgian_block.crg")).unwrap();
    let at = bad_header.windows(6).position(|w| w == b"#:KRBI").unwrap();
    bad_header[at + 5] = b'X';
    std::fs::write(dir.path().join("header.crg"), bad_header).unwrap();
    std::fs::write(dir.path().join("straight.crg"), &straight).unwrap();
    let cases: [(&[&str], &str); 8] = [
        (&["--road-file", "damaged.crg"], "not whole 80-byte records"),
        (
            &["--road", "bump", "--road-file", "straight.crg"],
            "a road file names its own road",
        ),
        (&["--road-file", "header.crg"], "data format `KRBX`"),
        (&["--road-file", "cut.crg"], "declares 23 cross sections"),
        (
            &["--road-file", "kept.crg", "--road-set", "offset=0.6"],
            "reads a missing cell of the surface at u = 7 m, v = 1.5 m",
        ),
        (&["--road", "crg"], "the surface is missing"),
        (
            &["--road-file", "straight.crg", "--road-set", "offset=abc"],
            "offset = \"abc\" is not allowed: expected a number",
        ),
        (
            &["--road-file", "straight.crg", "--road-set", "width=1"],
            "unknown setting `width`",
        ),
    ];
    for (args, needle) in cases {
        common::assert_refused_in(dir.path(), &[&["simulate"], args].concat(), needle);
    }
    // `--road crg` may name the kind of the file it goes with.
    let named = common::fullcar(dir.path())
        .args([
            "simulate",
            "--road",
            "crg",
            "--road-file",
            "straight.crg",
            "--duration",
            "1",
        ])
        .output()
        .unwrap();
    assert!(named.status.success(), "{named:?}");
    // A file that is not there is a failure to read: exit 1.
    let output = common::fullcar(dir.path())
        .args(["simulate", "--road-file", "absent.crg"])
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(1));
}

#[test]
fn an_opencrg_road_prints_as_a_road_file_that_drives_the_same() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(
        crg_sample("handmade_curved.crg"),
        dir.path().join("curved.crg"),
    )
    .unwrap();
    let printed = common::fullcar(dir.path())
        .args([
            "road",
            "--road-file",
            "curved.crg",
            "--road-set",
            "offset=0.3",
        ])
        .args(["--distance", "20", "--out", "direct.csv"])
        .output()
        .unwrap();
    assert!(printed.status.success(), "{printed:?}");
    let text = String::from_utf8(printed.stdout).unwrap();
    assert!(
        text.contains("type = \"crg\"") && text.contains("offset = 0.3"),
        "{text}"
    );
    assert!(
        text.contains(
            "u from 0 to 22 m (23 cross sections), v from -1.5 to 1.5 m (7 long sections)"
        ) && text.contains("tracks at v = -0.45 (right) and 1.05 m (left)"),
        "{text}"
    );
    // Saved elsewhere, the road file still finds its surface (named by its absolute path).
    std::fs::create_dir(dir.path().join("elsewhere")).unwrap();
    std::fs::write(dir.path().join("elsewhere/road.toml"), &text).unwrap();
    let again = common::fullcar(dir.path())
        .args([
            "road",
            "--road-file",
            "elsewhere/road.toml",
            "--distance",
            "20",
        ])
        .args(["--out", "again.csv"])
        .output()
        .unwrap();
    assert!(again.status.success(), "{again:?}");
    let read = |name: &str| std::fs::read_to_string(dir.path().join(name)).unwrap();
    assert_eq!(read("direct.csv"), read("again.csv"));
    // The road file saved elsewhere drives a run.
    let run = common::fullcar(dir.path())
        .args([
            "simulate",
            "--road-file",
            "elsewhere/road.toml",
            "--duration",
            "1",
        ])
        .output()
        .unwrap();
    let summary = String::from_utf8_lossy(&run.stdout);
    assert!(run.status.success(), "{summary}");
}

#[test]
fn a_tyre_radius_draws_the_effective_road_beside_the_road_and_runs_on_it() {
    // `fullcar road` with R_0 writes each wheel's effective road beside its road; a run over a
    // step meets it earlier than the point contact does (the disc's chord ahead of the edge).
    let dir = tempfile::tempdir().unwrap();
    let road = [
        "road",
        "--road",
        "step",
        "--road-set",
        "length=0.005",
        "--distance",
        "6",
        "--set",
        "R_0=0.316",
        "--out",
        "road.csv",
    ];
    common::succeeds(dir.path(), &road);
    let (header, rows) = common::read_csv(&dir.path().join("road.csv"));
    let column = |name: &str| header.iter().position(|h| h == name).unwrap();
    let (x, road, effective) = (column("x"), column("r_1"), column("r_1_effective"));
    let first = |j: usize| rows.iter().find(|r| r[j] > 0.0).map(|r| r[x]).unwrap();
    let ahead = first(road) - first(effective);
    assert!(
        (ahead - 0.171).abs() < 0.011,
        "rises {ahead} m ahead of the step"
    );
    let run = [
        "simulate",
        "--road",
        "step",
        "--set",
        "R_0=0.316",
        "--duration",
        "2",
        "--out",
        "run.csv",
    ];
    common::succeeds(dir.path(), &run);
    common::assert_refused_without_output(&["simulate", "--set", "R_0=-1"], "R_0 = -1");
}
