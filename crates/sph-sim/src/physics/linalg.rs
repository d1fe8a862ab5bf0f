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

/// A 3-vector.
pub(super) type V3 = [f64; 3];
/// A 3×3 matrix, row-major.
pub(super) type M3 = [[f64; 3]; 3];

/// `a·b`.
pub(super) fn mat_mul(a: &M3, b: &M3) -> M3 {
    let mut c = [[0.0; 3]; 3];
    for r in 0..3 {
        for k in 0..3 {
            c[r][k] = a[r][0] * b[0][k] + a[r][1] * b[1][k] + a[r][2] * b[2][k];
        }
    }
    c
}

/// `a·x`.
pub(super) fn mat_vec(a: &M3, x: &V3) -> V3 {
    [
        a[0][0] * x[0] + a[0][1] * x[1] + a[0][2] * x[2],
        a[1][0] * x[0] + a[1][1] * x[1] + a[1][2] * x[2],
        a[2][0] * x[0] + a[2][1] * x[1] + a[2][2] * x[2],
    ]
}

/// The row-sum norm `‖a‖∞`.
pub(super) fn inf_norm(a: &M3) -> f64 {
    a.iter()
        .map(|r| r.iter().map(|x| x.abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

/// The matrix functions of `A` that carry `v̇ = A·v + b` (constant `b`)
/// exactly over a step `h`: `v(h) = e0·v(0) + e1·b` and the displacement
/// `∫₀ʰ v = e1·v(0) + e2·b`.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(super) struct Phi {
    /// `e^{Ah}`.
    pub(super) e0: M3,
    /// `∫₀ʰ e^{As} ds = h·φ₁(Ah)`.
    pub(super) e1: M3,
    /// `∫₀ʰ ∫₀ˢ e^{Aσ} dσ ds = h²·φ₂(Ah)`.
    pub(super) e2: M3,
}

/// [`Phi`] of `a` over `h`, by the Taylor series of `e^{Ah}`, summed until
/// the terms fall below 1e-18 of the first (`‖A·h‖∞ ≤ 1` keeps it to about
/// 18 terms and rounding at the last bit). Exact zeros of `A` that a power
/// of `A` keeps (decoupled motions) stay exact zeros.
pub(super) fn phi(a: &M3, h: f64) -> Phi {
    let mut x = [[0.0; 3]; 3];
    for r in 0..3 {
        for c in 0..3 {
            x[r][c] = a[r][c] * h;
        }
    }
    let mut term = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    let mut p = Phi::default();
    let (mut s1, mut s2) = (h, h * h * 0.5);
    for k in 0..60 {
        let mut big = 0.0f64;
        for r in 0..3 {
            for c in 0..3 {
                let t = term[r][c];
                p.e0[r][c] += t;
                p.e1[r][c] += s1 * t;
                p.e2[r][c] += s2 * t;
                big = big.max(t.abs());
            }
        }
        if big <= 1e-18 {
            break;
        }
        // term_{k+1} = term_k·X/(k+1); s1 = h/(k+2), s2 = h²/((k+2)(k+3)).
        let kk = (k + 1) as f64;
        let next = mat_mul(&term, &x);
        for r in 0..3 {
            for c in 0..3 {
                term[r][c] = next[r][c] / kk;
            }
        }
        s1 = h / (kk + 1.0);
        s2 = h * h / ((kk + 1.0) * (kk + 2.0));
    }
    p
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn phi_matches_the_scalar_closed_forms() {
        // Diagonal A: e^{ah}, (e^{ah} − 1)/a, (e^{ah} − 1 − ah)/a².
        let (a0, a1, h) = (-20.0, -3.5, 0.021);
        let p = phi(&[[a0, 0.0, 0.0], [0.0, a1, 0.0], [0.0, 0.0, 0.0]], h);
        for (i, a) in [(0, a0), (1, a1)] {
            let e = (a * h).exp();
            assert!((p.e0[i][i] - e).abs() < 1e-15);
            assert!((p.e1[i][i] - (e - 1.0) / a).abs() < 1e-16);
            assert!((p.e2[i][i] - (e - 1.0 - a * h) / (a * a)).abs() < 1e-17);
        }
        assert_eq!(p.e0[2][2], 1.0);
        assert_eq!(p.e1[2][2], h);
        assert_eq!(p.e2[2][2], h * h / 2.0);
        assert_eq!(p.e0[0][1], 0.0);
        // A coupled A against scaling and squaring: e^{A·2h} = (e^{Ah})².
        let a = [[-20.0, 3.0, 0.5], [2.0, -15.0, 1.0], [0.3, 0.2, -40.0]];
        let (p1, p2) = (phi(&a, 0.0125), phi(&a, 0.025));
        let sq = mat_mul(&p1.e0, &p1.e0);
        for r in 0..3 {
            for c in 0..3 {
                assert!((sq[r][c] - p2.e0[r][c]).abs() < 1e-15, "{r}{c}");
            }
        }
    }
}
