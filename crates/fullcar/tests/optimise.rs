//! The optimiser on the car: a one-parameter case against the best of a fine sweep over the
//! same range, and the constraints checked again at the reported optimum by a separate run.

use fullcar::analysis::{
    ComfortSettings, Constraint, OptimiseSettings, Outputs, Relation, RunLength, SweepBase,
    Variable, optimise, simulate_and_summarise, sweep,
};
use fullcar::model::{FullCar, ModelVariant, Params};
use fullcar::numerics::{Method, RunSettings};
use fullcar::road::{Iso8608Settings, RoadClass, RoadSpec};

fn base() -> SweepBase {
    SweepBase {
        params: Params::default(),
        nonlinear: Default::default(),
        road: RoadSpec::Iso8608(Iso8608Settings {
            class: RoadClass::C,
            seed: 1,
            ..Iso8608Settings::default()
        }),
        speed: 20.0,
        length: RunLength::Duration(2.0),
        dt: 0.001,
        method: Method::Exact,
        variant: ModelVariant::Energy,
        comfort: ComfortSettings::default(),
        outputs: Outputs::default(),
    }
}

#[test]
fn one_parameter_agrees_with_the_best_of_a_fine_sweep() {
    // The seat's weighted r.m.s. against the suspension damping on a class C road: the sweep
    // by 10 N·s/m and the swarm must agree to the sweep's step.
    let settings = OptimiseSettings {
        base: base(),
        speeds: vec![20.0],
        variables: vec![Variable {
            name: "c_wz".into(),
            lo: 500.0,
            hi: 4000.0,
        }],
        objective: "a_wz_rms".into(),
        constraints: vec![],
        particles: 8,
        iterations: 15,
        seed: 3,
    };
    let optimum = optimise(&settings).unwrap();
    let grid: Vec<f64> = (0..=350).map(|k| 500.0 + 10.0 * k as f64).collect();
    let runs = sweep(&settings.base, "c_wz", &grid, &|_| {}).unwrap();
    let (best, value) = grid
        .iter()
        .zip(&runs)
        .map(|(c, s)| (*c, s.comfort.unwrap().seat_z.rms))
        .fold((0.0, f64::INFINITY), |b, n| if n.1 < b.1 { n } else { b });
    let found = optimum.best.x[0];
    assert!((found - best).abs() <= 10.0, "swarm {found}, sweep {best}");
    assert!(
        optimum.best.objective <= value + 1e-12,
        "{} against {value}",
        optimum.best.objective
    );
    assert!(optimum.best.objective < optimum.base.objective);
    assert_eq!(
        optimum.history.len(),
        16,
        "the first generation and 15 iterations"
    );
    assert!(
        optimum.history.windows(2).all(|w| w[1] <= w[0]),
        "the best only improves"
    );
}

#[test]
fn constraints_hold_at_the_optimum_when_run_again() {
    // Minimise the seat's vertical weighted r.m.s. while the peak deflection of corner 3 stays
    // under 30 mm, which binds: unconstrained, the optimum deflects 37.6 mm. The reported
    // optimum, run again by `simulate`, meets it with the margin the optimiser reports (the
    // batched sweep and a single run agree to 1e-12), and costs comfort against the free one.
    let settings = OptimiseSettings {
        base: base(),
        speeds: vec![15.0, 25.0],
        variables: vec![
            Variable {
                name: "k_wz".into(),
                lo: 15000.0,
                hi: 40000.0,
            },
            Variable {
                name: "c_wz".into(),
                lo: 500.0,
                hi: 4000.0,
            },
        ],
        objective: "a_wz_rms".into(),
        constraints: vec![Constraint {
            column: "deflection_peak_w3".into(),
            relation: Relation::Below,
            limit: 0.03,
        }],
        particles: 8,
        iterations: 10,
        seed: 5,
    };
    let optimum = optimise(&settings).unwrap();
    assert!(optimum.best.feasible(), "{:?}", optimum.best);
    let free = optimise(&OptimiseSettings {
        constraints: vec![],
        ..settings.clone()
    })
    .unwrap();
    assert!(
        free.best.objective < optimum.best.objective,
        "the constraint binds"
    );
    let car = FullCar::new(&optimum.params).unwrap();
    let mut worst: f64 = 0.0;
    for speed in settings.speeds {
        let road = settings
            .base
            .road
            .build(car.wheelbase(), speed * 2.0)
            .unwrap();
        let run = RunSettings {
            speed,
            duration: 2.0,
            ..RunSettings::default()
        };
        let (_, summary) = simulate_and_summarise(
            &car,
            &Default::default(),
            road.as_ref(),
            &run,
            &ComfortSettings::default(),
        )
        .unwrap();
        let value = summary
            .columns()
            .into_iter()
            .find(|(n, _)| n == "deflection_peak_w3")
            .unwrap()
            .1;
        worst = worst.max(value);
    }
    assert!(worst < 0.03, "deflection {worst}");
    assert!((worst - optimum.best.constrained[0]).abs() <= 1e-12 * worst);
}
