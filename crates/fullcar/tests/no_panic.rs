//! No public path panics: arbitrary values — NaN, infinities, zeros of both signs, the largest
//! and smallest doubles, negative and huge numbers, text of any kind — fed to every public
//! constructor, parser and run function of the library. Each call must return a value or an
//! error; proptest fails the test on any panic. Runs are kept short (a few thousand samples at
//! most) so that the cases are many; a request too large to run is refused before it starts,
//! which is checked without running it.

use std::sync::Arc;

use fullcar::analysis::{
    ComfortSettings, Outputs, Plan, RoadInput, RunLength, SweepBase, damped_modes,
    frequency_response, log_frequencies, range, static_tyre_loads, sweep, undamped_modes,
};
use fullcar::config::{RoadRequest, params_from_toml, parse_assignment, road, setting_value};
use fullcar::model::{BumpStop, Contact, FullCar, ModelVariant, Nonlinear, PARAMETERS, Params};
use fullcar::numerics::{Discrete, Method, RunSettings, Siso, System, simulate};
use fullcar::road::{
    BumpSettings, BumpShape, Coherence, FFT_LONGEST_WAVES, Iso8608, Iso8608Settings, PaperSine,
    PotholeSettings, Profile, RoadClass, RoadSpec, Side, SineSettings, StepSettings, Synthesis,
};
use proptest::prelude::*;

/// Any double, special values well represented.
fn any_number() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(0.0),
        Just(-0.0),
        Just(f64::MAX),
        Just(f64::MIN),
        Just(f64::MIN_POSITIVE),
        Just(1e-300),
        Just(1e300),
        -1e12..1e12f64,
        -10.0..10.0f64,
        any::<f64>(),
    ]
}

/// A parameter set: Table 1 with up to three parameters changed, each to any number or to a
/// value anywhere in its allowed range (so that many cars are valid and get run).
fn any_params() -> impl Strategy<Value = Params> {
    let change = (
        0..PARAMETERS.len(),
        any_number(),
        0.0..1.0f64,
        any::<bool>(),
    );
    prop::collection::vec(change, 0..4).prop_map(|changes| {
        let mut params = Params::default();
        for (index, number, fraction, in_range) in changes {
            let info = &PARAMETERS[index];
            let (lo, hi) = info.kind.range();
            let value = if in_range {
                lo + fraction * (hi - lo)
            } else {
                number
            };
            params.set(info.name, value).unwrap();
        }
        params
    })
}

/// Nonlinear elements: mostly none or the unilateral tyre, sometimes stops and dampers of any
/// values and tables of any points.
fn any_nonlinear() -> impl Strategy<Value = Nonlinear> {
    let table = prop::collection::vec((any_number(), any_number()), 0..5);
    (
        any::<bool>(),
        prop::option::weighted(0.3, (any_number(), any_number(), any_number())),
        prop::option::weighted(0.3, any_number()),
        prop::option::weighted(0.2, table),
    )
        .prop_map(|(unilateral, stops, rebound, table)| {
            let mut n = Nonlinear {
                contact: if unilateral {
                    Contact::Unilateral
                } else {
                    Contact::Linear
                },
                ..Nonlinear::default()
            };
            if let Some((k, jounce, gap)) = stops {
                n.stops[0] = BumpStop {
                    jounce: jounce.abs().min(1.0),
                    rebound: gap.abs().min(1.0),
                    stiffness: k.abs().min(1e7),
                    table: None,
                };
                n.stops[3] = BumpStop {
                    jounce,
                    rebound: gap,
                    stiffness: k,
                    table: None,
                };
            }
            if let Some(rebound) = rebound {
                n.dampers[1].rebound = Some(rebound);
            }
            if let Some(points) = table {
                n.dampers[2].table = Some(points);
            }
            n
        })
}

fn any_method() -> impl Strategy<Value = Method> {
    prop_oneof![Just(Method::Exact), Just(Method::Euler), Just(Method::Rk4)]
}

fn any_road() -> impl Strategy<Value = RoadSpec> {
    let side = prop_oneof![Just(Side::Both), Just(Side::Left), Just(Side::Right)];
    let shape = prop_oneof![Just(BumpShape::HalfSine), Just(BumpShape::Cosine)];
    prop_oneof![
        Just(RoadSpec::default()),
        Just(RoadSpec::Bump(BumpSettings::default())),
        (
            any_number(),
            any_number(),
            any_number(),
            prop::option::of(any_number())
        )
            .prop_map(|(amplitude, lambda, length, s_2)| RoadSpec::PaperSine(
                SineSettings {
                    amplitude,
                    lambda,
                    length,
                    s_2,
                    ..SineSettings::default()
                }
            )),
        (
            any_number(),
            any_number(),
            any_number(),
            shape,
            side.clone()
        )
            .prop_map(|(height, length, start, shape, side)| RoadSpec::Bump(
                BumpSettings {
                    height,
                    length,
                    start,
                    shape,
                    side,
                }
            )),
        (any_number(), any_number(), any_number()).prop_map(|(height, length, start)| {
            RoadSpec::Step(StepSettings {
                height,
                length,
                start,
                side: Side::Both,
            })
        }),
        (any_number(), any_number()).prop_map(|(depth, length)| {
            RoadSpec::Pothole(PotholeSettings {
                depth,
                length,
                ..PotholeSettings::default()
            })
        }),
        (
            any::<u64>(),
            0..8usize,
            any_number(),
            any_number(),
            prop_oneof![Just(0usize), 1..50usize, Just(usize::MAX)],
            any_number(),
            any::<bool>(),
            any_number(),
            0..3usize
        )
            .prop_map(
                |(
                    seed,
                    class,
                    n_min,
                    n_max,
                    components,
                    correlation,
                    isotropic,
                    track_width,
                    synthesis,
                )| {
                    RoadSpec::Iso8608(Iso8608Settings {
                        class: RoadClass::ALL[class],
                        seed,
                        n_min,
                        n_max,
                        components,
                        correlation,
                        coherence: if isotropic {
                            Coherence::Isotropic
                        } else {
                            Coherence::Constant
                        },
                        track_width,
                        synthesis: [Synthesis::Fft, Synthesis::Blocks, Synthesis::Cosines]
                            [synthesis],
                    })
                }
            ),
    ]
}

/// How many cases of `a_run_never_panics` got as far as running.
static RUNS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);

/// Runs short enough for a property test: at most this many steps are stepped.
const MAX_STEPS: usize = 3000;

/// A random road's synthesis small enough to run here (a larger one is only validated).
fn small_enough(spec: &RoadSpec, extent: f64) -> bool {
    match spec {
        RoadSpec::Iso8608(s) => {
            let points = extent.max(0.0) * 20.0 * s.n_max;
            match s.synthesis {
                Synthesis::Cosines => {
                    s.components <= 50 && points.is_finite() && points * (s.components as f64) < 2e6
                }
                // The FFT's grid: the road's points or 20 longest wavelengths, whichever is more.
                Synthesis::Fft => {
                    let grid = points.max(FFT_LONGEST_WAVES / s.n_min * 20.0 * s.n_max);
                    grid.is_finite() && grid < 1e6
                }
                // A block's grid, and as many blocks as the road is long.
                Synthesis::Blocks => {
                    let block = FFT_LONGEST_WAVES / s.n_min * 20.0 * s.n_max;
                    block.is_finite() && block < 1e6 && points / block < 8.0
                }
            }
        }
        _ => true,
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn building_a_car_never_panics(params in any_params(), printed in any::<bool>()) {
        let variant = if printed { ModelVariant::PaperPrinted } else { ModelVariant::Energy };
        if let Ok(car) = FullCar::with_variant(&params, variant) {
            let _ = static_tyre_loads(&car);
            let _ = undamped_modes(&car);
            let _ = damped_modes(&car);
            let _ = System::new(&car, &[]);
        }
    }

    #[test]
    fn a_run_never_panics(
        params in any_params(),
        road_spec in any_road(),
        speed in prop_oneof![3 => 0.0..60.0f64, 1 => any_number()],
        steps in prop_oneof![3 => (1..3000usize).prop_map(|n| n as f64), 1 => any_number()],
        dt in prop_oneof![3 => 1e-4..0.01f64, 1 => any_number()],
        method in any_method(),
        window in prop_oneof![3 => Just(None), 1 => any_number().prop_map(Some)],
        k_z in prop_oneof![3 => Just(1.0), 1 => any_number()],
        nonlinear in any_nonlinear(),
    ) {
        let Ok(car) = FullCar::new(&params) else { return Ok(()); };
        // Mostly a whole number of steps (as a valid run needs), sometimes anything.
        let duration = steps * dt;
        let settings = RunSettings { speed, duration, dt, method };
        let Ok(steps) = settings.steps() else { return Ok(()); };
        if steps > MAX_STEPS {
            return Ok(());
        }
        let extent = speed * duration;
        if !small_enough(&road_spec, extent) {
            let _ = road_spec.validate(&car.footprint());
            return Ok(());
        }
        let Ok(road) = road_spec.build(&car.footprint(), extent) else { return Ok(()); };
        RUNS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let _ = simulate(&car, road.as_ref(), &settings);
        let comfort = ComfortSettings { k_z, k_y: 1.0, window };
        if let Ok(plan) = Plan::new(&car, &nonlinear, &Outputs::default(), &comfort, duration, dt) {
            let _ = plan.run(road.as_ref(), &settings);
        }
        // The numerics take the elements of checked settings (a negative damper, say, makes a
        // law that chatters, slowly but boundedly): unchecked ones go no further than here.
        if nonlinear.check(&car).is_ok() {
            let elements = nonlinear.elements(&car, &car.static_tyre_loads());
            let _ = fullcar::numerics::simulate_nonlinear(&car, &elements, road.as_ref(), &settings);
        }
        let _ = Discrete::new(&System::new(&car, &[]), dt, method);
    }

    #[test]
    fn a_sweep_never_panics(
        params in any_params(),
        name in prop_oneof![
            Just("speed".to_string()),
            Just("m_c".to_string()),
            Just("k_wz".to_string()),
            Just("a".to_string()),
            "\\PC{0,12}",
        ],
        values in prop::collection::vec(any_number(), 0..4),
        from in any_number(),
        to in any_number(),
        step in any_number(),
        duration in prop_oneof![any_number(), 0.01..0.2f64],
        distance in prop::option::of(any_number()),
    ) {
        let _ = range(from, to, step);
        let base = SweepBase {
            params,
            road: RoadSpec::default(),
            speed: 20.0,
            length: match distance {
                Some(d) => RunLength::Distance(d),
                None => RunLength::Duration(duration),
            },
            dt: 0.001,
            method: Method::Exact,
            variant: ModelVariant::Energy,
            nonlinear: Default::default(),
            comfort: ComfortSettings::default(),
            outputs: Outputs::default(),
        };
        // Runs of at most MAX_STEPS samples: longer ones are checked, not run.
        let longest = match base.length {
            RunLength::Duration(d) => d / base.dt,
            RunLength::Distance(d) => {
                let slowest = values.iter().copied().filter(|v| *v > 0.0).fold(f64::INFINITY, f64::min);
                d / slowest.min(20.0) / base.dt
            }
        };
        if longest.is_finite() && longest <= MAX_STEPS as f64 {
            let _ = sweep(&base, &name, &values, &|_| {});
        }
    }

    #[test]
    fn roads_never_panic(spec in any_road(), wheelbase in any_number(), x in any_number()) {
        let footprint = fullcar::road::Footprint { wheelbase, right: 0.75, left: 0.75, envelope: 0.0 };
        let _ = spec.validate(&footprint);
        let extent = 50.0;
        if small_enough(&spec, extent) && let Ok(road) = spec.build(&footprint, extent) {
            let _ = road.heights(x);
            let _ = road.max_wavenumber();
        }
        let _ = spec.with_seed(7);
        let _ = Iso8608::new(Iso8608Settings { components: 2, synthesis: Synthesis::Cosines, ..Iso8608Settings::default() }, wheelbase, x.min(1e5));
        let _ = PaperSine::new(&SineSettings::default(), wheelbase);
    }

    #[test]
    fn profiles_never_panic(
        distance in prop::collection::vec(any_number(), 0..6),
        right in prop::collection::vec(any_number(), 0..6),
        left in prop::collection::vec(any_number(), 0..6),
        x in any_number(),
    ) {
        if let Ok(profile) = Profile::new(distance, right, left) {
            let _ = profile.tracks(x);
            let spec = RoadSpec::Measured(Arc::new(profile));
            if let Ok(road) = spec.build(&fullcar::road::Footprint::of_wheelbase(3.1), 10.0) {
                let _ = road.heights(x);
            }
        }
    }

    #[test]
    fn transfer_functions_never_panic(
        num in prop::collection::vec(any_number(), 0..4),
        den in prop::collection::vec(any_number(), 0..4),
        re in any_number(),
        im in any_number(),
    ) {
        if let Ok(filter) = Siso::from_transfer(&num, &den) {
            let _ = filter.response(nalgebra::Complex::new(re, im));
        }
    }

    #[test]
    fn frequency_responses_never_panic(
        from in any_number(),
        to in any_number(),
        points in prop_oneof![0..5usize, Just(usize::MAX)],
        f in any_number(),
        speed in any_number(),
    ) {
        let _ = log_frequencies(from, to, points);
        let car = FullCar::new(&Params::default()).unwrap();
        let road = PaperSine::paper(car.wheelbase()).unwrap();
        for input in [RoadInput::Wheel(0), RoadInput::Wheel(9), RoadInput::InPhase] {
            let _ = frequency_response(&car, fullcar::analysis::Response::parse("r_dz_ddot").unwrap(), &input, f);
        }
        if let Ok(input) = RoadInput::paper_road(&road, speed) {
            let _ = frequency_response(&car, fullcar::analysis::Response::parse("theta_cx").unwrap(), &input, f);
        }
    }

    #[test]
    fn parsers_never_panic(
        text in "\\PC{0,80}",
        key in "[a-z_0-9]{0,8}",
        value in "\\PC{0,20}",
        kind in prop_oneof![Just(None), Just(Some("bump".to_string())), Just(Some("iso8608".to_string())), "\\PC{0,10}".prop_map(Some)],
    ) {
        let mut params = Params::default();
        let _ = params_from_toml(&text, "test", &mut params);
        let _ = parse_assignment(&text, "--set");
        let _ = setting_value(&value);
        let _ = fullcar::analysis::Response::parse(&text);
        let request = RoadRequest {
            kind,
            settings: vec![(key, value)],
            ..RoadRequest::default()
        };
        let _ = road(&request);
    }
}

#[test]
fn many_of_the_arbitrary_runs_are_run() {
    // The strategies are only worth something if valid cases come up: a_run_never_panics must
    // step a good share of its cases, not refuse them all.
    a_run_never_panics();
    let runs = RUNS.load(std::sync::atomic::Ordering::Relaxed);
    eprintln!("{runs} of 256 arbitrary cases were run");
    assert!(runs >= 25, "only {runs} of 256 cases ran");
}
