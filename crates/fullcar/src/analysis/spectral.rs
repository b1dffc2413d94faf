//! The stationary response of the linear car to a random road, from the road's PSD: no
//! samples, no seeds.
//!
//! The road is two tracks of one-sided displacement PSD `G_d(n) = G_d(n₀) (n/n₀)^(−w)` on the
//! band `n_min … n_max` (ISO 8608; `n₀ = 0.1` cycles/m), the left track correlated with the
//! right by a constant `ρ` or by the isotropic surface's `ρ(n)`, as the generator builds it
//! (cross-spectrum `ρ(n) G_d`). At speed `v`
//! a wavenumber `n` is the frequency `f = v n`, and the PSD in time is `G(f) = G_d(f/v) / v`.
//! The rear wheels meet the front track `τ = L / v` later (`L` the wheelbase), so a response
//! `y` sees each track through `T(ω) = H_front(ω) + H_rear(ω) e^(−iωτ)`, and its PSD is
//!
//! `S_y(f) = G(f) (|T_R|² + |T_L|² + 2ρ(f/v) Re(T_R T̄_L))`,
//!
//! its variance `σ² = ∫ S_y df` over the band. `H` comes from the second-order form
//! `(K − ω²M + iωC) q = F r` (the closed loop of an active suspension included), the seat's
//! weighted accelerations through the ISO 2631-1 filters' own frequency responses.
//!
//! The integral is taken in `ln f` by adaptive Gauss–Kronrod (7/15 points), every interval
//! bisected until each output's summed error estimate `|K₁₅ − G₇|` is below `tolerance` of its
//! integral (default 1e-6): the lightly damped modes' peaks and the rear wheels' ripple in `f` (period `1/τ`)
//! are found by the estimate, not assumed. The estimate of `|K₁₅ − G₇|` bounds the error of
//! the 7-point rule and so, generously, of the 15-point one the result uses.

use nalgebra::{Complex, SMatrix};

use crate::model::{Coordinate, FullCar, N_DOF, N_WHEELS};
use crate::numerics::{Responder, SEAT_WEIGHTINGS};
use std::sync::Arc;

use crate::road::{
    BandSpectrum, Coherence, Iso8608Settings, N0, RoadError, RoadSpec, isotropic_correlation,
};
use crate::words::{Num, Setting, Vocabulary, display_with_plain_names};

use super::ComfortSettings;
use super::comfort::DEFLECTION_ELEMENTS;

/// A random road's two tracks as a spectrum.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrackSpectrum {
    /// `G_d(n₀)`, m³ (ISO 8608 class C: 256e-6).
    pub gd_n0: f64,
    /// The waviness `w` (ISO 8608: 2).
    pub waviness: f64,
    /// The band's lowest wavenumber, cycles/m.
    pub n_min: f64,
    /// The band's highest wavenumber, cycles/m.
    pub n_max: f64,
    /// The constant correlation `ρ` of the left track with the right, 0 to 1 (with the
    /// constant coherence).
    pub correlation: f64,
    /// How the left track follows the right: a constant `ρ`, or the isotropic surface's
    /// `ρ(n)` ([`crate::road::isotropic_correlation`]).
    pub coherence: Coherence,
    /// The distance between the tracks, m (the isotropic coherence's `B`).
    pub track_width: f64,
}

impl TrackSpectrum {
    /// The spectrum the generator of `settings` samples: its class's `G_d(n₀)`, `w = 2`, its
    /// band and correlation.
    pub fn iso8608(settings: &Iso8608Settings) -> Self {
        Self {
            gd_n0: settings.class.gd_n0(),
            waviness: 2.0,
            n_min: settings.n_min,
            n_max: settings.n_max,
            correlation: settings.correlation,
            coherence: settings.coherence,
            track_width: settings.track_width,
        }
    }

    /// The correlation `ρ(n)` of the left track with the right at wavenumber `n`, cycles/m:
    /// the cross-spectrum is `ρ(n) G_d(n)`.
    pub fn correlation_at(&self, n: f64) -> f64 {
        match self.coherence {
            Coherence::Constant => self.correlation,
            Coherence::Isotropic => isotropic_correlation(n, self.track_width, self.waviness),
        }
    }

    /// `G_d(n)`, m³ (m² per cycle/m).
    pub fn gd(&self, n: f64) -> f64 {
        self.gd_n0 * (n / N0).powf(-self.waviness)
    }

    fn check(&self) -> Result<(), SpectralError> {
        let bad = |what: &'static str, value: f64, allowed: &'static str| {
            Err(SpectralError::BadSpectrum {
                what,
                value,
                allowed,
            })
        };
        if !(self.gd_n0 > 0.0 && self.gd_n0.is_finite() && self.gd_n0 <= 1.0) {
            return bad("gd_n0", self.gd_n0, "a PSD level above 0 and at most 1 m³");
        }
        if !(0.0..=5.0).contains(&self.waviness) {
            return bad("waviness", self.waviness, "a waviness from 0 to 5");
        }
        if !(self.n_min >= 1e-6 && self.n_min < self.n_max && self.n_max <= 1e3) {
            return bad(
                "n_min",
                self.n_min,
                "a band 1e-6 <= n_min < n_max <= 1000 cycles/m",
            );
        }
        if !(0.0..=1.0).contains(&self.correlation) {
            return bad("correlation", self.correlation, "a correlation from 0 to 1");
        }
        if self.coherence == Coherence::Isotropic {
            if !(self.track_width > 0.0 && self.track_width <= 100.0) {
                return bad(
                    "track_width",
                    self.track_width,
                    "a distance between the tracks above 0 and at most 100 m",
                );
            }
            if self.waviness <= 0.0 {
                return bad(
                    "waviness",
                    self.waviness,
                    "a waviness above 0 with the isotropic coherence",
                );
            }
            if self.correlation != 0.0 {
                return bad(
                    "correlation",
                    self.correlation,
                    "no constant correlation with the isotropic coherence, which sets its own",
                );
            }
        }
        Ok(())
    }
}

/// Why a spectral response cannot be computed.
#[derive(Debug, Clone, PartialEq)]
pub enum SpectralError {
    /// A speed outside 0.001 to 1000 m/s.
    BadSpeed(f64),
    /// A setting of the road's spectrum out of its range.
    BadSpectrum {
        /// Its name.
        what: &'static str,
        /// Its value.
        value: f64,
        /// What is allowed.
        allowed: &'static str,
    },
    /// A swept value or name that is not allowed.
    Sweep(super::SweepError),
    /// A car whose linear model cannot be made (its LQR regulator, say).
    Car(crate::model::ParamError),
    /// A car with elements its linear model leaves out (in words): the spectral response
    /// would describe it without them.
    NotLinear(Vec<String>),
    /// The adaptive integral did not meet its tolerance within its budget of intervals.
    NoConvergence {
        /// The output whose integral had not converged.
        output: String,
        /// Its relative error estimate then.
        error: f64,
    },
}

impl SpectralError {
    /// The error in one line, the settings named in `words`.
    pub fn describe(&self, words: &dyn Vocabulary) -> String {
        match self {
            SpectralError::BadSpeed(v) => format!(
                "{} is not allowed: the spectral response needs a finite speed from 0.001 to 1000 m/s",
                words.assignment(Setting::Speed, &Num(*v))
            ),
            SpectralError::BadSpectrum {
                what,
                value,
                allowed,
            } => format!(
                "road setting {what} = {} is not allowed: {allowed}",
                Num(*value)
            ),
            SpectralError::Sweep(e) => e.describe(words),
            SpectralError::Car(e) => e.to_string(),
            SpectralError::NotLinear(parts) => format!(
                "the spectral response is of the linear car, and this one has {}: ensembles of runs on long random roads give its response instead",
                parts.join(", ")
            ),
            SpectralError::NoConvergence { output, error } => format!(
                "the spectral integral of {output} did not converge (relative error {} after the most intervals allowed); a band this wide at this speed is beyond it",
                Num(crate::significant(*error, 3))
            ),
        }
    }
}

display_with_plain_names!(SpectralError);

impl From<super::SweepError> for SpectralError {
    fn from(error: super::SweepError) -> Self {
        SpectralError::Sweep(error)
    }
}

impl From<crate::model::ParamError> for SpectralError {
    fn from(error: crate::model::ParamError) -> Self {
        SpectralError::Car(error)
    }
}

/// A road as a spectrum: ISO 8608's model, or a measured profile's own estimate.
#[derive(Clone, Debug, PartialEq)]
pub enum RoadSpectrum {
    /// Two tracks of the ISO 8608 model's PSD and a coherence between them.
    Iso8608(TrackSpectrum),
    /// A measured profile's Welch estimates in third-octave bands
    /// ([`crate::road::BandSpectrum::of_profile`]).
    Measured(Arc<BandSpectrum>),
}

impl From<TrackSpectrum> for RoadSpectrum {
    fn from(spectrum: TrackSpectrum) -> Self {
        RoadSpectrum::Iso8608(spectrum)
    }
}

impl RoadSpectrum {
    /// The spectrum of a random road and the road in words: ISO 8608's model, or a measured
    /// profile's own PSD (Welch's in third octaves, [`BandSpectrum::of_profile`]); `None` for a
    /// road that is not random (the paper's sine, an event, a surface).
    pub fn of_road(spec: &RoadSpec) -> Result<Option<(Self, String)>, RoadError> {
        Ok(Some(match spec {
            RoadSpec::Iso8608(settings) => (
                TrackSpectrum::iso8608(settings).into(),
                format!(
                    "ISO 8608 class {} (n = {} to {} cycles/m, {})",
                    settings.class,
                    settings.n_min,
                    settings.n_max,
                    settings.tracks_in_words()
                ),
            ),
            RoadSpec::Measured(profile) => {
                let bands = BandSpectrum::of_profile(profile)?;
                let (lo, hi) = bands.band();
                let words = format!(
                    "the measured profile's own PSD ({} m, Welch in {} third octaves of n = {} to {} cycles/m)",
                    crate::significant(profile.length(), 4),
                    bands.edges.len() - 1,
                    crate::significant(lo, 3),
                    crate::significant(hi, 3)
                );
                (RoadSpectrum::Measured(Arc::new(bands)), words)
            }
            _ => return Ok(None),
        }))
    }

    /// The band of wavenumbers the road has, cycles/m.
    pub fn band(&self) -> (f64, f64) {
        match self {
            RoadSpectrum::Iso8608(s) => (s.n_min, s.n_max),
            RoadSpectrum::Measured(m) => m.band(),
        }
    }

    /// `(G_RR, G_LL, G_RL)` at wavenumber `n`, m³.
    fn at(&self, n: f64) -> (f64, f64, Complex<f64>) {
        match self {
            RoadSpectrum::Iso8608(s) => {
                let g = s.gd(n);
                (g, g, Complex::new(s.correlation_at(n) * g, 0.0))
            }
            RoadSpectrum::Measured(m) => m.at(n),
        }
    }

    /// The edges of the pieces the integral starts from, in `ln f` at `speed`: four a decade
    /// for the model's smooth PSD (each spans 78 % in f; the error estimate splits those
    /// holding a peak or the rear wheels' ripple), the bands' own edges for a measured one
    /// (its PSD is constant within a band and jumps between).
    fn initial_pieces(&self, speed: f64) -> Vec<f64> {
        match self {
            RoadSpectrum::Iso8608(s) => {
                let (a, b) = ((speed * s.n_min).ln(), (speed * s.n_max).ln());
                let count = ((b - a) / std::f64::consts::LN_10 * 4.0).ceil().max(1.0) as usize;
                even_edges(a, b, count)
            }
            RoadSpectrum::Measured(m) => m.edges.iter().map(|n| (speed * n).ln()).collect(),
        }
    }

    fn check(&self) -> Result<(), SpectralError> {
        match self {
            RoadSpectrum::Iso8608(s) => s.check(),
            RoadSpectrum::Measured(m) => {
                let finite = m
                    .right
                    .iter()
                    .chain(&m.left)
                    .all(|g| g.is_finite() && *g >= 0.0)
                    && m.cross.iter().all(|g| g.re.is_finite() && g.im.is_finite());
                let increasing = m.edges.len() >= 2
                    && m.edges
                        .windows(2)
                        .all(|e| e[0] > 0.0 && e[1] > e[0] && e[1].is_finite());
                if finite && increasing {
                    Ok(())
                } else {
                    Err(SpectralError::BadSpectrum {
                        what: "measured spectrum",
                        value: f64::NAN,
                        allowed: "bands of increasing positive wavenumbers and finite, non-negative PSDs",
                    })
                }
            }
        }
    }
}

/// `count` equal pieces' edges from `a` to `b` (`b` exactly).
fn even_edges(a: f64, b: f64, count: usize) -> Vec<f64> {
    (0..=count)
        .map(|k| {
            if k == count {
                b
            } else {
                a + k as f64 * (b - a) / count as f64
            }
        })
        .collect()
}

/// What is asked of a spectral response.
#[derive(Clone, Debug, PartialEq)]
pub struct SpectralSettings {
    /// Speed, m/s.
    pub speed: f64,
    /// The road.
    pub spectrum: RoadSpectrum,
    /// The comfort factors of the total value `a_v`.
    pub comfort: ComfortSettings,
    /// Relative tolerance of every output's variance (default 1e-6).
    pub tolerance: f64,
}

impl SpectralSettings {
    /// At `speed` on `spectrum`, the comfort factors of the seat surface, tolerance 1e-6.
    pub fn new(speed: f64, spectrum: impl Into<RoadSpectrum>) -> Self {
        Self {
            speed,
            spectrum: spectrum.into(),
            comfort: ComfortSettings::default(),
            tolerance: 1e-6,
        }
    }

    /// The frequencies a response's PSDs are drawn and written at, Hz: 400, log-spaced over the
    /// road's band of wavenumbers met at the speed.
    pub fn psd_frequencies(&self) -> Result<Vec<f64>, super::FrfError> {
        let (n_min, n_max) = self.spectrum.band();
        super::log_frequencies(self.speed * n_min, self.speed * n_max, 400)
    }
}

/// One linear output of the car: how its phasor follows from the coordinates' and the road's.
#[derive(Clone, Debug, PartialEq)]
enum Output {
    /// A coordinate (0), its rate (1) or its acceleration (2).
    Coordinate(usize, u32),
    /// A seat acceleration through its ISO 2631-1 weighting: the coordinate, and the index of
    /// its weighting in [`SEAT_WEIGHTINGS`].
    Weighted(usize, usize),
    /// A tyre's dynamic load `k_r (r − r_wz)`.
    TyreLoad(usize),
    /// A force element's deflection `gᵀq − r` (the suspension's and the seat's): `g`'s
    /// nonzero entries and the wheel whose road height enters, if any.
    Deflection {
        g: Vec<(usize, f64)>,
        road: Option<usize>,
    },
}

/// The outputs and their column names, in order: the sweep's r.m.s. columns of comfort, road
/// holding and working space, then every coordinate's and acceleration's r.m.s.
fn outputs(car: &FullCar) -> Vec<(String, Output)> {
    let mut out = Vec::new();
    for (k, &(q, _)) in SEAT_WEIGHTINGS.iter().enumerate() {
        let axis = if q == Coordinate::r_dz { "z" } else { "y" };
        out.push((format!("a_w{axis}_rms"), Output::Weighted(q.index(), k)));
    }
    for w in 0..N_WHEELS {
        out.push((format!("tyre_load_rms_w{}", w + 1), Output::TyreLoad(w)));
    }
    let names = ["w1", "w2", "w3", "w4", "seat_z", "seat_y"];
    for (name, element) in names.iter().zip(DEFLECTION_ELEMENTS) {
        if let Some(e) = car
            .elements()
            .iter()
            .find(|e| e.stiffness_name() == element)
        {
            let g = (0..N_DOF)
                .filter(|&i| e.g()[i] != 0.0)
                .map(|i| (i, e.g()[i]))
                .collect();
            out.push((
                format!("deflection_rms_{name}"),
                Output::Deflection { g, road: e.road() },
            ));
        }
    }
    for q in Coordinate::ALL {
        out.push((
            format!("{}_rms", q.name()),
            Output::Coordinate(q.index(), 0),
        ));
        out.push((
            format!("{}_ddot_rms", q.name()),
            Output::Coordinate(q.index(), 2),
        ));
    }
    out
}

/// The car's response phasors to the right and to the left track at one frequency.
struct Responses<'a> {
    car: &'a FullCar,
    outputs: Vec<(String, Output)>,
    tau: f64,
    spectrum: &'a RoadSpectrum,
    speed: f64,
    /// Where the wheels' coordinates couple to nothing but the body's and themselves (the
    /// passive car's do; an active suspension's closed loop couples everything), their
    /// couplings, so that the solve can eliminate them first ([`solve_by_wheels`]).
    wheels: Option<WheelCouplings>,
    /// The seat weightings' factors, in the order of [`SEAT_WEIGHTINGS`].
    weights: [Responder; SEAT_WEIGHTINGS.len()],
}

/// Each wheel coordinate's nonzero couplings to the body's and seat's (the first
/// [`FIRST_WHEEL`] coordinates): `(body coordinate, stiffness, damping)` in its column of the
/// matrices (`above`) and in its row (`beside`).
struct WheelCouplings {
    above: Vec<Vec<(usize, f64, f64)>>,
    beside: Vec<Vec<(usize, f64, f64)>>,
}

impl WheelCouplings {
    fn of(car: &FullCar) -> Option<Self> {
        if !wheels_apart(car) {
            return None;
        }
        let (k, c) = (car.stiffness(), car.damping());
        // Wheel j's nonzero terms with each body coordinate i, at (row, column) of `at(i, j)`.
        let couplings = |at: fn(usize, usize) -> (usize, usize)| -> Vec<Vec<(usize, f64, f64)>> {
            (FIRST_WHEEL..N_DOF)
                .map(|j| {
                    (0..FIRST_WHEEL)
                        .map(|i| (i, at(i, j)))
                        .filter(|&(_, e)| k[e] != 0.0 || c[e] != 0.0)
                        .map(|(i, e)| (i, k[e], c[e]))
                        .collect()
                })
                .collect()
        };
        let above = couplings(|i, j| (i, j));
        let beside = couplings(|i, j| (j, i));
        Some(Self { above, beside })
    }
}

/// The first coordinate of the wheels': those after it are the eight wheel coordinates.
const FIRST_WHEEL: usize = 6;

/// Whether no wheel coordinate couples to another (their stiffness and damping, off the
/// diagonal, zero; the mass is diagonal).
fn wheels_apart(car: &FullCar) -> bool {
    (FIRST_WHEEL..N_DOF).all(|i| {
        (FIRST_WHEEL..N_DOF)
            .all(|j| i == j || (car.stiffness()[(i, j)] == 0.0 && car.damping()[(i, j)] == 0.0))
    })
}

/// Solves `Z(ω) q = b`, `Z = K − ω²M + iωC`, for a car whose wheel coordinates
/// ([`FIRST_WHEEL`] on) couple only to the body's ([`WheelCouplings`]): the wheels eliminated
/// first (`S = A − B D⁻¹ C`, 6 × 6, and its right-hand side), the body and seat solved, then
/// each wheel back-substituted; a seventh of the full LU's work. `None` where a wheel's own
/// diagonal is near zero against its terms (undamped at its resonance), which the full LU
/// handles instead.
fn solve_by_wheels(
    car: &FullCar,
    wheels: &WheelCouplings,
    omega: f64,
    rhs: &SMatrix<Complex<f64>, N_DOF, 2>,
) -> Option<SMatrix<Complex<f64>, N_DOF, 2>> {
    const B: usize = FIRST_WHEEL;
    let (k, c, m) = (car.stiffness(), car.damping(), car.mass());
    let entry = |i: usize, j: usize| {
        let mass = if i == j { m[i] } else { 0.0 };
        Complex::new(k[(i, j)] - omega * omega * mass, omega * c[(i, j)])
    };
    let mut s = SMatrix::<Complex<f64>, B, B>::from_fn(entry);
    let mut top = SMatrix::<Complex<f64>, B, 2>::from_fn(|i, t| rhs[(i, t)]);
    let mut inverse = [Complex::new(0.0, 0.0); N_DOF];
    for (w, j) in (B..N_DOF).enumerate() {
        let d = entry(j, j);
        let size = k[(j, j)].abs() + omega * omega * m[j] + omega * c[(j, j)].abs();
        if d.norm_sqr().is_nan() || d.norm_sqr() <= (1e-9 * size).powi(2) {
            return None;
        }
        inverse[j] = d.inv();
        for &(i, ki, ci) in &wheels.above[w] {
            let factor = Complex::new(ki, omega * ci) * inverse[j];
            for &(l, kl, cl) in &wheels.beside[w] {
                s[(i, l)] -= factor * Complex::new(kl, omega * cl);
            }
            for t in 0..2 {
                top[(i, t)] -= factor * rhs[(j, t)];
            }
        }
    }
    let body = gauss_solve(s, top)?;
    let mut q = SMatrix::<Complex<f64>, N_DOF, 2>::zeros();
    for t in 0..2 {
        for i in 0..B {
            q[(i, t)] = body[(i, t)];
        }
        for (w, j) in (B..N_DOF).enumerate() {
            let coupled: Complex<f64> = wheels.beside[w]
                .iter()
                .map(|&(l, kl, cl)| Complex::new(kl, omega * cl) * body[(l, t)])
                .sum();
            q[(j, t)] = (rhs[(j, t)] - coupled) * inverse[j];
        }
    }
    Some(q)
}

/// Solves `a x = b` by Gaussian elimination with partial pivoting on the small dense system,
/// both right-hand sides at once (nalgebra's general LU, factor then two triangular solves,
/// took three times as long at this size); `None` where a pivot is zero or not finite.
fn gauss_solve<const B: usize>(
    mut a: SMatrix<Complex<f64>, B, B>,
    mut b: SMatrix<Complex<f64>, B, 2>,
) -> Option<SMatrix<Complex<f64>, B, 2>> {
    for col in 0..B {
        let pivot =
            (col..B).max_by(|&i, &j| a[(i, col)].norm_sqr().total_cmp(&a[(j, col)].norm_sqr()))?;
        let size = a[(pivot, col)].norm_sqr();
        if !(size > 0.0 && size.is_finite()) {
            return None;
        }
        a.swap_rows(col, pivot);
        b.swap_rows(col, pivot);
        let inverse = a[(col, col)].inv();
        for row in col + 1..B {
            let factor = a[(row, col)] * inverse;
            for k in col + 1..B {
                let above = a[(col, k)];
                a[(row, k)] -= factor * above;
            }
            for t in 0..2 {
                let above = b[(col, t)];
                b[(row, t)] -= factor * above;
            }
        }
    }
    for col in (0..B).rev() {
        let inverse = a[(col, col)].inv();
        for t in 0..2 {
            let mut x = b[(col, t)];
            for k in col + 1..B {
                x -= a[(col, k)] * b[(k, t)];
            }
            b[(col, t)] = x * inverse;
        }
    }
    Some(b)
}

/// `Z(ω) = K − ω²M + iωC`, all of it.
fn impedance(car: &FullCar, omega: f64) -> SMatrix<Complex<f64>, N_DOF, N_DOF> {
    SMatrix::<Complex<f64>, N_DOF, N_DOF>::from_fn(|i, j| {
        let mass = if i == j { car.mass()[i] } else { 0.0 };
        Complex::new(
            car.stiffness()[(i, j)] - omega * omega * mass,
            omega * car.damping()[(i, j)],
        )
    })
}

impl<'a> Responses<'a> {
    /// The responses of `car` at the speed and on the road of `settings`, both checked.
    fn new(car: &'a FullCar, settings: &'a SpectralSettings) -> Result<Self, SpectralError> {
        let v = settings.speed;
        // Below a millimetre a second the band in time underflows (a subnormal speed made its
        // logarithm infinite, and the integral's pieces numberless).
        if !(1e-3..=1e3).contains(&v) {
            return Err(SpectralError::BadSpeed(v));
        }
        settings.spectrum.check()?;
        Ok(Self {
            car,
            outputs: outputs(car),
            tau: car.wheelbase() / v,
            spectrum: &settings.spectrum,
            speed: v,
            wheels: WheelCouplings::of(car),
            weights: SEAT_WEIGHTINGS.map(|(_, w)| w.responder()),
        })
    }

    /// `S_y(f)` of every output, per Hz (NaN where the system is singular).
    fn psd(&self, f: f64, out: &mut Vec<f64>) {
        out.clear();
        let omega = std::f64::consts::TAU * f;
        let car = self.car;
        let delay = Complex::from_polar(1.0, -omega * self.tau);
        let one = Complex::new(1.0, 0.0);
        let zero = Complex::new(0.0, 0.0);
        // The right track drives wheels 1 and 3 (3 later), the left wheels 2 and 4.
        let heights = [[one, zero, delay, zero], [zero, one, zero, delay]];
        // Each wheel's input `F + iω F_c` (`F_c` from the tyres' damping, zero in the paper).
        let (r, rc) = (car.road_input(), car.road_rate_input());
        let input = |i: usize, w: usize| Complex::new(r[(i, w)], omega * rc[(i, w)]);
        let rhs = SMatrix::<Complex<f64>, N_DOF, 2>::from_fn(|i, t| {
            delay * input(i, t + 2) + input(i, t)
        });
        let solved = self
            .wheels
            .as_ref()
            .and_then(|wheels| solve_by_wheels(car, wheels, omega, &rhs))
            .or_else(|| impedance(car, omega).lu().solve(&rhs));
        let Some(q) = solved else {
            out.resize(self.outputs.len(), f64::NAN);
            return;
        };
        // The road's spectra in time: G(f) = G_d(f/v) / v.
        let (g_rr, g_ll, g_rl) = self.spectrum.at(f / self.speed);
        let (g_rr, g_ll, g_rl) = (g_rr / self.speed, g_ll / self.speed, g_rl / self.speed);
        let psd = |right: Complex<f64>, left: Complex<f64>| {
            g_rr * right.norm_sqr() + g_ll * left.norm_sqr() + 2.0 * (right * left.conj() * g_rl).re
        };
        // Each coordinate's PSD once: its acceleration's is ω⁴ times it, a weighted
        // acceleration's |W|² ω⁴ times it.
        let coordinates: [f64; N_DOF] = std::array::from_fn(|i| psd(q[(i, 0)], q[(i, 1)]));
        let powers = [1.0, omega * omega, omega.powi(4)];
        let gains = self.weights.each_ref().map(|w| w.gain_squared(f));
        for (_, output) in &self.outputs {
            out.push(match output {
                Output::Coordinate(i, order) => coordinates[*i] * powers[*order as usize],
                Output::Weighted(i, k) => coordinates[*i] * powers[2] * gains[*k],
                Output::TyreLoad(w) => {
                    let wheel = Coordinate::r_w1z.index() + w;
                    let tyre = Complex::new(car.params().k_r()[*w], omega * car.params().c_r()[*w]);
                    psd(
                        (heights[0][*w] - q[(wheel, 0)]) * tyre,
                        (heights[1][*w] - q[(wheel, 1)]) * tyre,
                    )
                }
                Output::Deflection { g, road } => {
                    let phasor = |t: usize| {
                        let sum: Complex<f64> = g.iter().map(|&(i, gi)| q[(i, t)] * gi).sum();
                        road.map_or(sum, |w| sum - heights[t][w])
                    };
                    psd(phasor(0), phasor(1))
                }
            });
        }
    }
}

/// The stationary response of a linear car on a random road.
#[derive(Clone, Debug, PartialEq)]
pub struct SpectralResponse {
    /// The r.m.s. of every output under the sweep's column names (`a_wz_rms`, …, and `a_v`),
    /// SI units.
    pub columns: Vec<(String, f64)>,
    /// Each column's relative error estimate of its variance (`a_v`'s from its parts).
    pub errors: Vec<f64>,
    /// Frequencies the integrand was evaluated at.
    pub evaluations: usize,
    /// The band in time, Hz: `v n_min … v n_max`.
    pub band: (f64, f64),
}

impl SpectralResponse {
    /// The r.m.s. of a column, if the response has it.
    pub fn get(&self, name: &str) -> Option<f64> {
        self.columns
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| *v)
    }
}

// Gauss–Kronrod 7/15 nodes and weights on [−1, 1] (Piessens et al., QUADPACK, 1983).
const XGK: [f64; 8] = [
    0.991_455_371_120_812_6,
    0.949_107_912_342_758_5,
    0.864_864_423_359_769_1,
    0.741_531_185_599_394_4,
    0.586_087_235_467_691_1,
    0.405_845_151_377_397_2,
    0.207_784_955_007_898_5,
    0.0,
];
const WGK: [f64; 8] = [
    0.022_935_322_010_529_22,
    0.063_092_092_629_978_55,
    0.104_790_010_322_250_2,
    0.140_653_259_715_525_9,
    0.169_004_726_639_267_9,
    0.190_350_578_064_785_4,
    0.204_432_940_075_298_9,
    0.209_482_141_084_727_8,
];
/// The Gauss weights of the nodes `XGK[1], XGK[3], XGK[5], XGK[7]`.
const WG: [f64; 4] = [
    0.129_484_966_168_869_7,
    0.279_705_391_489_276_7,
    0.381_830_050_505_118_9,
    0.417_959_183_673_469_4,
];

/// One interval of `ln f` with its Kronrod integrals and error estimates per output.
struct Piece {
    lo: f64,
    hi: f64,
    value: Vec<f64>,
    error: Vec<f64>,
}

/// Integrals of several outputs, their error estimates, and the evaluations they took.
pub(crate) struct Integral {
    values: Vec<f64>,
    errors: Vec<f64>,
    evaluations: usize,
}

/// The most intervals the adaptive integral may split the band into.
const MAX_PIECES: usize = 20_000;

/// Integrates `h(u)` (a vector per `u`) adaptively from `edges[0]` to its last, starting from
/// the pieces between consecutive `edges` (at least two, increasing): each output's summed
/// error estimate below `tolerance` of its integral. Returns the integrals, their
/// error estimates and the number of evaluations, or the worst output's index and relative
/// error when `MAX_PIECES` is reached.
pub(crate) fn integrate(
    edges: &[f64],
    tolerance: f64,
    h: &mut dyn FnMut(f64, &mut Vec<f64>),
) -> Result<Integral, (usize, f64)> {
    let mut buffer = Vec::new();
    let mut evaluations = 0;
    let mut rule = |lo: f64, hi: f64, evaluations: &mut usize| -> Piece {
        let (centre, half) = (0.5 * (lo + hi), 0.5 * (hi - lo));
        let mut kronrod: Vec<f64> = Vec::new();
        let mut gauss: Vec<f64> = Vec::new();
        for (k, &x) in XGK.iter().enumerate() {
            for sign in if x == 0.0 {
                &[1.0][..]
            } else {
                &[-1.0, 1.0][..]
            } {
                h(centre + sign * half * x, &mut buffer);
                *evaluations += 1;
                if kronrod.is_empty() {
                    kronrod = vec![0.0; buffer.len()];
                    gauss = vec![0.0; buffer.len()];
                }
                for (i, v) in buffer.iter().enumerate() {
                    kronrod[i] += WGK[k] * v;
                    if k % 2 == 1 {
                        gauss[i] += WG[k / 2] * v;
                    }
                }
            }
        }
        let value: Vec<f64> = kronrod.iter().map(|v| v * half).collect();
        let error = kronrod
            .iter()
            .zip(&gauss)
            .map(|(k, g)| ((k - g) * half).abs())
            .collect();
        Piece {
            lo,
            hi,
            value,
            error,
        }
    };
    let mut pieces: Vec<Piece> = edges
        .windows(2)
        .map(|e| rule(e[0], e[1], &mut evaluations))
        .collect();
    if pieces.is_empty() {
        return Err((0, f64::NAN));
    }
    loop {
        let outputs = pieces[0].value.len();
        let total: Vec<f64> = (0..outputs)
            .map(|i| pieces.iter().map(|p| p.value[i]).sum())
            .collect();
        let error: Vec<f64> = (0..outputs)
            .map(|i| pieces.iter().map(|p| p.error[i]).sum())
            .collect();
        // The output furthest from its tolerance; a NaN integral cannot converge.
        let relative = |i: usize| {
            let scale = total[i].abs();
            if scale.is_nan() || error[i].is_nan() {
                f64::NAN
            } else if scale > 0.0 {
                error[i] / scale
            } else if error[i] > 0.0 {
                f64::INFINITY
            } else {
                0.0
            }
        };
        let (worst, worst_error) =
            (0..outputs)
                .map(|i| (i, relative(i)))
                .fold((0, 0.0), |best, next| {
                    if next.1 > best.1 || next.1.is_nan() {
                        next
                    } else {
                        best
                    }
                });
        if worst_error <= tolerance {
            return Ok(Integral {
                values: total,
                errors: error,
                evaluations,
            });
        }
        if pieces.len() >= MAX_PIECES || worst_error.is_nan() {
            return Err((worst, worst_error));
        }
        // Bisect the piece contributing most error to the worst output.
        let k = (0..pieces.len())
            .max_by(|&p, &q| pieces[p].error[worst].total_cmp(&pieces[q].error[worst]))
            .unwrap_or(0);
        let piece = pieces.swap_remove(k);
        let mid = 0.5 * (piece.lo + piece.hi);
        pieces.push(rule(piece.lo, mid, &mut evaluations));
        pieces.push(rule(mid, piece.hi, &mut evaluations));
    }
}

/// The car the spectral method answers for: `vehicle`'s linear model (an LQR loop closed, as
/// it is linear), or [`SpectralError::NotLinear`] naming what the linear model would leave out
/// (unilateral tyres, stops, damper laws, semi-active dampers).
pub fn spectral_model(
    vehicle: &crate::model::Vehicle,
    variant: crate::model::ModelVariant,
) -> Result<super::LinearModel, SpectralError> {
    let model = super::linear_model(vehicle, variant)?;
    if model.left_out.is_empty() {
        Ok(model)
    } else {
        Err(SpectralError::NotLinear(model.left_out))
    }
}

/// The stationary response of the linear `car` (an active suspension's loop closed) to the
/// random road of `settings`: every output's r.m.s., exact to the tolerance.
pub fn spectral_response(
    car: &FullCar,
    settings: &SpectralSettings,
) -> Result<SpectralResponse, SpectralError> {
    if car.params().R_0 != 0.0 {
        return Err(SpectralError::Car(
            crate::model::ParamError::Contradiction {
                first: format!("R_0 = {}", crate::Num(car.params().R_0)),
                second: "the spectral method".to_string(),
                why: "the rigid-disc envelope is a nonlinear filter of the road, and the spectral method is the linear response to the road's own PSD: use an ensemble of runs, or R_0 = 0",
            },
        ));
    }
    let responses = Responses::new(car, settings)?;
    let v = settings.speed;
    let (n_min, n_max) = settings.spectrum.band();
    let band = (v * n_min, v * n_max);
    let initial = settings.spectrum.initial_pieces(v);
    let tolerance = settings.tolerance.clamp(1e-13, 1e-2);
    let mut h = |u: f64, out: &mut Vec<f64>| {
        let f = u.exp();
        responses.psd(f, out);
        out.iter_mut().for_each(|s| *s *= f);
    };
    let Integral {
        values: variances,
        errors,
        evaluations,
    } = integrate(&initial, tolerance, &mut h).map_err(|(worst, error)| {
        SpectralError::NoConvergence {
            output: responses.outputs[worst].0.clone(),
            error,
        }
    })?;
    let mut columns: Vec<(String, f64)> = responses
        .outputs
        .iter()
        .zip(&variances)
        .map(|((name, _), var)| (name.clone(), var.max(0.0).sqrt()))
        .collect();
    let mut relative: Vec<f64> = errors
        .iter()
        .zip(&variances)
        .map(|(e, v)| if *v > 0.0 { e / v } else { 0.0 })
        .collect();
    // The total value of the seat's two axes, a_v = √((k_z a_wz)² + (k_y a_wy)²).
    let (z, y) = (variances[0], variances[1]);
    let (kz, ky) = (settings.comfort.k_z, settings.comfort.k_y);
    let av2 = kz * kz * z + ky * ky * y;
    columns.insert(2, ("a_v".into(), av2.max(0.0).sqrt()));
    relative.insert(
        2,
        if av2 > 0.0 {
            (kz * kz * errors[0] + ky * ky * errors[1]) / av2
        } else {
            0.0
        },
    );
    Ok(SpectralResponse {
        columns,
        errors: relative,
        evaluations,
        band,
    })
}

/// The spectral response of `vehicle` (linear: the paper's car, or the closed loop of its
/// active suspension) as `name` (`speed`, a parameter or a group) takes `values`, the others
/// at `settings`: one response per value, in parallel.
pub fn spectral_sweep(
    vehicle: &crate::model::Vehicle,
    variant: crate::model::ModelVariant,
    name: &str,
    values: &[f64],
    settings: &SpectralSettings,
) -> Result<Vec<SpectralResponse>, SpectralError> {
    use super::SweepError;
    use rayon::prelude::*;
    if values.is_empty() {
        return Err(SweepError::Empty.into());
    }
    if values.len() > super::MAX_SWEEP_VALUES {
        return Err(SweepError::TooManyValues(values.len() as f64).into());
    }
    if name != "speed" {
        vehicle.acts(name).map_err(SweepError::UnknownParam)?;
    }
    // Each value's car and speed first, checked in order: the first bad value is the one said.
    let mut cars = Vec::with_capacity(values.len());
    for &value in values {
        let mut at = vehicle.clone();
        let mut speed = settings.speed;
        if name == "speed" {
            speed = value;
        } else {
            at.params
                .set(name, value)
                .map_err(SweepError::UnknownParam)?;
            at.params
                .validate()
                .map_err(|source| SweepError::InvalidValue {
                    name: name.to_string(),
                    value,
                    source,
                })?;
        }
        let model = super::linear_model(&at, variant)?;
        cars.push((model.car, speed));
    }
    cars.par_iter()
        .map(|(car, speed)| {
            spectral_response(
                car,
                &SpectralSettings {
                    speed: *speed,
                    ..settings.clone()
                },
            )
        })
        .collect()
}

/// The response PSDs `S_y(f)` of every output at the frequencies `f` (Hz), per Hz, in the
/// order of [`SpectralResponse::columns`] without `a_v`, named `_psd` for `_rms`
/// (`a_wz_psd`, `tyre_load_w1_psd`, `r_dz_ddot_psd`): outside the road's band the PSD is zero.
pub fn response_psds(
    car: &FullCar,
    settings: &SpectralSettings,
    frequencies: &[f64],
) -> Result<Vec<(String, Vec<f64>)>, SpectralError> {
    let responses = Responses::new(car, settings)?;
    let v = settings.speed;
    let (n_min, n_max) = settings.spectrum.band();
    let (lo, hi) = (v * n_min, v * n_max);
    let mut columns: Vec<(String, Vec<f64>)> = responses
        .outputs
        .iter()
        .map(|(name, _)| {
            (
                name.replacen("_rms", "", 1) + "_psd",
                Vec::with_capacity(frequencies.len()),
            )
        })
        .collect();
    let mut row = Vec::new();
    for &f in frequencies {
        if f >= lo && f <= hi {
            responses.psd(f, &mut row);
        } else {
            row.clear();
            row.resize(columns.len(), 0.0);
        }
        for (column, value) in columns.iter_mut().zip(&row) {
            column.1.push(*value);
        }
    }
    Ok(columns)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::ModelVariant;

    #[test]
    fn the_spectral_method_takes_the_linear_car_and_the_lqr_loop_and_refuses_the_rest() {
        use crate::model::{Value, Vehicle};
        let with = |pairs: &[(&str, &str)]| {
            let mut vehicle = Vehicle::default();
            for (name, word) in pairs {
                vehicle
                    .set_value(name, Value::Word(word.to_string()))
                    .unwrap();
            }
            spectral_model(&vehicle, ModelVariant::Energy)
        };
        let passive = with(&[]).unwrap();
        assert!(!passive.closed_loop && passive.left_out.is_empty());
        assert!(with(&[("control", "lqr")]).unwrap().closed_loop);
        for (pairs, part) in [
            (&[("control", "skyhook")][..], "skyhook"),
            (&[("contact", "unilateral")], "unilateral"),
        ] {
            match with(pairs) {
                Err(SpectralError::NotLinear(parts)) => {
                    assert!(parts.iter().any(|p| p.contains(part)), "{parts:?}");
                    let words = SpectralError::NotLinear(parts).to_string();
                    assert!(words.contains("is of the linear car"), "{words}");
                }
                other => panic!("{pairs:?}: {other:?}"),
            }
        }
    }

    #[test]
    fn a_road_s_spectrum_is_iso_8608_s_model_or_a_profile_s_own_and_nothing_else() {
        let settings = Iso8608Settings {
            class: crate::road::RoadClass::D,
            correlation: 0.5,
            ..Iso8608Settings::default()
        };
        let (spectrum, words) = RoadSpectrum::of_road(&RoadSpec::Iso8608(settings))
            .unwrap()
            .unwrap();
        assert_eq!(spectrum, TrackSpectrum::iso8608(&settings).into());
        assert!(
            words.starts_with("ISO 8608 class D (n = 0.01 to 10"),
            "{words}"
        );
        assert!(words.contains("correlated 0.5"), "{words}");
        // A measured profile: its own Welch bands, which the spectrum holds as they are.
        let count = 4096;
        let distance: Vec<f64> = (0..count).map(|k| 0.05 * k as f64).collect();
        let right: Vec<f64> = distance.iter().map(|x| 0.01 * (1.3 * x).sin()).collect();
        let left: Vec<f64> = distance.iter().map(|x| 0.01 * (0.7 * x).cos()).collect();
        let profile = Arc::new(crate::road::Profile::new(distance, right, left).unwrap());
        let (spectrum, words) = RoadSpectrum::of_road(&RoadSpec::Measured(profile.clone()))
            .unwrap()
            .unwrap();
        let bands = BandSpectrum::of_profile(&profile).unwrap();
        assert_eq!(spectrum, RoadSpectrum::Measured(Arc::new(bands)));
        assert!(words.contains("204.8 m"), "{words}");
        // A profile too short for a PSD is an error; a road that is not random has none.
        let short = crate::road::Profile::new(vec![0.0, 1.0, 2.0], vec![0.0; 3], vec![0.0; 3]);
        let short = Arc::new(short.unwrap());
        assert!(RoadSpectrum::of_road(&RoadSpec::Measured(short)).is_err());
        assert!(
            RoadSpectrum::of_road(&RoadSpec::default())
                .unwrap()
                .is_none()
        );
    }

    #[test]
    fn the_psds_are_drawn_over_the_road_s_band_met_at_the_speed() {
        let settings = SpectralSettings::new(20.0, TrackSpectrum::iso8608(&Default::default()));
        let f = settings.psd_frequencies().unwrap();
        assert_eq!(f.len(), 400);
        // n = 0.01 to 10 cycles/m at 20 m/s: 0.2 to 200 Hz, log-spaced.
        assert!(
            (f[0] - 0.2).abs() < 1e-12 && (f[399] - 200.0).abs() < 1e-9,
            "{f:?}"
        );
        assert!((f[1] / f[0] - f[399] / f[398]).abs() < 1e-12);
    }

    #[test]
    fn the_adaptive_integral_meets_closed_forms_with_sharp_peaks() {
        // ∫ of a Lorentzian of half-width 1e-4 at 0.3 over [0, 1] (in one variable), and of
        // a ripple: closed forms, each to its tolerance.
        let (x0, g) = (0.3, 1e-4);
        let mut h = |u: f64, out: &mut Vec<f64>| {
            out.clear();
            out.push(g / ((u - x0).powi(2) + g * g));
            out.push((40.0 * u).cos() + 1.0);
        };
        let Integral {
            values,
            evaluations,
            ..
        } = integrate(&even_edges(0.0, 1.0, 8), 1e-10, &mut h).unwrap();
        let lorentz = ((1.0 - x0) / g).atan() + (x0 / g).atan();
        let ripple = (40.0f64).sin() / 40.0 + 1.0;
        assert!(
            (values[0] - lorentz).abs() < 1e-9 * lorentz,
            "{} {lorentz}",
            values[0]
        );
        assert!(
            (values[1] - ripple).abs() < 1e-9 * ripple,
            "{} {ripple}",
            values[1]
        );
        assert!(evaluations < 20_000, "{evaluations}");
    }

    #[test]
    fn a_quarter_car_on_white_road_velocity_meets_its_closed_form() {
        // A quarter car (sprung m_s on k_s, c_s over an unsprung m_u on a tyre k_t) driven by a
        // road whose velocity is white, of two-sided PSD S_0 over ω: the sprung mass's
        // acceleration has σ² = π S_0 [k_s² (m_s + m_u) / c_s + c_s k_t] / m_s² (the classic
        // result; e.g. Wong, Theory of Ground Vehicles, for the quarter-car ride model). The
        // same integral here over ω from 1e-4 to 1e5 rad/s, in ln ω: the tails outside are
        // O(ω³) below and O(ω⁻³) above, far under the tolerance.
        let (ms, mu, ks, cs, kt, s0) = (250.0, 40.0, 16_000.0, 1_000.0, 160_000.0, 1e-4);
        let gain = |omega: f64| -> f64 {
            // (K − ω²M + iωC) z = [0, k_t] z_r, z̈_s = −ω² z_s, ż_r = iω z_r.
            let i = Complex::new(0.0, omega);
            let a = Complex::new(ks - omega * omega * ms, 0.0) + i * cs;
            let b = Complex::new(-ks, 0.0) - i * cs;
            let d = Complex::new(ks + kt - omega * omega * mu, 0.0) + i * cs;
            let det = a * d - b * b;
            let zs = -b * kt / det;
            (-(omega * omega) * zs / i).norm_sqr()
        };
        let mut h = |u: f64, out: &mut Vec<f64>| {
            let omega = u.exp();
            out.clear();
            out.push(2.0 * s0 * gain(omega) * omega);
        };
        let values = integrate(
            &even_edges((1e-4f64).ln(), (1e5f64).ln(), 90),
            1e-10,
            &mut h,
        )
        .unwrap()
        .values;
        let closed = std::f64::consts::PI * s0 * (ks * ks * (ms + mu) / cs + cs * kt) / (ms * ms);
        assert!(
            (values[0] - closed).abs() < 1e-8 * closed,
            "{} against {closed}",
            values[0]
        );
    }

    #[test]
    fn eliminating_the_wheels_first_is_the_full_solve() {
        // The passive car's wheels couple only to the body: the Schur-complement solve equals
        // nalgebra's LU of the whole 14 × 14 system to rounding (1e-11 of the largest
        // response, over four decades of frequency and both model variants).
        for variant in [ModelVariant::Energy, ModelVariant::PaperPrinted] {
            let car = FullCar::with_variant(&crate::model::Params::default(), variant).unwrap();
            let wheels = WheelCouplings::of(&car).expect("the wheels couple only to the body");
            for k in 0..200 {
                let f = 0.01 * 1.05f64.powi(k);
                let omega = std::f64::consts::TAU * f;
                let z = impedance(&car, omega);
                let rhs = SMatrix::<Complex<f64>, N_DOF, 2>::from_fn(|i, t| {
                    Complex::new(car.road_input()[(i, t)], car.road_input()[(i, t + 2)])
                });
                let fast = solve_by_wheels(&car, &wheels, omega, &rhs).unwrap();
                let full = z.lu().solve(&rhs).unwrap();
                let size = full.iter().map(|x| x.norm()).fold(0.0, f64::max);
                let worst = (fast - full).iter().map(|x| x.norm()).fold(0.0, f64::max);
                assert!(
                    worst <= 1e-11 * size,
                    "{variant:?} at {f} Hz: {worst} of {size}"
                );
            }
        }
    }

    #[test]
    fn the_small_solve_pivots_and_refuses_a_singular_matrix() {
        // A zero first pivot needs the row swap; the answer checked by its residual (rounding
        // of a well-conditioned 3 × 3, so 1e-14) and against nalgebra's LU.
        let c = |re: f64, im: f64| Complex::new(re, im);
        let a = SMatrix::<Complex<f64>, 3, 3>::new(
            c(0.0, 0.0),
            c(2.0, 1.0),
            c(1.0, 0.0),
            c(3.0, -1.0),
            c(1.0, 0.0),
            c(0.0, 2.0),
            c(1.0, 1.0),
            c(0.0, 0.0),
            c(4.0, 0.0),
        );
        let b = SMatrix::<Complex<f64>, 3, 2>::new(
            c(1.0, 0.0),
            c(0.0, 1.0),
            c(2.0, 0.0),
            c(1.0, -1.0),
            c(0.0, 3.0),
            c(5.0, 0.0),
        );
        let x = gauss_solve(a, b).unwrap();
        assert!((a * x - b).norm() <= 1e-14 * b.norm());
        assert!((x - a.lu().solve(&b).unwrap()).norm() <= 1e-14 * x.norm());
        let mut singular = a;
        let first = singular.row(0).into_owned();
        singular.set_row(2, &(first * c(2.0, 0.0)));
        assert_eq!(gauss_solve(singular, b), None);
    }

    #[test]
    fn a_speed_too_small_for_the_band_is_refused_not_a_panic() {
        // The explorer's fuzzer found 5e-324 m/s: v·n_min was 0, its logarithm −∞, and the
        // integral's first pieces numberless (a capacity overflow).
        let car = FullCar::new(&crate::model::Params::default()).unwrap();
        let spectrum = TrackSpectrum::iso8608(&Iso8608Settings::default());
        for v in [5e-324, 1e-300, 9.99e-4, 0.0, -1.0, f64::NAN, 1001.0] {
            let settings = SpectralSettings::new(v, spectrum);
            assert!(
                matches!(
                    spectral_response(&car, &settings),
                    Err(SpectralError::BadSpeed(_))
                ),
                "{v}"
            );
        }
        let slowest = SpectralSettings::new(1e-3, spectrum);
        assert!(spectral_response(&car, &slowest).is_ok());
    }

    #[test]
    fn a_nan_integrand_is_an_error_not_a_hang() {
        let mut h = |_: f64, out: &mut Vec<f64>| {
            out.clear();
            out.push(f64::NAN);
        };
        assert!(integrate(&even_edges(0.0, 1.0, 4), 1e-8, &mut h).is_err());
    }
}
