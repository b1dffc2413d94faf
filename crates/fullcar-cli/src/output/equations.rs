//! The equations of motion written out in the paper's form, as Markdown or LaTeX.

use std::fmt::Write as _;

use fullcar::model::{
    Coordinate, Equation, EquationTerm, ForceElement, ModelVariant, equations, missing_terms,
};

/// How the equations are written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EquationFormat {
    /// Unicode in indented code lines: `m_c r̈_cz − k_dz [r_dz − r_cz + e θ_cy − f θ_cx] … = 0`.
    Markdown,
    /// LaTeX `align*` rows.
    Latex,
}

/// The order of a time derivative in a symbol.
#[derive(Clone, Copy, PartialEq)]
enum Dots {
    None,
    One,
    Two,
}

/// A coordinate's symbol with its dots: `θ̇_cy` or `\dot{\theta}_{cy}`.
fn coordinate(q: Coordinate, dots: Dots, format: EquationFormat) -> String {
    let name = q.name();
    let (base, subscript) = name
        .split_once('_')
        .expect("coordinate names have a subscript");
    match format {
        EquationFormat::Markdown => {
            let base = if base == "theta" { "θ" } else { base };
            let mark = match dots {
                Dots::None => "",
                Dots::One => "\u{307}",
                Dots::Two => "\u{308}",
            };
            format!("{base}{mark}_{subscript}")
        }
        EquationFormat::Latex => {
            let base = if base == "theta" { "\\theta" } else { base };
            let base = match dots {
                Dots::None => base.to_string(),
                Dots::One => format!("\\dot{{{base}}}"),
                Dots::Two => format!("\\ddot{{{base}}}"),
            };
            format!("{base}_{{{subscript}}}")
        }
    }
}

/// A parameter's symbol: `k_w1z` or `k_{w1z}`.
fn symbol(name: &str, format: EquationFormat) -> String {
    match (format, name.split_once('_')) {
        (EquationFormat::Latex, Some((base, subscript))) => format!("{base}_{{{subscript}}}"),
        _ => name.to_string(),
    }
}

fn sign(positive: bool, first: bool, format: EquationFormat) -> &'static str {
    match (positive, first, format) {
        (true, true, _) => "",
        (false, true, EquationFormat::Markdown) => "−",
        (false, true, EquationFormat::Latex) => "-",
        (true, false, _) => " + ",
        (false, false, EquationFormat::Markdown) => " − ",
        (false, false, EquationFormat::Latex) => " - ",
    }
}

/// The deflection of an element (or its rate) in brackets.
fn bracket(element: &ForceElement, rate: bool, format: EquationFormat) -> String {
    let dots = if rate { Dots::One } else { Dots::None };
    let mut text = String::new();
    for (k, term) in element.terms().iter().enumerate() {
        text.push_str(sign(term.sign > 0.0, k == 0, format));
        if let Some(lever) = term.lever {
            text.push_str(&symbol(lever.name(), format));
            text.push_str(if format == EquationFormat::Latex {
                "\\,"
            } else {
                " "
            });
        }
        text.push_str(&coordinate(term.coordinate, dots, format));
    }
    if let Some(wheel) = element.road() {
        let road = format!("r_{}", wheel + 1);
        let road = match (format, rate) {
            (EquationFormat::Markdown, false) => road,
            (EquationFormat::Markdown, true) => format!("r\u{307}_{}", wheel + 1),
            (EquationFormat::Latex, false) => format!("r_{{{}}}", wheel + 1),
            (EquationFormat::Latex, true) => format!("\\dot{{r}}_{{{}}}", wheel + 1),
        };
        text.push_str(sign(false, false, format));
        text.push_str(&road);
    }
    match format {
        EquationFormat::Markdown => format!("[{text}]"),
        EquationFormat::Latex => format!("\\left[ {text} \\right]"),
    }
}

fn term(t: &EquationTerm, elements: &[ForceElement], format: EquationFormat) -> String {
    let mut text = String::from(sign(t.sign > 0.0, false, format));
    text.push_str(&symbol(t.coefficient, format));
    text.push(' ');
    if let Some(lever) = t.lever {
        text.push_str(&symbol(lever.name(), format));
        text.push(' ');
    }
    if let Some(element) = elements.get(t.element) {
        text.push_str(&bracket(element, t.rate, format));
    }
    text
}

/// One equation on one line: `m_c r̈_cz − k_dz [...] + ... = 0`.
pub fn equation_line(
    equation: &Equation,
    elements: &[ForceElement],
    format: EquationFormat,
) -> String {
    let head = format!(
        "{} {}",
        symbol(equation.inertia, format),
        coordinate(equation.coordinate, Dots::Two, format)
    );
    let terms: Vec<String> = equation
        .terms
        .iter()
        .map(|t| term(t, elements, format))
        .collect();
    match format {
        EquationFormat::Markdown => head + &terms.concat() + " = 0",
        // Two terms a line, continued under the first, so that an equation of ten terms fits a
        // page: `m_c r̈_cz & − k_dz […] + … \\ &\quad + … = 0`.
        EquationFormat::Latex => {
            let lines: Vec<String> = terms.chunks(2).map(|c| c.concat()).collect();
            let mut text = format!("{head} &{}", lines.first().cloned().unwrap_or_default());
            for line in lines.iter().skip(1) {
                text.push_str(" \\\\\n  &\\quad");
                text.push_str(line);
            }
            text + " = 0"
        }
    }
}

/// All 14 equations of a variant, with a heading per equation; with `compare_paper`, followed
/// by the terms that the equations as printed (eq. 6-19) leave out.
pub fn equations_document(
    elements: &[ForceElement],
    variant: ModelVariant,
    format: EquationFormat,
    compare_paper: bool,
) -> String {
    let set = equations(elements, variant);
    let mut out = String::new();
    match format {
        EquationFormat::Markdown => {
            let _ = writeln!(
                out,
                "# Equations of motion of the 14-DOF full car (model `{variant}`)\n\n\
                 Written out from the force elements by Lagrange's equation. A dot above a \
                 symbol is a time derivative; all quantities in SI units. These are the linear \
                 model's equations, tyres in contact: unilateral tyres, stops and damper curves \
                 add to an element's force a piecewise-linear correction ψ of its deflection or \
                 rate (docs/model.md).\n"
            );
            for equation in &set {
                let _ = writeln!(
                    out,
                    "({}) {}, `{}`:\n\n    {}\n",
                    equation.number,
                    equation.coordinate.motion(),
                    equation.coordinate.name(),
                    equation_line(equation, elements, format)
                );
            }
        }
        EquationFormat::Latex => {
            let _ = writeln!(
                out,
                "% Equations of motion of the 14-DOF full car (model {variant}): the linear model, tyres in contact"
            );
            let _ = writeln!(out, "\\begin{{align*}}");
            for (k, equation) in set.iter().enumerate() {
                let end = if k + 1 < set.len() { " \\\\" } else { "" };
                let _ = writeln!(
                    out,
                    "{} \\tag{{{}}}{end}",
                    equation_line(equation, elements, format),
                    equation.number
                );
            }
            let _ = writeln!(out, "\\end{{align*}}");
        }
    }
    if compare_paper {
        let printed = equations(elements, ModelVariant::PaperPrinted);
        let energy = equations(elements, ModelVariant::Energy);
        let comment = if format == EquationFormat::Latex {
            "% "
        } else {
            ""
        };
        let heading = if format == EquationFormat::Latex {
            "%\n% "
        } else {
            "\n## "
        };
        let _ = writeln!(
            out,
            "{heading}Where eq. 6-19 as printed differ from the energy-consistent equations\n{comment}"
        );
        let differences = missing_terms(&energy, &printed);
        if differences.is_empty() {
            let _ = writeln!(out, "{comment}- nowhere");
        }
        for (equation, terms) in differences {
            let missing: String = terms.iter().map(|t| term(t, elements, format)).collect();
            let _ = writeln!(
                out,
                "{comment}- eq. {} ({}): the printed equation leaves out{}",
                equation.number,
                equation.coordinate.name(),
                missing
            );
        }
    }
    out
}
