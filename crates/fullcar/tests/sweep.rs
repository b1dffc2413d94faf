//! Sweeps against separate single runs: the batched kernel (speed sweeps) and the per-value
//! path (parameter sweeps) must give what `simulate` gives, value by value — peaks, weighted
//! accelerations, tyre loads and deflections alike.

mod common;

use fullcar::analysis::{
    ComfortSettings, Outputs, RunLength, RunSummary, SweepBase, SweepError, sweep, sweep_seeds,
};
use fullcar::model::{FullCar, ModelVariant, Params};
use fullcar::numerics::{Method, RunSettings, simulate};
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
        nonlinear: Default::default(),
        comfort: ComfortSettings::default(),
        outputs: Outputs {
            velocity_peaks: true,
            ..Outputs::default()
        },
    }
}

/// The slow path: one `simulate` run and its summary from the definitions, sample by sample.
fn single(params: &Params, speed: f64, duration: f64, method: Method, window: f64) -> RunSummary {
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
    let run = simulate(&car, &road, &settings).unwrap();
    let samples = (window / 0.001).round() as usize;
    common::reference_summary(&car, &run, &comfort, samples)
}

/// The two paths add the same terms in another order, so only rounding (≈1e-15 per step,
/// over thousands of steps) separates them: 1e-12.
fn assert_same(a: &RunSummary, b: &RunSummary, what: &str) {
    common::assert_same_summary(a, b, 1e-12, what);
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
            assert_same(run, &single(&params, *speed, 6.25, method, 1.0), &what);
        }
    }
}

#[test]
fn an_ensemble_steps_its_seeds_together_and_gives_each_seeds_own_sweep() {
    // Every seed's runs in one batch (speed) or the seeds in parallel (a parameter), against
    // each seed's sweep run alone: the same arithmetic, grouped differently in the products,
    // so 1e-12 as above.
    let mut ensemble = base(common::lopsided_params());
    ensemble.road = RoadSpec::Iso8608(fullcar::road::Iso8608Settings::default());
    ensemble.length = RunLength::Duration(2.0);
    let seeds = [3, 4, 5];
    for (name, values) in [
        ("speed", vec![5.0, 12.0, 20.0]),
        ("c_wz", vec![800.0, 1500.0]),
    ] {
        let together = sweep_seeds(&ensemble, name, &values, &seeds, &|_| {}).unwrap();
        assert_eq!(together.len(), seeds.len());
        for (seed, runs) in seeds.iter().zip(&together) {
            let mut alone = ensemble.clone();
            alone.road = ensemble.road.with_seed(*seed).unwrap();
            let expected = sweep(&alone, name, &values, &|_| {}).unwrap();
            assert_eq!(runs.len(), expected.len());
            for ((value, run), expected) in values.iter().zip(runs).zip(&expected) {
                assert_same(run, expected, &format!("seed {seed}, {name} = {value}"));
            }
        }
        // And the seeds' roads differ: the ensemble is not one road three times.
        assert_ne!(together[0][0], together[1][0], "{name}");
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
            run,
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
            run,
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
            run,
            &single(&p, 20.0, 6.25, Method::Exact, 1.0),
            "mass sweep",
        );
    }
    // The geometry moves the road's rear lags too.
    let runs = sweep(&base(params.clone()), "b", &[1.2, 2.0], &|_| {}).unwrap();
    let mut p = params.clone();
    p.b = 2.0;
    assert_same(
        &runs[1],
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

#[test]
fn a_run_asked_to_stop_gives_up_and_one_not_asked_runs_as_ever() {
    // The linear car and a switching (skyhook) one: a stop requested before the run ends it
    // at its first look; an untouched stop changes nothing, bit for bit.
    use fullcar::analysis::{ComfortSettings, run, run_until};
    use fullcar::model::{Control, ModelVariant, Vehicle};
    use fullcar::numerics::{RunError, Stop};
    use fullcar::road::RoadSpec;

    for control in [Control::Passive, Control::Skyhook] {
        let mut vehicle = Vehicle::default();
        vehicle.nonlinear.control = control;
        let spec = RoadSpec::default();
        let settings = RunSettings::default();
        let comfort = ComfortSettings::default();
        let stop = Stop::default();
        stop.request();
        let stopped = run_until(
            &vehicle,
            ModelVariant::Energy,
            &spec,
            &settings,
            &comfort,
            &stop,
        );
        assert!(
            matches!(
                stopped,
                Err(fullcar::analysis::AnalysisError::Run(RunError::Stopped))
            ),
            "{control:?}: {:?}",
            stopped.err()
        );
        let untouched = Stop::default();
        let a = run_until(
            &vehicle,
            ModelVariant::Energy,
            &spec,
            &settings,
            &comfort,
            &untouched,
        )
        .unwrap();
        let b = run(&vehicle, ModelVariant::Energy, &spec, &settings, &comfort).unwrap();
        assert_eq!(a.trajectory.states, b.trajectory.states, "{control:?}");
        assert_eq!(a.trajectory.events, b.trajectory.events, "{control:?}");
    }
}
