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
