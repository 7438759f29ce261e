//! A small dense LU solve with partial pivoting, in place, for the continuation's
//! bordered systems (at most 66 × 66). Written out here so that the solver's inner loop
//! allocates nothing; cross-checked against nalgebra in the tests.

/// Solve `A x = b` in place: `a` is row-major `n × n` (destroyed), `b` becomes `x`.
/// Returns `false` when a pivot is below `1e-300` or not finite (singular matrix).
pub fn solve_in_place(a: &mut [f64], b: &mut [f64], n: usize) -> bool {
    let a = &mut a[..n * n];
    let b = &mut b[..n];
    for k in 0..n {
        // Pivot: largest |a_ik| for i ≥ k.
        let (mut p, mut best) = (k, a[k * n + k].abs());
        for i in k + 1..n {
            let v = a[i * n + k].abs();
            if v > best {
                best = v;
                p = i;
            }
        }
        if !(best > crate::tolerance::PIVOT_FLOOR) || !best.is_finite() {
            return false;
        }
        if p != k {
            let (top, bottom) = a.split_at_mut(p * n);
            top[k * n..k * n + n].swap_with_slice(&mut bottom[..n]);
            b.swap(k, p);
        }
        let (top, bottom) = a.split_at_mut((k + 1) * n);
        let pivot_row = &mut top[k * n + k..k * n + n];
        // Store the pivot's reciprocal: divisions are the slow part of a small LU.
        let inv = 1.0 / pivot_row[0];
        pivot_row[0] = inv;
        let pivot_row = &*pivot_row;
        let bk = b[k];
        for (r, row) in bottom.chunks_exact_mut(n).enumerate() {
            let factor = row[k] * inv;
            if factor != 0.0 {
                for (x, y) in row[k + 1..].iter_mut().zip(&pivot_row[1..]) {
                    *x -= factor * y;
                }
                b[k + 1 + r] -= factor * bk;
            }
        }
    }
    for k in (0..n).rev() {
        let row = &a[k * n..k * n + n];
        let s: f64 = row[k + 1..]
            .iter()
            .zip(&b[k + 1..])
            .map(|(x, y)| x * y)
            .sum();
        b[k] = (b[k] - s) * row[k];
    }
    b.iter().all(|v| v.is_finite())
}

/// Solve the bordered system of the continuation in O(n²) when its structure allows:
/// `a` is row-major `n × n` whose first `n − 1` rows are `[c_r | L_r]` with `L` lower
/// triangular (column 0 dense, columns 1.. lower triangular), and whose last row is dense.
///
/// ```text
/// u = L⁻¹ r,  v = L⁻¹ c,  x0 = (r_n − l·u) / (l_0 − l·v),  x_θ = u − v x0
/// ```
///
/// Returns `false`, leaving `a` and `b` untouched, when `L` has an entry above its diagonal,
/// or a diagonal entry of `L` or the bordering pivot is below `1e-6` of its row (near a fold of one section, where the
/// triangular solve would amplify rounding): the caller then uses [`solve_in_place`].
/// `work` needs `2 n` entries.
pub fn solve_bordered_lower(a: &[f64], b: &mut [f64], n: usize, work: &mut [f64]) -> bool {
    let m = n - 1;
    // Only for the structure it is meant for: anything above the diagonal of L → LU.
    for r in 0..m {
        if a[r * n + 2 + r..r * n + n].iter().any(|&x| x != 0.0) {
            return false;
        }
    }
    let (u, v) = work[..2 * m].split_at_mut(m);
    for r in 0..m {
        let row = &a[r * n..r * n + n];
        let d = row[1 + r];
        let scale = row.iter().fold(0.0f64, |s, x| s.max(x.abs()));
        if !(d.abs() > 1e-6 * scale) {
            return false;
        }
        let (mut su, mut sv) = (b[r], row[0]);
        for c in 0..r {
            su -= row[1 + c] * u[c];
            sv -= row[1 + c] * v[c];
        }
        let inv = 1.0 / d;
        u[r] = su * inv;
        v[r] = sv * inv;
    }
    finish_bordered(&a[m * n..m * n + n], u, v, b)
}

/// The last step of a bordered solve, given `u = L⁻¹ b` and `v = L⁻¹ c` (c the bordered
/// column) for the first `m = u.len()` rows and the bordering row `l` (`l[0]` in the
/// bordered column): `x_0 = (b_m − l·u) / (l_0 − l·v)`, `x_θ = u − v x_0`, into `b`.
///
/// Returns `false`, leaving `b` untouched, where the pivot `l_0 − l·v` is below 1e-6 of
/// its terms or a result is not a finite number.
pub fn finish_bordered(border: &[f64], u: &[f64], v: &[f64], b: &mut [f64]) -> bool {
    let m = u.len();
    let (mut num, mut den) = (b[m], border[0]);
    let mut size = border[0].abs();
    for c in 0..m {
        num -= border[1 + c] * u[c];
        den -= border[1 + c] * v[c];
        size += (border[1 + c] * v[c]).abs();
    }
    if !(den.abs() > 1e-6 * size) {
        return false;
    }
    let x0 = num / den;
    if !x0.is_finite() || (0..m).any(|c| !(u[c] - v[c] * x0).is_finite()) {
        return false;
    }
    b[0] = x0;
    for c in 0..m {
        b[1 + c] = u[c] - v[c] * x0;
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, DVector};

    #[test]
    fn agrees_with_nalgebra_on_seeded_random_systems() {
        let mut seed = 0x2545F4914F6CDD1Du64;
        let mut rnd = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for n in [1usize, 2, 5, 7, 20, 41] {
            let a: Vec<f64> = (0..n * n).map(|_| rnd()).collect();
            let b: Vec<f64> = (0..n).map(|_| rnd()).collect();
            let mut a2 = a.clone();
            let mut x = b.clone();
            assert!(solve_in_place(&mut a2, &mut x, n));
            let na = DMatrix::from_row_slice(n, n, &a);
            let nx = na
                .clone()
                .lu()
                .solve(&DVector::from_vec(b.clone()))
                .unwrap();
            for i in 0..n {
                assert!(
                    (x[i] - nx[i]).abs() <= 1e-10 * (1.0 + nx[i].abs()) * n as f64,
                    "n={n}"
                );
            }
        }
    }

    #[test]
    fn bordered_lower_solve_agrees_with_lu() {
        let mut seed = 0x9E3779B97F4A7C15u64;
        let mut rnd = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for n in [1usize, 2, 4, 7, 41] {
            let m = n - 1;
            let mut a = vec![0.0; n * n];
            for r in 0..m {
                a[r * n] = rnd();
                for c in 0..=r {
                    a[r * n + 1 + c] = rnd() + if c == r { 2.0 } else { 0.0 };
                }
            }
            for c in 0..n {
                a[m * n + c] = rnd();
            }
            let b: Vec<f64> = (0..n).map(|_| rnd()).collect();
            let mut x = b.clone();
            let mut work = vec![0.0; 2 * n];
            assert!(solve_bordered_lower(&a, &mut x, n, &mut work), "n={n}");
            let (mut a2, mut y) = (a.clone(), b.clone());
            assert!(solve_in_place(&mut a2, &mut y, n));
            for i in 0..n {
                assert!(
                    (x[i] - y[i]).abs() <= 1e-10 * (1.0 + y[i].abs()),
                    "n={n} i={i}"
                );
            }
        }
        // An entry above the diagonal of L refuses too.
        let full = [1.0, 2.0, 0.5, 0.3, 1.0, 2.0, 1.0, 1.0, 1.0];
        let mut b3 = [1.0, 2.0, 3.0];
        assert!(!solve_bordered_lower(&full, &mut b3, 3, &mut [0.0; 6]));
        // A zero diagonal refuses (the caller falls back to LU with pivoting).
        let a = vec![1.0, 0.0, 0.5, 2.0];
        let mut b = vec![1.0, 1.0];
        let mut work = vec![0.0; 4];
        assert!(!solve_bordered_lower(&a, &mut b, 2, &mut work));
        assert_eq!(b, vec![1.0, 1.0]);
    }

    #[test]
    fn reports_singular_matrices() {
        let mut a = vec![1.0, 2.0, 2.0, 4.0];
        let mut b = vec![1.0, 1.0];
        assert!(!solve_in_place(&mut a, &mut b, 2));
    }
}
