//! LU factorization with partial pivoting of an `n × n` matrix whose storage is allocated once
//! and reused for every factorization (Doolittle, Golub & Van Loan, *Matrix Computations*,
//! Alg. 3.4.1).
//!
//! nalgebra's `LU` on a `DMatrix` allocates at each decomposition; the integrator factorizes
//! `I − cJ` hundreds of times a run, so this one keeps its buffers. The loops are those of the
//! former fixed-size version, in the same order, so the results are bit for bit the same; a
//! unit test cross-checks them against nalgebra's.

/// `P A = L U` with unit lower-triangular `L` and upper-triangular `U`, of a column-major
/// `n × n` matrix, both kept in place: column `j` holds `U`'s rows `..=j` and `L`'s strict
/// rows below, so that the substitutions run over contiguous pieces of columns.
#[derive(Debug, Clone)]
pub(crate) struct Lu {
    n: usize,
    /// The matrix being factorized (column-major), then its factors.
    work: Vec<f64>,
    /// `perm[i]` is the row of `A` that ended up in row `i`.
    perm: Vec<usize>,
}

impl Lu {
    /// Buffers for `n × n` matrices; nothing is factorized yet.
    pub(crate) fn new(n: usize) -> Self {
        Self {
            n,
            work: vec![0.0; n * n],
            perm: (0..n).collect(),
        }
    }

    /// Factorizes `I − c J` for the column-major `n × n` matrix `jac`; `false` if it is
    /// exactly singular or contains NaN or infinities.
    pub(crate) fn factor_shifted(&mut self, jac: &[f64], c: f64) -> bool {
        let n = self.n;
        for (j, (column, jac_column)) in self
            .work
            .chunks_exact_mut(n.max(1))
            .zip(jac.chunks_exact(n.max(1)))
            .enumerate()
        {
            for (i, (a_ij, jac_ij)) in column.iter_mut().zip(jac_column).enumerate() {
                let identity = if i == j { 1.0 } else { 0.0 };
                *a_ij = identity - jac_ij * c;
            }
        }
        self.factor()
    }

    /// Factorizes `self.work` in place. The loops run down columns, which are contiguous in
    /// column-major storage.
    fn factor(&mut self) -> bool {
        let n = self.n;
        let a = &mut self.work;
        if !a.iter().all(|x| x.is_finite()) {
            return false;
        }
        for (i, p) in self.perm.iter_mut().enumerate() {
            *p = i;
        }
        for k in 0..n {
            let column_k = &a[k * n..(k + 1) * n];
            let (offset, pivot_abs) = column_k[k..].iter().map(|x| x.abs()).enumerate().fold(
                (0, -1.0),
                |best, (i, x)| if x > best.1 { (i, x) } else { best },
            );
            if pivot_abs == 0.0 {
                return false;
            }
            let p = k + offset;
            if p != k {
                for column in a.chunks_exact_mut(n) {
                    column.swap(k, p);
                }
                self.perm.swap(k, p);
            }
            let (left, right) = a.split_at_mut((k + 1) * n);
            let column_k = &mut left[k * n..];
            let pivot = column_k[k];
            for l_ik in &mut column_k[k + 1..] {
                *l_ik /= pivot;
            }
            let multipliers = &column_k[k + 1..];
            for column_j in right.chunks_exact_mut(n) {
                let a_kj = column_j[k];
                if a_kj != 0.0 {
                    for (a_ij, l_ik) in column_j[k + 1..].iter_mut().zip(multipliers) {
                        *a_ij -= l_ik * a_kj;
                    }
                }
            }
        }
        true
    }

    /// Solves `A x = b` for the last factorized `A`.
    pub(crate) fn solve(&self, b: &[f64], x: &mut [f64]) {
        let n = self.n;
        if n == 0 {
            return;
        }
        for (x_i, &p) in x.iter_mut().zip(&self.perm) {
            *x_i = b[p];
        }
        // Only the rows below (above) the diagonal of a column of L (U) are read: subtracting
        // the zeros elsewhere, as the fixed-size version did, changes no finite result but the
        // sign of a zero. The columns are taken two at a time, so that each `x_i` is loaded and
        // stored once for both; its subtractions keep their order, so the result is the same
        // bit for bit as one column at a time.
        let x = &mut x[..n];
        let mut j = 0;
        while j + 1 < n {
            let (l_a, l_b) = (&self.work[j * n..], &self.work[(j + 1) * n..]);
            let x_a = x[j];
            x[j + 1] -= l_a[j + 1] * x_a;
            let x_b = x[j + 1];
            let (x_rest, l_a, l_b) = (&mut x[j + 2..], &l_a[j + 2..n], &l_b[j + 2..n]);
            for i in 0..x_rest.len() {
                x_rest[i] = x_rest[i] - l_a[i] * x_a - l_b[i] * x_b;
            }
            j += 2;
        }
        let mut j = n;
        while j >= 2 {
            let (a, b) = (j - 1, j - 2);
            let (u_a, u_b) = (&self.work[a * n..], &self.work[b * n..]);
            x[a] /= u_a[a];
            let x_a = x[a];
            x[b] -= u_a[b] * x_a;
            x[b] /= u_b[b];
            let x_b = x[b];
            let (x_rest, u_a, u_b) = (&mut x[..b], &u_a[..b], &u_b[..b]);
            for i in 0..b {
                x_rest[i] = x_rest[i] - u_a[i] * x_a - u_b[i] * x_b;
            }
            j -= 2;
        }
        if j == 1 {
            x[0] /= self.work[0];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, DVector};
    use proptest::prelude::*;

    /// Factorizes `a` itself, through `factor` directly.
    fn lu_of(a: &DMatrix<f64>) -> Option<Lu> {
        let mut lu = Lu::new(a.nrows());
        lu.work.copy_from_slice(a.as_slice());
        lu.factor().then_some(lu)
    }

    fn solve(lu: &Lu, b: &DVector<f64>) -> DVector<f64> {
        let mut x = DVector::zeros(b.len());
        lu.solve(b.as_slice(), x.as_mut_slice());
        x
    }

    /// The substitutions one column at a time, as before they were paired.
    fn solve_by_columns(lu: &Lu, b: &[f64]) -> Vec<f64> {
        let n = lu.n;
        let mut x: Vec<f64> = lu.perm.iter().map(|&p| b[p]).collect();
        for j in 0..n {
            for i in j + 1..n {
                x[i] -= lu.work[j * n + i] * x[j];
            }
        }
        for j in (0..n).rev() {
            x[j] /= lu.work[j * n + j];
            for i in 0..j {
                x[i] -= lu.work[j * n + i] * x[j];
            }
        }
        x
    }

    proptest! {
        #[test]
        fn solves_like_nalgebra(
            entries in prop::collection::vec(-10.0..10.0f64, 36),
            rhs in prop::collection::vec(-10.0..10.0f64, 6),
        ) {
            let a = DMatrix::from_vec(6, 6, entries);
            let b = DVector::from_vec(rhs);
            let reference = a.clone().lu().solve(&b);
            match (lu_of(&a), reference) {
                (Some(lu), Some(x_ref)) => {
                    let x = solve(&lu, &b);
                    let cond = a.norm() * a.clone().try_inverse().map_or(f64::INFINITY, |i| i.norm());
                    prop_assume!(cond < 1e8);
                    prop_assert!((&x - &x_ref).norm() <= 1e-12 * cond * x_ref.norm().max(1.0));
                    prop_assert!((&a * &x - &b).norm() <= 1e-10 * cond * b.norm().max(1.0));
                }
                (None, None) => {}
                (ours, theirs) => prop_assert!(false, "{:?} vs {:?}", ours.is_some(), theirs),
            }
        }

        #[test]
        fn paired_substitutions_are_bit_identical(
            n in 0..9usize,
            entries in prop::collection::vec(-10.0..10.0f64, 81),
            rhs in prop::collection::vec(-10.0..10.0f64, 9),
        ) {
            let a = DMatrix::from_column_slice(n, n, &entries[..n * n]);
            if let Some(lu) = lu_of(&a) {
                let b = DVector::from_column_slice(&rhs[..n]);
                let x = solve(&lu, &b);
                let expected = solve_by_columns(&lu, b.as_slice());
                let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                prop_assert_eq!(bits(x.as_slice()), bits(&expected));
            }
        }
    }

    #[test]
    fn pivots_and_detects_singularity() {
        // A zero leading entry needs a row swap.
        let a = DMatrix::from_row_slice(3, 3, &[0.0, 2.0, 1.0, 1.0, 0.0, 0.0, 3.0, 1.0, 4.0]);
        let b = DVector::from_vec(vec![1.0, 2.0, 3.0]);
        let x = solve(&lu_of(&a).expect("regular"), &b);
        assert!((&a * x - b).norm() < 1e-14);
        let singular =
            DMatrix::from_row_slice(3, 3, &[1.0, 2.0, 3.0, 2.0, 4.0, 6.0, 0.0, 1.0, 1.0]);
        assert!(lu_of(&singular).is_none());
        assert!(lu_of(&DMatrix::from_element(3, 3, f64::NAN)).is_none());
        let empty = lu_of(&DMatrix::zeros(0, 0)).expect("regular");
        assert_eq!(solve(&empty, &DVector::zeros(0)).len(), 0);
    }

    #[test]
    fn the_shifted_matrix_is_identity_minus_c_j() {
        let jac = DMatrix::from_row_slice(2, 2, &[-3.0, 1.0, 0.5, -2.0]);
        let c = 0.1;
        let mut lu = Lu::new(2);
        assert!(lu.factor_shifted(jac.as_slice(), c));
        let a = DMatrix::identity(2, 2) - &jac * c;
        let b = DVector::from_vec(vec![1.0, -1.0]);
        assert!((&a * solve(&lu, &b) - b).norm() < 1e-15);
    }
}
