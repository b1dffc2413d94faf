//! `summary.md` of `fullcar reproduce`: the paper's findings beside ours, and the assumptions
//! in force. Formatting only: every number comes from the analysis.

use std::fmt::Write as _;

use fullcar::analysis::{
    CREST_LIMIT, ClaimCheck, MassStudy, PeakExplanation, STUDY_DURATION, STUDY_MASSES, STUDY_SPEED,
    STUDY_SPEEDS, SpeedStudy, Study, StudySettings, UnilateralStudy, comfort_band,
};
use fullcar::model::{Coordinate, ModelVariant, PARAMETERS, Params};

use super::findings::{cell, contrast_markdown, counts_text, ledger_markdown};
use super::metrics_out::nonlinear_parts;

/// Where a summary came from: the command that made it and the car it ran.
#[derive(Clone, Debug, Default)]
pub struct Provenance {
    /// The command line, as typed.
    pub command: String,
    /// The car's parameters as `fullcar params` prints them (hashed into the summary).
    pub parameters: String,
}

/// A file of the results and what it holds.
#[derive(Clone, Debug)]
pub struct ResultFile {
    /// Its name in the results directory.
    pub name: String,
    /// What it holds, in words.
    pub description: String,
}

/// FNV-1a, 64 bits: a short fingerprint of the parameters, to tell two summaries' cars apart.
fn fingerprint(text: &str) -> u64 {
    text.bytes().fold(0xcbf2_9ce4_8422_2325, |hash, byte| {
        (hash ^ u64::from(byte)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// The summary as Markdown.
#[allow(clippy::too_many_arguments)]
pub fn summary_markdown(
    ledger: &[ClaimCheck],
    explanations: &[PeakExplanation],
    mass: &MassStudy,
    speed: &SpeedStudy,
    settings: &StudySettings,
    unilateral: Option<&UnilateralStudy>,
    scaled: Option<(&MassStudy, &[ClaimCheck])>,
    files: &[ResultFile],
    provenance: &Provenance,
) -> String {
    let mut md = String::new();
    let p = &settings.params;
    let _ = writeln!(md, "# Reproduction of the paper's studies\n");
    let _ = writeln!(
        md,
        "The studies of M. Eroğlu, *Investigation of Lateral and Vertical Dynamic Responses of a \
         Full Car Model Exposed to Sine Road Input*, Sakarya University Journal of Science \
         (SAUJS), computed by fullcar {} from the 14-DOF model assembled from the paper's energy \
         functions. Of the paper's **{} claims** (every statement of its results, §3, and \
         conclusions, §4, split into checkable parts), **{}** as written. Each is listed below \
         with the paper's sentence, the rule, its tolerance and why, and the verdict's reason; \
         `findings.json` holds the same ledger for programs.\n",
        env!("CARGO_PKG_VERSION"),
        ledger.len(),
        counts_text(ledger)
    );
    let _ = writeln!(
        md,
        "- Command: `{}`\n- Car: parameters fingerprint `{:016x}` (FNV-1a of the car as \
         `fullcar params` prints it; the changes from Table 1 are under Assumptions)\n",
        provenance.command.replace('`', "'"),
        fingerprint(&provenance.parameters)
    );
    let _ = writeln!(md, "## The paper's claims, checked\n");
    let _ = writeln!(
        md,
        "The rules: a value or ratio read off a figure within ±20 %; a peak's speed within \
         ±2 m/s; a trend over every point of the stated range, a move against it counting once \
         it exceeds 5 % of the running extreme (*partly* when the curve still ends on the \
         stated side, with the stretches against it named); similar curves, each over its own \
         largest value, within 0.2 everywhere. The mass study changes `m_c` alone and keeps \
         `I_cy = {} kg·m²` and `I_cx = {} kg·m²` at Table 1 at every mass{}.",
        p.I_cy,
        p.I_cx,
        if scaled.is_some() {
            " (the mass study with the radii of gyration kept is below)"
        } else {
            "; `fullcar reproduce --scale-inertia` also runs it with the radii of gyration kept"
        }
    );
    ledger_markdown(&mut md, ledger);
    if let Some((scaled_mass, scaled_ledger)) = scaled {
        let _ = writeln!(
            md,
            "\n## The mass study with the radii of gyration kept (beyond the paper)\n"
        );
        let cars: Vec<String> = scaled_mass
            .cars
            .iter()
            .map(|c| format!("{} kg: I_cy = {}, I_cx = {} kg·m²", c.m_c, c.I_cy, c.I_cx))
            .collect();
        let mass_only: Vec<ClaimCheck> = scaled_ledger
            .iter()
            .filter(|c| c.study == Study::Mass)
            .cloned()
            .collect();
        let _ = writeln!(
            md,
            "The paper changes `m_c` alone. Here `I_cx` and `I_cy` scale with it, as a bigger \
             body of the same shape would have them ({}). Of the {} claims on the mass study, \
             {} this way:\n",
            cars.join("; "),
            mass_only.len(),
            counts_text(&mass_only)
        );
        contrast_markdown(
            &mut md,
            ledger,
            scaled_ledger,
            ("Table 1 inertias", "radii kept"),
            &|c| c.study == Study::Mass,
        );
    }
    let _ = writeln!(md, "\n## Which mode makes each peak of the speed sweep\n");
    let _ = writeln!(
        md,
        "The sine road of half-wavelength λ meets a mode of damped frequency f_d head on at \
         v = 2 λ f_d. For each response, the lightly damped mode (ζ < 0.5) nearest its largest \
         peak (`fullcar modes` lists them all):\n"
    );
    let _ = writeln!(
        md,
        "| response | largest peak at | mode | f_d | ζ | v = 2λf_d |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|");
    for e in explanations {
        let _ = writeln!(
            md,
            "| `{}` | {} m/s | {} | {:.3} Hz | {:.3} | {:.1} m/s |",
            e.response.name(),
            e.peak_speed,
            e.mode,
            e.frequency_hz,
            e.damping_ratio,
            e.mode_speed
        );
    }
    let _ = writeln!(
        md,
        "\n## Comfort and road holding of the paper's runs (beyond the paper)\n"
    );
    let _ = writeln!(
        md,
        "ISO 2631-1 frequency-weighted seat accelerations (Wk vertical, Wd lateral), seat-surface \
         comfort factors k_z = {}, k_y = {}; dynamic tyre load `k_r (r − r_wz)` against the static \
         load from the model under gravity. The mass study, 20 m/s for 6.25 s:\n",
        settings.comfort.k_z, settings.comfort.k_y
    );
    let _ = writeln!(
        md,
        "| m_c | a_wz | a_wy | a_v | Annex C | MTVV z | VDV z | crest z | worst unloading | first to leave the road |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|---|---|---|---|");
    for (m_c, summary) in mass.masses.iter().zip(&mass.summaries) {
        let (Some(c), Some(r)) = (&summary.comfort, &summary.road_holding) else {
            continue;
        };
        let (worst_wheel, unloading) =
            r.unloading_ratio
                .iter()
                .copied()
                .enumerate()
                .fold(
                    (0, 0.0),
                    |best, (w, u)| if u > best.1 { (w, u) } else { best },
                );
        let leaves = match r.leaves_road {
            Some((w, t)) => format!("**yes**: wheel {} at {t:.3} s", w + 1),
            None => "no".to_string(),
        };
        let crest = if c.seat_z.crest > CREST_LIMIT {
            format!("**{:.1}** (> 9)", c.seat_z.crest)
        } else {
            format!("{:.1}", c.seat_z.crest)
        };
        let _ = writeln!(
            md,
            "| {m_c} kg | {:.3} m/s² | {:.3} m/s² | {:.3} m/s² | {} | {:.3} m/s² | {:.3} m/s^1.75 | {crest} | {:.0} % (wheel {}) | {leaves} |",
            c.seat_z.rms,
            c.seat_y.rms,
            c.a_v,
            comfort_band(c.a_v),
            c.seat_z.mtvv,
            c.seat_z.vdv,
            unloading * 100.0,
            worst_wheel + 1
        );
    }
    let _ = writeln!(
        md,
        "\nFigure 8(a) draws the same values against speed over the Annex C bands. Each is the \
         r.m.s. over the run's fixed {STUDY_DURATION} s, while the 25 m of sine pass in 25/v s: \
         a fast run's transient is averaged over more quiet time, so a_w shrinks with speed for \
         that reason as well as for the car's; it is not the stationary comfort of a long road."
    );
    let leaving: Vec<f64> = speed
        .speeds
        .iter()
        .zip(&speed.summaries)
        .filter(|(_, s)| s.road_holding.is_some_and(|r| r.leaves_road.is_some()))
        .map(|(v, _)| *v)
        .collect();
    let _ = match (leaving.first(), leaving.last()) {
        (Some(lo), Some(hi)) => writeln!(
            md,
            "\nIn the speed sweep ({} kg), a wheel leaves the road at {} of {} speeds, between {lo} and {hi} m/s: \
             there the linear model, which lets a tyre pull on the road, no longer holds.",
            settings.params.m_c,
            leaving.len(),
            speed.speeds.len()
        ),
        _ => writeln!(
            md,
            "\nIn the speed sweep ({} kg), no wheel leaves the road.",
            settings.params.m_c
        ),
    };
    match unilateral {
        Some(unilateral) => unilateral_section(&mut md, ledger, speed, unilateral),
        None => {
            let _ = writeln!(
                md,
                "\n## When the tyres may leave the road\n\nNot computed: the unilateral model \
                 is stepped exactly between events, and this reproduction used the `{}` method.",
                settings.method
            );
        }
    }
    let _ = writeln!(md, "\n## Assumptions in force\n");
    let _ = writeln!(
        md,
        "- `h = {} m`, the seat lateral spring's roll lever, is not in Table 1: our assumption.",
        p.h
    );
    let _ = writeln!(
        md,
        "- Mass study: only `m_c` changes ({}); the inertias stay at `I_cy = {} kg·m²`, \
         `I_cx = {} kg·m²` (the paper does not say they change). {} m/s for {} s.",
        STUDY_MASSES.map(|m| format!("{m} kg")).join(", "),
        p.I_cy,
        p.I_cx,
        STUDY_SPEED,
        STUDY_DURATION
    );
    let (from, to, step) = STUDY_SPEEDS;
    let _ = writeln!(
        md,
        "- Speed sweep: {from} to {to} m/s by {step}; every run lasts {STUDY_DURATION} s (the \
         time is kept, not the distance), so a slow run sees less road than a fast one."
    );
    let _ = writeln!(
        md,
        "- Method `{}`, `dt = {} s`; the road is sampled every step and linear in between.",
        settings.method, settings.dt
    );
    let _ = match settings.variant {
        ModelVariant::Energy => writeln!(
            md,
            "- Model `energy`: the roll equation is the energy-consistent one, eq. 11 plus the \
             seat's lateral element, `k_dy·h·[r_dy − r_cy + h·θ_cx]` and its damping term."
        ),
        ModelVariant::PaperPrinted => writeln!(
            md,
            "- Model `paper-printed`: eq. 6-19 as printed, whose roll equation leaves out the \
             seat's lateral element; not energy-consistent, for comparison only."
        ),
    };
    let road = &settings.road;
    let lags = road.lags(p.a + p.b);
    let road_text: Vec<String> = [
        ("amplitude", road.amplitude),
        ("lambda", road.lambda),
        ("length", road.length),
    ]
    .into_iter()
    .chain(["s_1", "s_2", "s_3", "s_4"].into_iter().zip(lags))
    .map(|(name, value)| format!("{name} = {} m", super::clean(value)))
    .collect();
    let _ = writeln!(md, "- Road (eq. 20): {}.", road_text.join(", "));
    let changed = changed_parameters(p);
    if changed.is_empty() {
        let _ = writeln!(md, "- All other parameters: Table 1.");
    } else {
        let _ = writeln!(md, "- Changed from Table 1: {}.", changed.join(", "));
    }
    let _ = writeln!(
        md,
        "- The ISO 2631 level of {} m/s² is the paper's quotation, drawn on the linear \
         acceleration panels of Figures 5 and 6 for comparison; it is not a frequency-weighted \
         ISO 2631-1 assessment.",
        fullcar::analysis::ISO_2631_LEVEL
    );
    let _ = writeln!(md, "\n## Files\n");
    let _ = writeln!(md, "| file | what |\n|---|---|");
    for file in files {
        let _ = writeln!(md, "| `{}` | {} |", file.name, cell(&file.description));
    }
    // Each figure shown, as a reader of this file on a forge or in an editor sees it.
    for file in files.iter().filter(|f| f.name.ends_with(".png")) {
        let _ = writeln!(md, "\n![{}]({})", file.description, file.name);
    }
    md
}

/// The section on the unilateral model: the findings in both models, the airborne time of each
/// wheel in the mass study, and where in the speed sweep the models part.
fn unilateral_section(
    md: &mut String,
    linear: &[ClaimCheck],
    speed: &SpeedStudy,
    contrast: &UnilateralStudy,
) {
    let _ = writeln!(
        md,
        "\n## When the tyres may leave the road (beyond the paper)\n"
    );
    let extra = nonlinear_parts(&contrast.settings.nonlinear);
    let _ = writeln!(
        md,
        "The paper's tyres are linear springs that pull the wheel down to the road when its load \
         would go negative. Here the same studies are run again with {}: a tyre's force is \
         `max(0, W + k_r (r − r_wz))`, so a wheel leaves the road, flies under gravity and its \
         suspension, and lands. Figure 9 sets the peaks of both models side by side. The \
         paper's claims, with the same rules: {} with unilateral tyres (with linear ones, {}). \
         Where a verdict changes:\n",
        extra.join(", "),
        counts_text(&contrast.ledger),
        counts_text(linear)
    );
    let changed = |c: &ClaimCheck| {
        contrast
            .ledger
            .iter()
            .find(|u| u.id == c.id)
            .is_some_and(|u| u.verdict != c.verdict)
    };
    contrast_markdown(
        md,
        linear,
        &contrast.ledger,
        ("linear tyres", "unilateral tyres"),
        &changed,
    );
    let _ = writeln!(md);
    let _ = writeln!(
        md,
        "How long each wheel is airborne in the mass study's runs ({STUDY_SPEED} m/s, \
         {STUDY_DURATION} s), and how many times it leaves the road; events count every \
         lift-off and landing (and stop or damper switch):\n"
    );
    let _ = writeln!(
        md,
        "| m_c | wheel 1 | wheel 2 | wheel 3 | wheel 4 | events |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|");
    for (m_c, summary) in contrast.mass.masses.iter().zip(&contrast.mass.summaries) {
        let Some(r) = &summary.road_holding else {
            continue;
        };
        let cells: Vec<String> = (0..4)
            .map(|w| match r.lift_offs[w] {
                0.0 => "on the road".to_string(),
                1.0 => format!("{:.3} s (once)", r.airborne[w]),
                n => format!("{:.3} s ({n} times)", r.airborne[w]),
            })
            .collect();
        let _ = writeln!(
            md,
            "| {m_c} kg | {} | {} |",
            cells.join(" | "),
            summary.events
        );
    }
    let lifting_speeds = contrast
        .speed
        .summaries
        .iter()
        .filter(|s| {
            s.road_holding
                .is_some_and(|r| r.lift_offs.iter().any(|&n| n > 0.0))
        })
        .count();
    // Where the two sweeps part: the largest relative difference of each figure's peaks.
    let events: usize = contrast.speed.summaries.iter().map(|s| s.events).sum();
    let _ = writeln!(
        md,
        "\nIn the speed sweep ({} kg), a wheel leaves the road at {lifting_speeds} of {} speeds \
         ({events} events in all). Where the peaks part most:\n",
        contrast.settings.params.m_c,
        contrast.speed.speeds.len()
    );
    let _ = writeln!(
        md,
        "| response | largest difference | at | linear tyres | unilateral tyres |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|");
    let (linear_peaks, unilateral_peaks) = (speed.peaks(), contrast.speed.peaks());
    for (name, q, acceleration) in [
        ("passenger vertical acceleration", Coordinate::r_dz, true),
        ("body vertical acceleration", Coordinate::r_cz, true),
        ("roll angle", Coordinate::theta_cx, false),
        ("pitch angle", Coordinate::theta_cy, false),
    ] {
        let i = q.index();
        let pick = |p: &fullcar::analysis::Peaks| {
            if acceleration {
                p.acceleration[i]
            } else {
                p.displacement[i]
            }
        };
        let (mut worst, mut at, mut pair) = (0.0, speed.speeds[0], (0.0, 0.0));
        for ((v, l), u) in speed
            .speeds
            .iter()
            .zip(&linear_peaks)
            .zip(&unilateral_peaks)
        {
            let (a, b) = (pick(l), pick(u));
            let difference = (b / a - 1.0).abs();
            if difference > worst {
                (worst, at, pair) = (difference, *v, (a, b));
            }
        }
        // Angles in degrees, as the figures draw them.
        let (unit, factor) = match (acceleration, q.unit()) {
            (true, unit) => (format!("{unit}/s²"), 1.0),
            (false, "rad") => ("°".to_string(), 180.0 / std::f64::consts::PI),
            (false, unit) => (unit.to_string(), 1.0),
        };
        let _ = writeln!(
            md,
            "| {name} | {:.1} % | {at} m/s | {} {unit} | {} {unit} |",
            worst * 100.0,
            significant(pair.0 * factor, 4),
            significant(pair.1 * factor, 4)
        );
    }
}

/// `x` to `digits` significant digits, in fixed notation: `significant(0.0123456, 3)` is
/// `0.0123`.
fn significant(x: f64, digits: i32) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let decimals = (digits - 1 - x.abs().log10().floor() as i32).max(0) as usize;
    format!("{x:.decimals$}")
}

/// `name = value` for every parameter that differs from Table 1's default.
fn changed_parameters(p: &Params) -> Vec<String> {
    let defaults = Params::default();
    PARAMETERS
        .iter()
        .filter(|info| p.get(info.name) != defaults.get(info.name))
        .map(|info| {
            format!(
                "`{} = {} {}`",
                info.name,
                p.get(info.name).unwrap_or(f64::NAN),
                info.kind.unit()
            )
        })
        .collect()
}
