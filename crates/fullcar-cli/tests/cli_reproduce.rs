//! Black-box tests of `fullcar reproduce`: every file, computed summaries, and no partial output.

mod common;

use common::fullcar;

const FIGURES: [&str; 7] = ["fig3", "fig4", "fig5", "fig6", "fig7", "fig8", "fig9"];

#[test]
fn reproduce_writes_every_figure_its_data_and_a_computed_summary() {
    let dir = tempfile::tempdir().unwrap();
    let output = fullcar(dir.path()).args(["reproduce"]).output().unwrap();
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let results = dir.path().join("results");
    for figure in FIGURES {
        let png = std::fs::read(results.join(format!("{figure}.png"))).unwrap();
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n", "{figure}.png is a PNG");
        let svg = std::fs::read_to_string(results.join(format!("{figure}.svg"))).unwrap();
        assert!(
            svg.contains("<svg") && svg.contains("<text"),
            "{figure}.svg has text"
        );
        assert!(
            svg.contains(&format!("Figure {}", &figure[3..])),
            "{figure}.svg has its title"
        );
        let csv = std::fs::read_to_string(results.join(format!("{figure}.csv"))).unwrap();
        let rows = csv.lines().count() - 1;
        let expected = if figure == "fig3" || figure == "fig4" {
            6251
        } else {
            471
        };
        assert_eq!(rows, expected, "{figure}.csv rows");
    }
    let fig3 = std::fs::read_to_string(results.join("fig3.csv")).unwrap();
    assert!(
        fig3.lines()
            .next()
            .unwrap()
            .starts_with("t,r_dz_500kg,r_dz_1000kg"),
        "fig3 header"
    );
    let summary = std::fs::read_to_string(results.join("summary.md")).unwrap();
    assert!(summary.contains("| Fig. 3c |"), "{summary}");
    assert!(summary.contains("`h = 0.5 m`"), "{summary}");
    assert!(
        summary.contains("Method `exact`, `dt = 0.001 s`"),
        "{summary}"
    );
    // The light car's seat acceleration is computed, not typed: 17.92 m/s² with Table 1.
    assert!(summary.contains("17.92 m/s²"), "{summary}");
    // The paper's 500 kg run at 20 m/s: does a wheel leave the road? The summary says.
    let light = summary
        .lines()
        .find(|l| l.starts_with("| 500 kg |"))
        .expect("the 500 kg comfort row");
    // Whether a wheel lifts is decided independently here, from the library's own run of the
    // 500 kg car, and the summary must say the same.
    let mut params = fullcar::model::Params::default();
    params.set("m_c", 500.0).unwrap();
    let car = fullcar::model::FullCar::new(&params).unwrap();
    let road = fullcar::road::PaperSine::paper(params.a + params.b).unwrap();
    let run = fullcar::numerics::simulate(&car, &road, &Default::default()).unwrap();
    let comfort = fullcar::analysis::ComfortSettings::default();
    let reference = common::reference_summary(&car, &run, &comfort, 1000);
    match reference.road_holding.unwrap().leaves_road {
        Some((wheel, t)) => assert!(
            light.contains(&format!("**yes**: wheel {} at {t:.3} s", wheel + 1)),
            "{light}"
        ),
        None => assert!(light.ends_with("| no |"), "{light}"),
    }
    // Figure 9's section: the airborne times of the 2000 kg run are the library's unilateral
    // run's (itself checked against an independent integrator in the core's tests).
    assert!(
        summary.contains("## When the tyres may leave the road"),
        "{summary}"
    );
    assert!(summary.contains("findings still hold**"), "{summary}");
    let nonlinear = fullcar::model::Nonlinear {
        contact: fullcar::model::Contact::Unilateral,
        ..Default::default()
    };
    let car = fullcar::model::FullCar::new(&fullcar::model::Params::default()).unwrap();
    let road = fullcar::road::PaperSine::paper(car.wheelbase()).unwrap();
    let (_, metrics) = fullcar::analysis::simulate_and_summarise(
        &car,
        &nonlinear,
        &road,
        &Default::default(),
        &comfort,
    )
    .unwrap();
    let airborne = metrics.road_holding.unwrap().airborne;
    let row = summary
        .lines()
        .find(|l| l.starts_with("| 2000 kg |") && l.contains(" s ("))
        .expect("the 2000 kg airborne row");
    for (w, &time) in airborne.iter().enumerate() {
        if time > 0.0 {
            assert!(
                row.contains(&format!("{time:.3} s")),
                "wheel {}: {row}",
                w + 1
            );
        }
    }
    assert!(
        airborne.iter().any(|&t| t > 0.0),
        "a wheel of the 2000 kg car lifts"
    );
    let fig9 = std::fs::read_to_string(results.join("fig9.csv")).unwrap();
    assert!(
        fig9.starts_with("speed,max_abs_r_dz_ddot_linear,max_abs_r_dz_ddot_unilateral"),
        "fig9 header"
    );
}

#[test]
fn changing_a_parameter_changes_the_summary() {
    let dir = tempfile::tempdir().unwrap();
    let summary = |args: &[&str], out: &str| {
        fullcar(dir.path())
            .args(["reproduce", "--dt", "0.005", "--out", out])
            .args(args)
            .assert()
            .success();
        std::fs::read_to_string(dir.path().join(out).join("summary.md")).unwrap()
    };
    let base = summary(&[], "a");
    let changed = summary(&["--set", "h=0.3", "--set", "k_dz=12000"], "b");
    assert_ne!(base, changed);
    assert!(changed.contains("`h = 0.3 m`"), "{changed}");
    assert!(changed.contains("`k_dz = 12000 N/m`"), "{changed}");
    let seat_500 = |s: &str| {
        s.lines()
            .find(|l| l.contains("at m_c = 500 kg"))
            .unwrap()
            .to_string()
    };
    assert_ne!(
        seat_500(&base),
        seat_500(&changed),
        "the computed value moved"
    );
}

#[test]
fn reproduce_runs_with_the_paper_s_forward_euler() {
    let dir = tempfile::tempdir().unwrap();
    fullcar(dir.path())
        .args(["reproduce", "--method", "euler", "--out", "euler"])
        .assert()
        .success();
    let summary = std::fs::read_to_string(dir.path().join("euler/summary.md")).unwrap();
    assert!(summary.contains("Method `euler`"), "{summary}");
    // The unilateral car is stepped exactly only: no Figure 9, and the summary says why.
    assert!(summary.contains("used the `euler` method"), "{summary}");
    assert!(!dir.path().join("euler/fig9.png").exists());
}

#[test]
fn a_failing_reproduce_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("old")).unwrap();
    std::fs::write(dir.path().join("old/summary.md"), "precious").unwrap();
    for args in [
        &["--set", "m_d=-1", "--out", "new"][..],
        &["--dt", "0", "--out", "new"],
        &["--set", "m_d=-1", "--out", "old"],
        &["--method", "euler", "--dt", "0.00625", "--out", "old"],
    ] {
        let output = fullcar(dir.path())
            .arg("reproduce")
            .args(args)
            .output()
            .unwrap();
        let message = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{args:?}: {message}");
        assert_eq!(message.trim_end().lines().count(), 1, "{args:?}: {message}");
        assert!(
            !dir.path().join("new").exists(),
            "{args:?} created the output"
        );
        let old = std::fs::read_to_string(dir.path().join("old/summary.md")).unwrap();
        assert_eq!(old, "precious", "{args:?} touched an existing result");
        assert_eq!(
            std::fs::read_dir(dir.path()).unwrap().count(),
            1,
            "{args:?} left staging"
        );
    }
    std::fs::write(dir.path().join("file"), "").unwrap();
    let output = fullcar(dir.path())
        .args(["reproduce", "--out", "file"])
        .output()
        .unwrap();
    // An output directory that is a file is a failure to write (exit 1), not bad input.
    assert_eq!(output.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&output.stderr).contains("not a directory"));
}
