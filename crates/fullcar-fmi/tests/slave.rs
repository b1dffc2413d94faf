//! The FMU's instance, driven as an importer would, against the core library's own run: the
//! same exact steps, so the same states to rounding. (FMPy drives the built binary in the
//! Python tests; these need no Python.)

use fullcar::model::{FullCar, Params, Vehicle};
use fullcar::numerics::{RunSettings, simulate};
use fullcar::road::{PaperSine, Road};
use fullcar_fmi::{Kind, Phase, Slave, variables};

/// Runs the instance over the paper's road at 20 m/s with steps `h`, the road linear over each
/// (its rates set as an importer's fmi2SetRealInputDerivatives would); returns `r_cz` and
/// `a_wz` at every point.
fn drive(slave: &mut Slave, h: f64, steps: usize, road: &dyn Road) -> Vec<(f64, f64)> {
    let vars = variables();
    let find = |name: &str| vars.iter().position(|v| v.name == name).unwrap();
    let (r_cz, a_wz) = (find("r_cz"), find("a_wz"));
    let mut out = vec![(slave.get(r_cz).unwrap(), slave.get(a_wz).unwrap())];
    for k in 0..steps {
        let (now, next) = (
            road.heights(20.0 * k as f64 * h),
            road.heights(20.0 * (k + 1) as f64 * h),
        );
        for w in 0..4 {
            slave.set(w, now[w]).unwrap();
            slave.set_derivative(w, 1, (next[w] - now[w]) / h).unwrap();
        }
        slave.step(k as f64 * h, h).unwrap();
        for (w, height) in next.iter().enumerate() {
            slave.set(w, *height).unwrap();
        }
        out.push((slave.get(r_cz).unwrap(), slave.get(a_wz).unwrap()));
    }
    out
}

#[test]
fn the_instance_steps_as_the_core_s_exact_method() {
    // 1 ms and 10 ms steps against `simulate` at the same step: 1e-12 of the peaks.
    let car = FullCar::new(&Params::default()).unwrap();
    let road = PaperSine::paper(car.wheelbase()).unwrap();
    for (h, steps) in [(1e-3, 2000), (1e-2, 200)] {
        let run = simulate(
            &car,
            &road,
            &RunSettings {
                dt: h,
                duration: h * steps as f64,
                ..RunSettings::default()
            },
        )
        .unwrap();
        let mut slave = Slave::new(Vehicle::default());
        slave.setup(0.0).unwrap();
        slave.enter_initialisation().unwrap();
        slave.exit_initialisation().unwrap();
        assert_eq!(slave.phase(), Phase::Stepping);
        let fmu = drive(&mut slave, h, steps, &road);
        let peak = run.states.iter().map(|x| x[2].abs()).fold(0.0, f64::max);
        let seat = run.weighted.iter().map(|w| w[0].abs()).fold(0.0, f64::max);
        for (k, (z, a)) in fmu.iter().enumerate() {
            assert!(
                (z - run.states[k][2]).abs() <= 1e-12 * peak,
                "h {h}, sample {k}: r_cz"
            );
            assert!(
                (a - run.weighted[k][0]).abs() <= 1e-12 * seat,
                "h {h}, sample {k}: a_wz"
            );
        }
    }
}

#[test]
fn calls_out_of_order_and_bad_values_are_refused_with_a_reason() {
    let mut slave = Slave::new(Vehicle::default());
    assert!(
        slave
            .step(0.0, 1e-3)
            .unwrap_err()
            .contains("fmi2ExitInitializationMode")
    );
    assert!(slave.exit_initialisation().is_err());
    slave.enter_initialisation().unwrap();
    let m_c = variables()
        .iter()
        .position(|v| v.kind == Kind::Parameter(1))
        .unwrap();
    slave.set(m_c, -1.0).unwrap();
    assert!(slave.exit_initialisation().unwrap_err().contains("m_c"));
    slave.set(m_c, 1500.0).unwrap();
    slave.exit_initialisation().unwrap();
    assert_eq!(slave.get(m_c).unwrap(), 1500.0);
    assert!(slave.set(m_c, 1.0).unwrap_err().contains("parameter"));
    assert!(
        slave
            .step(0.0, -1.0)
            .unwrap_err()
            .contains("communication step")
    );
    assert!(
        slave
            .step(1.0, 1e-3)
            .unwrap_err()
            .contains("communication point")
    );
    assert!(slave.set(0, f64::NAN).is_err());
    assert!(slave.set_derivative(0, 2, 1.0).is_err());
    assert!(slave.get(100_000).unwrap_err().contains("value reference"));
    slave.terminate().unwrap();
    assert!(slave.step(0.0, 1e-3).is_err());
    slave.reset();
    assert_eq!(slave.phase(), Phase::Instantiated);
    assert_eq!(
        slave.get(m_c).unwrap(),
        2000.0,
        "reset restores the FMU's parameters"
    );
}
