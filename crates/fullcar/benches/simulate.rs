//! Benchmarks of one paper run: 6.25 s at dt = 1 ms (6,251 samples), and its parts.
//! Setup (parameters, road) stays outside the timed closures.

use fullcar::model::{FullCar, Params};
use fullcar::numerics::{
    Discrete, Method, RunSettings, State, StateSpace, sample_road, simulate, step,
};
use fullcar::road::PaperSine;

fn main() {
    divan::main();
}

/// The whole run as `fullcar simulate` does it: assembly, discretisation, stepping and
/// accelerations. Target: well under 5 ms.
#[divan::bench]
fn paper_run_exact(bencher: divan::Bencher) {
    let params = Params::default();
    let road = PaperSine::paper(params.a + params.b).unwrap();
    let settings = RunSettings::default();
    bencher.bench(|| {
        let car = FullCar::new(divan::black_box(&params)).unwrap();
        simulate(&car, &road, &settings).unwrap()
    });
}

/// The first-order-hold discretisation alone: one 36 × 36 matrix exponential.
#[divan::bench]
fn discretise_exact(bencher: divan::Bencher) {
    let ss = StateSpace::new(&FullCar::new(&Params::default()).unwrap());
    bencher.bench(|| Discrete::new(divan::black_box(&ss), 0.001, Method::Exact).unwrap());
}

/// The stepping loop alone, 6,250 steps of `Φ x + Γ0 u + Γ1 u'`.
#[divan::bench]
fn step_6250(bencher: divan::Bencher) {
    let params = Params::default();
    let ss = StateSpace::new(&FullCar::new(&params).unwrap());
    let discrete = Discrete::new(&ss, 0.001, Method::Exact).unwrap();
    let inputs = sample_road(
        &PaperSine::paper(params.a + params.b).unwrap(),
        20.0,
        0.001,
        6250,
    );
    bencher.bench(|| step(divan::black_box(&discrete), State::zeros(), &inputs));
}
