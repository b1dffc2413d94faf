//! Lowering to piecewise-linear elements: each of the car's elements beyond the linear model
//! is a law `f(s)` of one scalar `s`: a deflection `δ = gᵀq − r` of one of the paper's
//! elements, or its rate `δ̇`. The model writes it as the linear law the paper's element already
//! has plus a correction `ψ(s) = f(s) − f_linear(s)`, a continuous piecewise-linear function
//! that is zero where the element behaves as in the paper. Between the breakpoints of `ψ` the
//! car is a linear system with a constant force; the numerics step each such system exactly.

use nalgebra::SVector;

use super::dampers::table_law;
use super::{Contact, DamperLaw, Nonlinear, SemiActive};
use crate::model::FullCar;
use crate::model::coordinates::{N_DOF, N_WHEELS};

/// What a nonlinear element is, for its outputs and its events.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ElementKind {
    /// The unilateral tyre of a wheel (0-based): segment 1 is in the air.
    Tyre(usize),
    /// The stops of a corner: segment 0 on the bump stop, 1 free, 2 on the rebound stop.
    Stop(usize),
    /// The damper of a corner, by its velocity segments.
    Damper(usize),
    /// A switching plane of a corner's semi-active damper (the deflection rate, or the force
    /// asked for against the least or the most the valve gives): it exerts no force, its
    /// segment chooses the damper's law.
    Switch(usize),
}

/// Whether a law reads its element's deflection or the deflection's rate.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LawVariable {
    /// `δ = gᵀq − r`, m.
    Deflection,
    /// `δ̇ = gᵀq̇ − ṙ`, m/s.
    Rate,
}

/// A continuous piecewise-linear function: linear between `breakpoints` (increasing), with
/// `slopes[k]` on segment `k` (below breakpoint `k`; the last slope beyond the last breakpoint)
/// and `values[k]` at breakpoint `k`.
#[derive(Clone, Debug, PartialEq)]
pub struct PiecewiseLinear {
    breakpoints: Vec<f64>,
    slopes: Vec<f64>,
    /// Each segment's intercept, as [`PiecewiseLinear::affine`] gives it (computed once: the
    /// laws are evaluated for every run at every sample).
    intercepts: Vec<f64>,
}

impl PiecewiseLinear {
    /// From breakpoints (strictly increasing, finite), the slopes of the segments (one more
    /// than the breakpoints) and the value at the first breakpoint (the rest follow by
    /// continuity). Returns `None` if they do not fit together.
    pub fn new(breakpoints: Vec<f64>, slopes: Vec<f64>, first_value: f64) -> Option<Self> {
        if slopes.len() != breakpoints.len() + 1
            || breakpoints
                .windows(2)
                .any(|w| w[0].partial_cmp(&w[1]) != Some(std::cmp::Ordering::Less))
            || !breakpoints.iter().chain(&slopes).all(|x| x.is_finite())
            || !first_value.is_finite()
        {
            return None;
        }
        let mut values = Vec::with_capacity(breakpoints.len());
        let mut value = first_value;
        for (k, b) in breakpoints.iter().enumerate() {
            if k > 0 {
                value += slopes[k] * (b - breakpoints[k - 1]);
            }
            values.push(value);
        }
        let intercepts = (0..slopes.len())
            .map(|k| {
                // Anchored at the segment's upper breakpoint, or its lower one for the last.
                let anchor = k.min(breakpoints.len().saturating_sub(1));
                match (breakpoints.get(anchor), values.get(anchor)) {
                    (Some(b), Some(v)) => v - slopes[k] * b,
                    _ => first_value,
                }
            })
            .collect();
        Some(Self {
            breakpoints,
            slopes,
            intercepts,
        })
    }

    /// The breakpoints.
    pub fn breakpoints(&self) -> &[f64] {
        &self.breakpoints
    }

    /// Number of segments.
    pub fn segments(&self) -> usize {
        self.slopes.len()
    }

    /// The segment holding `s`: `k` with `b_{k−1} ≤ s < b_k` (a breakpoint belongs to the
    /// segment above it).
    pub fn segment(&self, s: f64) -> usize {
        self.breakpoints.partition_point(|&b| b <= s)
    }

    /// The bounds `[lo, hi)` of segment `k`: the breakpoints either side of it, infinite past
    /// the first and the last.
    pub fn segment_bounds(&self, k: usize) -> (f64, f64) {
        let lo = match k {
            0 => f64::NEG_INFINITY,
            k => self
                .breakpoints
                .get(k - 1)
                .copied()
                .unwrap_or(f64::INFINITY),
        };
        let hi = self.breakpoints.get(k).copied().unwrap_or(f64::INFINITY);
        (lo, hi)
    }

    /// The law on segment `k` as `(slope, intercept)`: `ψ = slope·s + intercept`.
    pub fn affine(&self, k: usize) -> (f64, f64) {
        let k = k.min(self.slopes.len() - 1);
        (self.slopes[k], self.intercepts[k])
    }

    /// Whether `ψ` is zero on every segment (a switch's law: it chooses, and exerts nothing).
    pub fn is_zero(&self) -> bool {
        self.slopes
            .iter()
            .chain(&self.intercepts)
            .all(|&x| x == 0.0)
    }

    /// `ψ(s)`.
    pub fn value(&self, s: f64) -> f64 {
        let (slope, intercept) = self.affine(self.segment(s));
        slope * s + intercept
    }
}

/// One nonlinear element of the car: its law `ψ(s)` on a variable of one of the paper's force
/// elements, whose generalised force is `−g ψ`.
#[derive(Clone, Debug, PartialEq)]
pub struct NonlinearElement {
    /// What it is.
    pub kind: ElementKind,
    /// The paper's element whose deflection it reads (index into [`FullCar::elements`]).
    pub element: usize,
    /// Whether `s` is the deflection or its rate.
    pub variable: LawVariable,
    /// `ψ(s)`, N.
    pub law: PiecewiseLinear,
    /// The segment of the paper's behaviour (`ψ = 0` there).
    pub linear_segment: usize,
    /// The direction `g` of its generalised force over the coordinates.
    pub g: SVector<f64, N_DOF>,
    /// The wheel whose road height enters the deflection, for tyres.
    pub road: Option<usize>,
    /// The direction of the velocities its variable reads, when not `g` (a semi-active
    /// damper's force asked for, read from the body's or the wheel's velocity).
    pub reads: Option<SVector<f64, N_DOF>>,
    /// For a semi-active damper: the switches whose segments choose its law.
    pub gate: Option<Gate>,
    /// `τ`, s: the variable reads `δ + τ δ̇` (a damped unilateral tyre, whose spring and damper
    /// lift together: `τ = c_r / k_r`, so that `k (δ + τ δ̇)` is their force); 0 otherwise.
    pub rate_weight: f64,
}

/// What makes a law switch with other elements' segments: a semi-active damper's.
#[derive(Clone, Debug, PartialEq)]
pub struct Gate {
    /// The switching elements, indices into the car's nonlinear elements; each has two
    /// segments.
    pub switches: Vec<usize>,
    /// The law for each combination of the switches' segments, `Σ segment_j 2^j`; they share
    /// their breakpoints.
    pub laws: Vec<PiecewiseLinear>,
}

impl Gate {
    /// The law when the switches are on `segments` (one per switch, in order).
    pub fn law(&self, segments: impl Iterator<Item = usize>) -> Option<&PiecewiseLinear> {
        let code = segments
            .enumerate()
            .map(|(j, k)| k.min(1) << j)
            .sum::<usize>();
        self.laws.get(code)
    }
}

impl Nonlinear {
    /// The car's nonlinear elements, for a car assembled from the paper's elements and its
    /// static tyre loads `W` (N). Stops of zero stiffness and linear dampers have none; a
    /// linear contact has none.
    pub fn elements(&self, car: &FullCar, static_loads: &[f64; N_WHEELS]) -> Vec<NonlinearElement> {
        let index = |name: &str| {
            car.elements()
                .iter()
                .position(|e| e.stiffness_name() == name)
        };
        let mut out = Vec::new();
        for (wheel, &load) in static_loads.iter().enumerate() {
            let n = wheel + 1;
            let Some(tyre) = index(&format!("k_r{n}")) else {
                continue;
            };
            if self.contact == Contact::Unilateral {
                // f(δ) = min(k δ, W): the linear spring until the wheel lifts at δ = W / k.
                // ψ = f − k δ = 0, then −k (δ − W/k). A damped tyre's spring and damper lift
                // together, when their force k δ + c δ̇ reaches W: the same law on δ + (c/k) δ̇.
                let paper = &car.elements()[tyre];
                let k = paper.stiffness();
                let lift = load / k;
                if let Some(law) = PiecewiseLinear::new(vec![lift], vec![0.0, -k], 0.0)
                    && lift.is_finite()
                {
                    let mut element = self.element(
                        car,
                        ElementKind::Tyre(wheel),
                        tyre,
                        LawVariable::Deflection,
                        law,
                        0,
                    );
                    element.rate_weight = paper.damping() / k;
                    out.push(element);
                }
            }
        }
        for corner in 0..N_WHEELS {
            let n = corner + 1;
            let Some(suspension) = index(&format!("k_w{n}z")) else {
                continue;
            };
            // Engaged below −jounce (compression) and above +rebound (extension), or where the
            // table pushes; free on the segment that holds static equilibrium.
            if let Some(law) = self.stops[corner].law() {
                let free = self.stops[corner].free_segment();
                out.push(self.element(
                    car,
                    ElementKind::Stop(corner),
                    suspension,
                    LawVariable::Deflection,
                    law,
                    free,
                ));
            }
            let c = car.elements()[suspension].damping();
            let damper = self.damper_law(corner);
            if let DamperLaw::SemiActive(law) = damper {
                self.semi_active(car, corner, suspension, c, law, &mut out);
                continue;
            }
            let law = match &damper {
                DamperLaw::Linear | DamperLaw::SemiActive(_) => None,
                DamperLaw::Asymmetric { rebound } => {
                    PiecewiseLinear::new(vec![0.0], vec![0.0, rebound - c], 0.0).map(|l| (l, 0))
                }
                DamperLaw::Table(points) => table_law(points, c),
            };
            if let Some((law, linear)) = law {
                out.push(self.element(
                    car,
                    ElementKind::Damper(corner),
                    suspension,
                    LawVariable::Rate,
                    law,
                    linear,
                ));
            }
        }
        out
    }

    fn element(
        &self,
        car: &FullCar,
        kind: ElementKind,
        element: usize,
        variable: LawVariable,
        law: PiecewiseLinear,
        linear_segment: usize,
    ) -> NonlinearElement {
        let paper = &car.elements()[element];
        NonlinearElement {
            kind,
            element,
            variable,
            law,
            linear_segment,
            g: *paper.g(),
            road: paper.road(),
            reads: None,
            gate: None,
            rate_weight: 0.0,
        }
    }

    /// A corner's semi-active damper (see [`SemiActive`]): three switches — the deflection
    /// rate `v`, `F* − c_min v` and `F* − c_max v` — and two force elements along the
    /// suspension's `g`, one reading `v` and one reading `F*`, whose laws the switches choose:
    /// `ψ = (c_min − c) v` or `(c_max − c) v` where the valve is at an end, `F* − c v` between
    /// (`c` the paper's `c_wiz`, which the linear model already applies).
    fn semi_active(
        &self,
        car: &FullCar,
        corner: usize,
        suspension: usize,
        c: f64,
        law: SemiActive,
        out: &mut Vec<NonlinearElement>,
    ) {
        let wheel = crate::model::Coordinate::WHEEL_Z[corner].index();
        let g = *car.elements()[suspension].g();
        // The deflection is ±(z_b − z_w): its body part read on the velocities is ±v_b, its
        // wheel part ∓v_w, so the force asked for, G (α v_b − (1 − α) v_w) in the damper's
        // sense, reads G (α body part + (1 − α) wheel part).
        let asked = SVector::<f64, N_DOF>::from_fn(|i, _| {
            law.gain
                * g[i]
                * if i == wheel {
                    1.0 - law.alpha
                } else {
                    law.alpha
                }
        });
        let constant = |slope: f64| PiecewiseLinear::new(vec![0.0], vec![slope, slope], 0.0);
        let (Some(none), Some(unit)) = (constant(0.0), constant(1.0)) else {
            return;
        };
        let mut switches = Vec::new();
        for reads in [g, asked - g * law.c_min, asked - g * law.c_max] {
            let mut switch = self.element(
                car,
                ElementKind::Switch(corner),
                suspension,
                LawVariable::Rate,
                none.clone(),
                0,
            );
            switch.reads = Some(reads);
            switches.push(out.len());
            out.push(switch);
        }
        // Which region each combination of the switches' segments is: segment 1 is `≥ 0`.
        // Moving up (v > 0) the valve gives c_min v below F* = c_min v, c_max v above F* =
        // c_max v, F* between; moving down the order of the two ends turns over.
        enum Region {
            Least,
            Most,
            Asked,
        }
        let region = |code: usize| {
            let (up, above_least, above_most) = (code & 1 == 1, code & 2 == 2, code & 4 == 4);
            match (up, above_least, above_most) {
                (true, false, _) | (false, true, _) => Region::Least,
                (true, true, true) | (false, false, false) => Region::Most,
                _ => Region::Asked,
            }
        };
        let rate_law = |code: usize| match region(code) {
            Region::Least => constant(law.c_min - c),
            Region::Most => constant(law.c_max - c),
            Region::Asked => constant(-c),
        };
        let asked_law = |code: usize| match region(code) {
            Region::Asked => Some(unit.clone()),
            _ => Some(none.clone()),
        };
        for (reads, laws) in [
            (None, (0..8).map(rate_law).collect::<Option<Vec<_>>>()),
            (
                Some(asked),
                (0..8).map(asked_law).collect::<Option<Vec<_>>>(),
            ),
        ] {
            let Some(laws) = laws else {
                return;
            };
            let mut damper = self.element(
                car,
                ElementKind::Damper(corner),
                suspension,
                LawVariable::Rate,
                laws[0].clone(),
                0,
            );
            damper.reads = reads;
            damper.gate = Some(Gate {
                switches: switches.clone(),
                laws,
            });
            out.push(damper);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_piecewise_linear_law_is_continuous_and_affine_on_each_segment() {
        let law = PiecewiseLinear::new(vec![-0.1, 0.2], vec![3.0, 0.0, 5.0], 0.0).unwrap();
        for s in [-1.0, -0.1, 0.0, 0.15, 0.2, 0.9] {
            let (slope, intercept) = law.affine(law.segment(s));
            assert!((law.value(s) - (slope * s + intercept)).abs() < 1e-15);
        }
        assert_eq!(law.value(0.05), 0.0);
        assert!(!law.is_zero(), "zero on one segment only");
        let switch = PiecewiseLinear::new(vec![0.0], vec![0.0, 0.0], 0.0).unwrap();
        assert!(switch.is_zero() && switch.value(-2.0) == 0.0);
        let offset = PiecewiseLinear::new(vec![0.0], vec![0.0, 0.0], 1.0).unwrap();
        assert!(!offset.is_zero(), "flat but not zero");
        assert!((law.value(-0.3) - 3.0 * -0.2).abs() < 1e-15);
        assert!((law.value(0.5) - 5.0 * 0.3).abs() < 1e-15);
        let eps = 1e-12;
        for b in [-0.1, 0.2] {
            assert!((law.value(b - eps) - law.value(b + eps)).abs() < 1e-10);
        }
    }
}
