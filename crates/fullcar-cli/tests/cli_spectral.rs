//! `fullcar spectral` against time-domain ensembles, its files, and its refusals.

mod common;

use common::{fullcar, read_csv};

fn column(header: &[String], name: &str) -> usize {
    header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no {name} in {header:?}"))
}

#[test]
fn the_stationary_response_agrees_with_an_ensemble_of_long_runs() {
    // Eight 1 km roads at 20 m/s (50 s each) of the generator the spectral response describes,
    // and their mean r.m.s.: the spectral value must lie within two standard errors of the
    // mean (the ensemble's `_se`, std / √8) plus the start's transient, which a 50 s run's r.m.s. dilutes to under
    // 2 % (the car starts at rest on the road's first point). Fewer cosines (200) keep the
    // roads quick to synthesise; each carries its band's variance, so the PSD is the same.
    // Both coherences: the constant correlation and the isotropic surface's ρ(n).
    for coherence in ["correlation=0.3", "coherence=isotropic"] {
        agrees_with_an_ensemble(coherence);
    }
}

fn agrees_with_an_ensemble(coherence: &str) {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let road = ["--road", "iso8608", "--road-set", coherence];
    let output = fullcar(d)
        .args([
            "sweep",
            "--speeds",
            "20",
            "--seeds",
            "8",
            "--distance",
            "1000",
        ])
        .args(road)
        .args([
            "--outputs",
            "comfort,road-holding,working-space",
            "--out",
            "ens.csv",
        ])
        .output()
        .unwrap();
    assert!(output.status.success(), "{output:?}");
    let output = fullcar(d)
        .args([
            "spectral",
            "--speed",
            "20",
            "--road-set",
            coherence,
            "--out",
            "s.csv",
        ])
        .output()
        .unwrap();
    assert!(output.status.success(), "{output:?}");
    let (eh, ens) = read_csv(&d.join("ens.csv"));
    let (sh, spec) = read_csv(&d.join("s.csv"));
    for name in [
        "a_wz_rms",
        "a_wy_rms",
        "tyre_load_rms_w1",
        "tyre_load_rms_w4",
        "deflection_rms_w3",
    ] {
        let mean = ens[0][column(&eh, &format!("{name}_mean"))];
        let se = ens[0][column(&eh, &format!("{name}_se"))];
        let exact = spec[0][column(&sh, name)];
        let allowed = 2.0 * se + 0.02 * exact;
        assert!(
            (mean - exact).abs() <= allowed,
            "{coherence}: {name}: ensemble {mean} ± {se}, spectral {exact}"
        );
    }
}

#[test]
fn the_psds_integrate_to_the_variances() {
    // The PSD file's a_wz and tyre-load columns, integrated by the trapezoid over its 400
    // log-spaced frequencies, give the variances the response reports: within 3 %, the
    // coarse grid's error at the lightly damped peaks.
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let output = fullcar(d)
        .args(["spectral", "--speed", "15", "--out", "s.csv", "--psd", "p"])
        .output()
        .unwrap();
    assert!(output.status.success(), "{output:?}");
    for file in ["p.png", "p.svg", "p.csv"] {
        assert!(d.join(file).is_file(), "{file}");
    }
    let (ph, psd) = read_csv(&d.join("p.csv"));
    let (sh, s) = read_csv(&d.join("s.csv"));
    let f = column(&ph, "f_hz");
    for (psd_name, rms_name) in [
        ("a_wz_psd", "a_wz_rms"),
        ("tyre_load_w2_psd", "tyre_load_rms_w2"),
    ] {
        let k = column(&ph, psd_name);
        let variance: f64 = psd
            .windows(2)
            .map(|w| 0.5 * (w[0][k] + w[1][k]) * (w[1][f] - w[0][f]))
            .sum();
        let rms = s[0][column(&sh, rms_name)];
        assert!(
            (variance.sqrt() / rms - 1.0).abs() < 0.03,
            "{psd_name}: {} against {rms}",
            variance.sqrt()
        );
    }
}

#[test]
fn cars_and_roads_it_cannot_describe_are_refused_in_one_line() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    for (args, needle) in [
        (&["--contact", "unilateral"][..], "unilateral tyres"),
        (&["--control", "skyhook"], "skyhook"),
        (&["--set", "k_wz_stop=2e5"], "stops"),
        (&["--road", "bump"], "not a random road"),
        (&["--road-set", "class=Z"], "class"),
        (&["--speed", "0"], "--speed 0"),
        (&["--speeds", "0,10"], "--speed 0"),
        (&["--road-set", "n_min=20"], "n_min"),
    ] {
        let output = fullcar(d)
            .arg("spectral")
            .args(args)
            .args(["--out", "x.csv"])
            .output()
            .unwrap();
        let message = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{args:?}: {message}");
        assert_eq!(message.trim_end().lines().count(), 1, "{args:?}: {message}");
        assert!(message.contains(needle), "{args:?}: {message}");
        assert!(!d.join("x.csv").exists(), "{args:?} wrote output");
    }
    // The active suspension's closed loop is linear: described, with a note.
    let output = fullcar(d)
        .args(["spectral", "--control", "lqr"])
        .output()
        .unwrap();
    assert!(output.status.success(), "{output:?}");
    assert!(String::from_utf8_lossy(&output.stderr).contains("closed loop"));
}

#[test]
fn a_spectral_sweep_is_the_spectral_response_at_each_value() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let ok = |args: &[&str]| {
        let output = fullcar(d).args(args).output().unwrap();
        assert!(output.status.success(), "{args:?}: {output:?}");
    };
    // Over speed: the same file as `spectral --speeds`, byte for byte.
    ok(&[
        "sweep",
        "--spectral",
        "--speeds",
        "8,16,32",
        "--out",
        "a.csv",
        "--plot",
        "a",
    ]);
    ok(&["spectral", "--speeds", "8,16,32", "--out", "b.csv"]);
    let a = std::fs::read_to_string(d.join("a.csv")).unwrap();
    let b = std::fs::read_to_string(d.join("b.csv")).unwrap();
    assert_eq!(a, b);
    assert!(d.join("a.png").is_file() && d.join("a.svg").is_file());
    // Over a parameter: each row is `spectral` of the car with that value set.
    ok(&[
        "sweep",
        "--spectral",
        "--param",
        "m_c",
        "--values",
        "1200,2400",
        "--speed",
        "15",
        "--out",
        "m.csv",
    ]);
    let (header, rows) = read_csv(&d.join("m.csv"));
    assert_eq!(header[0], "m_c");
    for (k, m) in ["1200", "2400"].iter().enumerate() {
        ok(&[
            "spectral",
            "--set",
            &format!("m_c={m}"),
            "--speed",
            "15",
            "--out",
            "one.csv",
        ]);
        let (h, one) = read_csv(&d.join("one.csv"));
        assert_eq!(h[1..], header[1..]);
        assert_eq!(one[0][1..], rows[k][1..], "m_c = {m}");
    }
    // What the stationary response has no use for is refused, in one line.
    for (args, needle) in [
        (&["--seeds", "3"][..], "--seeds"),
        (&["--duration", "2"], "--duration"),
        (&["--contact", "unilateral"], "unilateral"),
        (&["--road", "bump"], "random road"),
    ] {
        let output = fullcar(d)
            .args(["sweep", "--spectral", "--speeds", "10,20"])
            .args(args)
            .args(["--out", "x.csv"])
            .output()
            .unwrap();
        let message = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{args:?}: {message}");
        assert_eq!(message.trim_end().lines().count(), 1, "{args:?}: {message}");
        assert!(message.contains(needle), "{args:?}: {message}");
        assert!(!d.join("x.csv").exists());
    }
}

#[test]
fn a_measured_profile_s_own_psd_gives_what_a_run_over_it_gives() {
    // A 2 km profile (the generator's class C road with correlated tracks, written by `fullcar
    // road` every 1 cm) as a measured CSV. The spectral response from its Welch estimate
    // and one run over the same profile describe the same sample: they differ by how Welch
    // smooths its periodogram over third octaves (the lightly damped modes read a few
    // periodogram values in the run), measured at 1 % here; tolerance 5 %.
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    fullcar(d)
        .args([
            "road",
            "--road",
            "iso8608",
            "--road-set",
            "correlation=0.5",
            "--distance",
            "2000",
            "--out",
            "r.csv",
        ])
        .assert()
        .success();
    let (_, rows) = read_csv(&d.join("r.csv"));
    let mut profile = String::from("distance,right,left\n");
    for row in &rows {
        profile.push_str(&format!("{},{},{}\n", row[0], row[1], row[2]));
    }
    std::fs::write(d.join("p.csv"), profile).unwrap();
    // What `fullcar road --out` wrote reads back as the same profile (its front wheels').
    let direct = fullcar(d)
        .args([
            "spectral",
            "--road-csv",
            "r.csv",
            "--speed",
            "10",
            "--out",
            "direct.csv",
        ])
        .output()
        .unwrap();
    assert!(direct.status.success(), "{direct:?}");
    let output = fullcar(d)
        .args([
            "spectral",
            "--road-csv",
            "p.csv",
            "--speed",
            "10",
            "--out",
            "s.csv",
        ])
        .output()
        .unwrap();
    assert!(output.status.success(), "{output:?}");
    let stderr = String::from_utf8_lossy(&output.stderr);
    for track in ["right", "left"] {
        assert!(
            stderr.contains(&format!("the profile's {track} track: ISO 8608 class C (")),
            "{stderr}"
        );
    }
    fullcar(d)
        .args([
            "simulate",
            "--road-csv",
            "p.csv",
            "--speed",
            "10",
            "--duration",
            "190",
            "--metrics",
            "m.json",
        ])
        .assert()
        .success();
    let (sh, spec) = read_csv(&d.join("s.csv"));
    assert_eq!(read_csv(&d.join("direct.csv")), (sh.clone(), spec.clone()));
    // A spectral sweep over the profile is `spectral --speeds` over it, byte for byte.
    for (args, out) in [
        (&["sweep", "--spectral"][..], "sweep.csv"),
        (&["spectral"][..], "speeds.csv"),
    ] {
        fullcar(d)
            .args(args)
            .args(["--road-csv", "p.csv", "--speeds", "10,20", "--out", out])
            .assert()
            .success();
    }
    assert_eq!(
        std::fs::read_to_string(d.join("sweep.csv")).unwrap(),
        std::fs::read_to_string(d.join("speeds.csv")).unwrap()
    );
    // The same profile named by a road file: the sweep's metadata names the profile too, so
    // that its road reads back as a road file from anywhere, and gives the same sweep.
    std::fs::create_dir(d.join("roads")).unwrap();
    std::fs::write(
        d.join("roads/p.toml"),
        "type = \"measured\"\nfile = \"../p.csv\"\n",
    )
    .unwrap();
    let sweep_args = ["sweep", "--spectral", "--speeds", "10,20"];
    fullcar(d)
        .args(sweep_args)
        .args(["--road-file", "roads/p.toml", "--out", "file.csv"])
        .args(["--meta", "file.json"])
        .assert()
        .success();
    let meta: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("file.json")).unwrap()).unwrap();
    let road_file = meta["road"]["file"].as_str().unwrap();
    let profile = d.join("p.csv").canonicalize().unwrap();
    assert!(
        road_file.contains(&format!("file = {:?}", profile.display().to_string())),
        "{road_file}"
    );
    std::fs::write(d.join("again.toml"), road_file).unwrap();
    fullcar(d)
        .args(sweep_args)
        .args(["--road-file", "again.toml", "--out", "again.csv"])
        .assert()
        .success();
    for name in ["file.csv", "again.csv"] {
        assert_eq!(
            std::fs::read_to_string(d.join(name)).unwrap(),
            std::fs::read_to_string(d.join("speeds.csv")).unwrap(),
            "{name}"
        );
    }
    let metrics: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("m.json")).unwrap()).unwrap();
    let run = [
        ("a_wz_rms", metrics["comfort"]["seat_z"]["a_w_rms"].as_f64()),
        ("a_wy_rms", metrics["comfort"]["seat_y"]["a_w_rms"].as_f64()),
        (
            "tyre_load_rms_w1",
            metrics["road_holding"]["rms_dynamic_load_n"][0].as_f64(),
        ),
        (
            "tyre_load_rms_w4",
            metrics["road_holding"]["rms_dynamic_load_n"][3].as_f64(),
        ),
    ];
    for (name, value) in run {
        let value = value.unwrap();
        let own = spec[0][column(&sh, name)];
        assert!(
            (own / value - 1.0).abs() < 0.05,
            "{name}: spectral {own}, the run {value}"
        );
    }
    // A profile too short for a PSD: one line, exit 2.
    std::fs::write(
        d.join("short.csv"),
        "distance,right,left\n0,0,0\n1,0.01,0\n2,0,0\n",
    )
    .unwrap();
    let output = fullcar(d)
        .args(["spectral", "--road-csv", "short.csv"])
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(2), "{output:?}");
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(stderr.contains("too short for its PSD"), "{stderr}");
}
