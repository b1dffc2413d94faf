//! Road profiles: the ISO 8608 synthesis against its PSD, its seeds and track correlation,
//! measured profiles against their samples, and single obstacles through the model.

mod common;

use std::f64::consts::PI;

use fullcar::analysis::ComfortSettings;
use fullcar::model::{Coordinate, FullCar};
use fullcar::numerics::{Method, RunSettings, simulate};
use std::sync::Arc;

use fullcar::road::{
    BumpSettings, Iso8608, Iso8608Settings, Measured, N0, Profile, Road, RoadClass, RoadSpec, Side,
    Synthesis,
};

/// In-place radix-2 FFT of `(re, im)`; the length must be a power of two.
fn fft(re: &mut [f64], im: &mut [f64]) {
    let n = re.len();
    let mut j = 0;
    for i in 1..n {
        let mut bit = n >> 1;
        while j & bit != 0 {
            j ^= bit;
            bit >>= 1;
        }
        j |= bit;
        if i < j {
            re.swap(i, j);
            im.swap(i, j);
        }
    }
    let mut len = 2;
    while len <= n {
        let angle = -2.0 * PI / len as f64;
        for start in (0..n).step_by(len) {
            for k in 0..len / 2 {
                let (s, c) = (angle * k as f64).sin_cos();
                let (a, b) = (start + k, start + k + len / 2);
                let (tr, ti) = (re[b] * c - im[b] * s, re[b] * s + im[b] * c);
                re[b] = re[a] - tr;
                im[b] = im[a] - ti;
                re[a] += tr;
                im[a] += ti;
            }
        }
        len <<= 1;
    }
}

/// One-sided PSD by Welch's method: Hann windows of `segment` points, half overlapping.
fn welch(x: &[f64], dx: f64, segment: usize) -> Vec<(f64, f64)> {
    let window: Vec<f64> = (0..segment)
        .map(|i| 0.5 - 0.5 * (2.0 * PI * i as f64 / segment as f64).cos())
        .collect();
    let power: f64 = window.iter().map(|w| w * w).sum();
    let mut psd = vec![0.0; segment / 2 + 1];
    let mut count = 0;
    let mut start = 0;
    while start + segment <= x.len() {
        let mut re: Vec<f64> = (0..segment).map(|i| x[start + i] * window[i]).collect();
        let mut im = vec![0.0; segment];
        fft(&mut re, &mut im);
        for (k, p) in psd.iter_mut().enumerate() {
            let scale = if k == 0 || k == segment / 2 { 1.0 } else { 2.0 };
            *p += scale * (re[k] * re[k] + im[k] * im[k]) * dx / power;
        }
        count += 1;
        start += segment / 2;
    }
    psd.iter()
        .enumerate()
        .map(|(k, p)| (k as f64 / (segment as f64 * dx), p / count as f64))
        .collect()
}

fn random_road(seed: u64, correlation: f64, n_min: f64, extent: f64) -> Iso8608 {
    random_band(seed, correlation, n_min, 10.0, extent)
}

fn random_band(seed: u64, correlation: f64, n_min: f64, n_max: f64, extent: f64) -> Iso8608 {
    let settings = Iso8608Settings {
        seed,
        correlation,
        n_min,
        n_max,
        ..Iso8608Settings::default()
    };
    Iso8608::new(settings, 3.1, extent).unwrap()
}

/// Welch's PSD of the right track of `road`, `samples` of it `dx` apart, against the class C
/// line octave by octave from 0.05 to 5 cycles/m: each octave's mean ratio within `tolerance`.
fn lies_on_the_class_line(road: &Iso8608, samples: usize, dx: f64, segment: usize, tolerance: f64) {
    let samples: Vec<f64> = (0..samples).map(|k| road.tracks(k as f64 * dx).0).collect();
    let psd = welch(&samples, dx, segment);
    let gd0 = RoadClass::C.gd_n0();
    let mut n = 0.05;
    while n < 5.0 {
        let band: Vec<&(f64, f64)> = psd
            .iter()
            .filter(|(f, _)| *f >= n && *f < 2.0 * n)
            .collect();
        let measured: f64 = band.iter().map(|(_, p)| p).sum::<f64>() / band.len() as f64;
        let line: f64 = band
            .iter()
            .map(|(f, _)| gd0 * (f / N0).powi(-2))
            .sum::<f64>()
            / band.len() as f64;
        let ratio = measured / line;
        eprintln!("octave from {n} cycles/m: PSD / class line = {ratio:.3}");
        assert!(
            (ratio - 1.0).abs() < tolerance,
            "octave from {n} cycles/m: PSD / class line = {ratio}"
        );
        n *= 2.0;
    }
}

#[test]
fn a_long_iso8608_profile_lies_on_its_class_line() {
    // The FFT road (the default): class C, 0.01-10 cycles/m, 6.4 km sampled every 2.5 cm in
    // 62 Welch segments of 205 m. The lowest octave (0.05-0.1) holds 10 periodogram values
    // of 62 segments each, so it scatters by about 1/√(10 × 62 / 2) ≈ 6 % (Hann segments half
    // overlapped), the others less; Hann leakage down the n⁻² slope biases the lowest octave
    // by under 1 % at this resolution (8 seeds measured: 0.96-1.03). 10 % bounds both.
    let fft = random_road(11, 0.0, 0.01, 6400.0);
    lies_on_the_class_line(&fft, 256_000, 0.025, 8192, 0.10);
    // The cosine synthesis, on the shorter road this test has always used (its synthesis is
    // O(points × cosines)): 1.6 km in 61 segments of 51 m; each octave averages ~100-10 000
    // periodogram values and scatters by a few per cent, and at this resolution Hann leakage
    // biases the lowest octave up by about 10 % (both syntheses, 8 seeds: 0.98-1.21). 15 %
    // bounds the seed this test runs.
    let settings = Iso8608Settings {
        seed: 11,
        synthesis: Synthesis::Cosines,
        ..Iso8608Settings::default()
    };
    let cosines = Iso8608::new(settings, 3.1, 1600.0).unwrap();
    lies_on_the_class_line(&cosines, 64_000, 0.025, 2048, 0.15);
}

#[test]
fn the_same_seed_gives_the_same_road_and_another_seed_another() {
    let (a, b, c) = (
        random_road(5, 0.3, 0.01, 200.0),
        random_road(5, 0.3, 0.01, 200.0),
        random_road(6, 0.3, 0.01, 200.0),
    );
    let mut differs = false;
    for k in 0..20_000 {
        let x = k as f64 * 0.01;
        let (ha, hb, hc) = (a.heights(x), b.heights(x), c.heights(x));
        assert_eq!(ha.map(f64::to_bits), hb.map(f64::to_bits), "at {x} m");
        differs |= ha != hc;
    }
    assert!(differs);
}

/// Sample correlation of the two tracks over `length` metres.
fn track_correlation(road: &Iso8608, length: f64) -> f64 {
    let samples: Vec<(f64, f64)> = (0..(length / 0.05) as usize)
        .map(|k| road.tracks(k as f64 * 0.05))
        .collect();
    let n = samples.len() as f64;
    let (mr, ml) = samples
        .iter()
        .fold((0.0, 0.0), |(a, b), (r, l)| (a + r / n, b + l / n));
    let (mut srl, mut srr, mut sll) = (0.0, 0.0, 0.0);
    for (r, l) in &samples {
        srl += (r - mr) * (l - ml);
        srr += (r - mr).powi(2);
        sll += (l - ml).powi(2);
    }
    srl / (srr * sll).sqrt()
}

#[test]
fn track_correlation_is_what_was_asked_for() {
    let same = random_road(2, 1.0, 0.1, 100.0);
    for k in 0..10_000 {
        let (r, l) = same.tracks(k as f64 * 0.01);
        assert_eq!(r, l, "correlation 1 gives identical tracks");
    }
    // From 0.1 cycles/m, 5 km hold 500 of the longest waves: the sample correlation of two
    // independent tracks scatters by about 1/√500 ≈ 0.05.
    // (The band stops at 1 cycle/m here to keep the synthesis quick; correlation does not
    // depend on the band.)
    // The road made block by block (blocks of 200 m here) as well as the FFT road.
    for blocks in [false, true] {
        for (asked, tolerance) in [(0.0, 0.12), (0.5, 0.12), (0.9, 0.06)] {
            let road = if blocks {
                blocks_road(3, asked, 0.1, 1.0)
            } else {
                random_band(3, asked, 0.1, 1.0, 5000.0)
            };
            let measured = track_correlation(&road, 5000.0);
            eprintln!("blocks {blocks}: correlation asked {asked}, measured {measured:.3}");
            assert!(
                (measured - asked).abs() < tolerance,
                "blocks {blocks}: asked {asked}, measured {measured}"
            );
        }
    }
}

#[test]
fn the_isotropic_coherence_correlates_long_waves_and_not_short_ones() {
    use fullcar::road::{Coherence, isotropic_correlation};
    let road = |seed: u64, n_min: f64, n_max: f64, coherence: Coherence| {
        let settings = Iso8608Settings {
            seed,
            n_min,
            n_max,
            coherence,
            ..Iso8608Settings::default()
        };
        Iso8608::new(settings, 3.1, 5000.0).unwrap()
    };
    // The right track is the constant generator's, bit for bit: only the left one is mixed.
    let (iso, constant) = (
        road(5, 0.05, 0.2, Coherence::Isotropic),
        road(5, 0.05, 0.2, Coherence::Constant),
    );
    for k in 0..1000 {
        let x = k as f64 * 0.37;
        assert_eq!(iso.tracks(x).0, constant.tracks(x).0);
    }
    // Over a band the tracks' correlation is ρ(n) weighted by the band's variance,
    // ∫ ρ(n) n⁻² dn / ∫ n⁻² dn (here by a fine midpoint rule in n). Four seeds of 5 km hold
    // about 4 × 5000 × 0.15 = 3000 independent wavelengths: their mean sample correlation
    // scatters by about 1/√3000 ≈ 0.02; tolerance 0.06.
    for (n_min, n_max) in [(0.05, 0.2), (0.5, 2.0)] {
        let (mut top, mut bottom) = (0.0, 0.0);
        let steps = 100_000;
        for k in 0..steps {
            let n = n_min + (k as f64 + 0.5) * (n_max - n_min) / steps as f64;
            top += isotropic_correlation(n, 1.5, 2.0) / (n * n);
            bottom += 1.0 / (n * n);
        }
        let expected = top / bottom;
        let measured: f64 = (0..4)
            .map(|seed| track_correlation(&road(seed, n_min, n_max, Coherence::Isotropic), 5000.0))
            .sum::<f64>()
            / 4.0;
        eprintln!("band {n_min}-{n_max}: correlation {measured:.3}, expected {expected:.3}");
        assert!(
            (measured - expected).abs() < 0.06,
            "band {n_min}-{n_max}: measured {measured}, expected {expected}"
        );
    }
}

#[test]
fn a_measured_profile_reproduces_its_samples_and_interpolates_between() {
    let distance = vec![10.0, 10.5, 11.0, 12.0];
    let right = vec![0.0, 0.02, -0.01, 0.0];
    let left = vec![0.0, 0.0, 0.03, 0.01];
    let profile = Profile::new(distance.clone(), right.clone(), left.clone()).unwrap();
    let road = Measured::new(Arc::new(profile), 3.1).unwrap();
    for i in 0..distance.len() {
        let h = road.heights(distance[i] - 10.0);
        assert_eq!((h[0], h[1]), (right[i], left[i]), "sample {i}");
        let rear = road.heights(distance[i] - 10.0 + 3.1);
        assert!(
            (rear[2] - right[i]).abs() < 1e-15 && (rear[3] - left[i]).abs() < 1e-15,
            "rear wheels one wheelbase later"
        );
    }
    assert!(
        (road.heights(0.25)[0] - 0.01).abs() < 1e-15,
        "halfway between 0 and 0.02"
    );
    assert!(Profile::new(vec![0.0], vec![0.0], vec![0.0]).is_err());
    assert!(Profile::new(vec![0.0, 0.0], vec![0.0; 2], vec![0.0; 2]).is_err());
    assert!(Profile::new(vec![0.0, 1.0], vec![0.0, f64::NAN], vec![0.0; 2]).is_err());
    assert!(
        Profile::new(vec![0.0, 1.0], vec![0.0], vec![0.0; 2]).is_err(),
        "tracks of another length"
    );
}

#[test]
fn a_bump_s_peak_response_is_linear_in_its_height() {
    let p = common::lopsided_params();
    let car = FullCar::new(&p).unwrap();
    let settings = RunSettings {
        speed: 8.0,
        duration: 3.0,
        dt: 0.001,
        method: Method::Exact,
    };
    let peak = |height: f64, side: Side| {
        let spec = RoadSpec::Bump(BumpSettings {
            height,
            side,
            ..BumpSettings::default()
        });
        let road = spec.build(&p.footprint(), 24.0).unwrap();
        let run = simulate(&car, road.as_ref(), &settings).unwrap();
        common::reference_summary(&car, &run, &ComfortSettings::default(), 1000)
            .peaks
            .unwrap()
    };
    let (small, large) = (peak(0.03, Side::Left), peak(0.09, Side::Left));
    for i in 0..14 {
        let (a, b) = (small.displacement[i], large.displacement[i]);
        assert!(
            (b - 3.0 * a).abs() <= 1e-12 * b.max(1e-300),
            "{}: {a} and {b}",
            Coordinate::ALL[i].name()
        );
    }
    assert!(
        small.displacement[Coordinate::theta_cx.index()] > 0.0,
        "a one-sided bump rolls the car"
    );
    let both = peak(0.03, Side::Both);
    assert!(
        both.displacement[Coordinate::theta_cx.index()]
            < small.displacement[Coordinate::theta_cx.index()]
    );
}

#[test]
fn a_class_c_road_grades_as_class_c_with_the_iri_its_psd_gives() {
    use fullcar::road::{displacement_psd, fit_class, iri};
    // On a road of slope PSD G_s = (2π n)² G_d (white for ISO 8608's w = 2), the golden car's
    // suspension rate is Gaussian with σ² = ∫ G_s |H(2π v n)|² sinc²(π n B) dn (H its
    // suspension's response to the road, written out here from its two equations; B the
    // 250 mm moving average), and the IRI is its mean rectified value √(2/π) σ over v (m/m).
    // Four 2 km roads: each mean scatters by a few per cent (a few hundred of the golden car's
    // correlation lengths), the mean of four by about 2 %: tolerance 6 %.
    let (k1, k2, c, mu) = (653.0, 63.3, 6.0, 0.15);
    let v = 80.0 / 3.6;
    let h = |omega: f64| {
        use nalgebra::Complex;
        let iw = Complex::new(0.0, omega);
        let spring = k2 + c * iw;
        let a11 = iw * iw + spring;
        let a22 = mu * iw * iw + spring + k1;
        let det = a11 * a22 - spring * spring;
        ((spring - a11) * k1 / det).norm()
    };
    let gd0 = RoadClass::C.gd_n0();
    let (lo, hi) = (0.01f64.ln(), 10f64.ln());
    let steps = 100_000;
    let variance: f64 = (0..steps)
        .map(|i| {
            let n = (lo + (i as f64 + 0.5) * (hi - lo) / steps as f64).exp();
            let x = PI * n * 0.25;
            let slope_psd = (2.0 * PI * N0).powi(2) * gd0;
            slope_psd * (h(2.0 * PI * v * n) * x.sin() / x).powi(2) * n * (hi - lo) / steps as f64
        })
        .sum();
    let expected = 1000.0 * (2.0 / PI).sqrt() * variance.sqrt();
    let dx = 0.01;
    let mut total = 0.0;
    for seed in 0..4 {
        let settings = Iso8608Settings {
            seed,
            ..Iso8608Settings::default()
        };
        let road = Iso8608::new(settings, 3.1, 2000.0).unwrap();
        let heights: Vec<f64> = (0..200_000).map(|k| road.tracks(k as f64 * dx).0).collect();
        total += iri(&heights, dx).unwrap() / 4.0;
        let fit = fit_class(&displacement_psd(&heights, dx, 1 << 14), 0.0, 10.0).unwrap();
        assert_eq!(fit.class, RoadClass::C, "seed {seed}: {fit:?}");
        assert!((fit.waviness - 2.0).abs() < 0.15, "seed {seed}: {fit:?}");
    }
    eprintln!("IRI of class C: {total:.3} m/km, from its PSD {expected:.3}");
    assert!(
        (total / expected - 1.0).abs() < 0.06,
        "{total} against {expected}"
    );
}

/// A road made block by block (`synthesis = blocks`).
fn blocks_road(seed: u64, correlation: f64, n_min: f64, n_max: f64) -> Iso8608 {
    let settings = Iso8608Settings {
        seed,
        correlation,
        n_min,
        n_max,
        synthesis: Synthesis::Blocks,
        ..Iso8608Settings::default()
    };
    // The extent does not matter: the road is made as far as it is read.
    Iso8608::new(settings, 3.1, 0.0).unwrap()
}

#[test]
fn a_road_made_block_by_block_lies_on_its_class_line() {
    // As the FFT road's test: 6.4 km (3 blocks' periods of 2 km and a little, 7 segments and
    // their cross-fades) every 2.5 cm, 62 Welch segments of 205 m, each octave within 10 %.
    // The cross-fade smooths the PSD over one wavenumber step of a block (1/2 km), far finer
    // than Welch's 1/205 m, so the octaves scatter as the FFT road's do.
    let road = blocks_road(11, 0.0, 0.01, 10.0);
    lies_on_the_class_line(&road, 256_000, 0.025, 8192, 0.10);
}

#[test]
fn a_road_made_block_by_block_has_the_same_variance_all_along_its_segments() {
    // Short blocks (n_min = 0.5 cycles/m: a block's period 40 m, segments of 20 m) over 20 km:
    // 1000 segments. The variance of the right track is that of a block, the sum of its
    // cosines' A² / 2 = Gd(n) Δn over the wavenumbers k / 40 m of the band (3.6 % above
    // ∫ Gd dn, the lines starting at n_min itself), at every point: each quarter of a segment's
    // length (where the two blocks' weights are sin² and cos² of different angles) must hold
    // it. Without the weights' squares summing to one it would swing by a factor of two along
    // a segment. About 20 km × 0.5 = 10 000 independent long waves give each quarter's sample
    // variance a scatter of about √(2 / 2500) ≈ 3 %; tolerance 10 %.
    let (n_min, n_max) = (0.5, 2.0);
    let road = blocks_road(4, 0.0, n_min, n_max);
    let period = 40.0;
    let expected: f64 = ((n_min * period).ceil() as usize..=(n_max * period).floor() as usize)
        .map(|k| RoadClass::C.gd_n0() * (k as f64 / period / N0).powi(-2) / period)
        .sum();
    let segment = 20.0;
    // Each quarter's sum, sum of squares and count.
    let mut quarters = [(0.0, 0.0, 0usize); 4];
    let step = 0.025;
    for k in 0..(20_000.0 / step) as usize {
        let x = k as f64 * step;
        let quarter = ((((x % segment) / segment) * 4.0) as usize).min(3);
        let r = road.tracks(x).0;
        let q = &mut quarters[quarter];
        (q.0, q.1, q.2) = (q.0 + r, q.1 + r * r, q.2 + 1);
    }
    // The track starts at zero (its first point is taken from every point): a constant shift,
    // which the sample variance about the mean leaves out.
    assert_eq!(road.tracks(0.0).0, 0.0);
    for (q, (sum, squares, count)) in quarters.iter().enumerate() {
        let mean = sum / *count as f64;
        let variance = squares / *count as f64 - mean * mean;
        eprintln!(
            "quarter {q}: variance / its lines' sum = {:.3}",
            variance / expected
        );
        assert!(
            (variance / expected - 1.0).abs() < 0.10,
            "quarter {q}: variance {variance}, expected {expected}"
        );
    }
}

#[test]
fn a_road_made_block_by_block_is_the_same_however_it_is_read_and_holds_a_few_blocks() {
    // Blocks of 40 m (segments of 20 m, 800 points at n_max = 2).
    let (n_min, n_max) = (0.5, 2.0);
    let forward = blocks_road(9, 0.3, n_min, n_max);
    let points = |x: f64| (x / (1.0 / (20.0 * n_max))) as usize;
    // One run reading 2 km in order holds four segments and the last two blocks made,
    // whatever the length.
    let along: Vec<[f64; 4]> = (0..20_000)
        .map(|k| forward.heights(k as f64 * 0.1))
        .collect();
    let held = forward.held_points();
    eprintln!("one run over 2 km holds {held} points");
    assert!(
        held <= points(4.0 * 20.0 + 2.0 * 40.0),
        "{held} points held"
    );
    // Read backwards, and by two runs far apart at once (as a sweep's runs at two speeds), the
    // same road, bit for bit: what is kept is only a cache.
    let backward = blocks_road(9, 0.3, n_min, n_max);
    for k in (0..20_000).rev() {
        assert_eq!(
            backward.heights(k as f64 * 0.1),
            along[k],
            "at {} m",
            k as f64 * 0.1
        );
    }
    let spread = blocks_road(9, 0.3, n_min, n_max);
    for k in 0..10_000 {
        let (slow, fast) = (k, 2 * k);
        assert_eq!(spread.heights(slow as f64 * 0.1), along[slow]);
        assert_eq!(spread.heights(fast as f64 * 0.1), along[fast]);
    }
    // Those two runs were 1 km (50 segments) apart at the end: each segment the slow run read
    // had been let go by then, until the cache had grown to keep what both read.
    let held = spread.held_points();
    eprintln!("two runs 1 km apart hold {held} points");
    assert!(held >= points(25.0 * 20.0), "{held} points held");
    let other = blocks_road(10, 0.3, n_min, n_max);
    assert_ne!(
        other.heights(50.0),
        along[500],
        "another seed, another road"
    );
}

#[test]
fn a_road_too_long_to_hold_is_refused_with_the_way_to_make_it() {
    // 200 km at the default band is 40 million grid points, past the 25 million an FFT road
    // holds: the error names the synthesis that makes it, which does.
    let settings = Iso8608Settings::default();
    let error = Iso8608::new(settings, 3.1, 200_000.0).unwrap_err();
    assert!(error.to_string().contains("synthesis = blocks"), "{error}");
    let blocks = Iso8608Settings {
        synthesis: Synthesis::Blocks,
        ..settings
    };
    let road = Iso8608::new(blocks, 3.1, 200_000.0).unwrap();
    assert!(road.heights(199_000.0).iter().all(|h| h.is_finite()));
}
