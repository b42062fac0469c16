//! Stack-only LU factorization with partial pivoting for `SMatrix<f64, N, N>`.
//!
//! nalgebra's `Matrix::lu` is stack-only too, but for a *generic* `const N` it needs the
//! bound `Const<N>: DimMin<Const<N>, Output = Const<N>>` (resolved through typenum), which
//! would leak into every public signature of the integrators. This small Doolittle
//! factorization (Golub & Van Loan, *Matrix Computations*, Alg. 3.4.1) has no such bound; a
//! unit test cross-checks it against nalgebra's.

use nalgebra::{SMatrix, SVector};

/// `P A = L U` with unit lower-triangular `L` and upper-triangular `U` packed in one matrix.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Lu<const N: usize> {
    lu: SMatrix<f64, N, N>,
    /// `perm[i]` is the row of `A` that ended up in row `i`.
    perm: [usize; N],
}

impl<const N: usize> Lu<N> {
    /// Factorizes `a`; `None` if it is exactly singular or contains NaN or infinities.
    pub(crate) fn new(mut a: SMatrix<f64, N, N>) -> Option<Self> {
        if !a.iter().all(|x| x.is_finite()) {
            return None;
        }
        let mut perm = [0; N];
        for (i, p) in perm.iter_mut().enumerate() {
            *p = i;
        }
        for k in 0..N {
            let (offset, pivot_abs) = a
                .view_range(k.., k)
                .iter()
                .map(|x| x.abs())
                .enumerate()
                .fold(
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
            let pivot = a[(k, k)];
            for i in k + 1..N {
                a[(i, k)] /= pivot;
            }
            for j in k + 1..N {
                let a_kj = a[(k, j)];
                if a_kj != 0.0 {
                    for i in k + 1..N {
                        a[(i, j)] -= a[(i, k)] * a_kj;
                    }
                }
            }
        }
        Some(Self { lu: a, perm })
    }

    /// Solves `A x = b`.
    pub(crate) fn solve(&self, b: &SVector<f64, N>) -> SVector<f64, N> {
        let mut x = SVector::<f64, N>::from_fn(|i, _| b[self.perm[i]]);
        for j in 0..N {
            let x_j = x[j];
            for i in j + 1..N {
                x[i] -= self.lu[(i, j)] * x_j;
            }
        }
        for j in (0..N).rev() {
            x[j] /= self.lu[(j, j)];
            let x_j = x[j];
            for i in 0..j {
                x[i] -= self.lu[(i, j)] * x_j;
            }
        }
        x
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
        assert!(Lu::new(SMatrix::<f64, 0, 0>::zeros()).is_some());
    }
}
