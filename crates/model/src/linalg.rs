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
        if !(best > 1e-300) || !best.is_finite() {
            return false;
        }
        if p != k {
            let (top, bottom) = a.split_at_mut(p * n);
            top[k * n..k * n + n].swap_with_slice(&mut bottom[..n]);
            b.swap(k, p);
        }
        let (top, bottom) = a.split_at_mut((k + 1) * n);
        let pivot_row = &top[k * n + k..k * n + n];
        let pivot = pivot_row[0];
        let bk = b[k];
        for (r, row) in bottom.chunks_exact_mut(n).enumerate() {
            let factor = row[k] / pivot;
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
        b[k] = (b[k] - s) / row[k];
    }
    b.iter().all(|v| v.is_finite())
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
    fn reports_singular_matrices() {
        let mut a = vec![1.0, 2.0, 2.0, 4.0];
        let mut b = vec![1.0, 1.0];
        assert!(!solve_in_place(&mut a, &mut b, 2));
    }
}
