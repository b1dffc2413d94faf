//! The step-to-step maps against each other and against answers known in closed form.
//!
//! All methods see the same input (the road sampled every `dt`, linear in between), so `exact`
//! is the true solution for that input and the others' errors are theirs alone.

mod common;

use fullcar::model::{FullCar, N_DOF, Params};
use fullcar::numerics::{
    Discrete, Input, Method, N_STATE, RunSettings, State, StateSpace, System,
    euler_stability_limit, rk4_stability_limit, sample_road, simulate, step,
};
use fullcar::road::PaperSine;

fn model() -> (FullCar, StateSpace) {
    let car = FullCar::new(&common::lopsided_params()).unwrap();
    let ss = StateSpace::new(&car);
    (car, ss)
}

/// The car's own state space, no filters appended.
fn system(car: &FullCar) -> System {
    System::new(car, &[])
}

fn run(car: &FullCar, road: &PaperSine, dt: f64, duration: f64, method: Method) -> Vec<State> {
    let steps = (duration / dt).round() as usize;
    let inputs = sample_road(road, 20.0, dt, steps);
    step(
        &Discrete::new(&system(car), dt, method).unwrap(),
        State::zeros(),
        &inputs,
    )
}

/// Largest state error over the whole run, relative to the largest state value.
fn relative_error(states: &[State], reference: &[State]) -> f64 {
    assert_eq!(states.len(), reference.len());
    let scale = reference.iter().map(|x| x.abs().max()).fold(0.0, f64::max);
    let error = states
        .iter()
        .zip(reference)
        .map(|(x, r)| (x - r).abs().max())
        .fold(0.0, f64::max);
    error / scale
}

#[test]
fn state_matrix_has_a_double_zero_for_the_drift_and_decays_elsewhere() {
    let (_, ss) = model();
    let eigenvalues = ss.eigenvalues().expect("the Schur iteration converges");
    assert_eq!(eigenvalues.len(), N_STATE);
    let scale = ss.a().abs().max();
    let near_zero: Vec<_> = eigenvalues
        .iter()
        .filter(|l| l.norm() < 1e-7 * scale)
        .collect();
    assert_eq!(near_zero.len(), 2, "drift eigenvalues: {near_zero:?}");
    for lambda in eigenvalues.iter().filter(|l| l.norm() >= 1e-7 * scale) {
        assert!(lambda.re < -0.1, "a mode does not decay: {lambda}");
    }
    // Exactly a Jordan chain: A [s; 0] = 0 and A [0; s] = [s; 0] for the drift shape s.
    let drift = FullCar::lateral_drift_shape();
    let mut position = State::zeros();
    position.fixed_rows_mut::<N_DOF>(0).copy_from(&drift);
    let mut velocity = State::zeros();
    velocity.fixed_rows_mut::<N_DOF>(N_DOF).copy_from(&drift);
    assert!((ss.a() * position).abs().max() < 1e-9);
    assert!((ss.a() * velocity - position).abs().max() < 1e-9);
}

#[test]
fn a_lateral_drift_moves_at_constant_speed_exactly() {
    // Closed form: from a uniform lateral velocity of 1 m/s and a flat road, every lateral
    // coordinate is t and nothing else moves. A discretisation through A⁻¹ could not give this.
    let (car, _) = model();
    let dt = 0.01;
    let discrete = Discrete::new(&system(&car), dt, Method::Exact).unwrap();
    let mut x0 = State::zeros();
    x0.fixed_rows_mut::<N_DOF>(N_DOF)
        .copy_from(&FullCar::lateral_drift_shape());
    let inputs = vec![Input::zeros(); 501];
    let states = step(&discrete, x0, &inputs);
    let drift = FullCar::lateral_drift_shape();
    for (k, x) in states.iter().enumerate() {
        let t = k as f64 * dt;
        let mut expected = x0;
        expected.fixed_rows_mut::<N_DOF>(0).copy_from(&(drift * t));
        // Rounding grows with the 500 steps; 1e-11 m over 5 m of drift is still ~1e-12 relative.
        assert!(
            (x - expected).abs().max() < 1e-11,
            "t = {t}: {}",
            (x - expected).abs().max()
        );
    }
}

#[test]
fn matrix_rk4_equals_stage_by_stage_rk4() {
    // The slow, obviously-right path: the four stages on the vector ODE, input linear in the step.
    let (car, ss) = model();
    let road = PaperSine::paper(car.params().a + car.params().b).unwrap();
    let dt = 0.002;
    let steps = 1000;
    let inputs = sample_road(&road, 20.0, dt, steps);
    let fast = step(
        &Discrete::new(&system(&car), dt, Method::Rk4).unwrap(),
        State::zeros(),
        &inputs,
    );
    let f = |x: &State, u: &Input| ss.a() * x + ss.b() * u;
    let mut x = State::zeros();
    let mut slow = vec![x];
    for k in 0..steps {
        let (u0, u1) = (inputs[k], inputs[k + 1]);
        let um = (u0 + u1) / 2.0;
        let k1 = f(&x, &u0);
        let k2 = f(&(x + k1 * (dt / 2.0)), &um);
        let k3 = f(&(x + k2 * (dt / 2.0)), &um);
        let k4 = f(&(x + k3 * dt), &u1);
        x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0);
        slow.push(x);
    }
    // Same arithmetic in another order: rounding only.
    let error = relative_error(&fast, &slow);
    assert!(error < 1e-12, "matrix RK4 vs stage RK4: {error:e}");
}

#[test]
fn exact_agrees_with_rk4_at_a_small_step() {
    // RK4's local error per step is about (|λ|·dt)⁵/120 ≈ 7e-14 for the fastest (wheel-hop)
    // mode, |λ| ≈ 62 1/s; it damps out in about 1/11 s, i.e. ~900 steps, so the error held at
    // any time is ~1e-10 of the response (measured: 1.6e-11). The brief's 1e-9 bounds it.
    let (car, _) = model();
    let road = PaperSine::paper(car.params().a + car.params().b).unwrap();
    let exact = run(&car, &road, 1e-4, 6.25, Method::Exact);
    let rk4 = run(&car, &road, 1e-4, 6.25, Method::Rk4);
    let error = relative_error(&rk4, &exact);
    eprintln!("exact vs rk4 at dt = 1e-4: {error:e}");
    assert!(error < 1e-9, "exact vs rk4 at dt = 1e-4: {error:e}");
    assert!(
        error > 0.0,
        "the two paths should not be the same arithmetic"
    );
}

/// `log2(e(2h)/e(h))` from errors against `exact` at three halving steps.
fn measured_orders(method: Method, steps: [f64; 3]) -> [f64; 2] {
    let (car, _) = model();
    let road = PaperSine::paper(car.params().a + car.params().b).unwrap();
    let errors = steps.map(|dt| {
        relative_error(
            &run(&car, &road, dt, 2.0, method),
            &run(&car, &road, dt, 2.0, Method::Exact),
        )
    });
    [
        (errors[0] / errors[1]).log2(),
        (errors[1] / errors[2]).log2(),
    ]
}

#[test]
fn forward_euler_converges_at_first_order() {
    let orders = measured_orders(Method::Euler, [1e-3, 5e-4, 2.5e-4]);
    eprintln!("Euler orders {orders:?}");
    for order in orders {
        // The second-order term still shows at these steps (measured 1.06, 1.03).
        assert!((order - 1.0).abs() < 0.1, "Euler orders {orders:?}");
    }
}

#[test]
fn rk4_converges_at_fourth_order() {
    let orders = measured_orders(Method::Rk4, [4e-3, 2e-3, 1e-3]);
    eprintln!("RK4 orders {orders:?}");
    for order in orders {
        // Measured 4.016 and 4.003; the fifth-order term fades as dt halves.
        assert!((order - 4.0).abs() < 0.1, "RK4 orders {orders:?}");
    }
}

#[test]
fn euler_stability_limit_is_where_euler_starts_to_grow() {
    let car = FullCar::new(&Params::default()).unwrap();
    let ss = StateSpace::new(&car);
    let limit = euler_stability_limit(&ss).unwrap();
    // docs/model.md: stable only for dt below about 5.7 ms with Table 1.
    assert!((0.004..0.007).contains(&limit), "limit {limit}");
    let road = PaperSine::paper(car.params().a + car.params().b).unwrap();
    let peak = |dt: f64| {
        let steps = (30.0 / dt) as usize;
        let inputs = sample_road(&road, 20.0, dt, steps);
        let phi = nalgebra::SMatrix::<f64, N_STATE, N_STATE>::identity() + ss.a() * dt;
        let mut x = State::zeros();
        let mut tail: f64 = 0.0;
        for (k, u) in inputs.iter().enumerate().take(steps) {
            x = phi * x + ss.b() * dt * u;
            if k > steps / 2 {
                tail = tail.max(x.abs().max());
            }
        }
        tail
    };
    assert!(
        peak(0.97 * limit) < 1.0,
        "just inside the limit the response decays"
    );
    assert!(peak(1.03 * limit) > 1e3, "just beyond the limit it grows");
    let err = Discrete::new(&system(&car), 1.01 * limit, Method::Euler).unwrap_err();
    assert!(err.to_string().contains("stability limit"), "{err}");
}

#[test]
fn rk4_stability_limit_is_where_rk4_starts_to_grow() {
    // RK4's map on the free car is R(A dt) = I + A dt + (A dt)²/2 + (A dt)³/6 + (A dt)⁴/24,
    // written out here from the method's definition; released from a 1 cm heave (no lateral
    // momentum, so the drift mode stays still), its response decays inside the limit and
    // grows beyond it.
    let car = FullCar::new(&Params::default()).unwrap();
    let ss = StateSpace::new(&car);
    let limit = rk4_stability_limit(&ss).unwrap();
    let euler = euler_stability_limit(&ss).unwrap();
    assert!(
        limit > 2.0 * euler,
        "RK4's region is larger: {limit} against {euler}"
    );
    let tail = |dt: f64| {
        let z = ss.a() * dt;
        let identity = nalgebra::SMatrix::<f64, N_STATE, N_STATE>::identity();
        let phi =
            identity + z * (identity + z * (identity / 2.0 + z * (identity / 6.0 + z / 24.0)));
        let mut x = State::zeros();
        x[fullcar::model::Coordinate::r_cz.index()] = 0.01;
        let steps = (60.0 / dt) as usize;
        let mut tail: f64 = 0.0;
        for k in 0..steps {
            x = phi * x;
            if k > steps / 2 {
                tail = tail.max(x.abs().max());
            }
        }
        tail
    };
    assert!(
        tail(0.97 * limit) < 0.01,
        "just inside the limit the response decays"
    );
    assert!(tail(1.03 * limit) > 1e3, "just beyond the limit it grows");
    let err = Discrete::new(&system(&car), 1.01 * limit, Method::Rk4).unwrap_err();
    assert!(err.to_string().contains("RK4's stability limit"), "{err}");
    assert!(Discrete::new(&system(&car), 0.99 * limit, Method::Rk4).is_ok());
}

#[test]
fn accelerations_are_the_model_s_own() {
    // q̈ from A x + B u at each sample must satisfy M q̈ + C q̇ + K q = F r.
    let car = FullCar::new(&common::lopsided_params()).unwrap();
    let road = PaperSine::paper(car.params().a + car.params().b).unwrap();
    let run = simulate(&car, &road, &RunSettings::default()).unwrap();
    let mut worst: f64 = 0.0;
    for k in 0..run.len() {
        let x = run.states[k];
        let q = x.fixed_rows::<N_DOF>(0);
        let q_dot = x.fixed_rows::<N_DOF>(N_DOF);
        let force = car.road_input() * run.inputs[k];
        let residual = car.mass().component_mul(&run.accelerations[k])
            + car.damping() * q_dot
            + car.stiffness() * q
            - force;
        worst = worst.max(residual.abs().max());
    }
    assert!(worst < 1e-6, "equation residual {worst} N");
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(64))]
    /// The eigenvalues (and so Euler's limit) are found for any sensible car, not only Table 1's:
    /// the unbalanced, defective state matrix once made the QR iteration fail at m_c = 500 kg.
    #[test]
    fn eigenvalues_converge_for_cars_far_from_table_1(
        scale in proptest::collection::vec(0.2f64..5.0, 36),
    ) {
        let mut p = Params::default();
        for (info, s) in fullcar::model::PARAMETERS.iter().zip(&scale) {
            let value = p.get(info.name).unwrap() * s;
            p.set(info.name, value).unwrap();
        }
        let ss = StateSpace::new(&FullCar::new(&p).unwrap());
        let eigenvalues = ss.eigenvalues();
        proptest::prop_assert!(eigenvalues.is_some(), "no convergence for {p:?}");
        let eigenvalues = eigenvalues.unwrap();
        proptest::prop_assert_eq!(eigenvalues.len(), N_STATE);
        // The drift's double zero is a Jordan block: an eigensolver splits it into two values
        // of order sqrt(rounding) times the matrix's scale, which for some cars passes 1e-7 of
        // the largest entry. Judged instead by the gap: the two smallest moduli lie far below
        // the next, the car's slowest real mode.
        let mut moduli: Vec<f64> = eigenvalues.iter().map(|l| l.norm()).collect();
        moduli.sort_by(f64::total_cmp);
        proptest::prop_assert!(
            moduli[1] < 1e-4 * moduli[2],
            "drift {:e} {:e} against the next {:e}",
            moduli[0],
            moduli[1],
            moduli[2]
        );
        proptest::prop_assert!(euler_stability_limit(&ss).unwrap() > 0.0);
    }
}

#[test]
fn the_mass_study_cars_all_have_an_euler_limit() {
    for m_c in [500.0, 1000.0, 2000.0, 3000.0] {
        let p = Params {
            m_c,
            ..Params::default()
        };
        let ss = StateSpace::new(&FullCar::new(&p).unwrap());
        let limit = euler_stability_limit(&ss).expect("eigenvalues converge");
        assert!((0.004..0.007).contains(&limit), "m_c = {m_c}: {limit}");
    }
}
