//! The continuous algebraic Riccati equation of a linear-quadratic regulator, and the Lyapunov
//! equations its Newton iteration solves.
//!
//! `AᵀP + PA − (PB + N) R⁻¹ (BᵀP + Nᵀ) + Q = 0` is solved by Kleinman's Newton iteration from
//! a stabilising gain (zero, for a stable `A`): each step solves the Lyapunov equation of the
//! current closed loop, and the iterates fall monotonically to the stabilising solution,
//! quadratically near it. Each Lyapunov equation `AᵀX + XA + Q = 0` is solved by the matrix
//! sign function's Newton iteration on `A` (Roberts' method), with determinant scaling: only
//! inverses of `n × n` matrices, which converge for any stable `A`.

use nalgebra::DMatrix;

/// Why a Riccati or Lyapunov equation could not be solved.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RiccatiError {
    /// The matrices do not fit together.
    #[error("the matrices of the Riccati equation do not fit together: {0}")]
    Shape(String),
    /// A closed loop is not stable: the iteration needs a stabilising start, and each of its
    /// steps a stable closed loop.
    #[error(
        "the closed loop is not stable (an eigenvalue on or right of the imaginary axis): the design needs a stabilisable system"
    )]
    NotStable,
    /// `R` is not positive definite.
    #[error("the weight on the inputs must be positive definite")]
    BadInputWeight,
    /// No convergence within the iterations allowed.
    #[error("the iteration did not converge ({0} steps)")]
    NoConvergence(usize),
}

/// The most steps of each iteration.
const MAX_STEPS: usize = 100;

/// Solves `AᵀX + XA + Q = 0` for `X`, `A` stable (every eigenvalue left of the imaginary
/// axis): the sign function's iteration `A ← (cA + (cA)⁻¹)/2`, `Q ← (cQ + c⁻¹A⁻ᵀQA⁻¹)/2`
/// tends to `A → −I`, `Q → 2X`.
pub fn lyapunov(a: &DMatrix<f64>, q: &DMatrix<f64>) -> Result<DMatrix<f64>, RiccatiError> {
    let n = a.nrows();
    if a.ncols() != n || q.shape() != (n, n) {
        return Err(RiccatiError::Shape(format!(
            "A is {}×{}, Q {}×{}",
            a.nrows(),
            a.ncols(),
            q.nrows(),
            q.ncols()
        )));
    }
    let (mut a, mut q) = (a.clone(), q.clone());
    for _ in 0..MAX_STEPS {
        let lu = a.clone().lu();
        let determinant = lu.determinant();
        let inverse = lu.try_inverse().ok_or(RiccatiError::NotStable)?;
        // Determinant scaling: |det(cA)| = 1, which brings the eigenvalues' moduli together.
        let c = if determinant.is_finite() && determinant != 0.0 {
            determinant.abs().powf(-1.0 / n as f64)
        } else {
            1.0
        };
        let next_a = (&a * c + &inverse / c) * 0.5;
        let next_q = (&q * c + inverse.transpose() * &q * &inverse / c) * 0.5;
        let change = (&next_a - &a).norm() / a.norm().max(f64::MIN_POSITIVE);
        a = next_a;
        q = next_q;
        if !a.iter().all(|v| v.is_finite()) {
            return Err(RiccatiError::NotStable);
        }
        if change < 1e-13 {
            // The limit is −I only if every eigenvalue was stable.
            let off = (&a + DMatrix::<f64>::identity(n, n)).norm();
            if off > 1e-6 * (n as f64).sqrt() {
                return Err(RiccatiError::NotStable);
            }
            return Ok(q * 0.5);
        }
    }
    Err(RiccatiError::NoConvergence(MAX_STEPS))
}

/// The stabilising solution of the Riccati equation and its gain.
#[derive(Clone, Debug, PartialEq)]
pub struct RiccatiSolution {
    /// `P`, symmetric positive semi-definite.
    pub p: DMatrix<f64>,
    /// The optimal gain `K = R⁻¹ (BᵀP + Nᵀ)`: the input `u = −K x`.
    pub k: DMatrix<f64>,
    /// Newton steps taken.
    pub steps: usize,
}

/// The residual of the Riccati equation at `p`, relative to the size of its terms:
/// `‖AᵀP + PA − (PB + N)R⁻¹(BᵀP + Nᵀ) + Q‖ / (‖AᵀP‖ + ‖PA‖ + ‖(PB + N)R⁻¹(BᵀP + Nᵀ)‖ + ‖Q‖)`
/// in the Frobenius norm.
pub fn riccati_residual(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    n: &DMatrix<f64>,
    p: &DMatrix<f64>,
) -> f64 {
    let Some(r_inv) = r.clone().try_inverse() else {
        return f64::INFINITY;
    };
    let pb = p * b + n;
    let quadratic = &pb * r_inv * pb.transpose();
    let (left, right) = (a.transpose() * p, p * a);
    let residual = &left + &right - &quadratic + q;
    let size = left.norm() + right.norm() + quadratic.norm() + q.norm();
    if size == 0.0 {
        residual.norm()
    } else {
        residual.norm() / size
    }
}

/// Solves the Riccati equation of the regulator minimising `∫ xᵀQx + 2xᵀNu + uᵀRu dt` subject
/// to `ẋ = Ax + Bu`, from the stabilising gain `k0` (zero for a stable `A`).
pub fn care(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    n: &DMatrix<f64>,
    k0: &DMatrix<f64>,
) -> Result<RiccatiSolution, RiccatiError> {
    let (states, inputs) = (a.nrows(), b.ncols());
    if a.shape() != (states, states)
        || b.nrows() != states
        || q.shape() != (states, states)
        || r.shape() != (inputs, inputs)
        || n.shape() != (states, inputs)
        || k0.shape() != (inputs, states)
    {
        return Err(RiccatiError::Shape(format!(
            "A {:?}, B {:?}, Q {:?}, R {:?}, N {:?}, K0 {:?}",
            a.shape(),
            b.shape(),
            q.shape(),
            r.shape(),
            n.shape(),
            k0.shape()
        )));
    }
    let r_symmetric = (r + r.transpose()) * 0.5;
    let cholesky = r_symmetric
        .clone()
        .cholesky()
        .ok_or(RiccatiError::BadInputWeight)?;
    let r_inv = cholesky.inverse();
    let mut k = k0.clone();
    let mut previous: Option<DMatrix<f64>> = None;
    let mut last_change = f64::INFINITY;
    for step in 1..=MAX_STEPS {
        // The Lyapunov equation of the closed loop under K:
        // (A − BK)ᵀP + P(A − BK) + Q − NK − KᵀNᵀ + KᵀRK = 0.
        let closed = a - b * &k;
        let weight = q - n * &k - k.transpose() * n.transpose() + k.transpose() * &r_symmetric * &k;
        let weight = (&weight + weight.transpose()) * 0.5;
        let p = lyapunov(&closed, &weight)?;
        let p = (&p + p.transpose()) * 0.5;
        k = &r_inv * (b.transpose() * &p + n.transpose());
        if let Some(last) = &previous {
            let change = (&p - last).norm();
            // Converged when P no longer moves, or once its changes are down at rounding's
            // floor (about 1e-13 of it) and stop falling.
            let stalled = change <= 1e-10 * p.norm() && change >= 0.5 * last_change;
            if change <= 1e-14 * p.norm() || stalled {
                return Ok(RiccatiSolution { p, k, steps: step });
            }
            last_change = change;
        }
        previous = Some(p);
    }
    Err(RiccatiError::NoConvergence(MAX_STEPS))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_scalar_riccati_equation_has_its_closed_form() {
        // ẋ = a x + b u, cost q x² + r u²: p = r (a + sqrt(a² + b² q / r)) / b².
        for (a, b, q, r) in [
            (-1.0, 1.0, 1.0, 1.0),
            (2.0, 0.5, 3.0, 0.1),
            (-5.0, 2.0, 0.0, 1.0),
        ] {
            let m = |v: f64| DMatrix::from_element(1, 1, v);
            // An unstable a needs a stabilising start: u = −k0 x with a − b k0 < 0.
            let k0 = if a >= 0.0 { (a + 1.0) / b } else { 0.0 };
            let solution = care(&m(a), &m(b), &m(q), &m(r), &m(0.0), &m(k0)).unwrap();
            let expected = r * (a + (a * a + b * b * q / r).sqrt()) / (b * b);
            let p = solution.p[(0, 0)];
            assert!(
                (p - expected).abs() <= 1e-12 * expected.abs().max(1.0),
                "{p} against {expected}"
            );
        }
    }

    #[test]
    fn lyapunov_solves_its_equation_and_refuses_an_unstable_matrix() {
        let a = DMatrix::from_row_slice(3, 3, &[-1.0, 2.0, 0.0, -3.0, -0.5, 1.0, 0.0, 0.2, -4.0]);
        let q = DMatrix::from_row_slice(3, 3, &[2.0, 0.5, 0.0, 0.5, 1.0, 0.1, 0.0, 0.1, 3.0]);
        let x = lyapunov(&a, &q).unwrap();
        let residual = a.transpose() * &x + &x * &a + &q;
        assert!(residual.norm() <= 1e-12 * q.norm(), "{}", residual.norm());
        let unstable = DMatrix::from_row_slice(2, 2, &[0.5, 1.0, 0.0, -1.0]);
        assert_eq!(
            lyapunov(&unstable, &DMatrix::identity(2, 2)),
            Err(RiccatiError::NotStable)
        );
    }
}
