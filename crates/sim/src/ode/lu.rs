//! Stack-only LU factorization with partial pivoting for `SMatrix<f64, N, N>`.
//!
//! nalgebra's `Matrix::lu` is stack-only too, but for a *generic* `const N` it needs the
//! bound `Const<N>: DimMin<Const<N>, Output = Const<N>>` (resolved through typenum), which
//! would leak into every public signature of the integrators. This small Doolittle
//! factorization (Golub & Van Loan, *Matrix Computations*, Alg. 3.4.1) has no such bound; a
//! unit test cross-checks it against nalgebra's.

use nalgebra::{SMatrix, SVector};

/// `P A = L U` with unit lower-triangular `L` and upper-triangular `U`.
///
/// The strict triangles are kept in two full matrices, zero elsewhere: the substitutions then
/// run over whole columns of a length known at compile time, which the compiler unrolls and
/// vectorizes, and the zeros change nothing.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Lu<const N: usize> {
    /// The strict lower triangle of `L`.
    lower: SMatrix<f64, N, N>,
    /// The strict upper triangle of `U`.
    upper: SMatrix<f64, N, N>,
    /// The diagonal of `U`.
    diagonal: [f64; N],
    /// `perm[i]` is the row of `A` that ended up in row `i`.
    perm: [usize; N],
}

impl<const N: usize> Lu<N> {
    /// Factorizes `a`; `None` if it is exactly singular or contains NaN or infinities.
    ///
    /// The loops run down columns, which are contiguous in nalgebra's column-major storage.
    pub(crate) fn new(mut a: SMatrix<f64, N, N>) -> Option<Self> {
        if !a.as_slice().iter().all(|x| x.is_finite()) {
            return None;
        }
        let mut perm: [usize; N] = std::array::from_fn(|i| i);
        for k in 0..N {
            let column_k = &a.as_slice()[k * N..(k + 1) * N];
            let (offset, pivot_abs) = column_k[k..].iter().map(|x| x.abs()).enumerate().fold(
                (0, -1.0),
                |best, (i, x)| if x > best.1 { (i, x) } else { best },
            );
            if pivot_abs == 0.0 {
                return None;
            }
            let p = k + offset;
            if p != k {
                a.swap_rows(k, p);
                perm.swap(k, p);
            }
            let (left, right) = a.as_mut_slice().split_at_mut((k + 1) * N);
            let column_k = &mut left[k * N..];
            let pivot = column_k[k];
            for l_ik in &mut column_k[k + 1..] {
                *l_ik /= pivot;
            }
            let multipliers = &column_k[k + 1..];
            for column_j in right.chunks_exact_mut(N) {
                let a_kj = column_j[k];
                if a_kj != 0.0 {
                    for (a_ij, l_ik) in column_j[k + 1..].iter_mut().zip(multipliers) {
                        *a_ij -= l_ik * a_kj;
                    }
                }
            }
        }
        Some(Self {
            lower: SMatrix::from_fn(|i, j| if i > j { a[(i, j)] } else { 0.0 }),
            upper: SMatrix::from_fn(|i, j| if i < j { a[(i, j)] } else { 0.0 }),
            diagonal: std::array::from_fn(|i| a[(i, i)]),
            perm,
        })
    }

    /// Solves `A x = b`.
    pub(crate) fn solve(&self, b: &SVector<f64, N>) -> SVector<f64, N> {
        if N == 0 {
            return *b;
        }
        let mut x: [f64; N] = std::array::from_fn(|i| b[self.perm[i]]);
        // Column j of the strict triangles is zero in row j, so x_j is final when it is read.
        for (j, column) in self.lower.as_slice().chunks_exact(N).enumerate() {
            let x_j = x[j];
            for (x_i, l_ij) in x.iter_mut().zip(column) {
                *x_i -= l_ij * x_j;
            }
        }
        for (j, column) in self.upper.as_slice().chunks_exact(N).enumerate().rev() {
            x[j] /= self.diagonal[j];
            let x_j = x[j];
            for (x_i, u_ij) in x.iter_mut().zip(column) {
                *x_i -= u_ij * x_j;
            }
        }
        SVector::from(x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix3, SMatrix, SVector};
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn solves_like_nalgebra(
            entries in prop::collection::vec(-10.0..10.0f64, 36),
            rhs in prop::collection::vec(-10.0..10.0f64, 6),
        ) {
            let a = SMatrix::<f64, 6, 6>::from_iterator(entries);
            let b = SVector::<f64, 6>::from_iterator(rhs);
            let reference = a.lu().solve(&b);
            match (Lu::new(a), reference) {
                (Some(lu), Some(x_ref)) => {
                    let x = lu.solve(&b);
                    let cond = a.norm() * a.try_inverse().map_or(f64::INFINITY, |i| i.norm());
                    prop_assume!(cond < 1e8);
                    prop_assert!((x - x_ref).norm() <= 1e-12 * cond * x_ref.norm().max(1.0));
                    prop_assert!((a * x - b).norm() <= 1e-10 * cond * b.norm().max(1.0));
                }
                (None, None) => {}
                (ours, theirs) => prop_assert!(false, "{:?} vs {:?}", ours.is_some(), theirs),
            }
        }
    }

    #[test]
    fn pivots_and_detects_singularity() {
        // A zero leading entry needs a row swap.
        let a = Matrix3::new(0.0, 2.0, 1.0, 1.0, 0.0, 0.0, 3.0, 1.0, 4.0);
        let b = SVector::from([1.0, 2.0, 3.0]);
        let x = Lu::new(a).expect("regular").solve(&b);
        assert!((a * x - b).norm() < 1e-14);
        let singular = Matrix3::new(1.0, 2.0, 3.0, 2.0, 4.0, 6.0, 0.0, 1.0, 1.0);
        assert!(Lu::new(singular).is_none());
        assert!(Lu::new(Matrix3::from_element(f64::NAN)).is_none());
        let empty = Lu::new(SMatrix::<f64, 0, 0>::zeros()).expect("regular");
        assert_eq!(empty.solve(&SVector::<f64, 0>::zeros()).len(), 0);
    }
}
