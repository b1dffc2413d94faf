//! # fullcar: ride dynamics of a 14-degree-of-freedom full car with a passenger seat
//!
//! The model of Eroğlu's "Investigation of Lateral and Vertical Dynamic Responses of a Full
//! Car Model Exposed to Sine Road Input", built from its energy functions and simulated exactly.
//! This is the core library: no command line, terminal or plotting here; the `fullcar` command
//! (crate `fullcar-cli`) and the Python package are faces on top of it.
//!
//! The layers import only downwards:
//!
//! 1. physics — [`model`] (parameters, force elements, `M q̈ + C q̇ + K q = F r`) and
//!    [`road`] (profiles the wheels meet, chosen by a typed [`road::RoadSpec`]);
//! 2. numerics — [`numerics`] (state space, outputs as rows `y = C x + D u`, exact
//!    first-order-hold discretisation, stepping, reducers, the batched kernel);
//! 3. analysis — [`analysis`] (what a run reports, sweeps, the paper's studies and findings,
//!    modes, frequency responses);
//! 4. input — [`config`] (parameter files, road files, measured profiles).
//!
//! Errors are values ([`Error`]) that name the setting at fault; each face words them in its own
//! [`Vocabulary`].
//!
//! ## From model to road to simulation
//!
//! ```
//! use fullcar::analysis::{ComfortSettings, simulate_and_summarise};
//! use fullcar::model::{Coordinate, FullCar, Params};
//! use fullcar::numerics::RunSettings;
//! use fullcar::road::PaperSine;
//!
//! let mut params = Params::default();
//! params.set("m_c", 500.0)?;                       // the light car of the mass study
//! let car = FullCar::new(&params)?;                // K, C symmetric by construction
//! let road = PaperSine::paper(car.wheelbase())?;   // eq. 20, A = 0.1 m, λ = 5 m, L = 25 m
//! let settings = RunSettings::default();           // 20 m/s, 6.25 s, dt = 1 ms
//! let (run, summary) = simulate_and_summarise(&car, &Default::default(), &road, &settings, &ComfortSettings::default())?;
//! assert_eq!(run.len(), 6251);
//!
//! let seat = summary.peaks.unwrap().acceleration[Coordinate::r_dz.index()];
//! assert!(seat > 1.0, "the seat is shaken: {seat} m/s²");
//! let a_v = summary.comfort.unwrap().a_v;          // ISO 2631-1 total value, m/s²
//! assert!(a_v > 2.0, "extremely uncomfortable: {a_v} m/s²");
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! ## Studies
//!
//! A sweep runs one parameter, or the speed, over a list of values and keeps what each run
//! reports ([`analysis::Outputs`]: peaks, comfort, road holding, working space). Speed sweeps
//! share one discretisation and are stepped together, many runs per matrix product; the
//! paper's own studies are [`analysis::mass_study`] and [`analysis::speed_study`].
//!
//! ```
//! use fullcar::analysis::{Outputs, RunLength, SweepBase, range, sweep};
//! use fullcar::model::{Coordinate, ModelVariant, Params};
//! use fullcar::numerics::Method;
//! use fullcar::road::RoadSpec;
//!
//! let base = SweepBase {
//!     params: Params::default(),
//!     road: RoadSpec::default(),                   // the paper's sine
//!     speed: 20.0,
//!     length: RunLength::Duration(2.0),
//!     dt: 0.001,
//!     method: Method::Exact,
//!     variant: ModelVariant::Energy,
//!     nonlinear: Default::default(),                 // the paper\'s linear car
//!     comfort: Default::default(),
//!     outputs: Outputs::default(),
//! };
//! let speeds = range(5.0, 15.0, 5.0)?;                 // 5, 10, 15 m/s
//! let runs = sweep(&base, "speed", &speeds, &|_| {})?;
//! let seat = Coordinate::r_dz.index();
//! let peak = |k: usize| runs[k].peaks.unwrap().displacement[seat];
//! assert!(peak(1) > peak(0)); // nearer the bounce resonance at 10 m/s
//! assert!(runs[1].comfort.unwrap().seat_z.rms > 0.0); // ISO 2631-1 weighted r.m.s., m/s²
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
mod words;

pub use error::{Error, ErrorKind};
pub use names::excerpt;
pub use words::{Num, Plain, Setting, Vocabulary, significant};

/// The README's Rust examples, compiled and run as doctests so that they work as pasted.
#[cfg(doctest)]
#[doc = include_str!("../../../README.md")]
pub struct ReadmeDoctests;
