//! The batched kernel's one product, `out = Z · B`, for its shape: `Z` holds many runs' variables
//! as columns (runs contiguous), `B` is a small constant matrix (a step map's transpose).
//!
//! A general matrix product packs both operands into panels at every call; here `Z`'s columns are
//! already what a micro-kernel reads (eight runs at a time, contiguous) and `B` never changes, so
//! `B` is packed once and `Z` not at all. Where the processor has AVX2 and FMA the micro-kernel
//! keeps 8 runs × 6 outputs in twelve registers and adds each term by a fused multiply-add;
//! elsewhere the product is nalgebra's (matrixmultiply's) general one.

use nalgebra::{DMatrix, DMatrixView, DMatrixViewMut};

/// Outputs per panel of the packed `B`: 8 runs × 6 outputs take twelve of the sixteen AVX2
/// registers, leaving room for the two loads of `Z` and a broadcast.
const NR: usize = 6;
/// Runs per micro-kernel call: two vectors of four doubles.
const MR: usize = 8;

/// A constant right operand `B` (`k × m`), kept as given and, for the micro-kernel, as panels
/// of [`NR`] columns, each `k` rows of `NR` values (the last panel padded with zeros).
#[derive(Clone, Debug)]
pub(crate) struct Operand {
    matrix: DMatrix<f64>,
    panels: Vec<f64>,
    /// `B` row by row, each row padded with zeros to whole vectors of [`WIDTH`], for
    /// [`Operand::product_row`].
    rows: Vec<f64>,
}

/// Doubles in one AVX2 vector.
const WIDTH: usize = 4;

impl Operand {
    pub(crate) fn new(matrix: DMatrix<f64>) -> Self {
        let (k, m) = matrix.shape();
        let count = m.div_ceil(NR);
        let mut panels = vec![0.0; count * k * NR];
        for p in 0..count {
            for row in 0..k {
                for i in 0..NR.min(m - p * NR) {
                    panels[(p * k + row) * NR + i] = matrix[(row, p * NR + i)];
                }
            }
        }
        let stride = m.div_ceil(WIDTH) * WIDTH;
        let mut rows = vec![0.0; k * stride];
        for row in 0..k {
            for i in 0..m {
                rows[row * stride + i] = matrix[(row, i)];
            }
        }
        Operand {
            matrix,
            panels,
            rows,
        }
    }

    /// The operand as a matrix.
    pub(crate) fn matrix(&self) -> &DMatrix<f64> {
        &self.matrix
    }

    /// `out[rows, to..to + m] = Z[rows, first..k] · B[first..k, ..]`: the rows `first..` of `B`
    /// against the same columns of `Z`. `z` and `out` are column-major with `n` rows (runs)
    /// each; where `rows` starts and ends on a multiple of eight the micro-kernel takes them.
    pub(crate) fn product(
        &self,
        out: &mut [f64],
        to: usize,
        z: &[f64],
        n: usize,
        first: usize,
        rows: std::ops::Range<usize>,
    ) {
        let (k, m) = self.matrix.shape();
        assert!(
            rows.end <= n && first <= k,
            "rows or first row out of range"
        );
        assert!(
            z.len() >= k * n && out.len() >= (to + m) * n,
            "operands too short"
        );
        if rows.is_empty() || m == 0 {
            return;
        }
        #[cfg(target_arch = "x86_64")]
        {
            if rows.start.is_multiple_of(MR)
                && rows.end.is_multiple_of(MR)
                && std::is_x86_feature_detected!("avx2")
                && std::is_x86_feature_detected!("fma")
            {
                // SAFETY: the features were just detected, and the bounds of every read and
                // write checked above: rows within `n`, columns within both operands.
                unsafe { product_avx2(out, to, z, n, first, k, m, &self.panels, rows) };
                return;
            }
        }
        let len = rows.len();
        let z = DMatrixView::from_slice(&z[..k * n], n, k);
        let mut out = DMatrixViewMut::from_slice(&mut out[..(to + m) * n], n, to + m);
        out.view_mut((rows.start, to), (len, m)).gemm(
            1.0,
            &z.view((rows.start, first), (len, k - first)),
            &self.matrix.rows(first, k - first),
            0.0,
        );
    }

    /// `out = z · B` for one run, `z` its `k` variables: bit for bit what [`Operand::product`]
    /// gives that run's row in a block of eight, whichever runs share the block. Each output is
    /// the micro-kernel's chain of fused multiply-adds over `B`'s rows in order, from zero, so a
    /// run's step does not depend on whether others in its mode were stepped with it. Without
    /// AVX2 and FMA both are the general product.
    pub(crate) fn product_row(&self, z: &[f64], out: &mut [f64]) {
        let (k, m) = self.matrix.shape();
        assert!(
            z.len() == k && out.len() == m,
            "operands of the wrong length"
        );
        #[cfg(target_arch = "x86_64")]
        {
            if std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma") {
                // SAFETY: the features were just detected.
                unsafe { product_row_fma(z, &self.rows, out) };
                return;
            }
        }
        self.product(out, 0, z, 1, 0, 0..1);
    }
}

/// [`Operand::product_row`] where the processor has AVX2 and FMA (called only where they were
/// detected): the outputs [`CHUNK`] vectors at a time, each vector's four chains of fused
/// multiply-adds over `B`'s rows (`rows`, padded row by row to whole vectors) advanced by one
/// instruction, so that every output takes the micro-kernel's arithmetic in its order.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn product_row_fma(z: &[f64], rows: &[f64], out: &mut [f64]) {
    let stride = out.len().div_ceil(WIDTH) * WIDTH;
    let mut first = 0;
    while first < stride {
        let vectors = ((stride - first) / WIDTH).min(CHUNK);
        let end = (first + vectors * WIDTH).min(out.len());
        let outputs = &mut out[first..end];
        // SAFETY: the features were detected by the caller; `rows` holds `z.len()` rows of
        // `stride`, and `first + vectors · WIDTH <= stride`.
        unsafe {
            match vectors {
                1 => row_chunk::<1>(z, rows, stride, first, outputs),
                2 => row_chunk::<2>(z, rows, stride, first, outputs),
                3 => row_chunk::<3>(z, rows, stride, first, outputs),
                4 => row_chunk::<4>(z, rows, stride, first, outputs),
                5 => row_chunk::<5>(z, rows, stride, first, outputs),
                6 => row_chunk::<6>(z, rows, stride, first, outputs),
                7 => row_chunk::<7>(z, rows, stride, first, outputs),
                _ => row_chunk::<CHUNK>(z, rows, stride, first, outputs),
            }
        }
        first += vectors * WIDTH;
    }
}

/// Vectors of outputs [`product_row_fma`] keeps in registers at once: eight of the sixteen,
/// leaving room for the broadcast and the loads.
#[cfg(target_arch = "x86_64")]
const CHUNK: usize = 8;

/// Outputs `first..first + V · WIDTH` of one run's product (the padding dropped on the way
/// out).
///
/// # Safety
/// The processor has AVX2 and FMA; `rows` holds `z.len()` rows of `stride` doubles, and
/// `first + V · WIDTH <= stride`.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn row_chunk<const V: usize>(
    z: &[f64],
    rows: &[f64],
    stride: usize,
    first: usize,
    out: &mut [f64],
) {
    use std::arch::x86_64::*;
    assert!(rows.len() >= z.len() * stride && first + V * WIDTH <= stride);
    // SAFETY: the assertion bounds every load; the features are the caller's promise.
    unsafe {
        let mut acc = [_mm256_setzero_pd(); V];
        for (row, zr) in z.iter().enumerate() {
            let zr = _mm256_set1_pd(*zr);
            let b = rows.as_ptr().add(row * stride + first);
            for (v, acc) in acc.iter_mut().enumerate() {
                *acc = _mm256_fmadd_pd(zr, _mm256_loadu_pd(b.add(v * WIDTH)), *acc);
            }
        }
        let mut all = [0.0; WIDTH * CHUNK];
        for (v, acc) in acc.iter().enumerate() {
            _mm256_storeu_pd(all.as_mut_ptr().add(v * WIDTH), *acc);
        }
        out.copy_from_slice(&all[..out.len()]);
    }
}

/// The micro-kernel over every block of eight runs and every panel of six outputs.
///
/// # Safety
/// The processor has AVX2 and FMA; `z` holds at least `k` columns of `n`, `out` at least
/// `to + m` columns of `n`; `rows` lies within `0..n` and its ends are multiples of eight.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
#[allow(clippy::too_many_arguments)]
unsafe fn product_avx2(
    out: &mut [f64],
    to: usize,
    z: &[f64],
    n: usize,
    first: usize,
    k: usize,
    m: usize,
    panels: &[f64],
    rows: std::ops::Range<usize>,
) {
    use std::arch::x86_64::*;
    // SAFETY: the caller's promise (see above) bounds every pointer read and written.
    unsafe {
        let z = z.as_ptr();
        let out = out.as_mut_ptr();
        let mut r = rows.start;
        while r < rows.end {
            for p in 0..m.div_ceil(NR) {
                let panel = panels.as_ptr().add(p * k * NR);
                let mut acc = [_mm256_setzero_pd(); 2 * NR];
                for row in first..k {
                    let column = z.add(row * n + r);
                    let a0 = _mm256_loadu_pd(column);
                    let a1 = _mm256_loadu_pd(column.add(4));
                    let b = panel.add(row * NR);
                    for i in 0..NR {
                        let bi = _mm256_broadcast_sd(&*b.add(i));
                        acc[2 * i] = _mm256_fmadd_pd(a0, bi, acc[2 * i]);
                        acc[2 * i + 1] = _mm256_fmadd_pd(a1, bi, acc[2 * i + 1]);
                    }
                }
                for i in 0..NR.min(m - p * NR) {
                    let column = out.add((to + p * NR + i) * n + r);
                    _mm256_storeu_pd(column, acc[2 * i]);
                    _mm256_storeu_pd(column.add(4), acc[2 * i + 1]);
                }
            }
            r += MR;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The product against the plain triple loop, for shapes like the kernel's (28 and 13
    /// outputs, all rows or from a later first row, all runs, a block of them, or a block that
    /// is not of whole micro-kernels and so takes the general product): every term
    /// is one rounding of a product and a sum, so the two agree to a few ulps of the largest
    /// partial sum, 1e-13 of values of order one.
    #[test]
    fn equals_the_plain_product() {
        let value = |i: usize, j: usize, s: f64| ((i * 31 + j * 17) as f64 * s).sin();
        for (k, m) in [(36, 28), (49, 13), (5, 1)] {
            let n = 40;
            let b = DMatrix::from_fn(k, m, |i, j| value(i, j, 0.37));
            let z = DMatrix::from_fn(n, k + 3, |i, j| value(i, j, 0.11));
            let operand = Operand::new(b.clone());
            for (first, rows) in [(0, 0..n), (8.min(k - 1), 8..32), (1, 3..21)] {
                let mut out = DMatrix::from_element(n, m + 2, f64::NAN);
                operand.product(out.as_mut_slice(), 1, z.as_slice(), n, first, rows.clone());
                for r in 0..n {
                    for c in 0..m + 2 {
                        let got = out[(r, c)];
                        if !rows.contains(&r) || c == 0 || c > m {
                            assert!(got.is_nan(), "({r}, {c}) written outside the product");
                            continue;
                        }
                        let want: f64 = (first..k).map(|j| z[(r, j)] * b[(j, c - 1)]).sum();
                        assert!((got - want).abs() < 1e-13, "({r}, {c}): {got} vs {want}");
                    }
                }
            }
        }
    }

    /// One run's product equals, bit for bit, its row in the blocked product, with the block's
    /// other runs anything: the batched kernel steps a run alone or with others in its mode.
    #[test]
    fn one_run_equals_its_row_of_a_block() {
        let value = |i: usize, j: usize, s: f64| ((i * 31 + j * 17) as f64 * s).sin() * 1e3;
        for (k, m) in [(51, 42), (37, 28), (5, 1), (60, 55)] {
            let n = 16;
            let b = DMatrix::from_fn(k, m, |i, j| value(i, j, 0.37));
            let z = DMatrix::from_fn(n, k, |i, j| value(i, j, 0.11));
            let operand = Operand::new(b);
            let mut out = DMatrix::zeros(n, m);
            operand.product(out.as_mut_slice(), 0, z.as_slice(), n, 0, 0..n);
            for r in 0..n {
                let row: Vec<f64> = z.row(r).iter().copied().collect();
                let mut alone = vec![f64::NAN; m];
                operand.product_row(&row, &mut alone);
                for (c, v) in alone.iter().enumerate() {
                    assert_eq!(v.to_bits(), out[(r, c)].to_bits(), "{k} x {m}: ({r}, {c})");
                }
            }
        }
    }
}
