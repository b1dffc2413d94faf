//! Benchmarks of sweeps, all on the 2-core development machine's defaults: the paper's
//! 471-speed sweep (6.25 s at dt = 1 ms, `exact`) with every output and with the 28 peaks only,
//! the same with unilateral tyres (and with stops and rebound damping as well) and with skyhook
//! dampers, and sweeps over
//! a random ISO 8608 road, of 11 speeds and of 11 values of `k_wz`.

use fullcar::analysis::{ComfortSettings, Outputs, RunLength, SweepBase, range, sweep};
use fullcar::model::{Contact, Control, ModelVariant, Nonlinear, Params};
use fullcar::numerics::Method;
use fullcar::road::{Iso8608Settings, RoadSpec};

fn main() {
    divan::main();
}

fn base(road: RoadSpec, outputs: Outputs) -> SweepBase {
    SweepBase {
        params: Params::default(),
        road,
        speed: 20.0,
        length: RunLength::Duration(6.25),
        dt: 0.001,
        method: Method::Exact,
        variant: ModelVariant::Energy,
        nonlinear: Default::default(),
        comfort: ComfortSettings::default(),
        outputs,
    }
}

/// The paper's sweep with every output (peaks, comfort, road holding, working space), as
/// `reproduce` runs it. Target: no slower than before the generic kernel (0.22-0.25 s).
#[divan::bench(sample_count = 20)]
fn speed_sweep_471_everything(bencher: divan::Bencher) {
    let base = base(RoadSpec::default(), Outputs::default());
    let speeds = range(3.0, 50.0, 0.1).unwrap();
    bencher.bench(|| sweep(divan::black_box(&base), "speed", &speeds, &|_| {}).unwrap());
}

/// The paper's 28 peaks only: no weighting filters, no other probe. Target: ≤ 0.10 s.
#[divan::bench(sample_count = 20)]
fn speed_sweep_471_peaks_only(bencher: divan::Bencher) {
    let outputs = Outputs {
        peaks: true,
        ..Outputs::none()
    };
    let base = base(RoadSpec::default(), outputs);
    let speeds = range(3.0, 50.0, 0.1).unwrap();
    bencher.bench(|| sweep(divan::black_box(&base), "speed", &speeds, &|_| {}).unwrap());
}

fn unilateral() -> Nonlinear {
    Nonlinear {
        contact: Contact::Unilateral,
        ..Nonlinear::default()
    }
}

/// The paper's sweep with every output and unilateral tyres: wheels leave the road at 268 of
/// the 471 speeds. Target: ≤ 1.5 s.
#[divan::bench(sample_count = 10)]
fn speed_sweep_471_unilateral(bencher: divan::Bencher) {
    let base = SweepBase {
        nonlinear: unilateral(),
        ..base(RoadSpec::default(), Outputs::default())
    };
    let speeds = range(3.0, 50.0, 0.1).unwrap();
    bencher.bench(|| sweep(divan::black_box(&base), "speed", &speeds, &|_| {}).unwrap());
}

/// The same with bump and rebound stops (2e5 N/m at the default clearances) and rebound
/// damping of 2000 N·s/m on every corner: every run switches its dampers twice a cycle.
#[divan::bench(sample_count = 10)]
fn speed_sweep_471_unilateral_stops_rebound(bencher: divan::Bencher) {
    let mut nonlinear = unilateral();
    nonlinear.set("k_wz_stop", 2e5).unwrap();
    nonlinear.set("c_wz_rebound", 2000.0).unwrap();
    let base = SweepBase {
        nonlinear,
        ..base(RoadSpec::default(), Outputs::default())
    };
    let speeds = range(3.0, 50.0, 0.1).unwrap();
    bencher.bench(|| sweep(divan::black_box(&base), "speed", &speeds, &|_| {}).unwrap());
}

/// The paper's sweep with every output and clipped skyhook dampers at every corner (their
/// default settings): every run's dampers switch at almost every sample. Judged against
/// `speed_sweep_471_everything` in the same run (issue 25: ≤ 3×).
#[divan::bench(sample_count = 10)]
fn speed_sweep_471_skyhook(bencher: divan::Bencher) {
    let nonlinear = Nonlinear {
        control: Control::Skyhook,
        ..Nonlinear::default()
    };
    let base = SweepBase {
        nonlinear,
        ..base(RoadSpec::default(), Outputs::default())
    };
    let speeds = range(3.0, 50.0, 0.1).unwrap();
    bencher.bench(|| sweep(divan::black_box(&base), "speed", &speeds, &|_| {}).unwrap());
}

fn iso() -> RoadSpec {
    RoadSpec::Iso8608(Iso8608Settings::default())
}

/// 11 speeds (10 to 30 m/s) over one ISO 8608 class C road.
#[divan::bench(sample_count = 10)]
fn iso8608_11_speeds(bencher: divan::Bencher) {
    let base = base(iso(), Outputs::default());
    let speeds = range(10.0, 30.0, 2.0).unwrap();
    bencher.bench(|| sweep(divan::black_box(&base), "speed", &speeds, &|_| {}).unwrap());
}

/// 11 values of `k_wz` at 20 m/s over the same road. Target: within 1.5× the 11 speeds (the
/// road is synthesised once, not once per value).
#[divan::bench(sample_count = 10)]
fn iso8608_11_k_wz(bencher: divan::Bencher) {
    let base = base(iso(), Outputs::default());
    let values = range(15000.0, 40000.0, 2500.0).unwrap();
    bencher.bench(|| sweep(divan::black_box(&base), "k_wz", &values, &|_| {}).unwrap());
}
