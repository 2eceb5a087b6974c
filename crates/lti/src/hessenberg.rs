//! Shifted linear solves with an upper-Hessenberg matrix: the O(n²) step of a frequency
//! response `C (sI − A)⁻¹ B` once `A = Q H Qᵀ` has been reduced to Hessenberg form (Laub,
//! "Efficient multivariable frequency response computations", IEEE TAC 26(2), 1981).

use crate::Complex;

/// Solve `(s I − H) Y = R` in place for the upper-Hessenberg `H` (`n × n`, row-major in `h`)
/// and `k` right-hand sides stored interleaved in `y` (`y[i·k + c]` is row `i` of column `c`;
/// on return the solution). Gaussian elimination with partial pivoting between adjacent rows
/// (the only rows that hold a non-zero in the column being eliminated), then back substitution:
/// `O(n² + n²k)` operations and one `n × n` complex work matrix. Entries of `h` below the
/// subdiagonal are never read.
pub fn solve_shifted(h: &[f64], n: usize, s: Complex, y: &mut [Complex], k: usize) {
    debug_assert_eq!(h.len(), n * n);
    debug_assert_eq!(y.len(), n * k);
    let mut m: Vec<Complex> = h.iter().map(|&v| Complex::new(-v, 0.0)).collect();
    for i in 0..n {
        m[i * n + i] += s;
    }
    for p in 0..n.saturating_sub(1) {
        let (r0, r1) = (p * n, (p + 1) * n);
        if m[r1 + p].norm_sqr() > m[r0 + p].norm_sqr() {
            for j in p..n {
                m.swap(r0 + j, r1 + j);
            }
            for c in 0..k {
                y.swap(p * k + c, (p + 1) * k + c);
            }
        }
        if m[r0 + p].norm_sqr() == 0.0 {
            continue;
        }
        let f = m[r1 + p] / m[r0 + p];
        if f.norm_sqr() != 0.0 {
            for j in p..n {
                let v = m[r0 + j];
                m[r1 + j] -= f * v;
            }
            for c in 0..k {
                let v = y[p * k + c];
                y[(p + 1) * k + c] -= f * v;
            }
        }
    }
    for i in (0..n).rev() {
        let row = &m[i * n..(i + 1) * n];
        for c in 0..k {
            let mut acc = y[i * k + c];
            for j in i + 1..n {
                acc -= row[j] * y[j * k + c];
            }
            y[i * k + c] = acc / row[i];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, DVector};

    #[test]
    fn matches_a_dense_solve_with_two_right_hand_sides() {
        // An upper-Hessenberg matrix whose subdiagonal forces pivoting in some columns.
        let n = 6;
        let h = DMatrix::from_fn(n, n, |i, j| {
            if i > j + 1 {
                0.0
            } else {
                ((i * 7 + j * 3) % 5) as f64 - 2.0 + if i == j + 1 { 3.0 } else { 0.0 }
            }
        });
        let s = Complex::new(0.3, 1.7);
        let rhs: Vec<Complex> = (0..2 * n)
            .map(|i| Complex::new(i as f64 - 4.0, 0.5))
            .collect();
        let mut y = rhs.clone();
        let row_major: Vec<f64> = h.transpose().as_slice().to_vec();
        solve_shifted(&row_major, n, s, &mut y, 2);
        // s I − H, solved densely by LU
        let a = DMatrix::from_fn(n, n, |i, j| {
            let d = if i == j { s } else { Complex::new(0.0, 0.0) };
            d - Complex::new(h[(i, j)], 0.0)
        });
        for c in 0..2 {
            let b = DVector::from_fn(n, |i, _| rhs[i * 2 + c]);
            let x = a.clone().lu().solve(&b).unwrap();
            for i in 0..n {
                assert!((x[i] - y[i * 2 + c]).norm() < 1e-12, "{c} {i}");
            }
        }
    }
}
