//! Small dense linear algebra on fixed-size arrays (no allocation).

// Small dense matrices are clearest with index loops.
#![allow(clippy::needless_range_loop)]

/// Gaussian elimination with partial pivoting on the leading `n×n` block;
/// the solution replaces `b`. False if singular.
pub(super) fn solve(a: &mut [[f64; 5]; 5], b: &mut [f64; 5], n: usize) -> bool {
    for col in 0..n {
        let mut piv = col;
        for r in col + 1..n {
            if a[r][col].abs() > a[piv][col].abs() {
                piv = r;
            }
        }
        if a[piv][col].abs().partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
            return false;
        }
        a.swap(col, piv);
        b.swap(col, piv);
        for r in col + 1..n {
            let f = a[r][col] / a[col][col];
            for c in col..n {
                a[r][c] -= f * a[col][c];
            }
            b[r] -= f * b[col];
        }
    }
    for r in (0..n).rev() {
        let mut s = b[r];
        for c in r + 1..n {
            s -= a[r][c] * b[c];
        }
        b[r] = s / a[r][r];
    }
    b[..n].iter().all(|x| x.is_finite())
}
