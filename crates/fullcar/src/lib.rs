//! # fullcar: ride dynamics of a 14-degree-of-freedom full car with a passenger seat
//!
//! The model of Eroğlu's "Investigation of Lateral and Vertical Dynamic Responses of a Full
//! Car Model Exposed to Sine Road Input", built from its energy functions and simulated exactly.
//!
//! The layers import only downwards:
//!
//! 1. physics — [`model`] (parameters, force elements, `M q̈ + C q̇ + K q = F r`) and
//!    [`road`] (profiles the wheels meet);
//! 2. numerics — [`numerics`] (state space, exact first-order-hold discretisation, stepping);
//! 3. analysis — [`analysis`] (peaks, sweeps, the paper's studies and findings);
//! 4. input — [`config`] (parameter files, road files, measured profiles).
//!
//! ## From model to road to simulation
//!
//! ```
//! use fullcar::model::{Coordinate, FullCar, Params};
//! use fullcar::numerics::{RunSettings, simulate};
//! use fullcar::road::PaperSine;
//!
//! let mut params = Params::default();
//! params.set("m_c", 500.0)?;                       // the light car of the mass study
//! let car = FullCar::new(&params)?;                // K, C symmetric by construction
//! let road = PaperSine::paper(params.a + params.b)?; // eq. 20, A = 0.1 m, λ = 5 m, L = 25 m
//! let run = simulate(&car, &road, &RunSettings::default())?; // 20 m/s, 6.25 s, dt = 1 ms
//! assert_eq!(run.len(), 6251);
//!
//! let peaks = fullcar::analysis::peaks(&run);
//! let seat = peaks[Coordinate::r_dz.index()].acceleration.value;
//! assert!(seat > 1.0, "the seat is shaken: {seat} m/s²");
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! ## Studies
//!
//! A sweep runs one parameter, or the speed, over a list of values and keeps the peak of every
//! response. Speed sweeps share one discretisation and are stepped together, many runs per
//! matrix product; the paper's own studies are [`analysis::mass_study`] and
//! [`analysis::speed_study`].
//!
//! ```
//! use fullcar::analysis::{RunLength, SweepBase, range, sweep};
//! use fullcar::model::{Coordinate, ModelVariant, Params};
//! use fullcar::numerics::Method;
//!
//! let base = SweepBase {
//!     params: Params::default(),
//!     road: fullcar::road::RoadSpec::default(),       // the paper's sine
//!     speed: 20.0,
//!     length: RunLength::Duration(2.0),
//!     dt: 0.001,
//!     method: Method::Exact,
//!     variant: ModelVariant::Energy,
//!     comfort: Default::default(),
//! };
//! let speeds = range(5.0, 15.0, 5.0)?;                 // 5, 10, 15 m/s
//! let peaks = sweep(&base, "speed", &speeds, &|_| {})?;
//! let seat = Coordinate::r_dz.index();
//! assert!(peaks[1].peaks().displacement[seat] > peaks[0].peaks().displacement[seat]); // nearer resonance
//! assert!(peaks[1].metrics.seat_z.rms > 0.0); // ISO 2631-1 weighted r.m.s., m/s²
//! # Ok::<(), fullcar::Error>(())
//! ```
#![warn(missing_docs)]

pub mod analysis;
pub mod config;
mod error;
pub mod model;
mod names;
pub mod numerics;
pub mod road;

pub use error::{Error, ErrorKind, Plain, Setting, Vocabulary};
