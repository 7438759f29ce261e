//! User input in messages: at most 80 characters, control characters escaped, so that a
//! message stays one line and never carries more of the input than needed to find it.

use std::path::Path;

/// The most characters of user input a message repeats.
pub const MAX_ECHO_CHARS: usize = 80;

/// `text` for a message: control characters as `\n`, `\r`, `\t` or `\u{..}`, and at most
/// [`MAX_ECHO_CHARS`] characters (the first 38 and the last 38 around `...`).
pub fn quoted(text: &str) -> String {
    let escaped: Vec<String> = text
        .chars()
        .map(|c| match c {
            '\n' => "\\n".to_string(),
            '\r' => "\\r".to_string(),
            '\t' => "\\t".to_string(),
            c if c.is_control() => format!("\\u{{{:x}}}", c as u32),
            c => c.to_string(),
        })
        .collect();
    let len: usize = escaped.iter().map(|s| s.chars().count()).sum();
    if len <= MAX_ECHO_CHARS {
        return escaped.concat();
    }
    let keep = (MAX_ECHO_CHARS - 3) / 2;
    let mut head = String::new();
    for s in &escaped {
        if head.chars().count() + s.chars().count() > keep {
            break;
        }
        head.push_str(s);
    }
    let mut tail: Vec<&str> = Vec::new();
    let mut n = 0;
    for s in escaped.iter().rev() {
        if n + s.chars().count() > keep {
            break;
        }
        n += s.chars().count();
        tail.push(s);
    }
    tail.reverse();
    format!("{head}...{}", tail.concat())
}

/// A path for a message (see [`quoted`]).
pub fn shown(path: &Path) -> String {
    quoted(&path.to_string_lossy())
}

/// Characters a terminal would act on instead of printing: C0/C1 controls, and the
/// bidirectional overrides and isolates that reorder the rest of the line.
pub fn is_unsafe(c: char) -> bool {
    c.is_control()
        || matches!(c, '\u{200e}' | '\u{200f}' | '\u{202a}'..='\u{202e}' | '\u{2066}'..='\u{2069}' | '\u{feff}')
}

/// `s` with control characters escaped (`\n`, `\t`, `\u{1b}`), at most `max` characters
/// (`…` marks a cut; an escape is never cut in two).
pub fn escape_bounded(s: &str, max: usize) -> String {
    let mut out = String::new();
    let mut used = 0usize;
    for c in s.chars() {
        let piece: String = if !is_unsafe(c) {
            c.to_string()
        } else {
            let e: String = c.escape_debug().collect();
            if e.chars().count() > 1 {
                e
            } else {
                c.escape_unicode().collect()
            }
        };
        let n = piece.chars().count();
        if used + n > max {
            out.push('…');
            return out;
        }
        used += n;
        out.push_str(&piece);
    }
    out
}

/// `s` as a message may quote it: in backticks, control characters escaped, at most
/// [`MAX_ECHO_CHARS`] characters of it (then `…`). For text the user typed (an option's
/// value), never for the content of a file.
///
/// ```
/// use sidenotch_files::quote_input;
/// assert_eq!(quote_input("Force (mN)"), "`Force (mN)`");
/// assert_eq!(quote_input("a\nb"), "`a\\nb`");
/// assert!(quote_input(&"x".repeat(500)).chars().count() <= 80 + 3);
/// ```
pub fn quote_input(s: &str) -> String {
    format!("`{}`", escape_bounded(s, MAX_ECHO_CHARS))
}

/// A number read from a file, for a message: its shortest form, never longer than 24
/// characters (`1e300` is not written out in 301 digits). Messages never repeat a cell's text: the file
/// may be anything, so a number the reader parsed is shown this way.
pub fn short_number(x: f64) -> String {
    if x == 0.0 {
        "0".into()
    } else if (1e-4..1e9).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_text_is_kept_and_control_characters_are_escaped() {
        assert_eq!(quoted("configs/a.toml"), "configs/a.toml");
        assert_eq!(quoted("a\nb\rc\u{7}"), "a\\nb\\rc\\u{7}");
    }

    #[test]
    fn long_text_keeps_both_ends_within_the_limit() {
        let long = format!("/{}/end.csv", "x".repeat(500));
        let q = quoted(&long);
        assert!(q.chars().count() <= MAX_ECHO_CHARS, "{q}");
        assert!(q.starts_with("/xxx") && q.ends_with("/end.csv") && q.contains("..."));
        let nl = "\n".repeat(200);
        assert!(quoted(&nl).chars().count() <= MAX_ECHO_CHARS);
        assert!(!quoted(&nl).contains('\n'));
    }
}
