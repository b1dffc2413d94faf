//! The equations of motion as the paper writes them, derived from the force elements, and the
//! model variants: the energy-consistent model and the paper's equations as printed.
//!
//! Lagrange's equation for coordinate `q_i` collects, from each element whose deflection `δ`
//! contains `q_i`, the term `(∂δ/∂q_i) · k · [δ]` and `(∂δ/∂q_i) · c · [δ̇]`; `∂δ/∂q_i` is that
//! term's sign and lever (`−a`, `+e`, `1`). That is the form of eq. 6-19.

use std::fmt;
use std::str::FromStr;

use super::coordinates::Coordinate;
use super::elements::{ForceElement, Lever};

/// Which set of equations the model follows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum ModelVariant {
    /// Lagrange's equations of the paper's energies (eq. 1-4): symmetric `K` and `C`.
    #[default]
    Energy,
    /// Eq. 6-19 as printed: the roll equation (eq. 11) leaves out the seat's lateral element
    /// (`docs/model.md`), so `K` and `C` are not symmetric. For comparison only.
    PaperPrinted,
}

impl ModelVariant {
    /// Every variant with its command-line name.
    pub const ALL: [(ModelVariant, &'static str); 2] = [
        (ModelVariant::Energy, "energy"),
        (ModelVariant::PaperPrinted, "paper-printed"),
    ];

    /// The command-line name.
    pub fn name(self) -> &'static str {
        ModelVariant::ALL
            .iter()
            .find(|(v, _)| *v == self)
            .map(|(_, n)| *n)
            .unwrap_or("energy")
    }

    /// Whether the paper's printed equations leave out this element's term in this row.
    fn omits(self, element: &ForceElement, row: Coordinate) -> bool {
        self == ModelVariant::PaperPrinted
            && element.stiffness_name() == "k_dy"
            && row == Coordinate::theta_cx
    }
}

impl fmt::Display for ModelVariant {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for ModelVariant {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        ModelVariant::ALL
            .iter()
            .find(|(_, name)| *name == s)
            .map(|(v, _)| *v)
            .ok_or_else(|| format!("unknown model `{s}`: use energy or paper-printed"))
    }
}

/// One term of an equation of motion: `sign · lever · coefficient · [δ]` (or `[δ̇]`).
#[derive(Clone, Debug, PartialEq)]
pub struct EquationTerm {
    /// +1 or −1: the sign of `∂δ/∂q_i`.
    pub sign: f64,
    /// The lever of `∂δ/∂q_i`, or `None` for 1.
    pub lever: Option<Lever>,
    /// The stiffness or damping parameter (`"k_w1z"`).
    pub coefficient: &'static str,
    /// The element whose deflection is in the bracket (index into the model's elements).
    pub element: usize,
    /// `true` for a damping term (the bracket holds rates).
    pub rate: bool,
}

/// The equation of motion of one coordinate.
#[derive(Clone, Debug, PartialEq)]
pub struct Equation {
    /// The coordinate whose equation this is.
    pub coordinate: Coordinate,
    /// The paper's equation number (6 to 19).
    pub number: usize,
    /// The inertia symbol (`m_c`, `I_cx`).
    pub inertia: &'static str,
    /// Stiffness terms in element order, then damping terms.
    pub terms: Vec<EquationTerm>,
}

/// The inertia symbol of each coordinate, as in eq. 1.
pub fn inertia_symbol(q: Coordinate) -> &'static str {
    use Coordinate::*;
    match q {
        r_dz | r_dy => "m_d",
        r_cz | r_cy => "m_c",
        theta_cy => "I_cy",
        theta_cx => "I_cx",
        _ => "m_w",
    }
}

/// The 14 equations of motion, in the order of eq. 5 (numbered 6 to 19), for a variant.
pub fn equations(elements: &[ForceElement], variant: ModelVariant) -> Vec<Equation> {
    Coordinate::ALL
        .iter()
        .map(|&q| {
            let mut stiffness = Vec::new();
            let mut damping = Vec::new();
            for (index, element) in elements.iter().enumerate() {
                if variant.omits(element, q) {
                    continue;
                }
                for term in element.terms().iter().filter(|t| t.coordinate == q) {
                    stiffness.push(EquationTerm {
                        sign: term.sign,
                        lever: term.lever,
                        coefficient: element.stiffness_name(),
                        element: index,
                        rate: false,
                    });
                    if let Some(name) = element.damping_name() {
                        damping.push(EquationTerm {
                            sign: term.sign,
                            lever: term.lever,
                            coefficient: name,
                            element: index,
                            rate: true,
                        });
                    }
                }
            }
            stiffness.extend(damping);
            Equation {
                coordinate: q,
                number: 6 + q.index(),
                inertia: inertia_symbol(q),
                terms: stiffness,
            }
        })
        .collect()
}

/// Terms of `a` that `b` does not have, equation by equation: `(equation of a, missing terms)`.
pub fn missing_terms<'a>(
    a: &'a [Equation],
    b: &[Equation],
) -> Vec<(&'a Equation, Vec<&'a EquationTerm>)> {
    a.iter()
        .zip(b)
        .filter_map(|(ea, eb)| {
            let missing: Vec<&EquationTerm> =
                ea.terms.iter().filter(|t| !eb.terms.contains(t)).collect();
            (!missing.is_empty()).then_some((ea, missing))
        })
        .collect()
}
