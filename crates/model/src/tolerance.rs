//! The numerical tolerances of the model, each named with the scale it is relative to.
//!
//! Every unknown the numerics iterate on is of order one by construction: angles in
//! radians (a notch bends at most π), the tracer's tension in units of the model's force
//! scale (`Model::force_scale_n`), positions along a path segment in \[0, 1\], and the
//! tracer's arc lengths in those scaled coordinates. A tolerance on one of them is
//! therefore relative to its own scale. Tolerances on dimensional quantities (N, N·mm,
//! mm) are written at the call site as a factor times the quantity's scale there (the
//! tension asked for, the largest moment present, the section's size), and the
//! corrector's bounds are the settings of [`crate::PathSettings`].

/// Round-off allowance of a comparison between two computed values of one quantity,
/// relative to the values (about 4 500 ulp).
pub(crate) const ROUND_OFF_REL: f64 = 1e-12;

/// Bracket width at which a root in an angle \[rad\] is final: a few ulp of an angle of
/// order one.
pub(crate) const ANGLE_ROOT_RAD: f64 = 1e-15;

/// The same for the per-notch root of the sequential algorithm (one ulp of an angle of
/// order one: it is solved once per notch and force, and its error feeds the next notch).
pub(crate) const NOTCH_ROOT_RAD: f64 = 1e-16;

/// An arc of a bend angle below this \[rad\] counts as straight: it has no interior
/// extremum to resolve.
pub(crate) const STRAIGHT_RAD: f64 = 1e-12;

/// Below this bend angle \[rad\] the bend's ratios `sin θ / θ`, `(1 − cos θ)/θ` use their
/// Taylor series (the closed forms lose digits to cancellation there).
pub(crate) const SERIES_SWITCH_RAD: f64 = 1e-2;

/// Width in the segment parameter `w ∈ [0, 1]` at which a search along one path segment
/// is final.
pub(crate) const SEGMENT_SEARCH: f64 = 1e-12;

/// Bracket width in `w ∈ [0, 1]` at which a root along one path segment is final.
pub(crate) const SEGMENT_ROOT: f64 = 1e-14;

/// A pivot below this is zero: the matrix is singular to working precision (the
/// systems are scaled so that their entries are of order one).
pub(crate) const PIVOT_FLOOR: f64 = 1e-300;
