//! The ledger of the paper's claims in words and as `findings.json`. The claims, rules,
//! values and verdicts are the analysis layer's ([`fullcar::analysis::ledger`]); here they are
//! laid out.

use std::fmt::Write as _;

use fullcar::analysis::{ClaimCheck, Margin, Study, Verdict, verdict_counts};
use serde_json::{Value, json};

/// `H hold, P hold in part, F do not` for a ledger.
pub fn counts_text(claims: &[ClaimCheck]) -> String {
    let [holds, partly, fails] = verdict_counts(claims);
    format!("{holds} hold, {partly} hold in part, {fails} do not")
}

/// The verdict as a table cell.
pub fn verdict_cell(verdict: Verdict) -> &'static str {
    match verdict {
        Verdict::Holds => "holds",
        Verdict::Partly => "**partly**",
        Verdict::Fails => "**fails**",
    }
}

/// A margin in words: the amount against the paper's value or rule, then the tolerance.
pub fn margin_text(margin: Option<&Margin>) -> String {
    let Some(m) = margin else {
        return "—".into();
    };
    let amount = if m.amount.is_finite() {
        crate::output::clean(fullcar::significant(m.amount, 3))
    } else {
        "unbounded".into()
    };
    let unit = match m.unit {
        "" | "×" => String::new(),
        unit => format!(" {unit}"),
    };
    let amount = if m.unit == "×" {
        format!("×{amount}")
    } else {
        format!("{amount}{unit}")
    };
    format!("{} {amount} ({})", m.measure, m.limit)
}

/// One claim as JSON: `id`, `quote`, `verdict`, `values`, `reason` and the rest of its entry.
/// A value that is unbounded (not settled by the run's end) is `null`.
pub fn claim_json(c: &ClaimCheck) -> Value {
    let number = |x: f64| if x.is_finite() { json!(x) } else { Value::Null };
    json!({
        "id": c.id,
        "section": c.section,
        "figure": c.figure,
        "quote": c.quote,
        "study": match c.study { Study::Mass => "mass", Study::Speed => "speed" },
        "compared": c.compared,
        "rule": c.rule,
        "tolerance": c.tolerance,
        "values": c.values.iter().map(|q| json!({
            "name": q.name,
            "value": number(q.value),
            "unit": q.unit,
        })).collect::<Vec<_>>(),
        "margin": c.margin.as_ref().map(|m| json!({
            "measure": m.measure,
            "amount": number(m.amount),
            "unit": m.unit,
            "limit": m.limit,
        })),
        "verdict": c.verdict.word(),
        "reason": c.reason,
    })
}

/// A ledger as JSON: its counts and its claims.
pub fn ledger_json(claims: &[ClaimCheck]) -> Value {
    let [holds, partly, fails] = verdict_counts(claims);
    json!({
        "counts": { "claims": claims.len(), "holds": holds, "partly": partly, "fails": fails },
        "claims": claims.iter().map(claim_json).collect::<Vec<_>>(),
    })
}

/// `findings.json`: the ledger with the paper's linear tyres, and with unilateral ones and with
/// the inertias scaled when they were run.
pub fn findings_json(
    linear: &[ClaimCheck],
    unilateral: Option<&[ClaimCheck]>,
    scaled_inertia: Option<&[ClaimCheck]>,
    command: &str,
) -> String {
    let mut document = json!({
        "paper": "M. Eroğlu, Investigation of Lateral and Vertical Dynamic Responses of a Full \
                  Car Model Exposed to Sine Road Input, Sakarya University Journal of Science",
        "fullcar": env!("CARGO_PKG_VERSION"),
        "command": command,
        "linear": ledger_json(linear),
    });
    if let Some(u) = unilateral {
        document["unilateral"] = ledger_json(u);
    }
    if let Some(s) = scaled_inertia {
        document["scaled_inertia"] = ledger_json(s);
    }
    let mut text = serde_json::to_string_pretty(&document).unwrap_or_default();
    text.push('\n');
    text
}

/// Text for a Markdown table cell: a `|` would end the cell, so it is escaped.
pub(super) fn cell(text: &str) -> String {
    text.replace('|', "\\|")
}

fn section_name(section: &str) -> &'static str {
    match section {
        "3.1" => "§3.1 Effect of car mass",
        "3.2" => "§3.2 Effect of variable car velocity",
        _ => "§4 Conclusion",
    }
}

/// The ledger in Markdown: the claims grouped under the paper's sentences, in its order.
pub fn ledger_markdown(md: &mut String, claims: &[ClaimCheck]) {
    let mut section = "";
    let mut quote = "";
    for c in claims {
        if c.section != section {
            section = c.section;
            let _ = writeln!(md, "\n### {}\n", section_name(section));
            quote = "";
        }
        if c.quote != quote {
            quote = c.quote;
            let _ = writeln!(md, "\n> {quote}\n");
            let _ = writeln!(
                md,
                "| claim | fig. | compared, rule | tolerance | margin | verdict | why |"
            );
            let _ = writeln!(md, "|---|---|---|---|---|---|---|");
        }
        let _ = writeln!(
            md,
            "| `{}` | {} | {}: {} | {} | {} | {} | {} |",
            c.id,
            c.figure,
            cell(&c.compared),
            cell(&c.rule),
            cell(&c.tolerance),
            cell(&margin_text(c.margin.as_ref())),
            verdict_cell(c.verdict),
            cell(&c.reason)
        );
    }
}

/// Two ledgers side by side (the same claims in the same order): verdicts and the second's
/// reasons where its verdict differs.
pub fn contrast_markdown(
    md: &mut String,
    first: &[ClaimCheck],
    second: &[ClaimCheck],
    names: (&str, &str),
    keep: &dyn Fn(&ClaimCheck) -> bool,
) {
    let _ = writeln!(
        md,
        "| claim | fig. | {} | {} | why ({}) |",
        names.0, names.1, names.1
    );
    let _ = writeln!(md, "|---|---|---|---|---|");
    for (a, b) in first.iter().zip(second).filter(|(a, _)| keep(a)) {
        let why = if a.verdict == b.verdict {
            "as before".to_string()
        } else {
            cell(&b.reason)
        };
        let _ = writeln!(
            md,
            "| `{}` | {} | {} | {} | {why} |",
            b.id,
            b.figure,
            verdict_cell(a.verdict),
            verdict_cell(b.verdict)
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_margin_reads_as_the_difference_then_the_tolerance() {
        let m = Margin {
            measure: "differs by",
            amount: 0.08 / 18.0 * 100.0,
            unit: "%",
            limit: "±20 %".into(),
        };
        assert_eq!(margin_text(Some(&m)), "differs by 0.444 % (±20 %)");
        let m = Margin {
            measure: "off by",
            amount: 0.5,
            unit: "m/s",
            limit: "±2 m/s".into(),
        };
        assert_eq!(margin_text(Some(&m)), "off by 0.5 m/s (±2 m/s)");
        let m = Margin {
            measure: "lowest value minus the level",
            amount: 0.397,
            unit: "m/s²",
            limit: "above 0".into(),
        };
        assert_eq!(
            margin_text(Some(&m)),
            "lowest value minus the level 0.397 m/s² (above 0)"
        );
    }
}
