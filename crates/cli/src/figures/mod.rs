//! Figures of solved states: shapes at several tensions beside Θ(F) (`simulate`,
//! stroke control), model against measurements and the residual maps (`compare`), and
//! the error ladder (`diagnose --greedy`).

mod compare;
mod ladder;
mod residual;
mod simulate;

use sidenotch_model::{Model, Outline, State};
use sidenotch_plot::Shape;

pub use compare::compare_figure;
pub use ladder::ladder_figure;
pub use residual::residual_map;
pub use simulate::{dense_curves, simulate_figure, stroke_figure};

/// A shape of the tube at one state.
pub fn shape_of(model: &Model, state: &State, shade: f64, label: String, dashed: bool) -> Shape {
    let outline = Outline::of(model, state);
    Shape {
        label,
        shade,
        polygons: outline.polygons.into_iter().map(|p| p.points).collect(),
        points: state.notches.iter().flat_map(|n| [n.o2, n.o3]).collect(),
        hollow_points: Vec::new(),
        dashed,
    }
}

/// Indices of at most `k` entries spread evenly over `0..len` (first and last included).
pub fn spread(len: usize, k: usize) -> Vec<usize> {
    if len == 0 || k == 0 {
        return Vec::new();
    }
    if len <= k {
        return (0..len).collect();
    }
    let mut v: Vec<usize> = (0..k)
        .map(|i| (i * (len - 1) + (k - 1) / 2) / (k - 1))
        .collect();
    v.dedup();
    v
}

/// Most markers a figure draws for the rows of a table: a longer table is shown by every
/// k-th row, first and last included (the curves beside them are the model's own).
pub const MAX_MARKERS: usize = 250;

/// The rows of a table of `len` rows a figure marks ([`MAX_MARKERS`] at most) and the
/// series label that says so.
pub fn marked_rows(len: usize, label: &str) -> (Vec<usize>, String) {
    if len <= MAX_MARKERS {
        return ((0..len).collect(), label.to_string());
    }
    let rows = spread(len, MAX_MARKERS);
    let shown = format!("{label}, {} of {len} rows", rows.len());
    (rows, shown)
}

#[cfg(test)]
mod tests {
    use super::{MAX_MARKERS, marked_rows, spread};

    #[test]
    fn spread_picks_first_and_last() {
        assert_eq!(spread(10, 4), vec![0, 3, 6, 9]);
        assert_eq!(spread(3, 7), vec![0, 1, 2]);
        assert_eq!(spread(0, 3), Vec::<usize>::new());
        assert_eq!(spread(41, 7), vec![0, 7, 13, 20, 27, 33, 40]);
    }

    #[test]
    fn a_long_table_is_marked_by_a_spread_of_its_rows() {
        let (rows, label) = marked_rows(10_001, "table");
        assert_eq!(rows.len(), MAX_MARKERS);
        assert_eq!((rows[0], rows[MAX_MARKERS - 1]), (0, 10_000));
        assert_eq!(label, format!("table, {MAX_MARKERS} of 10001 rows"));
        assert_eq!(
            marked_rows(40, "table"),
            ((0..40).collect(), "table".into())
        );
    }
}
