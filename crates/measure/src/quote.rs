//! What a message may repeat of the user's input.
//!
//! Messages never quote the content of a file that failed to parse (a cell, a header, a
//! line: the file may be anything, `/etc/shadow` included); they name the file, the line
//! and the column and state the rule that was broken. Text the user typed on the command
//! line (a `--columns` name) may be quoted, through [`quote_input`]: in backticks, at most
//! [`MAX_QUOTED_CHARS`] characters, control characters escaped, so that a message stays
//! one short line.

/// Most characters of user input one quotation holds (escapes included).
pub const MAX_QUOTED_CHARS: usize = sidenotch_files::MAX_ECHO_CHARS;

pub use sidenotch_files::{escape_bounded, is_unsafe, quote_input};

/// A file name (or an option with its value) for a message: control characters escaped
/// (a name is the user's own, so it is not shortened).
pub(crate) fn file_name(s: &str) -> String {
    if s.chars().any(is_unsafe) {
        escape_bounded(s, usize::MAX)
    } else {
        s.to_string()
    }
}

pub use sidenotch_files::short_number;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quotes_are_short_one_line_and_escaped() {
        assert_eq!(quote_input("Force (mN)"), "`Force (mN)`");
        assert_eq!(quote_input("a\nb\tc\u{1b}[31m"), "`a\\nb\\tc\\u{1b}[31m`");
        assert_eq!(quote_input("x\u{202e}y"), "`x\\u{202e}y`");
        let long = quote_input(&"é".repeat(500));
        assert_eq!(long.chars().count(), 80 + 3);
        assert!(long.ends_with("…`"));
        // An escape is never cut in two.
        let esc = quote_input(&format!("{}\n", "a".repeat(79)));
        assert_eq!(esc, format!("`{}…`", "a".repeat(79)));
        assert!(!quote_input(&"\r\n".repeat(100)).contains(['\r', '\n']));
    }

    #[test]
    fn numbers_stay_short() {
        assert_eq!(short_number(0.5), "0.5");
        assert_eq!(short_number(-0.5), "-0.5");
        assert_eq!(short_number(12.0), "12");
        assert_eq!(short_number(1e300), "1e300");
        assert_eq!(short_number(-1.5e-300), "-1.5e-300");
        assert!(
            short_number(f64::MAX).len() <= 24,
            "{}",
            short_number(f64::MAX)
        );
        assert!(short_number(123456789.123).len() <= 24);
    }
}
