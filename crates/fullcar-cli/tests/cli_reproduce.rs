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
    assert!(
        summary.contains("| `3.1-seat-az-18-at-500kg` | 3c |"),
        "{summary}"
    );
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
    assert!(
        summary.contains("with unilateral tyres (with linear ones,"),
        "{summary}"
    );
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

/// Peaks of the columns of a figure's CSV whose names start with `prefix`, one per column, and
/// the first column.
fn csv_columns(text: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    let mut columns = vec![Vec::new(); header.len()];
    for line in lines {
        for (c, cell) in line.split(',').enumerate() {
            columns[c].push(cell.parse::<f64>().unwrap());
        }
    }
    (header, columns)
}

/// Whether a curve falls (or rises) at every point, a move against it allowed up to 5 % of the
/// running extreme: the ledger's rule, written again here from its statement.
fn keeps_trend(ys: &[f64], falling: bool) -> bool {
    let mut extreme = ys[0];
    for &y in &ys[1..] {
        if falling {
            if y > extreme * 1.05 {
                return false;
            }
            extreme = extreme.min(y);
        } else {
            if y < extreme * 0.95 {
                return false;
            }
            extreme = extreme.max(y);
        }
    }
    true
}

#[test]
fn findings_json_holds_every_claim_with_the_verdict_its_values_give() {
    let dir = tempfile::tempdir().unwrap();
    fullcar(dir.path()).args(["reproduce"]).assert().success();
    let results = dir.path().join("results");
    let text = std::fs::read_to_string(results.join("findings.json")).unwrap();
    let json: serde_json::Value = serde_json::from_str(&text).unwrap();
    let claims = json["linear"]["claims"].as_array().unwrap();
    assert!(claims.len() > 15, "{} claims", claims.len());
    let mut ids = std::collections::HashSet::new();
    for c in claims {
        for key in ["id", "quote", "verdict", "values", "reason"] {
            assert!(!c[key].is_null(), "{key} of {c}");
        }
        assert!(
            ids.insert(c["id"].as_str().unwrap()),
            "duplicate {}",
            c["id"]
        );
        assert!(
            ["holds", "partly", "fails"].contains(&c["verdict"].as_str().unwrap()),
            "{c}"
        );
    }
    let verdict = |id: &str| {
        claims
            .iter()
            .find(|c| c["id"] == id)
            .unwrap_or_else(|| panic!("{id} is in the ledger"))["verdict"]
            .as_str()
            .unwrap()
            .to_string()
    };
    // The mass study's trends, judged again from fig3.csv and fig4.csv: the peak of each
    // column over the four masses.
    let peaks = |file: &str, prefix: &str| -> Vec<f64> {
        let (header, columns) = csv_columns(&std::fs::read_to_string(results.join(file)).unwrap());
        header
            .iter()
            .zip(&columns)
            .filter(|(h, _)| h.starts_with(prefix) && h.ends_with("kg"))
            .map(|(_, c)| c.iter().fold(0.0, |m: f64, y| m.max(y.abs())))
            .collect()
    };
    for (id, file, prefix) in [
        ("3.1-seat-z-falls-with-mass", "fig3.csv", "r_dz_"),
        ("3.1-seat-az-falls-with-mass", "fig3.csv", "r_dz_ddot_"),
        ("3.1-body-z-falls-with-mass", "fig4.csv", "r_cz_"),
        ("3.1-body-az-falls-with-mass", "fig4.csv", "r_cz_ddot_"),
    ] {
        let mut ys = peaks(file, prefix);
        if !prefix.ends_with("ddot_") {
            // r_dz_ matches r_dz_ddot_ too: keep the four displacement columns.
            ys.truncate(4);
        }
        assert_eq!(ys.len(), 4, "{id}");
        let expected = if keeps_trend(&ys, true) {
            "holds"
        } else if ys[3] < ys[0] {
            "partly"
        } else {
            "fails"
        };
        assert_eq!(verdict(id), expected, "{id}: peaks {ys:?}");
    }
    // The cases: the seat's peak displacement 71.2 → 81.5 mm and acceleration
    // 4.48 → 6.01 m/s² from 2000 to 3000 kg are rises, so neither trend holds as written.
    assert_eq!(verdict("3.1-seat-z-falls-with-mass"), "partly");
    assert_eq!(verdict("3.1-seat-az-falls-with-mass"), "partly");
    // The sweep's trends from fig5.csv and fig6.csv.
    let (_, fig5) = csv_columns(&std::fs::read_to_string(results.join("fig5.csv")).unwrap());
    let (_, fig6) = csv_columns(&std::fs::read_to_string(results.join("fig6.csv")).unwrap());
    let speeds = &fig5[0];
    let range = |ys: &[f64], from: f64, to: f64| -> Vec<f64> {
        speeds
            .iter()
            .zip(ys)
            .filter(|(v, _)| **v >= from - 1e-9 && **v <= to + 1e-9)
            .map(|(_, y)| *y)
            .collect()
    };
    let peak_speed = |ys: &[f64]| {
        speeds
            .iter()
            .zip(ys)
            .fold(
                (0.0, f64::MIN),
                |m, (v, y)| if *y > m.1 { (*v, *y) } else { m },
            )
            .0
    };
    // Figure 5(c) rises from 4.1 to 5.1 m/s² between 18 and 25 m/s.
    let seat_a = &fig5[3];
    let after = range(seat_a, peak_speed(seat_a).max(10.0), 50.0);
    assert!(!keeps_trend(&after, true));
    assert_eq!(verdict("3.2-seat-az-falls-above-10"), "partly");
    // Figure 6(c) above 27 m/s: a hump at 31 and a dip at 42.
    let body_a = range(&fig6[3], 27.0, 50.0);
    assert!(!keeps_trend(&body_a, false));
    assert_eq!(
        verdict("3.2-body-az-rises-above-27"),
        if body_a.last() > body_a.first() {
            "partly"
        } else {
            "fails"
        }
    );
    // Figure 5(b)'s lateral displacement does fall above 10 m/s.
    let seat_y = range(&fig5[2], 10.0, 50.0);
    assert_eq!(
        verdict("3.2-seat-y-falls-above-10"),
        if keeps_trend(&seat_y, true) {
            "holds"
        } else {
            "partly"
        }
    );
    // The headline counts in summary.md are the JSON's.
    let counts = &json["linear"]["counts"];
    let summary = std::fs::read_to_string(results.join("summary.md")).unwrap();
    let headline = format!(
        "**{} claims** (every statement of its results, §3, and conclusions, §4, split into \
         checkable parts), **{} hold, {} hold in part, {} do not**",
        counts["claims"], counts["holds"], counts["partly"], counts["fails"]
    );
    assert!(summary.contains(&headline), "{headline}\n{summary}");
    let tally = |v: &str| claims.iter().filter(|c| c["verdict"] == v).count();
    assert_eq!(counts["holds"], tally("holds"));
    assert_eq!(counts["partly"], tally("partly"));
    assert_eq!(counts["fails"], tally("fails"));
    // The same ledger with unilateral tyres, claim for claim.
    let unilateral = json["unilateral"]["claims"].as_array().unwrap();
    assert_eq!(unilateral.len(), claims.len());
    // A margin is the difference to the paper's value, then the tolerance: 17.92 against 18
    // is 0.4 % off, not "inside by 19.6 %".
    let light = claims
        .iter()
        .find(|c| c["id"] == "3.1-seat-az-18-at-500kg")
        .unwrap();
    let amount = light["margin"]["amount"].as_f64().unwrap();
    assert!(amount < 1.0, "{light}");
    assert!(summary.contains("differs by 0.421 % (±20 %)"), "{summary}");
}

#[test]
fn reproduce_scale_inertia_checks_the_mass_study_again_with_the_radii_kept() {
    let dir = tempfile::tempdir().unwrap();
    fullcar(dir.path())
        .args([
            "reproduce",
            "--scale-inertia",
            "--dt",
            "0.005",
            "--out",
            "s",
        ])
        .assert()
        .success();
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("s/findings.json")).unwrap())
            .unwrap();
    let scaled = json["scaled_inertia"]["claims"].as_array().unwrap();
    assert_eq!(
        scaled.len(),
        json["linear"]["claims"].as_array().unwrap().len()
    );
    let summary = std::fs::read_to_string(dir.path().join("s/summary.md")).unwrap();
    // 500 kg with the radii of Table 1's 2000 kg car: I_cy = 1500/4, I_cx = 1680/4.
    assert!(
        summary.contains("500 kg: I_cy = 375, I_cx = 420 kg·m²"),
        "{summary}"
    );
    assert!(
        summary.contains("| Table 1 inertias | radii kept |"),
        "{summary}"
    );
}

#[test]
fn changing_a_parameter_changes_the_summary() {
    let dir = tempfile::tempdir().unwrap();
    let summary = |args: &[&str], out: &str| {
        fullcar(dir.path())
            .args(["reproduce", "--dt", "0.005", "--out-dir", out])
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
        .args(["reproduce", "--method", "euler", "--out-dir", "euler"])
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
        &["--set", "m_d=-1", "--out-dir", "new"][..],
        &["--dt", "0", "--out-dir", "new"],
        &["--set", "m_d=-1", "--out-dir", "old"],
        &["--method", "euler", "--dt", "0.00625", "--out-dir", "old"],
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
        .args(["reproduce", "--out-dir", "file"])
        .output()
        .unwrap();
    // An output directory that is a file is a failure to write (exit 1), not bad input.
    assert_eq!(output.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&output.stderr).contains("not a directory"));
}

#[test]
fn the_old_out_of_reproduce_still_works_with_a_note() {
    let dir = tempfile::tempdir().unwrap();
    let output = fullcar(dir.path())
        .args(["reproduce", "--dt", "0.005", "--out", "old"])
        .output()
        .unwrap();
    assert!(output.status.success(), "{output:?}");
    let note = String::from_utf8_lossy(&output.stderr);
    assert!(note.contains("--out is now --out-dir"), "{note}");
    assert!(dir.path().join("old/summary.md").exists());
    // Both names at once is refused, and nothing written.
    let output = fullcar(dir.path())
        .args(["reproduce", "--out", "a", "--out-dir", "b"])
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(2));
    assert!(!dir.path().join("a").exists() && !dir.path().join("b").exists());
}
