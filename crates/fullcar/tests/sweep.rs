//! Sweeps against separate single runs: the batched kernel (speed sweeps) and the per-value
//! path (parameter sweeps) must give what `simulate` gives, value by value — peaks, weighted
//! accelerations, tyre loads and deflections alike.

mod common;

use fullcar::analysis::{ComfortSettings, RunLength, SweepBase, SweepError, sweep};
use fullcar::model::{FullCar, ModelVariant, N_DOF, Params};
use fullcar::numerics::{Method, RunSettings, RunStats, simulate};
use fullcar::road::{PaperSine, RoadSpec, SineSettings};

fn base(params: Params) -> SweepBase {
    SweepBase {
        params,
        road: RoadSpec::PaperSine(SineSettings {
            amplitude: 0.08,
            ..SineSettings::default()
        }),
        speed: 20.0,
        length: RunLength::Duration(6.25),
        dt: 0.001,
        method: Method::Exact,
        variant: ModelVariant::Energy,
        comfort: ComfortSettings::default(),
    }
}

/// The slow path: one `simulate` run and its statistics sample by sample.
fn single(params: &Params, speed: f64, duration: f64, method: Method, window: f64) -> RunStats {
    let car = FullCar::new(params).unwrap();
    let settings = SineSettings {
        amplitude: 0.08,
        ..SineSettings::default()
    };
    let road = PaperSine::new(&settings, params.a + params.b).unwrap();
    let settings = RunSettings {
        speed,
        duration,
        dt: 0.001,
        method,
    };
    let comfort = ComfortSettings {
        window: Some(window),
        ..ComfortSettings::default()
    };
    let config = comfort.stats_config(&car, duration, 0.001).unwrap();
    RunStats::of(&car, &simulate(&car, &road, &settings).unwrap(), &config)
}

/// `a` and `b` agree to 1e-12 of `scale` (or of themselves). The two paths add the same terms
/// in another order, so only rounding (≈1e-15 per step) separates them.
fn close(a: f64, b: f64, scale: f64, what: &str) {
    let scale = scale.max(a.abs()).max(1e-300);
    let error = (a - b).abs() / scale;
    assert!(error < 1e-12, "{what}: {a} vs {b} ({error:e})");
}

fn assert_same(a: &RunStats, b: &RunStats, what: &str) {
    assert_eq!(a.samples, b.samples, "{what}: samples");
    for i in 0..N_DOF {
        close(
            a.peaks.displacement[i],
            b.peaks.displacement[i],
            0.0,
            &format!("{what}: |q{i}|"),
        );
        close(
            a.peaks.velocity[i],
            b.peaks.velocity[i],
            0.0,
            &format!("{what}: |q̇{i}|"),
        );
        close(
            a.peaks.acceleration[i],
            b.peaks.acceleration[i],
            0.0,
            &format!("{what}: |q̈{i}|"),
        );
    }
    for axis in 0..2 {
        let (x, y) = (&a.weighted[axis], &b.weighted[axis]);
        close(x.peak, y.peak, 0.0, &format!("{what}: a_w peak {axis}"));
        close(
            x.sum_squares,
            y.sum_squares,
            0.0,
            &format!("{what}: Σa_w² {axis}"),
        );
        close(
            x.sum_fourth,
            y.sum_fourth,
            0.0,
            &format!("{what}: Σa_w⁴ {axis}"),
        );
        close(
            x.max_window_mean_square,
            y.max_window_mean_square,
            0.0,
            &format!("{what}: MTVV² {axis}"),
        );
    }
    for w in 0..4 {
        let (x, y) = (&a.tyres[w], &b.tyres[w]);
        let scale = x.max.abs().max(x.min.abs());
        close(x.max, y.max, scale, &format!("{what}: tyre max {w}"));
        close(x.min, y.min, scale, &format!("{what}: tyre min {w}"));
        assert_eq!(
            x.first_unloaded, y.first_unloaded,
            "{what}: tyre {w} unloading"
        );
    }
    for d in 0..6 {
        close(
            a.deflections[d].0,
            b.deflections[d].0,
            0.0,
            &format!("{what}: deflection {d}"),
        );
        close(
            a.deflections[d].1,
            b.deflections[d].1,
            0.0,
            &format!("{what}: Σδ² {d}"),
        );
    }
}

#[test]
fn a_batched_speed_sweep_equals_separate_runs() {
    let params = common::lopsided_params();
    // Enough speeds for two chunks, each holding several runs, and a speed of zero.
    let speeds: Vec<f64> = (0..40).map(|i| 1.3 * i as f64).collect();
    for method in [Method::Exact, Method::Rk4, Method::Euler] {
        let mut sweep_base = base(params.clone());
        sweep_base.method = method;
        let runs = sweep(&sweep_base, "speed", &speeds, &|_| {}).unwrap();
        assert_eq!(runs.len(), speeds.len());
        for (speed, run) in speeds.iter().zip(&runs) {
            let what = format!("{method} at {speed} m/s");
            assert_same(
                &run.stats,
                &single(&params, *speed, 6.25, method, 1.0),
                &what,
            );
        }
    }
}

#[test]
fn a_distance_sweep_gives_each_run_its_own_length() {
    let params = Params::default();
    let mut sweep_base = base(params.clone());
    sweep_base.length = RunLength::Distance(40.0);
    let speeds = [5.0, 8.0, 20.0, 33.0];
    let runs = sweep(&sweep_base, "speed", &speeds, &|_| {}).unwrap();
    for (speed, run) in speeds.iter().zip(&runs) {
        let duration = (40.0 / speed / 0.001_f64).round() * 0.001;
        assert_same(
            &run.stats,
            &single(&params, *speed, duration, Method::Exact, 1.0),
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
    sweep_base.comfort.window = Some(0.01);
    let speeds = [10.0, 20.0, 30.0];
    let runs = sweep(&sweep_base, "speed", &speeds, &|_| {}).unwrap();
    for (speed, run) in speeds.iter().zip(&runs) {
        assert_same(
            &run.stats,
            &single(&params, *speed, 0.03, Method::Exact, 0.01),
            "short run",
        );
    }
}

#[test]
fn a_parameter_sweep_equals_separate_runs() {
    let params = Params::default();
    let masses = [500.0, 1000.0, 2000.0, 3000.0];
    let runs = sweep(&base(params.clone()), "m_c", &masses, &|_| {}).unwrap();
    for (m_c, run) in masses.iter().zip(&runs) {
        let mut p = params.clone();
        p.m_c = *m_c;
        assert_same(
            &run.stats,
            &single(&p, 20.0, 6.25, Method::Exact, 1.0),
            "mass sweep",
        );
    }
    // The geometry moves the road's rear lags too.
    let runs = sweep(&base(params.clone()), "b", &[1.2, 2.0], &|_| {}).unwrap();
    let mut p = params.clone();
    p.b = 2.0;
    assert_same(
        &runs[1].stats,
        &single(&p, 20.0, 6.25, Method::Exact, 1.0),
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
    let mut w = b.clone();
    w.comfort.window = Some(7.0);
    assert!(
        sweep(&w, "speed", &[10.0], &|_| {})
            .unwrap_err()
            .to_string()
            .contains("window = 7")
    );
    let mut k = b;
    k.comfort.k_z = -1.0;
    assert!(
        sweep(&k, "m_c", &[900.0], &|_| {})
            .unwrap_err()
            .to_string()
            .contains("k_z = -1")
    );
}
