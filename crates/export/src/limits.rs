//! Limits on what one export may build, checked before anything that grows with a user's
//! number is allocated or computed. Real instruments are 1–5 mm tubes with up to about 40
//! notches and at most a few hundred millimetres of tube; their wire path is below
//! 1000 mm. Each limit lies well above that, and below what the inspection (the program
//! read back and sampled every 0.2 µm, about 5000 points per mm of path) can do in a few
//! seconds without holding the points in memory.
//!
//! | limit | value | checked in |
//! |---|---|---|
//! | lead-in, lead-out, clearance | [`MAX_APPROACH_MM`] | [`crate::CutSettings::validate`] |
//! | clamp length | [`MAX_CLAMP_MM`] | [`crate::CutSettings::validate`] |
//! | spark gap | [`MAX_SPARK_GAP_MM`] | [`crate::CutSettings::validate`] |
//! | tolerance stated on the sheet | [`MAX_TOLERANCE_MM`] | [`crate::CutSettings::validate`] |
//! | tube outer diameter | [`MAX_OUTER_DIAMETER_MM`] | [`crate::Profile::new`] |
//! | number of notches | [`MAX_NOTCHES`] | [`crate::Profile::new`] |
//! | each notch opening and tooth height, and the part length | [`MAX_PART_LENGTH_MM`] | [`crate::Profile::new`] |
//! | the programmed wire path | [`MAX_WIRE_PATH_MM`] | [`crate::Profile::new`] |
//! | codes per dialect list, characters per code | [`MAX_DIALECT_LINES`], [`MAX_CODE_CHARS`] | [`crate::Dialect::validate`] |
//! | lines of a program read back | [`MAX_PROGRAM_LINES`] | [`crate::Machine::run`] |
//! | wire path of a program read back | [`MAX_READ_PATH_MM`] | [`crate::Machine::run`] |

/// Longest lead-in, lead-out and air clearance \[mm\] (real: 0.5–5 mm).
pub const MAX_APPROACH_MM: f64 = 100.0;

/// Longest clamp (plain tube kept proximal of the last notch) \[mm\] (real: 10–50 mm).
pub const MAX_CLAMP_MM: f64 = 1000.0;

/// Largest spark gap \[mm\] (real: 0.005–0.05 mm).
pub const MAX_SPARK_GAP_MM: f64 = 0.5;

/// Largest tolerance stated on the cut sheet \[mm\] (real: 0.005–0.05 mm).
pub const MAX_TOLERANCE_MM: f64 = 1.0;

/// Largest tube outer diameter \[mm\] (real: 1–5 mm).
pub const MAX_OUTER_DIAMETER_MM: f64 = 50.0;

/// Most notches: the forward model's limit, so that every model can be cut.
pub const MAX_NOTCHES: usize = sidenotch_model::MAX_NOTCHES;

/// Longest part, tip to the end of the clamp, and so the longest notch opening or tooth
/// \[mm\] (real: a few hundred mm of tube at most).
pub const MAX_PART_LENGTH_MM: f64 = 2000.0;

/// Longest programmed wire path: lead-in, every notch, the air moves, lead-out \[mm\]
/// (real: below 1000 mm; sample 2 has 42 mm).
pub const MAX_WIRE_PATH_MM: f64 = 5000.0;

/// Longest wire path of a program the reader executes \[mm\]: twice [`MAX_WIRE_PATH_MM`],
/// so that every program the writer makes reads back (compensation and corner rounding
/// lengthen the path a little).
pub const MAX_READ_PATH_MM: f64 = 2.0 * MAX_WIRE_PATH_MM;

/// Most lines of a program the reader executes (a program of the writer has at most
/// about 7 per notch plus the dialect's codes: a few thousand).
pub const MAX_PROGRAM_LINES: usize = 100_000;

/// Most codes in each of a dialect's lists (`before_cut`, `after_notch`, `before_end`).
pub const MAX_DIALECT_LINES: usize = 32;

/// Most characters of one dialect code.
pub const MAX_CODE_CHARS: usize = 100;

/// A length for a message: plain below 10⁵ mm, `1e9` above.
pub(crate) fn shown_mm(v: f64) -> String {
    if v.abs() >= 1e5 {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}
