//! Benchmarks of the spectral response (Table 1 on ISO 8608 class C): every output at one
//! speed (target ≤ 2 ms), the same on the isotropic coherence, and the 471-speed spectral sweep
//! (target ≤ 0.2 s: median 0.14 s on the 2-core development machine, 0.50 ms for one speed;
//! the 6 × 6 solve at each frequency and the outputs' complex arithmetic share the time).

use fullcar::analysis::{
    SpectralSettings, TrackSpectrum, range, spectral_response, spectral_sweep,
};
use fullcar::model::{FullCar, ModelVariant, Params, Vehicle};
use fullcar::road::{Coherence, Iso8608Settings};

fn main() {
    divan::main();
}

fn settings(coherence: Coherence) -> SpectralSettings {
    SpectralSettings::new(
        20.0,
        TrackSpectrum::iso8608(&Iso8608Settings {
            coherence,
            ..Iso8608Settings::default()
        }),
    )
}

/// Every output at 20 m/s, constant coherence. Target: ≤ 2 ms.
#[divan::bench(sample_count = 50)]
fn one_speed(bencher: divan::Bencher) {
    let car = FullCar::new(&Params::default()).unwrap();
    let on = settings(Coherence::Constant);
    bencher.bench(|| spectral_response(divan::black_box(&car), &on).unwrap());
}

/// Every output at 20 m/s, isotropic coherence (a Bessel function at each frequency).
#[divan::bench(sample_count = 50)]
fn one_speed_isotropic(bencher: divan::Bencher) {
    let car = FullCar::new(&Params::default()).unwrap();
    let on = settings(Coherence::Isotropic);
    bencher.bench(|| spectral_response(divan::black_box(&car), &on).unwrap());
}

/// The 471 speeds of the paper's sweep, in parallel. Target: ≤ 0.2 s.
#[divan::bench(sample_count = 10)]
fn speed_sweep_471(bencher: divan::Bencher) {
    let vehicle = Vehicle::default();
    let speeds = range(3.0, 50.0, 0.1).unwrap();
    let on = settings(Coherence::Constant);
    bencher.bench(|| {
        spectral_sweep(
            divan::black_box(&vehicle),
            ModelVariant::Energy,
            "speed",
            &speeds,
            &on,
        )
        .unwrap()
    });
}
