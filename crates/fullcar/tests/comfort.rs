//! ISO 2631-1 weighting and the comfort and road-holding metrics against independent
//! computations and closed-form cases.

mod common;

use std::f64::consts::{FRAC_1_SQRT_2, PI, TAU};

use fullcar::analysis::{
    ComfortSettings, GRAVITY, Outputs, Plan, RunSummary, simulate_and_summarise, static_tyre_loads,
};
use fullcar::model::{FullCar, Params};
use fullcar::numerics::{Method, RunSettings, Trajectory, Weighting, first_order_hold};
use fullcar::road::PaperSine;
use nalgebra::{Complex, DMatrix};

/// ISO 2631-1 Annex A written out again here, factor by factor, from its formulas.
fn iso_weighting(f: f64, vertical: bool) -> f64 {
    let s = Complex::new(0.0, TAU * f);
    let (f1, f2) = (0.4, 100.0);
    let (f3, f4, q4) = if vertical {
        (12.5, 12.5, 0.63)
    } else {
        (2.0, 2.0, 0.63)
    };
    let w = |f: f64| 2.0 * PI * f;
    let q1 = FRAC_1_SQRT_2;
    let hh = s * s / (s * s + s * w(f1) / q1 + w(f1) * w(f1));
    let hl = Complex::new(w(f2) * w(f2), 0.0) / (s * s + s * w(f2) / q1 + w(f2) * w(f2));
    let ht = (s / w(f3) + 1.0) / (s * s / (w(f4) * w(f4)) + s / (q4 * w(f4)) + 1.0);
    let hs = if vertical {
        let (f5, q5, f6, q6) = (2.37, 0.91, 3.35, 0.91);
        (s * s + s * w(f5) / q5 + w(f5) * w(f5)) / (s * s + s * w(f6) / q6 + w(f6) * w(f6))
    } else {
        Complex::new(1.0, 0.0)
    };
    (hh * hl * ht * hs).norm()
}

#[test]
fn weightings_match_the_standard_s_formula_at_one_third_octave_centres() {
    // One-third-octave centre frequencies 10^(n/10) Hz from 0.1 to 400 Hz. Both sides evaluate
    // the same rational function in a different arrangement: rounding only, 1e-12.
    for n in -10..=26 {
        let f = 10f64.powf(n as f64 / 10.0);
        for (weighting, vertical) in [(Weighting::Wk, true), (Weighting::Wd, false)] {
            let expected = iso_weighting(f, vertical);
            let from_factors = weighting.magnitude(f);
            let from_filter = weighting
                .filter()
                .response(Complex::new(0.0, TAU * f))
                .norm();
            assert!(
                (from_factors / expected - 1.0).abs() < 1e-12,
                "{weighting:?} at {f} Hz"
            );
            assert!(
                (from_filter / expected - 1.0).abs() < 1e-10,
                "{weighting:?} filter at {f} Hz: {from_filter} vs {expected}"
            );
        }
    }
    // Values of ISO 2631-1 Table 3 (given × 1000 to three digits, so ±0.0015 covers rounding):
    // they fix the gain of the upward step, which the parameters alone leave open.
    for (weighting, f, table) in [
        (Weighting::Wk, 1.0, 0.482),
        (Weighting::Wk, 6.3, 1.054),
        (Weighting::Wk, 16.0, 0.768),
        (Weighting::Wd, 1.0, 1.011),
        (Weighting::Wd, 2.0, 0.890),
    ] {
        let value = weighting.magnitude(f);
        assert!(
            (value - table).abs() < 0.0015,
            "{weighting:?} at {f} Hz: {value} vs table {table}"
        );
    }
}

#[test]
fn a_pure_sine_through_the_discretised_filter_has_the_weighted_rms_of_the_formula() {
    // a_w = |W(f)| A / √2 once the transient has died (20 s; the slowest pole, the 0.4 Hz
    // high-pass, decays at 1.8 1/s). The road-style linear hold of the input at dt = 1e-4 s errs
    // by about (2π f dt)²/12 ≤ 2e-6 at 8 Hz, so 1e-5.
    let dt = 1e-4;
    let amplitude = 2.0;
    for (weighting, f) in [
        (Weighting::Wk, 0.8),
        (Weighting::Wk, 5.0),
        (Weighting::Wd, 1.5),
        (Weighting::Wd, 8.0),
    ] {
        let filter = weighting.filter();
        let b = DMatrix::from_column_slice(filter.order(), 1, filter.b().as_slice());
        let (phi, gamma0, gamma1) = first_order_hold(filter.a(), &b, dt);
        let steps = (20.0 / dt) as usize;
        let input = |k: usize| amplitude * (TAU * f * k as f64 * dt).sin();
        let mut x = DMatrix::<f64>::zeros(filter.order(), 1);
        let tail = (10.0 * f).round() / f; // whole periods
        let start = steps - (tail / dt).round() as usize;
        let (mut sum, mut count) = (0.0, 0);
        for k in 0..steps {
            if k >= start {
                let y = (filter.c() * &x)[(0, 0)];
                sum += y * y;
                count += 1;
            }
            x = &phi * &x + &gamma0 * input(k) + &gamma1 * input(k + 1);
        }
        let rms = (sum / count as f64).sqrt();
        let expected = weighting.magnitude(f) * amplitude / 2f64.sqrt();
        assert!(
            (rms / expected - 1.0).abs() < 1e-5,
            "{weighting:?} at {f} Hz: {rms} vs {expected}"
        );
    }
}

#[test]
fn static_tyre_loads_carry_the_whole_weight() {
    for p in [Params::default(), common::lopsided_params()] {
        let car = FullCar::new(&p).unwrap();
        let loads = static_tyre_loads(&car);
        let weight = (p.m_d + p.m_c + 4.0 * p.m_w) * GRAVITY;
        let total: f64 = loads.iter().sum();
        assert!(
            (total / weight - 1.0).abs() < 1e-9,
            "{total} N vs {weight} N"
        );
        assert!(loads.iter().all(|&l| l > 0.0), "{loads:?}");
    }
    // A car symmetric left to right, seat on the centre line: left and right carry the same.
    let p = Params {
        f: 0.0,
        ..Params::default()
    };
    let loads = static_tyre_loads(&FullCar::new(&p).unwrap());
    assert!(
        (loads[0] - loads[1]).abs() < 1e-9 * loads[0]
            && (loads[2] - loads[3]).abs() < 1e-9 * loads[2]
    );
    // Front carries more: the centre of mass is nearer the front axle (a < b).
    assert!(loads[0] > loads[2], "{loads:?}");
}

#[test]
fn a_car_standing_still_has_no_dynamic_metric() {
    let p = Params::default();
    let car = FullCar::new(&p).unwrap();
    let road = PaperSine::paper(p.a + p.b).unwrap();
    let settings = RunSettings {
        speed: 0.0,
        duration: 3.0,
        dt: 0.001,
        method: Method::Exact,
    };
    let (_, summary) = simulate_and_summarise(
        &car,
        &Default::default(),
        &road,
        &settings,
        &ComfortSettings::default(),
    )
    .unwrap();
    let (c, r, w) = groups(&summary);
    assert_eq!(
        (
            c.seat_z.rms,
            c.seat_y.rms,
            c.a_v,
            c.seat_z.vdv,
            c.seat_z.mtvv
        ),
        (0.0, 0.0, 0.0, 0.0, 0.0)
    );
    assert_eq!(r.peak_dynamic_load, [0.0; 4]);
    assert!(r.leaves_road.is_none());
    assert!(
        w.deflections
            .iter()
            .all(|&(peak, rms)| peak == 0.0 && rms == 0.0)
    );
    assert!(
        r.static_loads.iter().all(|&l| l > 0.0),
        "static loads are not dynamic"
    );
}

/// The three metric groups of a summary that has them all.
fn groups(
    summary: &RunSummary,
) -> (
    fullcar::analysis::Comfort,
    fullcar::analysis::RoadHolding,
    fullcar::analysis::WorkingSpace,
) {
    (
        summary.comfort.expect("comfort asked for"),
        summary.road_holding.expect("road holding asked for"),
        summary.working_space.expect("working space asked for"),
    )
}

#[test]
fn metrics_follow_their_definitions_on_a_real_run() {
    let p = common::lopsided_params();
    let car = FullCar::new(&p).unwrap();
    let road = PaperSine::paper(p.a + p.b).unwrap();
    let comfort = ComfortSettings {
        k_z: 1.0,
        k_y: 1.4,
        window: Some(1.0),
    };
    let (run, summary): (Trajectory, _) = simulate_and_summarise(
        &car,
        &Default::default(),
        &road,
        &RunSettings::default(),
        &comfort,
    )
    .unwrap();
    let m = summary.comfort.unwrap();
    let a: Vec<f64> = run.weighted.iter().map(|w| w[0]).collect();
    let n = a.len() as f64;
    let rms = (a.iter().map(|x| x * x).sum::<f64>() / n).sqrt();
    let vdv = (a.iter().map(|x| x.powi(4)).sum::<f64>() * 0.001).powf(0.25);
    // MTVV directly: every 1 s window summed from scratch.
    let mtvv = (999..a.len())
        .map(|k| (a[k - 999..=k].iter().map(|x| x * x).sum::<f64>() / 1000.0).sqrt())
        .fold(0.0, f64::max);
    assert!((m.seat_z.rms / rms - 1.0).abs() < 1e-12);
    assert!((m.seat_z.vdv / vdv - 1.0).abs() < 1e-12);
    // The running sum drifts by rounding only.
    assert!(
        (m.seat_z.mtvv / mtvv - 1.0).abs() < 1e-9,
        "{} vs {mtvv}",
        m.seat_z.mtvv
    );
    assert!(
        m.seat_z.mtvv >= m.seat_z.rms,
        "a 1 s window on a transient beats the whole-run r.m.s."
    );
    let a_v = (m.seat_z.rms.powi(2) + (1.4 * m.seat_y.rms).powi(2)).sqrt();
    assert!((m.a_v / a_v - 1.0).abs() < 1e-12);
    // Comfort settings are checked.
    let plan = |comfort: ComfortSettings| {
        Plan::new(
            &car,
            &Default::default(),
            &Outputs::default(),
            &comfort,
            6.25,
            0.001,
        )
    };
    assert!(
        plan(ComfortSettings {
            window: Some(7.0),
            ..comfort
        })
        .is_err()
    );
    assert!(
        plan(ComfortSettings {
            k_y: -0.1,
            ..comfort
        })
        .is_err()
    );
}
