//! A custom study through the public API: how the vertical suspension damping `c_wz` trades
//! seat comfort against wheel motion at the speed where the seat resonates (about 10 m/s).
//!
//! Run with `cargo run --release --example damper_study`.

use fullcar::analysis::{RunLength, SweepBase, range, sweep};
use fullcar::model::{Coordinate, ModelVariant, Params};
use fullcar::numerics::Method;

fn main() -> Result<(), fullcar::Error> {
    let base = SweepBase {
        params: Params::default(),
        road_settings: Vec::new(),
        speed: 10.0,
        length: RunLength::Duration(6.25),
        dt: 0.001,
        method: Method::Exact,
        variant: ModelVariant::Energy,
    };
    let dampings = range(250.0, 4000.0, 250.0)?;
    let peaks = sweep(&base, "c_wz", &dampings, &|_| {})?;

    let seat = Coordinate::r_dz.index();
    let wheel = Coordinate::r_w1z.index();
    println!(
        "{:>8} {:>16} {:>16}",
        "c_wz", "seat |r̈_dz| m/s²", "wheel 1 |r_w1z| m"
    );
    for (c_wz, peak) in dampings.iter().zip(&peaks) {
        println!(
            "{c_wz:>8} {:>16.3} {:>16.4}",
            peak.acceleration[seat], peak.displacement[wheel]
        );
    }
    let (best, _) = dampings
        .iter()
        .zip(&peaks)
        .min_by(|a, b| a.1.acceleration[seat].total_cmp(&b.1.acceleration[seat]))
        .expect("the sweep has values");
    println!("least seat acceleration at c_wz = {best} N·s/m");
    Ok(())
}
