//! Random roads of ISO 8608: a displacement PSD `Gd(n) = Gd(n0) (n/n0)^-2`, `n0 = 0.1
//! cycles/m`, synthesised as a sum of cosines with random phases: on a uniform wavenumber grid
//! by one inverse FFT (the default), by such transforms block after block as the road is read
//! (`blocks`: memory bounded whatever the road's length), or log-spaced and summed point by
//! point (`cosines`, the generator of earlier versions, kept bit for bit).

use std::f64::consts::{PI, TAU};
use std::sync::{Arc, Mutex, PoisonError};

use rustfft::Fft;
use rustfft::num_complex::Complex;

use serde::{Deserialize, Serialize};

use super::coherence::{Coherence, isotropic_correlation};
use super::{Road, RoadError};

/// The reference wavenumber of ISO 8608, cycles/m.
pub const N0: f64 = 0.1;

/// How a random road's cosines are laid out and summed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Synthesis {
    /// One cosine at every wavenumber `k/P` of the band (`P` the road's period, at least its
    /// length and [`FFT_LONGEST_WAVES`] of its longest wavelength), all summed by one inverse
    /// FFT: O(N log N) in the grid's `N` points.
    #[default]
    Fft,
    /// FFT roads of one period each ([`FFT_LONGEST_WAVES`] of the longest wavelength), each
    /// from its own seed, laid half a period apart and cross-faded by sine windows whose
    /// squares sum to one: the same PSD, made a period at a time as the road is read, so that
    /// a run holds a few periods of road whatever its length.
    Blocks,
    /// `components` cosines log-spaced over the band, each summed at every grid point:
    /// O(N × components); the roads of earlier versions, bit for bit.
    Cosines,
}

/// The fewest of the band's longest wavelengths the FFT road's period holds: its lowest
/// octave then has at least this many cosines.
pub const FFT_LONGEST_WAVES: f64 = 20.0;

/// A road class of ISO 8608, A (best) to H.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum RoadClass {
    /// `Gd(n0)` = 16e-6 m³.
    A,
    /// 64e-6 m³.
    B,
    /// 256e-6 m³.
    C,
    /// 1024e-6 m³.
    D,
    /// 4096e-6 m³.
    E,
    /// 16384e-6 m³.
    F,
    /// 65536e-6 m³.
    G,
    /// 262144e-6 m³.
    H,
}

impl RoadClass {
    /// Every class, best first.
    pub const ALL: [RoadClass; 8] = [
        RoadClass::A,
        RoadClass::B,
        RoadClass::C,
        RoadClass::D,
        RoadClass::E,
        RoadClass::F,
        RoadClass::G,
        RoadClass::H,
    ];

    /// `Gd(n0)` of the class: the geometric mean of its band, m³ (16e-6 for A, ×4 per class).
    pub fn gd_n0(self) -> f64 {
        // ×4 per class is exact in binary: a shift of the exponent.
        16e-6 * f64::from(1u32 << (2 * self as u32))
    }

    /// The class's letter.
    pub fn letter(self) -> char {
        char::from(b'A' + self as u8)
    }
}

impl std::fmt::Display for RoadClass {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.letter())
    }
}

impl std::str::FromStr for RoadClass {
    type Err = RoadError;
    fn from_str(text: &str) -> Result<Self, RoadError> {
        let mut chars = text.chars();
        match (chars.next(), chars.next()) {
            (Some(letter), None) => RoadClass::ALL
                .into_iter()
                .find(|class| class.letter() == letter.to_ascii_uppercase())
                .ok_or_else(|| RoadError::BadClass(text.to_string())),
            _ => Err(RoadError::BadClass(text.to_string())),
        }
    }
}

impl Serialize for RoadClass {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_str(self)
    }
}

impl<'de> Deserialize<'de> for RoadClass {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let text = String::deserialize(deserializer)?;
        text.parse().map_err(serde::de::Error::custom)
    }
}

/// A seed as TOML holds it: an integer up to `i64::MAX`, and beyond it (TOML integers are
/// signed 64-bit) a string of digits, so that every `u64` seed round-trips.
mod seed_format {
    use serde::{Deserializer, Serializer, de};

    pub fn serialize<S: Serializer>(seed: &u64, serializer: S) -> Result<S::Ok, S::Error> {
        match i64::try_from(*seed) {
            Ok(small) => serializer.serialize_i64(small),
            Err(_) => serializer.collect_str(seed),
        }
    }

    struct SeedVisitor;

    impl de::Visitor<'_> for SeedVisitor {
        type Value = u64;
        fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
            write!(f, "a whole number from 0 to {}", u64::MAX)
        }
        fn visit_i64<E: de::Error>(self, value: i64) -> Result<u64, E> {
            u64::try_from(value).map_err(|_| E::invalid_value(de::Unexpected::Signed(value), &self))
        }
        fn visit_u64<E: de::Error>(self, value: u64) -> Result<u64, E> {
            Ok(value)
        }
        fn visit_str<E: de::Error>(self, text: &str) -> Result<u64, E> {
            text.trim()
                .parse()
                .map_err(|_| E::invalid_value(de::Unexpected::Str(text), &self))
        }
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(deserializer: D) -> Result<u64, D::Error> {
        deserializer.deserialize_any(SeedVisitor)
    }
}

/// The most grid points a synthesised road may have, its FFT's period included (both tracks
/// are held, 16 bytes a point: 400 MB; 125 km at the default band).
pub const MAX_GRID_POINTS: usize = 25_000_000;

/// The most cosine evaluations a synthesis may take (about 10 s on one core).
pub const MAX_SYNTHESIS_TERMS: f64 = 5e9;

/// SplitMix64: a small, well-known generator, so that a seed gives the same road on every
/// machine and every version of every dependency.
pub(crate) struct SplitMix64(pub(crate) u64);

impl SplitMix64 {
    pub(crate) fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    fn uniform(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// The settings of a random road.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Iso8608Settings {
    /// Road class, A (best) to H.
    pub class: RoadClass,
    /// Seed of the random phases.
    #[serde(with = "seed_format")]
    pub seed: u64,
    /// Lowest wavenumber, cycles/m (default 0.01).
    pub n_min: f64,
    /// Highest wavenumber, cycles/m (default 10).
    pub n_max: f64,
    /// How the cosines are laid out and summed: `fft` (default) or `cosines`.
    pub synthesis: Synthesis,
    /// Number of cosines, log-spaced over the band, with `synthesis = cosines` (default 1000;
    /// the FFT's are its grid's).
    pub components: usize,
    /// Correlation of the left track with the right, 0 to 1 (default 0: independent), with
    /// the constant coherence.
    pub correlation: f64,
    /// How the left track follows the right: `constant` (`correlation` at every wavenumber,
    /// the default) or `isotropic` (Dodds and Robson's surface, [`super::isotropic_correlation`]).
    pub coherence: Coherence,
    /// The distance between the right and the left wheels' tracks, m, for the isotropic
    /// coherence (default 1.5, Table 1's `c + d`).
    pub track_width: f64,
}

impl Default for Iso8608Settings {
    fn default() -> Self {
        Self {
            class: RoadClass::C,
            seed: 0,
            n_min: 0.01,
            n_max: 10.0,
            synthesis: Synthesis::Fft,
            components: 1000,
            correlation: 0.0,
            coherence: Coherence::Constant,
            track_width: 1.5,
        }
    }
}

impl Iso8608Settings {
    /// How its tracks follow each other, in words: `tracks correlated 0.5`, or `tracks of an
    /// isotropic surface 1.5 m apart`.
    pub fn tracks_in_words(&self) -> String {
        match self.coherence {
            Coherence::Constant => format!("tracks correlated {}", crate::Num(self.correlation)),
            Coherence::Isotropic => format!(
                "tracks of an isotropic surface {} m apart",
                crate::Num(self.track_width)
            ),
        }
    }
}

/// A random road of both tracks, sampled on a fine grid and interpolated linearly.
#[derive(Clone, Debug, PartialEq)]
pub struct Iso8608 {
    settings: Iso8608Settings,
    wheelbase: f64,
    dx: f64,
    grid: Grid,
}

/// Where a road's grid points are: every one of them, or made a segment at a time.
#[derive(Clone, Debug, PartialEq)]
enum Grid {
    /// The tracks' heights at `0, dx, 2dx, …`: the right track's as the real part, the left's
    /// as the imaginary (the FFT's own buffer, kept: 16 bytes a grid point in all).
    Whole(Vec<Complex<f64>>),
    /// Made as they are read ([`Synthesis::Blocks`]).
    Blocks(Blocks),
}

/// The segments of a road kept at first, each `H` grid points (1000 m at the default band).
const KEPT_SEGMENTS: usize = 4;

/// The blocks kept for the segments still to be made: a segment needs two, and the next one
/// shares the later of them.
const KEPT_BLOCKS: usize = 2;

/// A road made block by block as it is read ([`Synthesis::Blocks`]).
///
/// Block `b` (from −1 on) is an FFT road of period `P = 2H` grid points, its phases from its
/// own seed ([`block_seed`]), laid from grid point `bH`. The road's point `j = sH + o`
/// (`0 ≤ o < H`, segment `s`) is `sin(πo/P)` times block `s`'s point `o` plus `cos(πo/P)` times
/// block `s − 1`'s point `o + H`: two independent Gaussian tracks of the same spectrum, weighted
/// so that `sin² + cos² = 1`. Every point's variance and the tracks' correlation are then the
/// FFT road's, and its PSD is theirs smoothed over one wavenumber step `1/P` of a block.
///
/// A segment is made when it is first read and kept among a few ([`KEPT_SEGMENTS`]); one run
/// reads them in order and needs no more. Runs spread along the road at once (a sweep's runs at
/// many speeds) read a segment again after it was let go: each such read makes room for half as
/// many again, up to [`MAX_GRID_POINTS`] points, so that the segments they share stay kept.
struct Blocks {
    /// `H`, grid points of a segment; a block has twice as many.
    half: usize,
    /// The road's first point as the blocks make it, taken from every point (each track
    /// starts at zero height).
    first: Complex<f64>,
    /// `sin(πo/P)` for `o` from 0 to `H`: the rising weight at `o`, and the falling one
    /// (`cos(πo/P) = sin(π(H − o)/P)`) at `H − o`.
    window: Arc<Vec<f64>>,
    fft: Arc<dyn Fft<f64>>,
    kept: Mutex<Kept>,
}

/// The segments and blocks a [`Blocks`] road holds.
struct Kept {
    /// Segments by index, in increasing order: `(index, heights, last read)`.
    segments: Vec<(usize, Vec<Complex<f64>>, u64)>,
    capacity: usize,
    /// The highest segment made so far: a segment below it not kept was let go.
    highest: Option<usize>,
    /// Counts reads, to find the segment read longest ago.
    clock: u64,
    /// The last blocks made, newest last.
    blocks: Vec<(i64, Arc<Vec<Complex<f64>>>)>,
    /// The last two segments read, newest first, with where they are in `segments`.
    recent: [Option<(usize, usize)>; 2],
}

impl Default for Kept {
    /// Nothing kept yet, room for [`KEPT_SEGMENTS`].
    fn default() -> Self {
        Self {
            segments: Vec::new(),
            capacity: KEPT_SEGMENTS,
            highest: None,
            clock: 0,
            blocks: Vec::new(),
            recent: [None, None],
        }
    }
}

impl Clone for Blocks {
    fn clone(&self) -> Self {
        Self {
            half: self.half,
            first: self.first,
            window: Arc::clone(&self.window),
            fft: Arc::clone(&self.fft),
            kept: Mutex::default(),
        }
    }
}

impl PartialEq for Blocks {
    /// The same road: what is kept of it is only a cache.
    fn eq(&self, other: &Self) -> bool {
        self.half == other.half && self.first == other.first
    }
}

impl std::fmt::Debug for Blocks {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Blocks")
            .field("half", &self.half)
            .field("first", &self.first)
            .finish_non_exhaustive()
    }
}

/// Where [`Iso8608::interpolate`] reads the grid's points.
trait Points {
    /// Grid point `j` of both tracks.
    fn point(&mut self, j: usize) -> Complex<f64>;
}

impl Points for &[Complex<f64>] {
    #[inline]
    fn point(&mut self, j: usize) -> Complex<f64> {
        self[j]
    }
}

/// The blocks' points, read with what they keep locked.
struct Reading<'a> {
    blocks: &'a Blocks,
    kept: std::sync::MutexGuard<'a, Kept>,
    settings: &'a Iso8608Settings,
    dx: f64,
}

impl Points for Reading<'_> {
    fn point(&mut self, j: usize) -> Complex<f64> {
        self.blocks.point(&mut self.kept, self.settings, self.dx, j)
    }
}

/// The seed of block `b` of the road seeded `seed` (`synthesis = blocks`): the seed and then
/// the block mixed by SplitMix64, so that neighbouring seeds and neighbouring blocks draw
/// unrelated phases.
fn block_seed(seed: u64, block: i64) -> u64 {
    let base = SplitMix64(seed).next();
    SplitMix64(base ^ block as u64).next()
}

impl Blocks {
    /// The blocks of `settings` with segments of `half` grid points `dx` apart.
    fn new(settings: &Iso8608Settings, dx: f64, half: usize) -> Self {
        let fft = rustfft::FftPlannerScalar::new().plan_fft_inverse(2 * half);
        let period = (2 * half) as f64;
        let window = (0..=half).map(|o| libm::sin(PI * o as f64 / period));
        let mut road = Self {
            half,
            first: Complex::new(0.0, 0.0),
            window: Arc::new(window.collect()),
            fft,
            kept: Mutex::default(),
        };
        // The first point is block −1's point H alone: block 0's weight there is sin 0 = 0.
        let mut kept = Kept::default();
        road.first = road.block(&mut kept, settings, dx, -1)[half];
        road.kept = Mutex::new(kept);
        road
    }

    /// Block `b`, made or kept.
    fn block(
        &self,
        kept: &mut Kept,
        settings: &Iso8608Settings,
        dx: f64,
        b: i64,
    ) -> Arc<Vec<Complex<f64>>> {
        if let Some((_, block)) = kept.blocks.iter().find(|(i, _)| *i == b) {
            return Arc::clone(block);
        }
        let own = Iso8608Settings {
            seed: block_seed(settings.seed, b),
            ..*settings
        };
        let points = 2 * self.half;
        let block = Arc::new(fft_tracks_by(&*self.fft, &own, dx, points, points));
        if kept.blocks.len() >= KEPT_BLOCKS {
            kept.blocks.remove(0);
        }
        kept.blocks.push((b, Arc::clone(&block)));
        block
    }

    /// Grid point `j` of both tracks, its segment made if it is not kept.
    fn point(
        &self,
        kept: &mut Kept,
        settings: &Iso8608Settings,
        dx: f64,
        j: usize,
    ) -> Complex<f64> {
        let (s, o) = (j / self.half, j % self.half);
        // The two segments read last (a car's front and rear wheels), found without a search.
        if let Some((_, at)) = kept.recent.iter().flatten().find(|r| r.0 == s) {
            return kept.segments[*at].1[o];
        }
        kept.clock += 1;
        let clock = kept.clock;
        let at = match kept.segments.binary_search_by_key(&s, |k| k.0) {
            Ok(at) => at,
            Err(_) => {
                // The segments move: the recent ones are looked up again (and their reads
                // counted, so that what was read since the last segment made stays kept).
                kept.recent = [None, None];
                let heights = self.segment(kept, settings, dx, s);
                if kept.highest.is_some_and(|h| s <= h) {
                    // Let go and read again: the reads are spread wider than what is kept.
                    let most = (MAX_GRID_POINTS / self.half).max(KEPT_SEGMENTS);
                    kept.capacity = (kept.capacity + kept.capacity / 2 + 1).min(most);
                }
                kept.highest = Some(kept.highest.map_or(s, |h| h.max(s)));
                if kept.segments.len() >= kept.capacity {
                    let oldest = (0..kept.segments.len())
                        .min_by_key(|&i| kept.segments[i].2)
                        .unwrap_or(0);
                    kept.segments.remove(oldest);
                }
                let at = kept.segments.partition_point(|k| k.0 < s);
                kept.segments.insert(at, (s, heights, clock));
                at
            }
        };
        kept.recent = [Some((s, at)), kept.recent[0]];
        let segment = &mut kept.segments[at];
        segment.2 = clock;
        segment.1[o]
    }

    /// Segment `s`: block `s` faded in over it, block `s − 1` faded out.
    fn segment(
        &self,
        kept: &mut Kept,
        settings: &Iso8608Settings,
        dx: f64,
        s: usize,
    ) -> Vec<Complex<f64>> {
        let h = self.half;
        let b = s as i64;
        let rising = self.block(kept, settings, dx, b);
        let falling = self.block(kept, settings, dx, b - 1);
        let w = &self.window;
        (0..h)
            .map(|o| rising[o] * w[o] + falling[o + h] * w[h - o] - self.first)
            .collect()
    }
}

/// One track as `(amplitude, wavenumber, phase)` cosines.
///
/// Only IEEE-754 operations (correctly rounded everywhere) and the pure-Rust `libm` functions
/// are used, never the platform's `sin` or `pow`, so that a seed gives the same road, bit for
/// bit, on every machine.
fn track(settings: &Iso8608Settings, rng: &mut SplitMix64) -> Vec<(f64, f64, f64)> {
    let gd0 = settings.class.gd_n0();
    let k = settings.components;
    let ratio = libm::pow(settings.n_max / settings.n_min, 1.0 / k as f64);
    (0..k)
        .map(|i| {
            // Band i spans [n_min r^i, n_min r^(i+1)]; its cosine sits at the geometric centre
            // and carries the band's variance: A² / 2 = Gd(n) Δn.
            let lo = settings.n_min * libm::pow(ratio, i as f64);
            let hi = lo * ratio;
            let n = (lo * hi).sqrt();
            let relative = n / N0;
            let gd = gd0 / (relative * relative);
            let amplitude = (2.0 * gd * (hi - lo)).sqrt();
            (amplitude, n, TAU * rng.uniform())
        })
        .collect()
}

/// Samples a sum of cosines on `0, dx, 2dx, …` by rotating each one's phasor along the grid.
fn sample(cosines: &[(f64, f64, f64)], dx: f64, points: usize) -> Vec<f64> {
    let mut values = vec![0.0; points];
    for &(amplitude, n, phase) in cosines {
        let (step_sin, step_cos) = libm::sincos(TAU * n * dx);
        let (mut s, mut c) = libm::sincos(phase);
        for (j, value) in values.iter_mut().enumerate() {
            // Re-anchor every 1024 points so rounding in the rotation cannot accumulate.
            if j % 1024 == 0 {
                (s, c) = libm::sincos(TAU * n * dx * j as f64 + phase);
            }
            *value += amplitude * c;
            (s, c) = (s * step_cos + c * step_sin, c * step_cos - s * step_sin);
        }
    }
    values
}

/// Both tracks as sums of log-spaced cosines, each summed at every one of `points` grid
/// points `dx` apart: the generator of earlier versions, bit for bit.
fn cosine_tracks(settings: &Iso8608Settings, dx: f64, points: usize) -> Vec<Complex<f64>> {
    let mut rng = SplitMix64(settings.seed);
    let right_cosines = track(settings, &mut rng);
    let independent = track(settings, &mut rng);
    let right = sample(&right_cosines, dx, points);
    let left: Vec<f64> = match settings.coherence {
        Coherence::Constant => {
            // Mixing keeps the PSD and gives the left track correlation ρ with the right.
            let (rho, rest) = (
                settings.correlation,
                (1.0 - settings.correlation.powi(2)).sqrt(),
            );
            right
                .iter()
                .zip(sample(&independent, dx, points))
                .map(|(r, i)| rho * r + rest * i)
                .collect()
        }
        Coherence::Isotropic => {
            // Each band mixed by its own ρ(n): the right track's cosine scaled by ρ, the
            // independent one's by √(1 − ρ²), which keeps the band's variance.
            let mixed: Vec<(f64, f64, f64)> = right_cosines
                .iter()
                .zip(&independent)
                .flat_map(|(&(a, n, phase), &(b, _, other))| {
                    let rho = isotropic_correlation(n, settings.track_width, 2.0);
                    [
                        (rho * a, n, phase),
                        ((1.0 - rho * rho).sqrt() * b, n, other),
                    ]
                })
                .collect();
            sample(&mixed, dx, points)
        }
    };
    right
        .into_iter()
        .zip(left)
        .map(|(r, l)| Complex::new(r, l))
        .collect()
}

/// The FFT road's grid length: at least `points` and [`FFT_LONGEST_WAVES`] of the band's
/// longest wavelength, rounded up to a product of 2s, 3s and 5s (which the FFT transforms
/// fastest; within a few per cent of the length asked for).
fn fft_length(settings: &Iso8608Settings, dx: f64, points: usize) -> f64 {
    let least = (points as f64).max((FFT_LONGEST_WAVES / settings.n_min / dx).ceil());
    if least > MAX_GRID_POINTS as f64 {
        return least;
    }
    let least = least as u64;
    let mut best = u64::MAX;
    let mut two = 1u64;
    while two < 2 * least {
        let mut three = two;
        while three < 2 * least {
            let mut five = three;
            while five < least {
                five *= 5;
            }
            best = best.min(five);
            three *= 3;
        }
        two *= 2;
    }
    best as f64
}

/// Both tracks, `points` samples `dx` apart, from inverse FFTs of `length` points: a cosine
/// at each wavenumber `n_k = k / P` of the band (`P = length dx`, the road's period), carrying
/// `A² / 2 = G_d(n_k) Δn` (`Δn = 1/P`), its phases φ (right) and ψ (independent) drawn in
/// order of `k`. One complex transform gives the right and the independent track together
/// (the right's Hermitian spectrum plus `i` times the independent's). With the constant
/// coherence the left track is `ρ · right + √(1 − ρ²) · independent`, point by point, as the
/// cosine generator mixes them; with the isotropic one each wavenumber's cosine is mixed by
/// its own `ρ(n_k)` and the left track is a second transform. Either way the right track is
/// the same bits for every coherence and correlation.
///
/// The transform is rustfft's scalar one (no run-time choice of SIMD code), so every CPU does
/// the same arithmetic; only its twiddle factors' `sin`/`cos` come from the platform's maths
/// library, which may round an ulp apart: a seed gives the same road on every machine to
/// rounding (a test bounds the transform against the direct sum at 1e-12 of the r.m.s.).
fn fft_tracks(
    settings: &Iso8608Settings,
    dx: f64,
    length: usize,
    points: usize,
) -> Vec<Complex<f64>> {
    let fft = rustfft::FftPlannerScalar::new().plan_fft_inverse(length);
    fft_tracks_by(&*fft, settings, dx, length, points)
}

/// [`fft_tracks`] by a transform of `length` points already planned.
fn fft_tracks_by(
    fft: &dyn Fft<f64>,
    settings: &Iso8608Settings,
    dx: f64,
    length: usize,
    points: usize,
) -> Vec<Complex<f64>> {
    let (mut heights, mixed) = fft_spectra(settings, dx, length);
    fft.process(&mut heights);
    heights.truncate(points);
    match mixed {
        None => {
            let rho = settings.correlation;
            let rest = (1.0 - rho * rho).sqrt();
            for h in &mut heights {
                h.im = rho * h.re + rest * h.im;
            }
        }
        Some(mut left) => {
            fft.process(&mut left);
            for (h, l) in heights.iter_mut().zip(&left) {
                h.im = l.re;
            }
        }
    }
    // A short road's period is far longer than the road: its buffer is given back.
    if heights.capacity() > points + points / 8 {
        heights.shrink_to_fit();
    }
    heights
}

/// The packed spectra [`fft_tracks`] transforms: `Z_k = (R_k + i I_k) / 2`,
/// `Z_(N−k) = (R̄_k + i Ī_k) / 2` for the band's `k` (zero elsewhere), so that
/// `Σ_k Z_k e^(2πi kj/N)` is `right_j + i independent_j`; and for the isotropic coherence the
/// left track's own, `L_k = ρ(n_k) R_k + √(1 − ρ²) I_k` packed alone.
pub(crate) fn fft_spectra(
    settings: &Iso8608Settings,
    dx: f64,
    length: usize,
) -> (Vec<Complex<f64>>, Option<Vec<Complex<f64>>>) {
    let period = length as f64 * dx;
    let dn = 1.0 / period;
    let gd0 = settings.class.gd_n0();
    let mut rng = SplitMix64(settings.seed);
    let zero = Complex::new(0.0, 0.0);
    let mut both = vec![zero; length];
    let mut left = match settings.coherence {
        Coherence::Constant => None,
        Coherence::Isotropic => Some(vec![zero; length]),
    };
    let lowest = (settings.n_min * period).ceil().max(1.0) as usize;
    let highest = ((settings.n_max * period).floor() as usize).min((length - 1) / 2);
    let i = Complex::new(0.0, 1.0);
    for k in lowest..=highest {
        let n = k as f64 * dn;
        let relative = n / N0;
        let amplitude = (2.0 * gd0 / (relative * relative) * dn).sqrt();
        let (phi, psi) = (TAU * rng.uniform(), TAU * rng.uniform());
        let (sin_phi, cos_phi) = libm::sincos(phi);
        let (sin_psi, cos_psi) = libm::sincos(psi);
        let right = Complex::new(cos_phi, sin_phi) * amplitude;
        let independent = Complex::new(cos_psi, sin_psi) * amplitude;
        both[k] = (right + i * independent) * 0.5;
        both[length - k] = (right.conj() + i * independent.conj()) * 0.5;
        if let Some(left) = &mut left {
            let rho = isotropic_correlation(n, settings.track_width, 2.0);
            let mixed = right * rho + independent * (1.0 - rho * rho).sqrt();
            left[k] = mixed * 0.5;
            left[length - k] = mixed.conj() * 0.5;
        }
    }
    (both, left)
}

impl Iso8608 {
    /// Synthesises the road over `extent` metres (the run's distance plus the wheelbase).
    pub fn new(settings: Iso8608Settings, wheelbase: f64, extent: f64) -> Result<Self, RoadError> {
        let invalid = |name: &str, value: f64, rule| RoadError::Invalid {
            name: name.to_string(),
            value,
            rule,
        };
        if !(0.0..=super::MAX_LENGTH).contains(&wheelbase) {
            return Err(invalid("wheelbase", wheelbase, "must be from 0 to 1e6 m"));
        }
        if !(settings.n_min >= 1e-6 && settings.n_min <= 1e3) {
            return Err(invalid(
                "n_min",
                settings.n_min,
                "the band must start from 1e-6 to 1000 cycles/m",
            ));
        }
        if !(settings.n_max > settings.n_min && settings.n_max <= 1e3) {
            return Err(invalid(
                "n_max",
                settings.n_max,
                "the band must end above n_min and at most 1000 cycles/m",
            ));
        }
        if settings.components == 0 || settings.components > 100_000 {
            return Err(invalid(
                "components",
                settings.components as f64,
                "between 1 and 100000 cosines",
            ));
        }
        if !(0.0..=1.0).contains(&settings.correlation) {
            return Err(invalid(
                "correlation",
                settings.correlation,
                "a correlation between 0 and 1",
            ));
        }
        if !(settings.track_width > 0.0 && settings.track_width <= 100.0) {
            return Err(invalid(
                "track_width",
                settings.track_width,
                "the distance between the tracks must be above 0 and at most 100 m",
            ));
        }
        if settings.coherence == Coherence::Isotropic && settings.correlation != 0.0 {
            return Err(invalid(
                "correlation",
                settings.correlation,
                "the isotropic coherence sets the tracks' correlation itself (from track_width): leave correlation unset",
            ));
        }
        if !(0.0..=1e12).contains(&extent) {
            return Err(invalid(
                "extent",
                extent,
                "the length of road to synthesise must be from 0 to 1e12 m",
            ));
        }
        // Twenty points per shortest wavelength: linear interpolation then errs by under 1 %.
        let dx = 1.0 / (20.0 * settings.n_max);
        let points = (extent / dx).ceil() + 2.0;
        if settings.synthesis != Synthesis::Cosines
            && settings.components != Iso8608Settings::default().components
        {
            return Err(invalid(
                "components",
                settings.components as f64,
                "components counts the cosines of synthesis = cosines; the FFT's are one per wavenumber of its grid: leave components unset, or set synthesis = cosines",
            ));
        }
        if settings.synthesis == Synthesis::Blocks {
            // Half a block: at least half of 20 longest wavelengths, of 2s, 3s and 5s.
            let half = fft_length(&settings, 2.0 * dx, 0);
            if 2.0 * half > MAX_GRID_POINTS as f64 {
                return Err(RoadError::TooLarge {
                    what: "grid points of a random road's block (20 of its longest wavelengths, times 20 n_max)",
                    needed: 2.0 * half,
                    limit: MAX_GRID_POINTS as f64,
                });
            }
            return Ok(Self {
                settings,
                wheelbase,
                dx,
                grid: Grid::Blocks(Blocks::new(&settings, dx, half as usize)),
            });
        }
        if points > MAX_GRID_POINTS as f64 {
            return Err(RoadError::TooLarge {
                what: "grid points of a random road (its length times 20 n_max; synthesis = blocks makes a road of any length, a few blocks held at a time)",
                needed: points,
                limit: MAX_GRID_POINTS as f64,
            });
        }
        let points = points as usize;
        let mut heights = match settings.synthesis {
            // (A road made block by block was returned above.)
            Synthesis::Fft | Synthesis::Blocks => {
                let length = fft_length(&settings, dx, points);
                if length > MAX_GRID_POINTS as f64 {
                    return Err(RoadError::TooLarge {
                        what: "grid points of a random road's FFT period (the longer of its length and 20 of its longest wavelengths, times 20 n_max)",
                        needed: length,
                        limit: MAX_GRID_POINTS as f64,
                    });
                }
                fft_tracks(&settings, dx, length as usize, points)
            }
            Synthesis::Cosines => {
                let tracks = match settings.coherence {
                    Coherence::Constant => 2.0,
                    Coherence::Isotropic => 3.0,
                };
                let work = points as f64 * settings.components as f64 * tracks;
                if work > MAX_SYNTHESIS_TERMS {
                    return Err(RoadError::TooLarge {
                        what: "cosine evaluations to synthesise a random road (grid points × components × 2 tracks, 3 with the isotropic coherence)",
                        needed: work,
                        limit: MAX_SYNTHESIS_TERMS,
                    });
                }
                cosine_tracks(&settings, dx, points)
            }
        };
        // Each track starts at zero height, so the car, at rest at zero, starts in equilibrium
        // (a constant shift of a track changes nothing else).
        let first = heights[0];
        heights.iter_mut().for_each(|h| *h -= first);
        Ok(Self {
            settings,
            wheelbase,
            dx,
            grid: Grid::Whole(heights),
        })
    }

    /// The right and left tracks at distance `s` from the start, m (0 before it).
    pub fn tracks(&self, s: f64) -> (f64, f64) {
        match &self.grid {
            Grid::Whole(heights) => self.interpolate(s, &mut heights.as_slice()),
            Grid::Blocks(blocks) => self.interpolate(s, &mut self.reading(blocks)),
        }
    }

    /// A reader of the blocks' points, what they keep locked while it reads.
    fn reading<'a>(&'a self, blocks: &'a Blocks) -> Reading<'a> {
        Reading {
            blocks,
            kept: blocks.kept.lock().unwrap_or_else(PoisonError::into_inner),
            settings: &self.settings,
            dx: self.dx,
        }
    }

    /// Both tracks at `s`, interpolated between the grid's points.
    #[inline]
    fn interpolate(&self, s: f64, points: &mut impl Points) -> (f64, f64) {
        if s < 0.0 {
            return (0.0, 0.0);
        }
        let position = s / self.dx;
        let j = (position.floor() as usize).min(self.last_point());
        let t = position - j as f64;
        let (a, b) = (points.point(j), points.point(j + 1));
        (a.re + t * (b.re - a.re), a.im + t * (b.im - a.im))
    }

    /// The last grid point a track is interpolated from: the whole grid's last but one (past
    /// the end the last two points' line goes on); the blocks' at the longest road allowed
    /// (1e12 m), so that no index overflows.
    fn last_point(&self) -> usize {
        match &self.grid {
            Grid::Whole(heights) => heights.len() - 2,
            Grid::Blocks(_) => (1e12 / self.dx) as usize,
        }
    }

    /// The four wheels' heights at `x`.
    #[inline]
    fn wheels(&self, x: f64, points: &mut impl Points) -> [f64; 4] {
        let (r1, l1) = self.interpolate(x, points);
        let (r3, l3) = self.interpolate(x - self.wheelbase, points);
        [r1, l1, r3, l3]
    }

    /// The four wheels' heights at the steps `first..` of a run at `speed` stepped by `dt`.
    fn wheels_along(
        &self,
        speed: f64,
        dt: f64,
        first: usize,
        out: &mut [[f64; 4]],
        points: &mut impl Points,
    ) {
        for (j, slot) in out.iter_mut().enumerate() {
            *slot = self.wheels(speed * ((first + j) as f64 * dt), points);
        }
    }

    /// Its settings.
    pub fn settings(&self) -> &Iso8608Settings {
        &self.settings
    }

    /// The grid spacing of the synthesised tracks, m.
    pub fn spacing(&self) -> f64 {
        self.dx
    }

    /// The grid points of both tracks it holds now (16 bytes each): the whole grid; or, made
    /// block by block, the segments and blocks kept.
    pub fn held_points(&self) -> usize {
        match &self.grid {
            Grid::Whole(heights) => heights.len(),
            Grid::Blocks(blocks) => {
                let kept = blocks.kept.lock().unwrap_or_else(PoisonError::into_inner);
                kept.segments.iter().map(|s| s.1.len()).sum::<usize>()
                    + kept.blocks.iter().map(|b| b.1.len()).sum::<usize>()
            }
        }
    }
}

impl Road for Iso8608 {
    fn heights(&self, x: f64) -> [f64; 4] {
        match &self.grid {
            Grid::Whole(heights) => self.wheels(x, &mut heights.as_slice()),
            Grid::Blocks(blocks) => self.wheels(x, &mut self.reading(blocks)),
        }
    }

    fn heights_along(&self, speed: f64, dt: f64, first: usize, out: &mut [[f64; 4]]) {
        match &self.grid {
            Grid::Whole(heights) => {
                self.wheels_along(speed, dt, first, out, &mut heights.as_slice());
            }
            // What the blocks keep is locked once for the whole stretch, not at every step.
            Grid::Blocks(blocks) => {
                self.wheels_along(speed, dt, first, out, &mut self.reading(blocks));
            }
        }
    }

    fn max_wavenumber(&self) -> Option<f64> {
        Some(self.settings.n_max)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_generator_gives_splitmix64_s_published_outputs() {
        // The reference outputs of SplitMix64 seeded with 0 (Vigna's splitmix64.c).
        let mut rng = SplitMix64(0);
        let outputs = [rng.next(), rng.next(), rng.next(), rng.next()];
        assert_eq!(
            outputs,
            [
                0xe220a8397b1dcdaf,
                0x6e789e6aa1b965f4,
                0x06c45d188009454f,
                0xf88bb8a8724c81ec
            ]
        );
    }

    #[test]
    fn a_seeded_road_is_pinned_to_its_stored_heights() {
        // Heights of the class C road of seed 7 (defaults otherwise, 100 m, wheelbase 3.1 m) as
        // this implementation synthesised them when the test was written, bit for bit. A change
        // that moves any of them changes every seeded road a user has run: it must be a
        // deliberate, announced one, never an accident of a dependency or a platform.
        // The cosine synthesis only: the FFT's roads are the same to rounding, not bit for bit,
        // and `the_fft_is_the_direct_sum_of_its_cosines` holds them to their definition.
        let settings = Iso8608Settings {
            seed: 7,
            synthesis: Synthesis::Cosines,
            ..Iso8608Settings::default()
        };
        let road = Iso8608::new(settings, 3.1, 100.0).unwrap();
        let heights: Vec<[u64; 4]> = [0.0, 1.234, 10.0, 55.5, 99.9]
            .iter()
            .map(|&x| road.heights(x).map(f64::to_bits))
            .collect();
        assert_eq!(heights, GOLDEN);
    }

    #[test]
    fn the_fft_is_the_direct_sum_of_its_cosines() {
        // The transform against the sum it stands for, `Σ_k Z_k e^(2πi kj/N)` term by term at
        // 300 grid points (the angle reduced exactly, `kj mod N`), for both coherences: equal
        // within 1e-12 of the track's r.m.s. (the FFT's rounding grows as log N ulps of the
        // sum's terms; the direct sum's as √(terms) ulps; both far under it).
        for coherence in Coherence::ALL {
            let settings = Iso8608Settings {
                seed: 11,
                n_min: 0.1,
                n_max: 2.0,
                coherence,
                correlation: if coherence == Coherence::Constant {
                    0.4
                } else {
                    0.0
                },
                ..Iso8608Settings::default()
            };
            let dx = 1.0 / (20.0 * settings.n_max);
            let length = fft_length(&settings, dx, 1000) as usize;
            assert!(length as f64 * dx >= FFT_LONGEST_WAVES / settings.n_min);
            let (both, mixed) = fft_spectra(&settings, dx, length);
            let heights = fft_tracks(&settings, dx, length, length);
            let (right, left): (Vec<f64>, Vec<f64>) = heights.iter().map(|h| (h.re, h.im)).unzip();
            let rms = (right.iter().map(|h| h * h).sum::<f64>() / length as f64).sqrt();
            let terms = |spectrum: &[Complex<f64>]| -> Vec<(usize, _)> {
                spectrum
                    .iter()
                    .enumerate()
                    .filter(|(_, z)| z.norm_sqr() > 0.0)
                    .map(|(k, z)| (k, *z))
                    .collect()
            };
            let (both, mixed) = (terms(&both), mixed.map(|m| terms(&m)));
            assert!(both.len() >= 2 * 381, "{} cosines", both.len() / 2);
            let sum = |terms: &[(usize, Complex<f64>)], j: usize| {
                let (mut re, mut im) = (0.0, 0.0);
                for &(k, z) in terms {
                    let turn = ((k as u64 * j as u64) % length as u64) as f64 / length as f64;
                    let (sin, cos) = libm::sincos(TAU * turn);
                    re += z.re * cos - z.im * sin;
                    im += z.re * sin + z.im * cos;
                }
                (re, im)
            };
            let rho = settings.correlation;
            for j in (0..length).step_by(length / 300) {
                let (re, independent) = sum(&both, j);
                let im = match &mixed {
                    None => rho * re + (1.0 - rho * rho).sqrt() * independent,
                    Some(mixed) => sum(mixed, j).0,
                };
                assert!(
                    (right[j] - re).abs() <= 1e-12 * rms && (left[j] - im).abs() <= 1e-12 * rms,
                    "{coherence:?} at {j}: ({}, {}) against ({re}, {im})",
                    right[j],
                    left[j]
                );
            }
        }
    }

    #[test]
    fn the_fft_grid_is_a_product_of_small_primes_just_above_what_is_asked() {
        let settings = Iso8608Settings::default();
        let dx = 1.0 / (20.0 * settings.n_max);
        for points in [1, 7, 400_000, 400_001, 2_000_003, 19_999_999] {
            let length = fft_length(&settings, dx, points) as u64;
            let least = (points as f64).max(FFT_LONGEST_WAVES / settings.n_min / dx) as u64;
            let mut rest = length;
            for p in [2, 3, 5] {
                while rest.is_multiple_of(p) {
                    rest /= p;
                }
            }
            assert_eq!(rest, 1, "{length}");
            // 5-smooth numbers lie within 8 % of each other from 400 000 up.
            assert!(
                length >= least && (length as f64) <= 1.08 * least as f64,
                "{points}: {length}"
            );
        }
    }

    /// The stored heights of `a_seeded_road_is_pinned_to_its_stored_heights`.
    const GOLDEN: [[u64; 4]; 5] = [
        [
            0x0000000000000000,
            0x0000000000000000,
            0x0000000000000000,
            0x0000000000000000,
        ],
        [
            0xbf78abfed0ececb3,
            0x3f1d9cb21dfc73e8,
            0x0000000000000000,
            0x0000000000000000,
        ],
        [
            0x3f77aa23f14554b9,
            0xbf9665df37d7e73e,
            0xbf678d8304f3e2fe,
            0xbf991c072ed5e1ee,
        ],
        [
            0x3f84d8122d161fa0,
            0xbfad07c3427cd90a,
            0x3f965f34bc028826,
            0xbf9b4f2326c297d9,
        ],
        [
            0x3f9eb291074de120,
            0x3f7a2b21b888c104,
            0x3f995eff9a124330,
            0x3f880cd6d98c471a,
        ],
    ];
}
