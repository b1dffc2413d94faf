//! The paper's findings in words: what each claims, what the paper and we have, the tolerance.
//! The numbers are the analysis layer's ([`fullcar::analysis::findings`]).

use fullcar::analysis::{Claim, Finding, Tolerance};

/// Where the paper shows it and what it says.
pub fn claim_text(claim: Claim) -> (&'static str, &'static str) {
    match claim {
        Claim::SeatAccelerationLight => (
            "Fig. 3c",
            "seat vertical acceleration peaks near 18 m/s² at m_c = 500 kg",
        ),
        Claim::SeatAccelerationHeavy => (
            "Fig. 3c",
            "seat vertical acceleration peaks near 6 m/s² at m_c = 3000 kg",
        ),
        Claim::SeatAccelerationFalls => (
            "Fig. 3c",
            "from 500 to 3000 kg the seat's vertical acceleration falls about 3 times",
        ),
        Claim::BodyAccelerationFalls => (
            "Fig. 4c",
            "the body's vertical acceleration also falls about 3 times with mass",
        ),
        Claim::SeatSettlesLight => (
            "Fig. 3a",
            "at 500 kg the seat's vertical motion has died out after about 60 m",
        ),
        Claim::SeatSettlesHeavy => ("Fig. 3a", "at 3000 kg it needs more than 120 m"),
        Claim::SeatLateralUnchanged => (
            "Fig. 3b",
            "the seat's lateral displacement hardly changes with mass",
        ),
        Claim::BodyLateralFalls => (
            "Fig. 4b",
            "the body's lateral response falls as the mass rises",
        ),
        Claim::SeatVerticalPeakSpeed => {
            ("Fig. 5", "the seat's vertical response peaks near 10 m/s")
        }
        Claim::SeatLateralPeakSpeed => ("Fig. 5", "the seat's lateral response peaks near 9 m/s"),
        Claim::RollPeakSpeed => ("Fig. 7", "roll peaks near 10 m/s"),
        Claim::PitchPeakSpeed => ("Fig. 7", "pitch peaks near 20 m/s"),
        Claim::BodyAccelerationRises => (
            "Fig. 6c",
            "the body's vertical acceleration rises again above about 27 m/s",
        ),
        Claim::SeatAboveIsoLevel => (
            "Fig. 5c",
            "the seat's peak vertical acceleration exceeds ISO 2631's 0.49 m/s² at every speed",
        ),
        Claim::BodyAboveIsoLevel => (
            "Fig. 6c",
            "the body's peak vertical acceleration exceeds ISO 2631's 0.49 m/s² at every speed",
        ),
    }
}

/// The paper's value, as its text or figure gives it.
pub fn paper_text(finding: &Finding) -> String {
    let reference = finding.checks.first().map_or(f64::NAN, |c| c.reference);
    match finding.claim {
        Claim::SeatAccelerationLight | Claim::SeatAccelerationHeavy => {
            format!("≈ {reference} m/s²")
        }
        Claim::SeatAccelerationFalls | Claim::BodyAccelerationFalls => format!("≈ {reference}×"),
        Claim::SeatSettlesLight => format!("≈ {reference} m"),
        Claim::SeatSettlesHeavy => format!("> {reference} m"),
        Claim::SeatLateralUnchanged => "almost unchanged".into(),
        Claim::BodyLateralFalls => "falls with mass".into(),
        Claim::SeatVerticalPeakSpeed
        | Claim::SeatLateralPeakSpeed
        | Claim::RollPeakSpeed
        | Claim::PitchPeakSpeed => format!("≈ {reference} m/s"),
        Claim::BodyAccelerationRises => format!("minimum ≈ {reference} m/s, rising after"),
        Claim::SeatAboveIsoLevel | Claim::BodyAboveIsoLevel => format!("> {reference} m/s²"),
    }
}

/// What we computed, with the numbers that explain it.
pub fn computed_text(finding: &Finding) -> String {
    let value = |i: usize| finding.checks.get(i).map_or(f64::NAN, |c| c.value);
    let detail = |i: usize| finding.details.get(i).copied().unwrap_or(f64::NAN);
    let settled = |distance: f64, length: f64| {
        if distance.is_finite() {
            format!("{distance:.1} m")
        } else {
            format!("not by the end of the run ({length:.0} m)")
        }
    };
    match finding.claim {
        Claim::SeatAccelerationLight | Claim::SeatAccelerationHeavy => {
            format!("{:.2} m/s²", value(0))
        }
        Claim::SeatAccelerationFalls => format!("{:.2}×", value(0)),
        Claim::BodyAccelerationFalls => format!(
            "{:.2}× ({:.2} → {:.2} m/s²)",
            value(0),
            detail(0),
            detail(1)
        ),
        Claim::SeatSettlesLight => format!(
            "{} (|r_dz| below 2 % of its peak)",
            settled(value(0), detail(0))
        ),
        Claim::SeatSettlesHeavy => settled(value(0), detail(0)),
        Claim::SeatLateralUnchanged => format!(
            "peaks {:.2}–{:.2} mm, spread {:.1} %",
            detail(0) * 1e3,
            detail(1) * 1e3,
            value(0) * 100.0
        ),
        Claim::BodyLateralFalls => format!(
            "peaks {} mm",
            finding
                .details
                .iter()
                .map(|x| format!("{:.3}", x * 1e3))
                .collect::<Vec<_>>()
                .join(", ")
        ),
        Claim::SeatVerticalPeakSpeed
        | Claim::SeatLateralPeakSpeed
        | Claim::RollPeakSpeed
        | Claim::PitchPeakSpeed => format!(
            "displacement {} m/s, acceleration {} m/s",
            value(0),
            value(1)
        ),
        Claim::BodyAccelerationRises => format!(
            "minimum {:.2} m/s² at {} m/s, {:.2} m/s² at {} m/s",
            detail(0),
            value(0),
            detail(2),
            detail(1)
        ),
        Claim::SeatAboveIsoLevel | Claim::BodyAboveIsoLevel => {
            format!("lowest {:.2} m/s² (at {} m/s)", value(0), detail(0))
        }
    }
}

/// The tolerance within which the two are taken to agree, and why.
pub fn tolerance_text(claim: Claim) -> &'static str {
    match claim {
        Claim::SeatAccelerationLight | Claim::SeatAccelerationHeavy => {
            "±20 %: read off the paper's figure"
        }
        Claim::SeatAccelerationFalls | Claim::BodyAccelerationFalls => {
            "±20 %: a ratio of two figure readings"
        }
        Claim::SeatSettlesLight => "±20 m: 'died out' read by eye",
        Claim::SeatSettlesHeavy => "the same 2 % band; agreement means not settled before 120 m",
        Claim::SeatLateralUnchanged => "spread below 15 % of the largest",
        Claim::BodyLateralFalls => "strictly falling over 500, 1000, 2000, 3000 kg",
        Claim::SeatVerticalPeakSpeed
        | Claim::SeatLateralPeakSpeed
        | Claim::RollPeakSpeed
        | Claim::PitchPeakSpeed => "±2 m/s: read off a broad peak",
        Claim::BodyAccelerationRises => {
            "minimum within ±5 m/s of 27 and the end of the range above it"
        }
        Claim::SeatAboveIsoLevel | Claim::BodyAboveIsoLevel => "none: a threshold",
    }
}

/// The unit a claim's checks are in, and the factor to show them in it.
fn check_unit(claim: Claim) -> (&'static str, f64) {
    match claim {
        Claim::SeatAccelerationLight | Claim::SeatAccelerationHeavy => ("m/s²", 1.0),
        Claim::SeatAccelerationFalls | Claim::BodyAccelerationFalls => ("", 1.0),
        Claim::SeatSettlesLight | Claim::SeatSettlesHeavy => ("m", 1.0),
        Claim::SeatLateralUnchanged => ("points of spread", 100.0),
        Claim::BodyLateralFalls => ("in the ratio", 1.0),
        Claim::SeatVerticalPeakSpeed
        | Claim::SeatLateralPeakSpeed
        | Claim::RollPeakSpeed
        | Claim::PitchPeakSpeed
        | Claim::BodyAccelerationRises => ("m/s", 1.0),
        Claim::SeatAboveIsoLevel | Claim::BodyAboveIsoLevel => ("m/s²", 1.0),
    }
}

/// How far inside (or outside) its tolerance a finding is: its tightest check's margin, in
/// the tolerance's terms.
pub fn margin_text(f: &Finding) -> String {
    let Some(check) = f
        .checks
        .iter()
        .min_by(|a, b| a.margin().total_cmp(&b.margin()))
    else {
        return "—".into();
    };
    let margin = check.margin();
    if margin == f64::INFINITY {
        return "unbounded (not settled by the run's end)".into();
    }
    let side = if check.passes() {
        "inside by"
    } else {
        "outside by"
    };
    let (unit, factor) = check_unit(f.claim);
    let amount = crate::output::clean(fullcar::significant(margin.abs() * factor, 3));
    match check.tolerance {
        Tolerance::Relative(r) => format!(
            "{side} {} % (of ±{} %)",
            crate::output::clean(fullcar::significant(margin.abs() * 100.0, 3)),
            crate::output::clean(r * 100.0)
        ),
        Tolerance::Absolute(a) => {
            format!(
                "{side} {amount} {unit} (of ±{} {unit})",
                crate::output::clean(a)
            )
        }
        Tolerance::Above | Tolerance::Below => format!("{side} {amount} {unit}"),
    }
    .replace("  ", " ")
}
