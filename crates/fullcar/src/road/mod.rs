//! Physics: road profiles, the input that drives the car.
//!
//! A road is anything that gives the heights under the four wheels once the car has travelled
//! a distance `x`. The paper's sine (eq. 20) is the first profile; bumps, random ISO 8608 roads
//! and measured profiles implement the same trait. A [`RoadSpec`] chooses one by kind and
//! typed settings.

mod coherence;
mod crg;
mod envelope;
mod iso8608;
mod measured;
mod paper_sine;
mod profiles;
mod roughness;
mod spec;
mod spectrum;

pub use coherence::{Coherence, isotropic_correlation};
pub use crg::{
    Border, CrgRoad, CrgSettings, CrgSpec, Edges, MAX_SURFACE_HEIGHT, NanFill, Surface,
    SurfaceData, fill_missing,
};
pub use envelope::Enveloped;
pub use iso8608::{
    FFT_LONGEST_WAVES, Iso8608, Iso8608Settings, MAX_GRID_POINTS, MAX_SYNTHESIS_TERMS, N0,
    RoadClass, Synthesis,
};
pub use measured::{Measured, Profile};
pub use paper_sine::{PaperSine, SineSettings};
pub use profiles::{
    BumpSettings, BumpShape, Obstacle, ObstacleKind, PotholeSettings, Side, StepSettings,
};
pub use roughness::{CLASS_BAND, ClassFit, IRI_BASE_LENGTH, IRI_SPEED, class_of, fit_class, iri};
pub use spec::RoadSpec;
pub use spectrum::{
    BandSpectrum, MIN_SPECTRUM_SAMPLES, TrackSpectra, Welch, class_psd, displacement_psd,
    track_spectra,
};

/// The largest road height or amplitude a road may have, m: far beyond any road, small enough
/// that the responses stay finite.
pub const MAX_HEIGHT: f64 = 10.0;

/// The longest length or distance a road setting may have, m.
pub const MAX_LENGTH: f64 = 1e6;

/// Where the wheels stand, as a road needs to know it: the rear wheels meet the road a
/// wheelbase later, and a road surface (OpenCRG) is read under each track.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Footprint {
    /// The wheelbase `a + b`, m.
    pub wheelbase: f64,
    /// How far the right wheels stand right of the car's centre line, `c`, m.
    pub right: f64,
    /// How far the left wheels stand left of it, `d`, m.
    pub left: f64,
    /// The tyres' radius for the rigid-disc envelope, m; 0 for the paper's point contact.
    pub envelope: f64,
}

impl Footprint {
    /// A footprint of wheelbase `wheelbase` (m) and no track width: both tracks on the centre
    /// line, as a road that reads no surface (all but OpenCRG) is indifferent to.
    pub fn of_wheelbase(wheelbase: f64) -> Self {
        Self {
            wheelbase,
            right: 0.0,
            left: 0.0,
            envelope: 0.0,
        }
    }

    /// The footprint as bits, to key a cache of roads built for it.
    pub fn key(&self) -> [u64; 4] {
        [
            self.wheelbase.to_bits(),
            self.right.to_bits(),
            self.left.to_bits(),
            self.envelope.to_bits(),
        ]
    }
}

/// A road profile as the four wheels meet it.
pub trait Road: Send + Sync {
    /// Road heights `r_1..r_4` (m) under wheels 1 to 4 (right front, left front, right rear,
    /// left rear) when the car has travelled `x` metres from where the run starts (`x = v·t`).
    fn heights(&self, x: f64) -> [f64; 4];

    /// The highest wavenumber (cycles/m) the profile holds much content at, if known: a run
    /// resolves it only if its spatial sampling `v·dt` is below half a wavelength.
    fn max_wavenumber(&self) -> Option<f64> {
        None
    }

    /// A distance beyond which every height is exactly zero, if the road has one (a sine or an
    /// obstacle that ends): a kernel may then skip asking for the heights there.
    fn zero_beyond(&self) -> Option<f64> {
        None
    }

    /// The heights at steps `first, first + 1, …` of a run at `speed` (m/s) stepped every `dt`
    /// (s), one step to each of `out`'s slots: `out[j] = heights(speed · ((first + j)·dt))`, as
    /// a kernel that steps many runs asks for them. A road may give them all at once within
    /// rounding of [`Road::heights`] (a few ulps of its heights) where that is much faster.
    fn heights_along(&self, speed: f64, dt: f64, first: usize, out: &mut [[f64; 4]]) {
        for (j, slot) in out.iter_mut().enumerate() {
            *slot = self.heights(speed * ((first + j) as f64 * dt));
        }
    }
}

/// Why a road could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RoadError {
    /// An ISO 8608 class outside A-H.
    #[error("road class `{}` is not allowed: ISO 8608 classes are A to H", crate::names::excerpt(&.0))]
    BadClass(String),
    /// A setting's value is not allowed.
    #[error("road setting {name} = {} is not allowed: {rule}", crate::Num(*.value))]
    Invalid {
        /// The setting.
        name: String,
        /// Its value.
        value: f64,
        /// What is allowed.
        rule: &'static str,
    },
    /// A road so long or so fine that it would not fit in memory or time.
    #[error("the road needs {needed:.3e} {what}, more than the limit of {limit:.3e}")]
    TooLarge {
        /// What is counted.
        what: &'static str,
        /// How many it would need.
        needed: f64,
        /// The most allowed.
        limit: f64,
    },
    /// A seed asked of a road that is not random.
    #[error("the road `{0}` has no seed: only iso8608 roads are random")]
    NoSeed(&'static str),
    /// A measured profile's tracks and distances differ in length.
    #[error(
        "a measured profile needs as many heights as distances: {distance} distances, {right} right and {left} left heights"
    )]
    ProfileLengths {
        /// Number of distances.
        distance: usize,
        /// Number of right-track heights.
        right: usize,
        /// Number of left-track heights.
        left: usize,
    },
    /// Fewer than two samples.
    #[error("a measured profile needs at least two rows, found {0}")]
    ProfileTooShort(usize),
    /// A measured profile too short, or too coarse, for its PSD.
    #[error(
        "a measured profile of {samples} samples {spacing} m apart is too short for its PSD: it needs at least {MIN_SPECTRUM_SAMPLES} samples at most 1 m apart"
    )]
    ProfileTooShortForSpectrum {
        /// Its samples at its mean spacing.
        samples: usize,
        /// Its mean spacing, m.
        spacing: crate::Num,
    },
    /// A sample that is not a number within bounds.
    #[error("sample {sample}: distances must be within ±1e6 m and heights within ±10 m")]
    ProfileNotFinite {
        /// The 0-based sample.
        sample: usize,
    },
    /// An OpenCRG surface that cannot be used.
    #[error("the OpenCRG surface is not usable: {0}")]
    CrgGrid(String),
    /// A run that would read an OpenCRG surface beyond an edge that gives no heights.
    #[error(
        "the {track} track reads the surface at {axis} = {} m, beyond its grid ({axis} from {} to {} m), and the file's border_mode_{axis} = 0 gives no heights there",
        crate::Num(*.at), crate::Num(*.first), crate::Num(*.last)
    )]
    CrgBeyond {
        /// `u` or `v`.
        axis: &'static str,
        /// Where, m.
        at: f64,
        /// The grid's first node along the axis, m.
        first: f64,
        /// Its last, m.
        last: f64,
        /// Which track (`right`, `left`).
        track: &'static str,
    },
    /// A run whose wheels would read a missing cell of an OpenCRG surface.
    #[error(
        "the {track} track reads a missing cell of the surface at u = {} m, v = {} m, and the file keeps missing cells (grid_nan_mode = 0, or a $ROAD_CRG_MODS block without grid_nan_mode)",
        crate::Num(*.u), crate::Num(*.v)
    )]
    CrgMissing {
        /// The cell's `u`, m.
        u: f64,
        /// Its `v`, m.
        v: f64,
        /// Which track (`right`, `left`, `centre`).
        track: &'static str,
    },
    /// Distances not strictly increasing.
    #[error("sample {sample}: distance {} does not increase (previous {})", crate::Num(*.distance), crate::Num(*.previous))]
    ProfileNotIncreasing {
        /// The 0-based sample.
        sample: usize,
        /// Its distance, m.
        distance: f64,
        /// The previous sample's distance, m.
        previous: f64,
    },
}
