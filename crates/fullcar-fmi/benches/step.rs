//! The cost of one `fmi2DoStep` of the FMU's instance, as an importer drives it: the road's
//! heights and rates set, one 1 ms step, over the paper's sine at 20 m/s. The passive car
//! steps on its cached exact map; the unilateral and the semi-active car on the
//! piecewise-linear model, its maps of the modes met cached per step size and built once
//! (two seconds are driven first to build them: divan's samples are the steady state).
//! Measured on the 2-core development machine (24 December): passive 0.94 µs a step,
//! unilateral 0.85 µs, skyhook 1.6 µs median, 1.4-3.2 µs (a switch located within most steps).

use fullcar::model::{Contact, Control, Nonlinear, Vehicle};
use fullcar::road::{PaperSine, Road};
use fullcar_fmi::Slave;

fn main() {
    divan::main();
}

/// Steps per benchmark iteration: the figure divan prints, divided by this, is a step's.
const STEPS: usize = 1000;

/// An instance of `vehicle`, initialised, and the road it drives.
fn ready(nonlinear: Nonlinear) -> (Slave, PaperSine) {
    let vehicle = Vehicle {
        nonlinear,
        ..Vehicle::default()
    };
    let road = PaperSine::paper(vehicle.params.a + vehicle.params.b).unwrap();
    let mut slave = Slave::new(vehicle);
    slave.setup(0.0).unwrap();
    slave.enter_initialisation().unwrap();
    slave.exit_initialisation().unwrap();
    (slave, road)
}

/// `STEPS` steps of 1 ms from where the instance is.
fn drive(slave: &mut Slave, road: &PaperSine) {
    let h = 1e-3;
    for _ in 0..STEPS {
        let t = slave.time();
        let (now, next) = (road.heights(20.0 * t), road.heights(20.0 * (t + h)));
        for w in 0..4 {
            slave.set(w, now[w]).unwrap();
            slave.set_derivative(w, 1, (next[w] - now[w]) / h).unwrap();
        }
        slave.step(t, h).unwrap();
    }
}

fn bench(bencher: divan::Bencher, nonlinear: Nonlinear) {
    let (mut slave, road) = ready(nonlinear);
    // Two seconds first (eight periods of the road): the modes met are built and cached.
    drive(&mut slave, &road);
    drive(&mut slave, &road);
    bencher
        .counter(divan::counter::ItemsCount::new(STEPS))
        .bench_local(|| drive(&mut slave, &road));
}

/// The paper's linear car.
#[divan::bench(sample_count = 20)]
fn passive(bencher: divan::Bencher) {
    bench(bencher, Nonlinear::default());
}

/// Unilateral tyres (linear while every wheel is on the road, as on the paper's sine at 20 m/s
/// for most of a period).
#[divan::bench(sample_count = 20)]
fn unilateral(bencher: divan::Bencher) {
    bench(
        bencher,
        Nonlinear {
            contact: Contact::Unilateral,
            ..Nonlinear::default()
        },
    );
}

/// Skyhook dampers: a switch at almost every step.
#[divan::bench(sample_count = 20)]
fn skyhook(bencher: divan::Bencher) {
    bench(
        bencher,
        Nonlinear {
            control: Control::Skyhook,
            ..Nonlinear::default()
        },
    );
}
