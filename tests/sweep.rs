//! Sweeps against separate single runs: the batched kernel (speed sweeps) and the per-value
//! path (parameter sweeps) must give what `simulate` gives, value by value.

mod common;

use fullcar::analysis::{RunLength, SweepBase, SweepError, sweep};
use fullcar::model::{FullCar, ModelVariant, N_DOF, Params};
use fullcar::numerics::{MaxAbs, Method, RunSettings, simulate};
use fullcar::road::PaperSine;

fn base(params: Params) -> SweepBase {
    SweepBase {
        params,
        road_settings: vec![("amplitude".into(), 0.08)],
        speed: 20.0,
        length: RunLength::Duration(6.25),
        dt: 0.001,
        method: Method::Exact,
        variant: ModelVariant::Energy,
    }
}

fn single(params: &Params, speed: f64, duration: f64, method: Method) -> MaxAbs {
    let car = FullCar::new(params).unwrap();
    let mut road = PaperSine::for_car(params);
    road.amplitude = 0.08;
    let settings = RunSettings {
        speed,
        duration,
        dt: 0.001,
        method,
    };
    MaxAbs::of(&simulate(&car, &road, &settings).unwrap())
}

/// Largest difference relative to the largest peak of the same response kind. The two paths
/// add the same terms in another order, so only rounding (≈1e-15 per step) separates them.
fn assert_close(a: &MaxAbs, b: &MaxAbs, what: &str) {
    for (x, y, kind) in [
        (a.displacement, b.displacement, "displacement"),
        (a.velocity, b.velocity, "velocity"),
        (a.acceleration, b.acceleration, "acceleration"),
    ] {
        for i in 0..N_DOF {
            let scale = x[i].abs().max(1e-300);
            let error = (x[i] - y[i]).abs() / scale;
            assert!(
                error < 1e-12,
                "{what}: {kind} {i}: {} vs {} ({error:e})",
                x[i],
                y[i]
            );
        }
    }
}

#[test]
fn a_batched_speed_sweep_equals_separate_runs() {
    let params = common::lopsided_params();
    // Enough speeds for two chunks, each holding several runs, and a speed of zero.
    let speeds: Vec<f64> = (0..40).map(|i| 0.0 + 1.3 * i as f64).collect();
    for method in [Method::Exact, Method::Rk4, Method::Euler] {
        let mut sweep_base = base(params.clone());
        sweep_base.method = method;
        let peaks = sweep(&sweep_base, "speed", &speeds, &|_| {}).unwrap();
        assert_eq!(peaks.len(), speeds.len());
        for (speed, peak) in speeds.iter().zip(&peaks) {
            let what = format!("{method} at {speed} m/s");
            assert_close(peak, &single(&params, *speed, 6.25, method), &what);
        }
    }
}

#[test]
fn a_distance_sweep_gives_each_run_its_own_length() {
    let params = Params::default();
    let mut sweep_base = base(params.clone());
    sweep_base.length = RunLength::Distance(40.0);
    let speeds = [5.0, 8.0, 20.0, 33.0];
    let peaks = sweep(&sweep_base, "speed", &speeds, &|_| {}).unwrap();
    for (speed, peak) in speeds.iter().zip(&peaks) {
        let duration = (40.0 / speed / 0.001_f64).round() * 0.001;
        assert_close(
            peak,
            &single(&params, *speed, duration, Method::Exact),
            "distance",
        );
    }
}

#[test]
fn a_run_so_short_that_its_last_sample_is_its_peak_keeps_that_sample() {
    // 30 ms in, the wheels are still climbing the first crest: every peak is at the end, so an
    // off-by-one in which samples the kernel counts shows here.
    let params = Params::default();
    let mut sweep_base = base(params.clone());
    sweep_base.length = RunLength::Duration(0.03);
    let speeds = [10.0, 20.0, 30.0];
    let peaks = sweep(&sweep_base, "speed", &speeds, &|_| {}).unwrap();
    for (speed, peak) in speeds.iter().zip(&peaks) {
        assert_close(
            peak,
            &single(&params, *speed, 0.03, Method::Exact),
            "short run",
        );
    }
}

#[test]
fn a_parameter_sweep_equals_separate_runs() {
    let params = Params::default();
    let masses = [500.0, 1000.0, 2000.0, 3000.0];
    let peaks = sweep(&base(params.clone()), "m_c", &masses, &|_| {}).unwrap();
    for (m_c, peak) in masses.iter().zip(&peaks) {
        let mut p = params.clone();
        p.m_c = *m_c;
        assert_close(peak, &single(&p, 20.0, 6.25, Method::Exact), "mass sweep");
    }
    // A group sweeps all four wheels together, and the geometry moves the road's rear lags.
    let peaks = sweep(&base(params.clone()), "b", &[1.2, 2.0], &|_| {}).unwrap();
    let mut p = params.clone();
    p.b = 2.0;
    assert_close(
        &peaks[1],
        &single(&p, 20.0, 6.25, Method::Exact),
        "wheelbase sweep",
    );
}

#[test]
fn progress_counts_every_run_once() {
    let counted = std::sync::atomic::AtomicUsize::new(0);
    let add = |n: usize| {
        counted.fetch_add(n, std::sync::atomic::Ordering::Relaxed);
    };
    let speeds: Vec<f64> = (1..=50).map(f64::from).collect();
    sweep(&base(Params::default()), "speed", &speeds, &add).unwrap();
    assert_eq!(counted.load(std::sync::atomic::Ordering::Relaxed), 50);
    counted.store(0, std::sync::atomic::Ordering::Relaxed);
    sweep(&base(Params::default()), "k_wz", &[2e4, 3e4, 4e4], &add).unwrap();
    assert_eq!(counted.load(std::sync::atomic::Ordering::Relaxed), 3);
}

#[test]
fn bad_sweeps_are_refused_before_any_run() {
    let b = base(Params::default());
    let err = sweep(&b, "m_cc", &[1.0], &|_| {}).unwrap_err();
    assert!(err.to_string().contains("did you mean `m_c`"), "{err}");
    let err = sweep(&b, "m_c", &[1000.0, -5.0], &|_| {}).unwrap_err();
    assert!(
        matches!(err, SweepError::InvalidValue { value, .. } if value == -5.0),
        "{err}"
    );
    let err = sweep(&b, "speed", &[10.0, -1.0], &|_| {}).unwrap_err();
    assert!(err.to_string().contains("-1"), "{err}");
    assert!(matches!(
        sweep(&b, "speed", &[], &|_| {}),
        Err(SweepError::Empty)
    ));
    let mut d = b.clone();
    d.length = RunLength::Distance(100.0);
    assert!(
        sweep(&d, "speed", &[0.0], &|_| {}).is_err(),
        "no end at zero speed"
    );
}
