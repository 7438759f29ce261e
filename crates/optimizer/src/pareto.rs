//! Non-dominated designs over force × length × strain (all minimised).

/// True when `a` dominates `b`: no worse in every objective, better in one.
pub fn dominates(a: &[f64; 3], b: &[f64; 3]) -> bool {
    a.iter().zip(b).all(|(x, y)| x <= y) && a.iter().zip(b).any(|(x, y)| x < y)
}

/// Indices of the non-dominated points of `points`, ascending (duplicates kept once).
///
/// In lexicographic order a point can only be dominated by an earlier one, and a point
/// dominated by a dominated point is dominated by a point of the front (transitivity), so
/// each point is compared with the front found so far: O(N·F).
pub fn front(points: &[[f64; 3]]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..points.len()).collect();
    order.sort_by(|&a, &b| {
        let (p, q) = (&points[a], &points[b]);
        p[0].total_cmp(&q[0])
            .then(p[1].total_cmp(&q[1]))
            .then(p[2].total_cmp(&q[2]))
            .then(a.cmp(&b))
    });
    let mut keep: Vec<usize> = Vec::new();
    for i in order {
        let p = &points[i];
        if keep
            .iter()
            .any(|&k| dominates(&points[k], p) || points[k] == *p)
        {
            continue;
        }
        keep.push(i);
    }
    keep.sort_unstable();
    keep
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn front_keeps_exactly_the_non_dominated_points() {
        let pts = [
            [1.0, 5.0, 1.0],
            [2.0, 2.0, 1.0],
            [2.0, 3.0, 1.0], // dominated by the second
            [5.0, 1.0, 0.5],
            [1.0, 5.0, 1.0], // duplicate of the first
            [6.0, 6.0, 6.0], // dominated by all
        ];
        assert_eq!(front(&pts), vec![0, 1, 3]);
        assert!(dominates(&pts[1], &pts[2]));
        assert!(!dominates(&pts[0], &pts[3]) && !dominates(&pts[3], &pts[0]));
    }

    /// The sweep equals the brute-force definition on a seeded random cloud.
    #[test]
    fn front_equals_the_brute_force_front() {
        let mut seed = 99u64;
        let mut next = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1);
            ((seed >> 33) % 20) as f64
        };
        let pts: Vec<[f64; 3]> = (0..300).map(|_| [next(), next(), next()]).collect();
        let brute: Vec<usize> = (0..pts.len())
            .filter(|&i| {
                !(0..pts.len()).any(|j| dominates(&pts[j], &pts[i]) || (j < i && pts[j] == pts[i]))
            })
            .collect();
        assert_eq!(front(&pts), brute);
        assert!(!brute.is_empty());
    }
}
