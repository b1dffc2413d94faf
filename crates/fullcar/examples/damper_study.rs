//! A custom study through the public API: how the vertical suspension damping `c_wz` trades
//! seat comfort (ISO 2631-1 weighted r.m.s. `a_wz`) against road holding (the peak dynamic tyre
//! load, as a share of the static load) on a random ISO 8608 class C road at 20 m/s.
//!
//! Soft damping isolates the seat from the road's short waves; stiff damping keeps the wheels
//! from hopping. The two optima sit at different dampings: that gap is the compromise a
//! suspension engineer chooses within.
//!
//! Run with `cargo run --release --example damper_study`.

use fullcar::analysis::{ComfortSettings, Outputs, RunLength, SweepBase, range, sweep};
use fullcar::model::{ModelVariant, Params};
use fullcar::numerics::Method;
use fullcar::road::{Iso8608Settings, RoadClass, RoadSpec};

fn main() -> Result<(), fullcar::Error> {
    let base = SweepBase {
        params: Params::default(),
        road: RoadSpec::Iso8608(Iso8608Settings {
            class: RoadClass::C,
            seed: 1,
            ..Iso8608Settings::default()
        }),
        speed: 20.0,
        length: RunLength::Duration(20.0),
        dt: 0.001,
        method: Method::Exact,
        variant: ModelVariant::Energy,
        nonlinear: Default::default(),
        comfort: ComfortSettings::default(),
        outputs: Outputs {
            comfort: true,
            road_holding: true,
            ..Outputs::none()
        },
    };
    let dampings = range(250.0, 6000.0, 250.0)?;
    let runs = sweep(&base, "c_wz", &dampings, &|_| {})?;

    println!(
        "{:>8} {:>12} {:>22}",
        "c_wz", "a_wz (m/s²)", "peak load / static"
    );
    let mut rows = Vec::new();
    for (c_wz, run) in dampings.iter().zip(&runs) {
        let (Some(comfort), Some(road)) = (run.comfort, run.road_holding) else {
            continue;
        };
        let worst = (0..4)
            .map(|w| road.peak_dynamic_load[w] / road.static_loads[w])
            .fold(0.0, f64::max);
        println!(
            "{c_wz:>8} {:>12.4} {:>21.1}%",
            comfort.seat_z.rms,
            worst * 100.0
        );
        rows.push((*c_wz, comfort.seat_z.rms, worst));
    }
    let best = |key: fn(&(f64, f64, f64)) -> f64| {
        rows.iter()
            .min_by(|a, b| key(a).total_cmp(&key(b)))
            .map_or(f64::NAN, |row| row.0)
    };
    println!(
        "most comfortable at c_wz = {} N·s/m; best road holding at c_wz = {} N·s/m",
        best(|r| r.1),
        best(|r| r.2)
    );
    Ok(())
}
