//! The printed equations of motion, parsed back from `equations_document`'s Markdown, give the
//! model's `K`, `C` and `F`; the `paper-printed` variant is eq. 6-19 as typed from the paper.

mod common;

use fullcar::model::{Coordinate, FullCar, ModelVariant, N_DOF, N_WHEELS, Params};
use fullcar_cli::output::{EquationFormat, equations_document};
use nalgebra::SMatrix;

struct Parsed {
    k: SMatrix<f64, N_DOF, N_DOF>,
    c: SMatrix<f64, N_DOF, N_DOF>,
    f: SMatrix<f64, N_DOF, N_WHEELS>,
    inertia: Vec<String>,
}

/// Splits `a + b − c` into signed items at depth zero of the brackets.
fn signed_items(text: &str) -> Vec<(f64, String)> {
    let mut items = Vec::new();
    let mut depth = 0;
    let mut sign = 1.0;
    let mut current = String::new();
    let chars: Vec<char> = text.chars().collect();
    let mut i = 0;
    while i < chars.len() {
        let ch = chars[i];
        match ch {
            '[' => depth += 1,
            ']' => depth -= 1,
            _ => {}
        }
        let at_operator = depth == 0
            && (ch == '+' || ch == '−')
            && (i == 0 || chars[i - 1] == ' ')
            && chars.get(i + 1).is_none_or(|c| *c == ' ');
        if at_operator {
            if !current.trim().is_empty() {
                items.push((sign, current.trim().to_string()));
            }
            current.clear();
            sign = if ch == '+' { 1.0 } else { -1.0 };
        } else {
            current.push(ch);
        }
        i += 1;
    }
    if !current.trim().is_empty() {
        items.push((sign, current.trim().to_string()));
    }
    items
}

/// A symbol without its dots: (`theta_cy`, number of dots).
fn undotted(symbol: &str) -> (String, usize) {
    let dots = symbol
        .chars()
        .filter(|c| *c == '\u{307}' || *c == '\u{308}')
        .map(|c| if c == '\u{307}' { 1 } else { 2 })
        .sum();
    let plain: String = symbol
        .chars()
        .filter(|c| *c != '\u{307}' && *c != '\u{308}')
        .collect();
    let plain = plain.replace("ṙ", "r").replace('θ', "theta");
    (plain, dots)
}

fn coordinate(name: &str) -> Option<Coordinate> {
    Coordinate::ALL.iter().copied().find(|q| q.name() == name)
}

fn parse(document: &str, p: &Params) -> Parsed {
    let value = |name: &str| {
        p.get(name)
            .unwrap_or_else(|| panic!("unknown symbol {name}"))
    };
    let mut parsed = Parsed {
        k: SMatrix::zeros(),
        c: SMatrix::zeros(),
        f: SMatrix::zeros(),
        inertia: Vec::new(),
    };
    let lines: Vec<&str> = document.lines().filter(|l| l.starts_with("    ")).collect();
    assert_eq!(lines.len(), N_DOF, "one equation line per coordinate");
    for line in lines {
        let body = line.trim().strip_suffix(" = 0").expect("ends in = 0");
        let mut items = signed_items(body).into_iter();
        let (_, head) = items.next().unwrap();
        let (inertia, accelerated) = head.split_once(' ').unwrap();
        let (name, dots) = undotted(accelerated);
        assert_eq!(dots, 2, "{head}");
        let row = coordinate(&name).unwrap().index();
        parsed.inertia.push(inertia.to_string());
        for (sign, item) in items {
            let (outside, bracket) = item.split_once('[').unwrap();
            let bracket = bracket.strip_suffix(']').unwrap();
            let mut words = outside.split_whitespace();
            let coefficient = value(words.next().unwrap());
            let lever = words.next().map_or(1.0, value);
            let factor = sign * lever * coefficient;
            for (inner_sign, inner) in signed_items(bracket) {
                let (inner_lever, symbol) = match inner.split_once(' ') {
                    Some((l, s)) => (value(l), s.to_string()),
                    None => (1.0, inner.clone()),
                };
                let (name, dots) = undotted(&symbol);
                let weight = factor * inner_sign * inner_lever;
                if let Some(q) = coordinate(&name) {
                    let target = if dots == 1 {
                        &mut parsed.c
                    } else {
                        &mut parsed.k
                    };
                    target[(row, q.index())] += weight;
                } else {
                    let wheel: usize = name.strip_prefix("r_").unwrap().parse().unwrap();
                    if dots == 0 {
                        parsed.f[(row, wheel - 1)] -= weight;
                    }
                }
            }
        }
    }
    parsed
}

fn check(variant: ModelVariant) {
    let p = common::lopsided_params();
    let car = FullCar::with_variant(&p, variant).unwrap();
    let document = equations_document(car.elements(), variant, EquationFormat::Markdown, false);
    let parsed = parse(&document, &p);
    let scale = car.stiffness().abs().max();
    assert!(
        (parsed.k - car.stiffness()).abs().max() < 1e-12 * scale,
        "K from the printed {variant} equations"
    );
    assert!(
        (parsed.c - car.damping()).abs().max() < 1e-12 * car.damping().abs().max(),
        "C"
    );
    assert!(
        (parsed.f - car.road_input()).abs().max() < 1e-12 * scale,
        "F"
    );
    for (q, inertia) in Coordinate::ALL.iter().zip(&parsed.inertia) {
        assert_eq!(
            car.mass()[q.index()],
            p.get(inertia).unwrap(),
            "{}",
            q.name()
        );
    }
}

#[test]
fn the_printed_energy_equations_parse_back_to_the_model() {
    check(ModelVariant::Energy);
}

#[test]
fn the_printed_paper_variant_parses_back_to_its_own_matrices() {
    check(ModelVariant::PaperPrinted);
}

#[test]
fn the_paper_printed_variant_is_eq_6_to_19_as_typed_from_the_paper() {
    let p = common::lopsided_params();
    let car = FullCar::with_variant(&p, ModelVariant::PaperPrinted).unwrap();
    let k = common::printed_matrix(&p, false);
    let c = common::printed_matrix(&p, true);
    assert!((car.stiffness() - k).abs().max() < 1e-9);
    assert!((car.damping() - c).abs().max() < 1e-9);
    assert!(
        (car.stiffness() - car.stiffness().transpose()).abs().max() > 1.0,
        "not symmetric"
    );
}

#[test]
fn comparing_with_the_paper_names_only_the_roll_equation() {
    let car = FullCar::new(&Params::default()).unwrap();
    let document = equations_document(
        car.elements(),
        ModelVariant::Energy,
        EquationFormat::Markdown,
        true,
    );
    let differences: Vec<&str> = document
        .lines()
        .filter(|l| l.starts_with("- eq."))
        .collect();
    assert_eq!(differences.len(), 1, "{differences:?}");
    assert!(
        differences[0].starts_with("- eq. 11 (theta_cx)"),
        "{}",
        differences[0]
    );
    assert!(
        differences[0].contains("+ k_dy h [r_dy − r_cy + h θ_cx]"),
        "{}",
        differences[0]
    );
    let rate = "+ c_dy h [r\u{307}_dy − r\u{307}_cy + h \u{3b8}\u{307}_cx]";
    assert!(differences[0].contains(rate), "{}", differences[0]);
    let latex = equations_document(
        car.elements(),
        ModelVariant::Energy,
        EquationFormat::Latex,
        false,
    );
    assert_eq!(latex.matches("\\tag{").count(), 14);
    assert!(latex.contains("I_{cx} \\ddot{\\theta}_{cx}"));
}
