//! Solving `M x = b` for a small symmetric positive definite `M` (the plant's `M_c*`).
//!
//! nalgebra's `Cholesky` is written for any size and storage; at 8×8 it spends more on
//! indexing than on arithmetic. This is the textbook `L Lᵀ` factorization (Golub & Van Loan,
//! Algorithm 4.2.1) on plain arrays whose loop bounds the compiler knows, followed by the two
//! triangular solves.

use nalgebra::{SMatrix, SVector};

/// `x` with `M x = b`, reading only the lower triangle of `m`; `None` unless `m` is positive
/// definite (a pivot that is not positive, or NaN).
#[inline]
pub(crate) fn solve_spd<const N: usize>(
    m: &SMatrix<f64, N, N>,
    b: &SVector<f64, N>,
) -> Option<SVector<f64, N>> {
    // l[j][i] = L(i, j) for i ≥ j: column j of L, with the reciprocal of its pivot in inv.
    let mut l = [[0.0; N]; N];
    let mut inv = [0.0; N];
    for j in 0..N {
        let pivot = l[..j]
            .iter()
            .fold(m[(j, j)], |p, column| p - column[j] * column[j]);
        // `!(pivot > 0)` also rejects NaN.
        if !(pivot > 0.0) {
            return None;
        }
        let diagonal = pivot.sqrt();
        inv[j] = 1.0 / diagonal;
        l[j][j] = diagonal;
        for i in j + 1..N {
            let sum = l[..j]
                .iter()
                .fold(m[(i, j)], |sum, column| sum - column[i] * column[j]);
            l[j][i] = sum * inv[j];
        }
    }
    // L y = b, then Lᵀ x = y.
    let mut x = [0.0; N];
    for i in 0..N {
        let mut sum = b[i];
        for k in 0..i {
            sum -= l[k][i] * x[k];
        }
        x[i] = sum * inv[i];
    }
    for i in (0..N).rev() {
        let mut sum = x[i];
        for k in i + 1..N {
            sum -= l[i][k] * x[k];
        }
        x[i] = sum * inv[i];
    }
    Some(SVector::from(x))
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    type Matrix8 = SMatrix<f64, 8, 8>;
    type Vector8 = SVector<f64, 8>;

    fn matrix(entries: &[f64]) -> Matrix8 {
        Matrix8::from_column_slice(entries)
    }

    proptest! {
        /// A = X Xᵀ + δ I is positive definite; the solution satisfies A x = b to round-off
        /// and agrees with nalgebra's Cholesky.
        #[test]
        fn solves_positive_definite_systems(
            x in prop::collection::vec(-3.0..3.0f64, 64),
            b in prop::collection::vec(-10.0..10.0f64, 8),
            delta in 1e-3..10.0f64,
        ) {
            let x = matrix(&x);
            let a = x * x.transpose() + Matrix8::identity() * delta;
            let b = Vector8::from_column_slice(&b);
            let solution = solve_spd(&a, &b).expect("positive definite");
            let residual = (a * solution - b).amax();
            let size = a.amax() * solution.amax() + b.amax();
            prop_assert!(residual <= 1e-12 * size, "residual {residual:e} of {size:e}");
            let reference = a.cholesky().unwrap().solve(&b);
            let scale = reference.amax().max(1.0);
            prop_assert!((solution - reference).amax() <= 1e-9 * scale * a.norm() / delta);
        }
    }

    #[test]
    fn rejects_matrices_that_are_not_positive_definite() {
        let b = Vector8::repeat(1.0);
        let mut a = Matrix8::identity();
        a[(5, 5)] = 0.0;
        assert_eq!(solve_spd(&a, &b), None);
        a[(5, 5)] = -1.0;
        assert_eq!(solve_spd(&a, &b), None);
        // Indefinite although every diagonal entry is positive.
        let mut a = Matrix8::identity();
        a[(3, 2)] = 2.0;
        a[(2, 3)] = 2.0;
        assert_eq!(solve_spd(&a, &b), None);
        let mut a = Matrix8::identity();
        a[(7, 0)] = f64::NAN;
        assert_eq!(solve_spd(&a, &b), None);
    }

    #[test]
    fn only_the_lower_triangle_is_read() {
        let a = Matrix8::from_fn(|i, j| {
            if i == j {
                4.0
            } else {
                1.0 / (1.0 + (i + j) as f64)
            }
        });
        let mut upper_garbage = a;
        for j in 1..8 {
            for i in 0..j {
                upper_garbage[(i, j)] = f64::NAN;
            }
        }
        let b = Vector8::from_fn(|i, _| i as f64 - 3.0);
        assert_eq!(solve_spd(&upper_garbage, &b), solve_spd(&a, &b));
    }
}
