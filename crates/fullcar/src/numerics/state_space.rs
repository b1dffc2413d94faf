//! The first-order form `ẋ = A x + B u + B₁ u̇` of the second-order model.

use nalgebra::linalg::Schur;
use nalgebra::{Complex, DMatrix, SMatrix, SVector};

use crate::model::{FullCar, N_DOF, N_WHEELS};

/// Number of states: displacements `q` then velocities `q̇`.
pub const N_STATE: usize = 2 * N_DOF;

/// A state vector `x = [q; q̇]`.
pub type State = SVector<f64, N_STATE>;
/// The four road heights `u = r`, m.
pub type Input = SVector<f64, N_WHEELS>;

/// `ẋ = A x + B u + B₁ u̇` with `x = [q; q̇]` and `u = r`:
///
/// `A = [[0, I], [−M⁻¹K, −M⁻¹C]]`, `B = [[0], [M⁻¹F]]`, `B₁ = [[0], [M⁻¹F_c]]`: `B₁` is zero
/// unless the tyres are damped (`c_r`), when the road's rate pushes through them.
///
/// `A` is singular: the lateral drift is a double zero eigenvalue (see `docs/model.md`).
#[derive(Clone, Debug)]
pub struct StateSpace {
    a: SMatrix<f64, N_STATE, N_STATE>,
    b: SMatrix<f64, N_STATE, N_WHEELS>,
    b1: SMatrix<f64, N_STATE, N_WHEELS>,
    /// Whether `B₁` has a nonzero entry, decided once: [`StateSpace::accelerations`] is called
    /// at every sample of a run.
    road_rate: bool,
}

impl StateSpace {
    /// The state-space form of an assembled car.
    pub fn new(car: &FullCar) -> Self {
        let mut a = SMatrix::<f64, N_STATE, N_STATE>::zeros();
        let mut b = SMatrix::<f64, N_STATE, N_WHEELS>::zeros();
        let mut b1 = SMatrix::<f64, N_STATE, N_WHEELS>::zeros();
        a.fixed_view_mut::<N_DOF, N_DOF>(0, N_DOF)
            .copy_from(&SMatrix::<f64, N_DOF, N_DOF>::identity());
        for i in 0..N_DOF {
            let inverse_mass = 1.0 / car.mass()[i];
            for j in 0..N_DOF {
                a[(N_DOF + i, j)] = -car.stiffness()[(i, j)] * inverse_mass;
                a[(N_DOF + i, N_DOF + j)] = -car.damping()[(i, j)] * inverse_mass;
            }
            for w in 0..N_WHEELS {
                b[(N_DOF + i, w)] = car.road_input()[(i, w)] * inverse_mass;
                b1[(N_DOF + i, w)] = car.road_rate_input()[(i, w)] * inverse_mass;
            }
        }
        let road_rate = b1.iter().any(|&v| v != 0.0);
        Self {
            a,
            b,
            b1,
            road_rate,
        }
    }

    /// State matrix `A` (28 × 28), 1/s and 1/s².
    pub fn a(&self) -> &SMatrix<f64, N_STATE, N_STATE> {
        &self.a
    }

    /// Input matrix `B` (28 × 4), 1/s².
    pub fn b(&self) -> &SMatrix<f64, N_STATE, N_WHEELS> {
        &self.b
    }

    /// Road-rate input matrix `B₁` (28 × 4), 1/s: zero for undamped tyres.
    pub fn b1(&self) -> &SMatrix<f64, N_STATE, N_WHEELS> {
        &self.b1
    }

    /// Whether the road's rate drives the car (`B₁ ≠ 0`: a tyre is damped).
    pub fn has_road_rate(&self) -> bool {
        self.road_rate
    }

    /// The accelerations `q̈` the model gives at state `x`, input `u` and its rate `u̇`: the
    /// lower half of `A x + B u + B₁ u̇`.
    pub fn accelerations(&self, x: &State, u: &Input, du: &Input) -> SVector<f64, N_DOF> {
        let a_lower = self.a.fixed_view::<N_DOF, N_STATE>(N_DOF, 0);
        let b_lower = self.b.fixed_view::<N_DOF, N_WHEELS>(N_DOF, 0);
        let mut q = a_lower * x + b_lower * u;
        if self.road_rate {
            q += self.b1.fixed_view::<N_DOF, N_WHEELS>(N_DOF, 0) * du;
        }
        q
    }

    /// The eigenvalues of `A` (from its real Schur form), in no particular order, 1/s;
    /// `None` if the QR iteration does not converge.
    ///
    /// `A` is badly scaled (ones above, stiffness over mass of order 10⁴ 1/s² below) and has a
    /// defective double zero, on which nalgebra's `complex_eigenvalues` iterates for ever. So
    /// the velocities are first rescaled by `w = √max(K_ii/M_ii)`, a similarity transform that
    /// keeps the eigenvalues and balances the blocks, and the Schur iteration is capped, from a
    /// tolerance of 1e-14 up to 1e-11 if the tighter one does not converge.
    pub fn eigenvalues(&self) -> Option<Vec<Complex<f64>>> {
        let w = (0..N_DOF)
            .map(|i| -self.a[(N_DOF + i, i)])
            .fold(1.0, f64::max)
            .sqrt();
        let balanced = DMatrix::from_fn(N_STATE, N_STATE, |i, j| {
            let scale = match (i < N_DOF, j < N_DOF) {
                (true, false) => w,
                (false, true) => 1.0 / w,
                _ => 1.0,
            };
            self.a[(i, j)] * scale
        });
        [1e-14, 1e-13, 1e-12, 1e-11].iter().find_map(|&tolerance| {
            Schur::try_new(balanced.clone(), tolerance, 10_000)
                .and_then(|schur| quasi_triangular_eigenvalues(&schur.unpack().1))
        })
    }
}

/// The eigenvalues of a real Schur form `T`: its 1 × 1 blocks, and each 2 × 2 block's pair
/// from `tr/2 ± √((a − d)²/4 + bc)`, real or complex by the sign under the root. (nalgebra's own
/// extraction returned NaN for a pair of the drift's nearly defective double zero.)
fn quasi_triangular_eigenvalues(t: &DMatrix<f64>) -> Option<Vec<Complex<f64>>> {
    let n = t.nrows();
    let mut out = Vec::with_capacity(n);
    let mut i = 0;
    while i < n {
        if i + 1 < n && t[(i + 1, i)] != 0.0 {
            let (a, b, c, d) = (t[(i, i)], t[(i, i + 1)], t[(i + 1, i)], t[(i + 1, i + 1)]);
            let mean = 0.5 * (a + d);
            let half = 0.5 * (a - d);
            let discriminant = half * half + b * c;
            if discriminant >= 0.0 {
                let root = discriminant.sqrt();
                out.push(Complex::new(mean + root, 0.0));
                out.push(Complex::new(mean - root, 0.0));
            } else {
                let root = (-discriminant).sqrt();
                out.push(Complex::new(mean, root));
                out.push(Complex::new(mean, -root));
            }
            i += 2;
        } else {
            out.push(Complex::new(t[(i, i)], 0.0));
            i += 1;
        }
    }
    out.iter()
        .all(|l| l.re.is_finite() && l.im.is_finite())
        .then_some(out)
}
