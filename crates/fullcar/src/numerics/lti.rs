//! Single-input single-output linear filters in state-space form, built from transfer
//! functions and connected in series.

use nalgebra::{Complex, DMatrix, DVector, RowDVector};

/// `ẋ = A x + B u`, `y = C x + D u` with one input and one output.
#[derive(Clone, Debug, PartialEq)]
pub struct Siso {
    a: DMatrix<f64>,
    b: DVector<f64>,
    c: RowDVector<f64>,
    d: f64,
}

/// Why a transfer function has no state-space realisation here.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TransferError {
    /// The denominator is empty or its leading coefficient is zero or not finite.
    #[error("the denominator needs a finite, non-zero leading coefficient")]
    NoLeadingCoefficient,
    /// The numerator has a higher degree than the denominator.
    #[error(
        "the transfer function is improper: numerator degree {numerator} above denominator degree {denominator}"
    )]
    Improper {
        /// Degree of the numerator.
        numerator: usize,
        /// Degree of the denominator.
        denominator: usize,
    },
    /// A coefficient is not finite.
    #[error("every coefficient must be finite")]
    NotFinite,
}

impl Siso {
    /// The controllable canonical realisation of `num(s) / den(s)`, coefficients in descending
    /// powers of `s`; `num` may be shorter than `den` but not longer (a proper filter).
    pub fn from_transfer(num: &[f64], den: &[f64]) -> Result<Self, TransferError> {
        if !den
            .first()
            .is_some_and(|lead| lead.is_finite() && *lead != 0.0)
        {
            return Err(TransferError::NoLeadingCoefficient);
        }
        if num.len() > den.len() {
            return Err(TransferError::Improper {
                numerator: num.len() - 1,
                denominator: den.len() - 1,
            });
        }
        if !num.iter().chain(den).all(|x| x.is_finite()) {
            return Err(TransferError::NotFinite);
        }
        Ok(Self::realise(num, den))
    }

    /// The realisation of a transfer function known to be proper, finite and with a non-zero
    /// leading denominator coefficient (the checks of [`Siso::from_transfer`]).
    pub(crate) fn realise(num: &[f64], den: &[f64]) -> Self {
        let n = den.len().saturating_sub(1);
        let lead = den.first().copied().unwrap_or(1.0);
        let a_coeffs: Vec<f64> = den.iter().skip(1).map(|x| x / lead).collect();
        let mut b_coeffs = vec![0.0; n + 1 - num.len()];
        b_coeffs.extend(num.iter().map(|x| x / lead));
        let d = b_coeffs[0];
        let mut a = DMatrix::zeros(n, n);
        for i in 0..n.saturating_sub(1) {
            a[(i, i + 1)] = 1.0;
        }
        for j in 0..n {
            a[(n - 1, j)] = -a_coeffs[n - 1 - j];
        }
        let mut b = DVector::zeros(n);
        if n > 0 {
            b[n - 1] = 1.0;
        }
        let c = RowDVector::from_fn(n, |_, j| b_coeffs[n - j] - a_coeffs[n - 1 - j] * d);
        Self { a, b, c, d }
    }

    /// State matrix `A`.
    pub fn a(&self) -> &DMatrix<f64> {
        &self.a
    }

    /// Input column `B`.
    pub fn b(&self) -> &DVector<f64> {
        &self.b
    }

    /// Output row `C`.
    pub fn c(&self) -> &RowDVector<f64> {
        &self.c
    }

    /// Feedthrough `D`.
    pub fn d(&self) -> f64 {
        self.d
    }

    /// Number of states.
    pub fn order(&self) -> usize {
        self.a.nrows()
    }

    /// `self` followed by `next`: the output of `self` drives `next`.
    pub fn series(&self, next: &Siso) -> Siso {
        let (n1, n2) = (self.order(), next.order());
        let mut a = DMatrix::zeros(n1 + n2, n1 + n2);
        a.view_mut((0, 0), (n1, n1)).copy_from(&self.a);
        a.view_mut((n1, n1), (n2, n2)).copy_from(&next.a);
        a.view_mut((n1, 0), (n2, n1))
            .copy_from(&(&next.b * &self.c));
        let mut b = DVector::zeros(n1 + n2);
        b.rows_mut(0, n1).copy_from(&self.b);
        b.rows_mut(n1, n2).copy_from(&(&next.b * self.d));
        let mut c = RowDVector::zeros(n1 + n2);
        c.columns_mut(0, n1).copy_from(&(&self.c * next.d));
        c.columns_mut(n1, n2).copy_from(&next.c);
        Siso {
            a,
            b,
            c,
            d: next.d * self.d,
        }
    }

    /// The transfer function at `s`: `C (s I − A)⁻¹ B + D`; `NaN` at a pole.
    pub fn response(&self, s: Complex<f64>) -> Complex<f64> {
        let n = self.order();
        if n == 0 {
            // A pure gain (nalgebra's solve does not take an empty system).
            return Complex::new(self.d, 0.0);
        }
        let shifted = DMatrix::from_fn(n, n, |i, j| {
            Complex::new(if i == j { 1.0 } else { 0.0 }, 0.0) * s
                - Complex::new(self.a[(i, j)], 0.0)
        });
        let b = self.b.map(|x| Complex::new(x, 0.0));
        let Some(x) = shifted.lu().solve(&b) else {
            return Complex::new(f64::NAN, f64::NAN);
        };
        (0..n).map(|j| x[j] * self.c[j]).sum::<Complex<f64>>() + self.d
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn realisations_reproduce_their_transfer_functions_alone_and_in_series() {
        let first = Siso::from_transfer(&[2.0, 1.0], &[1.0, 3.0, 5.0]).unwrap();
        let second = Siso::from_transfer(&[1.0, 0.0, 0.0], &[2.0, 2.0, 8.0]).unwrap();
        for s in [
            Complex::new(0.0, 0.7),
            Complex::new(-0.3, 2.0),
            Complex::new(1.0, 0.0),
        ] {
            let h1 = (s * 2.0 + 1.0) / (s * s + s * 3.0 + 5.0);
            let h2 = (s * s) / (s * s * 2.0 + s * 2.0 + 8.0);
            assert!((first.response(s) - h1).norm() < 1e-12);
            assert!((second.response(s) - h2).norm() < 1e-12);
            assert!((first.series(&second).response(s) - h1 * h2).norm() < 1e-12);
        }
    }

    #[test]
    fn transfer_functions_without_a_realisation_are_refused() {
        assert!(Siso::from_transfer(&[1.0], &[]).is_err());
        assert!(Siso::from_transfer(&[1.0], &[0.0, 1.0]).is_err());
        assert!(Siso::from_transfer(&[1.0, 0.0, 0.0], &[1.0, 1.0]).is_err());
        assert!(Siso::from_transfer(&[f64::NAN], &[1.0, 1.0]).is_err());
    }
}
