//! A custom study through the public API: how the vertical suspension damping `c_wz` trades
//! seat comfort (ISO 2631-1 weighted r.m.s.) against road holding (tyre unloading) at the
//! speed where the body bounces hardest on the paper's road (about 10 m/s).
//!
//! Run with `cargo run --release --example damper_study`.

use fullcar::analysis::{ComfortSettings, RunLength, SweepBase, range, sweep};
use fullcar::model::{Coordinate, ModelVariant, Params};
use fullcar::numerics::Method;
use fullcar::road::RoadSpec;

fn main() -> Result<(), fullcar::Error> {
    let base = SweepBase {
        params: Params::default(),
        road: RoadSpec::default(),
        speed: 10.0,
        length: RunLength::Duration(6.25),
        dt: 0.001,
        method: Method::Exact,
        variant: ModelVariant::Energy,
        comfort: ComfortSettings::default(),
    };
    let dampings = range(250.0, 4000.0, 250.0)?;
    let runs = sweep(&base, "c_wz", &dampings, &|_| {})?;

    let seat = Coordinate::r_dz.index();
    println!(
        "{:>8} {:>14} {:>14} {:>18}",
        "c_wz", "a_wz (m/s²)", "|r̈_dz| (m/s²)", "worst unloading"
    );
    for (c_wz, run) in dampings.iter().zip(&runs) {
        let unloading = run
            .metrics
            .unloading_ratio
            .iter()
            .copied()
            .fold(0.0, f64::max);
        println!(
            "{c_wz:>8} {:>14.3} {:>14.3} {:>17.0}%",
            run.metrics.seat_z.rms,
            run.peaks().acceleration[seat],
            unloading * 100.0
        );
    }
    let (best, _) = dampings
        .iter()
        .zip(&runs)
        .min_by(|a, b| a.1.metrics.seat_z.rms.total_cmp(&b.1.metrics.seat_z.rms))
        .expect("the sweep has values");
    println!("least weighted seat acceleration at c_wz = {best} N·s/m");
    Ok(())
}
