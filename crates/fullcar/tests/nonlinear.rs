//! The piecewise-linear car against independent computations: tyres that only push, bump and
//! rebound stops, asymmetric dampers, stepped exactly between events.
//!
//! - With no breakpoint ever reached, the nonlinear path is the linear one.
//! - Unilateral contact at 2000 kg and 20 m/s against an RK4 integration written here, with
//!   its own lift-off and touch-down instants located by bisection on its own steps.
//! - Invariants: the tyre force is never negative; road work = losses + stored energy, with
//!   the tyres' and stops' piecewise potentials; the mirror image of a symmetric run.
//! - The batched kernel against separate runs.

mod common;

use fullcar::analysis::{ComfortSettings, Outputs, RunLength, SweepBase, TimeHistory};
use fullcar::model::{
    Contact, Coordinate, DamperLaw, FullCar, ModelVariant, N_DOF, Nonlinear, Params,
};
use fullcar::numerics::{Method, RunSettings, Trajectory, simulate, simulate_nonlinear};
use fullcar::road::{PaperSine, Road, RoadSpec, SineSettings};
use nalgebra::SVector;

fn unilateral() -> Nonlinear {
    Nonlinear {
        contact: Contact::Unilateral,
        ..Nonlinear::default()
    }
}

fn run_nonlinear(
    car: &FullCar,
    nonlinear: &Nonlinear,
    road: &dyn Road,
    settings: &RunSettings,
) -> Trajectory {
    let elements = nonlinear.elements(car, &car.static_tyre_loads());
    simulate_nonlinear(car, &elements, road, settings).unwrap()
}

#[test]
fn with_no_breakpoint_reached_the_nonlinear_path_is_the_linear_one() {
    // A 1 cm sine: no wheel comes near lifting (it would need ~4 cm of tyre travel), and the
    // stops sit 30 cm away. The two paths step the same linear mode; they differ only in the
    // exponential's arithmetic (the nonlinear one carries a fifth, zero, input): rounding,
    // 1e-12 of each signal's peak.
    let params = common::lopsided_params();
    let car = FullCar::new(&params).unwrap();
    let road = PaperSine::new(
        &SineSettings {
            amplitude: 0.01,
            ..SineSettings::default()
        },
        car.wheelbase(),
    )
    .unwrap();
    let mut nonlinear = unilateral();
    nonlinear.set("k_wz_stop", 5e5).unwrap();
    nonlinear.set("gap_wz_jounce", 0.3).unwrap();
    nonlinear.set("gap_wz_rebound", 0.3).unwrap();
    let settings = RunSettings::default();
    let linear = simulate(&car, &road, &settings).unwrap();
    let piecewise = run_nonlinear(&car, &nonlinear, &road, &settings);
    assert_eq!(piecewise.events, 0, "no breakpoint is reached");
    for i in 0..2 * N_DOF {
        let peak = common::max_abs(linear.states.iter().map(|x| &x[i]));
        let worst = linear
            .states
            .iter()
            .zip(&piecewise.states)
            .map(|(a, b)| (a[i] - b[i]).abs())
            .fold(0.0, f64::max);
        assert!(worst <= 1e-12 * peak, "state {i}: {worst:e} of {peak:e}");
    }
    for axis in 0..2 {
        let peak = common::max_abs(linear.weighted.iter().map(|w| &w[axis]));
        let worst = linear
            .weighted
            .iter()
            .zip(&piecewise.weighted)
            .map(|(a, b)| (a[axis] - b[axis]).abs())
            .fold(0.0, f64::max);
        assert!(
            worst <= 1e-12 * peak,
            "weighted {axis}: {worst:e} of {peak:e}"
        );
    }
}

#[test]
fn unilateral_contact_agrees_with_an_independent_integrator() {
    // 2000 kg (Table 1) at 20 m/s: the right rear wheel leaves the road near 0.92 s.
    // Tolerances: the exact method is exact to rounding; the reference RK4 at 20 µs errs by
    // about (ω h)⁵/120 ≈ 3e-17 per step for the fastest mode (ω ≈ 62 1/s), a few 1e-12 of a
    // signal over the run, and locates each switch to the bisection's 1e-18 s. Peaks must
    // agree to 1e-8 of their size. Every event, lift-off and airborne time to 1e-7 s: the
    // library locates its switches on the exact flow (to rounding), the reference by
    // bisection on RK4 steps whose state errs by ~1e-12 m, i.e. ~1e-11 s at the contact
    // force's rate.
    let params = Params::default();
    let car = FullCar::new(&params).unwrap();
    let road = PaperSine::paper(car.wheelbase()).unwrap();
    let settings = RunSettings::default();
    let nonlinear = unilateral();
    let run = run_nonlinear(&car, &nonlinear, &road, &settings);
    let samples = run.len();
    let reference = common::reference(&car, &road, settings.speed, settings.dt, samples);
    common::assert_matches_reference(&run, &reference);
    let (_, summary) = fullcar::analysis::simulate_and_summarise(
        &car,
        &nonlinear,
        &road,
        &settings,
        &ComfortSettings::default(),
    )
    .unwrap();
    let holding = summary.road_holding.unwrap();
    for w in 0..4 {
        let mut airborne = 0.0;
        let mut first = None;
        let mut since = None;
        for &(wheel, t, lifting) in &reference.events {
            if wheel != w {
                continue;
            }
            if lifting {
                first.get_or_insert(t);
                since = Some(t);
            } else if let Some(t0) = since.take() {
                airborne += t - t0;
            }
        }
        if let Some(t0) = since {
            airborne += (samples - 1) as f64 * settings.dt - t0;
        }
        eprintln!(
            "wheel {}: airborne {:.6} s (reference {airborne:.6} s), first lift-off {:?} ({first:?})",
            w + 1,
            holding.airborne[w],
            holding.first_lift_off[w]
        );
        // From the located events: each end of each flight to 1e-7 s.
        assert!(
            (holding.airborne[w] - airborne).abs() < 2e-7,
            "wheel {} airborne",
            w + 1
        );
        match (holding.first_lift_off[w], first) {
            (Some(a), Some(b)) => assert!((a - b).abs() < 1e-7, "wheel {} lift-off", w + 1),
            (None, None) => {}
            other => panic!("wheel {}: lift-off {other:?}", w + 1),
        }
    }
}

#[test]
fn a_unilateral_tyre_never_pulls_on_the_road() {
    // 500 kg at 20 m/s: every wheel lifts (the linear tyre would pull by up to 306 % of the
    // static load).
    let params = Params {
        m_c: 500.0,
        ..Params::default()
    };
    let car = FullCar::new(&params).unwrap();
    let road = PaperSine::paper(car.wheelbase()).unwrap();
    let run = run_nonlinear(&car, &unilateral(), &road, &RunSettings::default());
    assert!(
        run.events >= 8,
        "all four wheels lift and land: {}",
        run.events
    );
    let history = TimeHistory::new(&car, &run);
    let header = TimeHistory::header();
    let forces: Vec<usize> = (1..=4)
        .map(|w| {
            header
                .iter()
                .position(|h| *h == format!("tyre_force_w{w}"))
                .unwrap()
        })
        .collect();
    // Which wheels are in the air at each sample, from the located events.
    let mut in_air = [false; 4];
    let mut events = run.event_log.iter().peekable();
    let mut row = Vec::new();
    let mut airborne = 0;
    for k in 0..history.len() {
        let t = run.time(k);
        while let Some(e) = events.next_if(|e| e.time <= t) {
            if let fullcar::model::ElementKind::Tyre(w) = run.elements[e.element].kind {
                in_air[w] = e.to != run.elements[e.element].linear_segment as u16;
            }
        }
        history.row(k, &mut row);
        for (w, &j) in forces.iter().enumerate() {
            assert!(row[j] >= 0.0, "sample {k}: tyre force {}", row[j]);
            if in_air[w] {
                // Exactly zero in the air, not ψ and the contact force cancelling to rounding.
                assert_eq!(row[j], 0.0, "sample {k}: wheel {} is airborne", w + 1);
                airborne += 1;
            }
        }
    }
    assert!(airborne > 100, "wheels spend time in the air");
}

/// `½ q̇ᵀ M q̇` plus every element's potential, the tyres' and the stops' written piecewise.
fn stored(car: &FullCar, nonlinear: &Nonlinear, run: &Trajectory, k: usize) -> f64 {
    let x = &run.states[k];
    let q = x.fixed_rows::<N_DOF>(0).into_owned();
    let v = x.fixed_rows::<N_DOF>(N_DOF).into_owned();
    let r: [f64; 4] = run.inputs[k].into();
    let loads = car.static_tyre_loads();
    let mut energy = car.kinetic_energy(&v);
    for e in car.elements() {
        let delta = e.deflection(&q, &r);
        energy += match e.road() {
            Some(w) if nonlinear.contact == Contact::Unilateral => {
                let (k, lift) = (e.stiffness(), loads[w] / e.stiffness());
                if delta <= lift {
                    0.5 * k * delta * delta
                } else {
                    loads[w] * delta - loads[w] * loads[w] / (2.0 * k)
                }
            }
            _ => 0.5 * e.stiffness() * delta * delta,
        };
        if let Some(corner) = e
            .stiffness_name()
            .strip_prefix("k_w")
            .and_then(|s| s.strip_suffix('z'))
        {
            let stop = &nonlinear.stops[corner.parse::<usize>().unwrap() - 1];
            if let Some(points) = &stop.table {
                energy += table_potential(points, delta);
                continue;
            }
            let beyond = if delta < -stop.jounce {
                delta + stop.jounce
            } else if delta > stop.rebound {
                delta - stop.rebound
            } else {
                0.0
            };
            energy += 0.5 * stop.stiffness * beyond * beyond;
        }
    }
    energy
}

/// The paper's car with the stop table `points` (`stop_wz`) at every corner, as a file gives it.
fn with_stop_table(points: Vec<(f64, f64)>) -> Nonlinear {
    let mut vehicle = fullcar::model::Vehicle::default();
    vehicle
        .set_value("stop_wz", fullcar::model::Value::Table(points))
        .unwrap();
    vehicle.validate().unwrap();
    vehicle.nonlinear
}

/// `∫₀^δ f(s) ds` of a stop table `f`, linear between its points and with its end slopes
/// beyond: trapezoids between 0, δ and the points between them, exact for a law linear on
/// each.
fn table_potential(points: &[(f64, f64)], delta: f64) -> f64 {
    let f = |s: f64| {
        let n = points.len();
        let j = (0..n - 1)
            .rev()
            .find(|&j| points[j].0 <= s)
            .unwrap_or(0)
            .min(n - 2);
        let ((a, fa), (b, fb)) = (points[j], points[j + 1]);
        fa + (fb - fa) * (s - a) / (b - a)
    };
    let (lo, hi) = (delta.min(0.0), delta.max(0.0));
    let mut nodes = vec![lo, hi];
    nodes.extend(points.iter().map(|p| p.0).filter(|&d| lo < d && d < hi));
    nodes.sort_by(f64::total_cmp);
    let area: f64 = nodes
        .windows(2)
        .map(|w| 0.5 * (w[1] - w[0]) * (f(w[0]) + f(w[1])))
        .sum();
    if delta < 0.0 { -area } else { area }
}

/// Road work, damper losses and the change in stored energy over a 2 s run at 20 m/s on the
/// paper's sine (doubled to 2.5 cm so that tyres lift), by trapezoidal integration of the powers
/// at dt = 5e-5 s; and the number of events.
fn energy_balance(params: &Params, nonlinear: &Nonlinear) -> (f64, f64, f64, usize) {
    let car = FullCar::new(params).unwrap();
    let road = PaperSine::paper(car.wheelbase()).unwrap();
    let dt = 5e-5;
    let settings = RunSettings {
        speed: 20.0,
        duration: 2.0,
        dt,
        method: Method::Exact,
    };
    let run = run_nonlinear(&car, nonlinear, &road, &settings);
    let loads = car.static_tyre_loads();
    let power = |k: usize, r_dot: &[f64; 4]| {
        let x = &run.states[k];
        let q = x.fixed_rows::<N_DOF>(0).into_owned();
        let v = x.fixed_rows::<N_DOF>(N_DOF).into_owned();
        let r: [f64; 4] = run.inputs[k].into();
        let (mut road_power, mut loss) = (0.0, 0.0);
        for e in car.elements() {
            if let Some(w) = e.road() {
                // The road moves the tyre's foot: power −f(δ) ṙ, f the tyre's force law.
                let delta = e.deflection(&q, &r);
                let f = match nonlinear.contact {
                    Contact::Unilateral => (e.stiffness() * delta).min(loads[w]),
                    Contact::Linear => e.stiffness() * delta,
                };
                road_power -= f * r_dot[w];
            }
            let rate = e.g().dot(&v);
            let c = match e
                .stiffness_name()
                .strip_prefix("k_w")
                .and_then(|s| s.strip_suffix('z'))
            {
                Some(corner) => match nonlinear.damper_law(corner.parse::<usize>().unwrap() - 1) {
                    DamperLaw::Asymmetric { rebound } if rate > 0.0 => rebound,
                    _ => e.damping(),
                },
                None => e.damping(),
            };
            loss += c * rate * rate;
        }
        (road_power, loss)
    };
    let (mut work, mut losses) = (0.0, 0.0);
    for k in 0..run.len() - 1 {
        let r_dot: [f64; 4] = ((run.inputs[k + 1] - run.inputs[k]) / dt).into();
        let (p0, d0) = power(k, &r_dot);
        let (p1, d1) = power(k + 1, &r_dot);
        work += 0.5 * dt * (p0 + p1);
        losses += 0.5 * dt * (d0 + d1);
    }
    let change = stored(&car, nonlinear, &run, run.len() - 1) - stored(&car, nonlinear, &run, 0);
    (work, losses, change, run.events)
}

#[test]
fn road_work_equals_losses_plus_stored_energy_with_unilateral_tyres_and_stops() {
    // The trapezoidal rule's relative error on signals near 3 Hz is about (ω dt)²/12 ≈ 7e-8 at
    // dt = 5e-5 s; a kink inside a step adds O(dt²) of that step's power: each balance must
    // close to 1e-6. (A damper held on its rebound law while it compressed, a bug this test
    // found, left 5e-3.)
    let params = Params {
        m_c: 900.0,
        ..Params::default()
    };
    let mut all = unilateral();
    all.set("k_wz_stop", 4e5).unwrap();
    all.set("gap_wz_jounce", 0.07).unwrap();
    all.set("gap_wz_rebound", 0.09).unwrap();
    all.set("c_wz_rebound", 1800.0).unwrap();
    let mut stops = Nonlinear::default();
    stops.stops = all.stops.clone();
    // Progressive stops that engage where the linear ones do and stiffen beyond.
    let progressive = with_stop_table(vec![
        (-0.12, -3e4),
        (-0.09, -8e3),
        (-0.07, 0.0),
        (0.09, 0.0),
        (0.11, 8e3),
        (0.14, 3e4),
    ]);
    let mut rebound = Nonlinear::default();
    rebound.set("c_wz_rebound", 1800.0).unwrap();
    for (label, nonlinear) in [
        ("unilateral", unilateral()),
        ("stops", stops),
        ("progressive stops", progressive),
        ("rebound damping", rebound),
        ("all three", all),
    ] {
        let (work, losses, change, events) = energy_balance(&params, &nonlinear);
        let imbalance = (work - losses - change).abs() / work.abs();
        eprintln!(
            "{label}: {events} events, work {work:.5} J, losses {losses:.5} J, stored {change:.5} J, imbalance {imbalance:e}"
        );
        assert!(events > 2, "{label}: breakpoints are crossed");
        assert!(losses > 0.1 * work, "{label}: the dampers matter");
        assert!(imbalance < 1e-6, "{label}: energy imbalance {imbalance:e}");
    }
}

#[test]
fn the_mirror_image_of_a_unilateral_run_is_the_run_of_the_mirror_image() {
    // A car symmetric left to right (f = 0), the road's left and right lags swapped: every
    // vertical coordinate of the mirror run equals the original's mirrored, lateral and roll
    // ones change sign. Both runs switch the same number of times at mirrored wheels.
    let params = Params {
        f: 0.0,
        m_c: 700.0,
        ..Params::default()
    };
    let car = FullCar::new(&params).unwrap();
    let road = PaperSine::paper(car.wheelbase()).unwrap();
    let [s1, s2, s3, s4] = road.lags();
    let mirror_road = PaperSine::new(
        &SineSettings {
            s_1: Some(s2),
            s_2: Some(s1),
            s_3: Some(s4),
            s_4: Some(s3),
            ..SineSettings::default()
        },
        car.wheelbase(),
    )
    .unwrap();
    let nonlinear = unilateral();
    let settings = RunSettings::default();
    let run = run_nonlinear(&car, &nonlinear, &road, &settings);
    let mirror = run_nonlinear(&car, &nonlinear, &mirror_road, &settings);
    assert!(run.events > 0);
    assert_eq!(run.events, mirror.events);
    use Coordinate::*;
    let image = [
        (r_dz, r_dz, 1.0),
        (r_dy, r_dy, -1.0),
        (r_cz, r_cz, 1.0),
        (r_cy, r_cy, -1.0),
        (theta_cy, theta_cy, 1.0),
        (theta_cx, theta_cx, -1.0),
        (r_w1z, r_w2z, 1.0),
        (r_w3z, r_w4z, 1.0),
        (r_w1y, r_w2y, -1.0),
        (r_w3y, r_w4y, -1.0),
    ];
    for (a, b, sign) in image {
        let scale = common::max_abs(run.states.iter().map(|x| &x[a.index()])).max(1e-12);
        for (x, y) in run.states.iter().zip(&mirror.states) {
            let error = (x[a.index()] - sign * y[b.index()]).abs();
            assert!(
                error <= 1e-9 * scale,
                "{}: {error:e} of {scale:e}",
                a.name()
            );
        }
    }
}

fn sweep_base(nonlinear: Nonlinear) -> SweepBase {
    SweepBase {
        params: Params::default(),
        road: RoadSpec::default(),
        speed: 20.0,
        length: RunLength::Duration(3.0),
        dt: 0.001,
        method: Method::Exact,
        variant: ModelVariant::Energy,
        nonlinear,
        comfort: ComfortSettings::default(),
        outputs: Outputs {
            velocity_peaks: true,
            ..Outputs::default()
        },
    }
}

#[test]
fn a_batched_unilateral_speed_sweep_equals_separate_runs() {
    // Speeds at which no wheel, one, or several lift; 17 runs so that the groups hold more than
    // one micro-kernel's eight. The batch steps the runs on the road with matrix products and
    // the others on their own: 1e-12, as for the linear kernel.
    let mut nonlinear = unilateral();
    nonlinear.set("c_w1z_rebound", 1500.0).unwrap();
    let speeds: Vec<f64> = (0..17).map(|i| 4.0 + 2.7 * i as f64).collect();
    let runs = common::assert_batched_equals_separate(&sweep_base(nonlinear), &speeds);
    let lifted = runs
        .iter()
        .filter(|(run, _)| run.road_holding.unwrap().airborne.iter().any(|&a| a > 0.0))
        .count();
    assert!(lifted >= 3, "several runs lift a wheel: {lifted}");
}

/// `count` speeds 0.01 m/s apart from 12 m/s, over `duration` s, with stops (2e5 N/m) and
/// rebound damping (3000 N·s/m) on every corner: runs that spend much of their time in the same
/// modes off the linear one.
fn near_speeds_with_stops(count: usize, duration: f64) -> (SweepBase, Vec<f64>) {
    let mut nonlinear = unilateral();
    nonlinear.set("k_wz_stop", 2e5).unwrap();
    nonlinear.set("c_wz_rebound", 3000.0).unwrap();
    let speeds = (0..count).map(|i| 12.0 + 0.01 * i as f64).collect();
    let base = SweepBase {
        length: RunLength::Duration(duration),
        ..sweep_base(nonlinear)
    };
    (base, speeds)
}

#[test]
fn runs_sharing_a_mode_stepped_by_one_product_equal_separate_runs() {
    // 64 runs at nearly the same speed, with stops and rebound damping on every corner: most
    // of the time dozens of them are in the same mode off the linear one, and the batch steps
    // them by one matrix product of their rows (its runs on the same map, four or more, at
    // once); the rest one by one. Every run equals its own event-driven run to 1e-12, and its
    // switches are the same.
    let (base, speeds) = near_speeds_with_stops(64, 1.5);
    for (speed, (_, events)) in speeds
        .iter()
        .zip(common::assert_batched_equals_separate(&base, &speeds))
    {
        assert!(events > 10, "{speed} m/s: the dampers turn");
    }
}

#[test]
fn a_run_swept_with_any_others_gives_the_same_bits() {
    // A run's result does not depend on which runs it is swept with (a Dask sweep cuts a sweep
    // into chunks; a user sweeps a few speeds again): 24 runs at nearly the same speed with
    // stops and rebound damping, where many steps find four or more of them in one mode and step
    // them by one product, equal bit for bit the same speeds swept three at a time and alone.
    let (base, speeds) = near_speeds_with_stops(24, 1.0);
    let sweep = |speeds: &[f64]| fullcar::analysis::sweep(&base, "speed", speeds, &|_| {}).unwrap();
    // Debug prints each value's shortest round trip: equal strings are equal bits (NaN aside).
    let all = format!("{:?}", sweep(&speeds));
    for size in [3, 1] {
        let parts: Vec<_> = speeds.chunks(size).flat_map(&sweep).collect();
        assert!(
            format!("{parts:?}") == all,
            "swept {size} at a time, the runs differ"
        );
    }
}

#[test]
fn bad_nonlinear_settings_are_refused() {
    let car = FullCar::new(&Params::default()).unwrap();
    let mut nonlinear = Nonlinear::default();
    nonlinear.set("k_w2z_stop", -5.0).unwrap();
    let error = fullcar::analysis::Plan::new(
        &car,
        &nonlinear,
        &Outputs::default(),
        &ComfortSettings::default(),
        1.0,
        0.001,
    )
    .unwrap_err();
    assert!(format!("{error:?}").contains("k_w2z_stop"), "{error:?}");
    let mut table = Nonlinear::default();
    table.dampers[3].table = Some(vec![(0.0, 0.0)]);
    assert!(table.validate().is_err());
    let euler = RunSettings {
        method: Method::Euler,
        ..RunSettings::default()
    };
    let road = PaperSine::paper(car.wheelbase()).unwrap();
    let elements = unilateral().elements(&car, &car.static_tyre_loads());
    let error = simulate_nonlinear(&car, &elements, &road, &euler).unwrap_err();
    assert!(error.to_string().contains("stepped exactly"), "{error}");
}

#[test]
fn a_damper_table_on_the_asymmetric_law_runs_as_the_asymmetric_law() {
    // Two descriptions of one force law: a table through (-1, -c), (0, 0), (1, c_r), extended
    // with its end slopes, is the asymmetric damper, and a table along c v is the linear one.
    // The laws are the same lines, so the runs differ only in how the slopes are computed
    // (f/v from the table): rounding, 1e-12 of each signal's peak.
    let params = Params::default();
    let car = FullCar::new(&params).unwrap();
    let road = PaperSine::paper(car.wheelbase()).unwrap();
    let settings = RunSettings::default();
    let c = params.c_wz()[0];
    let mut asymmetric = unilateral();
    asymmetric.set("c_wz_rebound", 3.0 * c).unwrap();
    let mut table = unilateral();
    table.dampers = std::array::from_fn(|_| fullcar::model::PassiveDamper {
        table: Some(vec![(-1.0, -c), (0.0, 0.0), (1.0, 3.0 * c)]),
        rebound: None,
    });
    let a = run_nonlinear(&car, &asymmetric, &road, &settings);
    let b = run_nonlinear(&car, &table, &road, &settings);
    let mut linear_table = unilateral();
    linear_table.dampers = std::array::from_fn(|_| fullcar::model::PassiveDamper {
        table: Some(vec![(-2.0, -2.0 * c), (0.5, 0.5 * c)]),
        rebound: None,
    });
    let l = run_nonlinear(&car, &unilateral(), &road, &settings);
    let m = run_nonlinear(&car, &linear_table, &road, &settings);
    for (x, y) in [(&a, &b), (&l, &m)] {
        for i in 0..N_DOF {
            let peak = x.states.iter().map(|q| q[i].abs()).fold(0.0, f64::max);
            let worst = x
                .states
                .iter()
                .zip(&y.states)
                .map(|(p, q)| (p[i] - q[i]).abs())
                .fold(0.0, f64::max);
            assert!(
                worst <= 1e-12 * peak.max(1e-30),
                "coordinate {i}: {worst} of {peak}"
            );
        }
    }
    // The asymmetric law does change the run: the comparison above is not of equal runs.
    let gap = a
        .states
        .iter()
        .zip(&l.states)
        .map(|(p, q)| (p[0] - q[0]).abs())
        .fold(0.0, f64::max);
    assert!(
        gap > 1e-4,
        "rebound damping changes the body's heave: {gap}"
    );
}

#[test]
fn peaks_between_samples_agree_with_a_twenty_times_finer_step() {
    // The paper's sine as a measured profile linear between knots 2 cm apart: at 20 m/s and
    // 1 ms every sample lands on a knot (the rear wheels, 2.8 m behind, too), so a run at 1 ms
    // and one at 0.05 ms step exactly the same road. The fine run's peaks are its samples'
    // (its step's own cubic error, (ω h)⁴/384 with ω ≈ 63 1/s for wheel hop, is ~1e-14); the
    // coarse run's between-sample peaks err by (ω h)⁴/384 ≈ 4e-8 of the swing, plus rounding.
    // They must agree to 1e-6 of the peak, while the coarse samples alone miss by more.
    let params = Params::default();
    let car = FullCar::new(&params).unwrap();
    let sine = PaperSine::paper(car.wheelbase()).unwrap();
    let knots: Vec<f64> = (0..=2000).map(|k| k as f64 * 0.02).collect();
    let track =
        |side: usize| -> Vec<f64> { knots.iter().map(|&x| sine.heights(x)[side]).collect() };
    let profile = fullcar::road::Profile::new(knots.clone(), track(0), track(1)).unwrap();
    let road = fullcar::road::Measured::new(std::sync::Arc::new(profile), car.wheelbase()).unwrap();
    assert!(((car.wheelbase() / 0.02) - (car.wheelbase() / 0.02).round()).abs() < 1e-9);
    let mut nonlinear = unilateral();
    nonlinear.set("k_wz_stop", 2e5).unwrap();
    nonlinear.set("gap_wz_jounce", 0.04).unwrap();
    nonlinear.set("gap_wz_rebound", 0.06).unwrap();
    let comfort = ComfortSettings::default();
    let summarise = |dt: f64| {
        let settings = RunSettings {
            speed: 20.0,
            duration: 2.0,
            dt,
            method: Method::Exact,
        };
        fullcar::analysis::simulate_and_summarise(&car, &nonlinear, &road, &settings, &comfort)
            .unwrap()
    };
    let (coarse_run, coarse) = summarise(1e-3);
    let (_, fine) = summarise(5e-5);
    let (c, f) = (coarse.road_holding.unwrap(), fine.road_holding.unwrap());
    let loads = car.static_tyre_loads();
    let k_r = params.k_r();
    for w in 0..4 {
        let (a, b) = (c.peak_dynamic_load[w], f.peak_dynamic_load[w]);
        assert!((a - b).abs() < 1e-6 * b, "wheel {}: {a} vs {b}", w + 1);
        // The coarse samples alone: the largest |load| they hold.
        let sampled = coarse_run
            .states
            .iter()
            .zip(&coarse_run.inputs)
            .map(|(x, u)| {
                let needed = loads[w] + k_r[w] * (u[w] - x[Coordinate::WHEEL_Z[w].index()]);
                (needed.max(0.0) - loads[w]).abs()
            })
            .fold(0.0, f64::max);
        eprintln!(
            "wheel {}: peak dynamic load {a:.9} N between samples, {b:.9} N fine, {sampled:.9} N at the samples",
            w + 1
        );
        assert!(
            sampled <= a + 1e-9,
            "between samples is at least the samples' peak"
        );
    }
    let (c, f) = (coarse.working_space.unwrap(), fine.working_space.unwrap());
    let mut stopped = 0;
    for corner in 0..4 {
        let (a, b) = (c.peak_stop_force[corner], f.peak_stop_force[corner]);
        if b > 0.0 {
            stopped += 1;
            assert!((a - b).abs() < 1e-6 * b, "stop {}: {a} vs {b}", corner + 1);
        }
        // The first contact's instant, located on the flow at either step.
        match (c.first_stop_contact[corner], f.first_stop_contact[corner]) {
            (Some(s), Some(t)) => {
                assert!((s - t).abs() < 1e-7, "corner {}: {s} vs {t}", corner + 1)
            }
            (s, t) => assert_eq!(s, t),
        }
    }
    assert!(stopped > 0, "some corner meets its stops");
}

#[test]
fn the_history_s_corner_forces_are_each_element_s_own_law() {
    // Rebound damping at 1800 N·s/m (compression at Table 1's c_wz), stops at ±7/9 cm with
    // unilateral tyres: at every sample the damper column is −c ṡ with the c the law picks by
    // the sign of ṡ, computed here from the states and the suspension's own g, not from the
    // corrections ψ the history reads; the stop column is zero while the deflection is within
    // the gaps, and pushes back beyond them.
    let params = Params {
        m_c: 900.0,
        ..Params::default()
    };
    let car = FullCar::new(&params).unwrap();
    let mut nonlinear = unilateral();
    nonlinear.set("k_wz_stop", 4e5).unwrap();
    nonlinear.set("gap_wz_jounce", 0.07).unwrap();
    nonlinear.set("gap_wz_rebound", 0.09).unwrap();
    nonlinear.set("c_wz_rebound", 1800.0).unwrap();
    let road = PaperSine::paper(car.wheelbase()).unwrap();
    let run = run_nonlinear(&car, &nonlinear, &road, &RunSettings::default());
    let history = TimeHistory::new(&car, &run);
    let columns = history.columns();
    let index = |name: &str| columns.iter().position(|c| c == name).unwrap();
    assert!(!columns.iter().any(|c| c.starts_with("actuator_force")));
    let mut row = Vec::new();
    let (mut engaged, mut checked) = (0, 0);
    for k in 0..history.len() {
        history.row(k, &mut row);
        assert_eq!(row.len(), columns.len());
        let x = &run.states[k];
        let q = x.fixed_rows::<N_DOF>(0).into_owned();
        let v = x.fixed_rows::<N_DOF>(N_DOF).into_owned();
        let r: [f64; 4] = run.inputs[k].into();
        for w in 0..4 {
            let e = car
                .elements()
                .iter()
                .find(|e| e.stiffness_name() == format!("k_w{}z", w + 1))
                .unwrap();
            let rate = e.g().dot(&v);
            let c = if rate > 0.0 { 1800.0 } else { e.damping() };
            let damper = row[index(&format!("damper_force_w{}", w + 1))];
            // Rounding of c ṡ and ψ, each of a few kN: 1e-9 of the force.
            assert!(
                (damper + c * rate).abs() <= 1e-9 * (c * rate).abs().max(1.0),
                "sample {k} corner {}: {damper} against {}",
                w + 1,
                -c * rate
            );
            let stop = row[index(&format!("stop_force_w{}", w + 1))];
            // The stops act on the deflection from rest, δ − δ_static.
            let delta = e.deflection(&q, &r) - e.deflection(&SVector::zeros(), &[0.0; 4]);
            if stop != 0.0 {
                engaged += 1;
                // Only past a gap (the nearer is 7 cm; the event lands within rounding of it),
                // and against the deflection.
                assert!(
                    delta.abs() > 0.07 - 1e-9,
                    "sample {k}: a stop at δ = {delta}"
                );
                assert!(stop * delta < 0.0, "sample {k}: {stop} N at δ = {delta}");
            }
            checked += 1;
        }
    }
    assert!(
        checked > 20_000 && engaged > 10,
        "{checked} checked, {engaged} on a stop"
    );
}

#[test]
fn a_stop_table_that_is_linear_is_the_linear_stop_bit_for_bit() {
    // k (δ + jounce) below −jounce, k (δ − rebound) above rebound, zero between, as a table of
    // four points half a metre past each clearance (binary fractions, so that every slope the
    // table gives is k exactly).
    let (k, jounce, rebound) = (4e5, 0.0625, 0.09375);
    let table = with_stop_table(vec![
        (-jounce - 0.5, -0.5 * k),
        (-jounce, 0.0),
        (rebound, 0.0),
        (rebound + 0.5, 0.5 * k),
    ]);
    let mut linear = Nonlinear::default();
    linear.set("k_wz_stop", k).unwrap();
    linear.set("gap_wz_jounce", jounce).unwrap();
    linear.set("gap_wz_rebound", rebound).unwrap();
    let params = Params {
        m_c: 900.0,
        ..Params::default()
    };
    let car = FullCar::new(&params).unwrap();
    let road = PaperSine::paper(car.wheelbase()).unwrap();
    let settings = RunSettings {
        speed: 20.0,
        duration: 2.0,
        dt: 1e-3,
        method: Method::Exact,
    };
    let a = run_nonlinear(&car, &table, &road, &settings);
    let b = run_nonlinear(&car, &linear, &road, &settings);
    assert!(a.events > 2, "the stops are met: {} events", a.events);
    assert_eq!(a.events, b.events);
    assert_eq!(a.states, b.states);
}

#[test]
fn bad_stop_tables_are_refused_with_what_is_wrong() {
    let refused = |points: Vec<(f64, f64)>| {
        let mut vehicle = fullcar::model::Vehicle::default();
        vehicle
            .set_value("stop_w2z", fullcar::model::Value::Table(points))
            .unwrap();
        vehicle.validate().unwrap_err().to_string()
    };
    let text = refused(vec![(-0.1, -100.0), (0.1, 100.0)]);
    assert!(
        text.contains("stop_w2z") && text.contains("pushes at static equilibrium"),
        "{text}"
    );
    let text = refused(vec![(-0.2, -100.0), (-0.1, 0.0), (0.1, 0.0), (0.2, -50.0)]);
    assert!(text.contains("rises with the deflection"), "{text}");
    let text = refused(vec![(-0.1, 0.0), (0.1, 0.0)]);
    assert!(text.contains("zero everywhere"), "{text}");
    let text = refused(vec![(0.1, 0.0), (-0.1, 0.0), (0.2, 10.0)]);
    assert!(text.contains("sort the points"), "{text}");
    let mut both = fullcar::model::Vehicle::default();
    both.set("k_w2z_stop", 1e5).unwrap();
    both.set_value(
        "stop_w2z",
        fullcar::model::Value::Table(vec![(-0.2, -100.0), (-0.1, 0.0), (0.1, 0.0)]),
    )
    .unwrap();
    let text = both.validate().unwrap_err().to_string();
    assert!(
        text.contains("k_w2z_stop") && text.contains("stop_w2z"),
        "{text}"
    );
}
