//! Benchmarks of one paper run: 6.25 s at dt = 1 ms (6,251 samples), and its parts.
//! Setup (parameters, road) stays outside the timed closures.

use fullcar::analysis::{ComfortSettings, simulate_and_summarise};
use fullcar::model::{FullCar, Params};
use fullcar::numerics::{
    Discrete, Method, RunSettings, SEAT_WEIGHTINGS, Signal, State, System, sample_road, simulate,
    step,
};
use fullcar::road::PaperSine;

fn main() {
    divan::main();
}

fn road(params: &Params) -> PaperSine {
    PaperSine::paper(params.a + params.b).unwrap()
}

/// The whole run as `fullcar simulate` records it: assembly, discretisation (with the seat's
/// weighting filters), stepping and accelerations. Target: well under 5 ms.
#[divan::bench]
fn paper_run_exact(bencher: divan::Bencher) {
    let params = Params::default();
    let road = road(&params);
    let settings = RunSettings::default();
    bencher.bench(|| {
        let car = FullCar::new(divan::black_box(&params)).unwrap();
        simulate(&car, &road, &settings).unwrap()
    });
}

/// The same with every metric of the summary, as `fullcar simulate` prints them.
#[divan::bench]
fn paper_run_with_summary(bencher: divan::Bencher) {
    let params = Params::default();
    let road = road(&params);
    let settings = RunSettings::default();
    let comfort = ComfortSettings::default();
    bencher.bench(|| {
        let car = FullCar::new(divan::black_box(&params)).unwrap();
        simulate_and_summarise(&car, &Default::default(), &road, &settings, &comfort).unwrap()
    });
}

/// A short run (0.5 s, 501 samples) as the Python binding's `simulate` makes it: the
/// vehicle checked, the road built, the run with its summary, and the time history laid out as
/// the array Python gets. Against `python/benchmarks/bench.py`'s loop of 1000 of them.
#[divan::bench]
fn short_run_as_python_gets_it(bencher: divan::Bencher) {
    let vehicle = fullcar::model::Vehicle::default();
    let settings = RunSettings {
        duration: 0.5,
        ..RunSettings::default()
    };
    let spec = fullcar::road::RoadSpec::default();
    let comfort = ComfortSettings::default();
    bencher.bench(|| {
        let run = fullcar::analysis::run(
            divan::black_box(&vehicle),
            fullcar::model::ModelVariant::Energy,
            &spec,
            &settings,
            &comfort,
        )
        .unwrap();
        let history = fullcar::analysis::TimeHistory::new(&run.car, &run.trajectory);
        (history.columns(), history.flat(), run.summary.columns())
    });
}

/// The first-order-hold discretisation alone: one matrix exponential of the car with its two
/// seat filters (50 states).
#[divan::bench]
fn discretise_exact_with_filters(bencher: divan::Bencher) {
    let car = FullCar::new(&Params::default()).unwrap();
    let signals = SEAT_WEIGHTINGS.map(|(q, w)| Signal::Weighted(q, w));
    let system = System::new(&car, &signals);
    bencher.bench(|| Discrete::new(divan::black_box(&system), 0.001, Method::Exact).unwrap());
}

/// The car alone (28 states), as a sweep of peaks only needs it.
#[divan::bench]
fn discretise_exact_car_only(bencher: divan::Bencher) {
    let car = FullCar::new(&Params::default()).unwrap();
    let system = System::new(&car, &[]);
    bencher.bench(|| Discrete::new(divan::black_box(&system), 0.001, Method::Exact).unwrap());
}

/// The stepping loop alone, 6,250 steps of `Φ x + Γ0 u + Γ1 u'`.
#[divan::bench]
fn step_6250(bencher: divan::Bencher) {
    let params = Params::default();
    let car = FullCar::new(&params).unwrap();
    let discrete = Discrete::new(&System::new(&car, &[]), 0.001, Method::Exact).unwrap();
    let inputs = sample_road(&road(&params), 20.0, 0.001, 6250);
    bencher.bench(|| step(divan::black_box(&discrete), State::zeros(), &inputs));
}
