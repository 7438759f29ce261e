//! An instrument's config as text that runs as it is from where it is written.

use std::path::{Path, PathBuf};

use sidenotch_model::{Instrument, MaterialChoice};

/// The TOML of `inst` to be written at `dest`: a header comment naming the version and
/// the source, and a measured curve's path made to resolve from `dest`'s folder
/// (relative when the curve is inside it, absolute otherwise).
pub fn config_text(inst: &Instrument, dest: &Path) -> String {
    text_with_curve(inst, |abs| {
        let dir: PathBuf = dest
            .parent()
            .filter(|d| !d.as_os_str().is_empty())
            .map(|d| d.to_path_buf())
            .unwrap_or_else(|| PathBuf::from("."));
        let dir = dir.canonicalize().unwrap_or(dir);
        match abs.strip_prefix(&dir) {
            Ok(r) => r.display().to_string(),
            Err(_) => abs.display().to_string(),
        }
    })
}

/// The TOML of `inst` with a measured curve's path absolute: it reads back the same from
/// any folder (what a program passes to another process).
pub fn portable_config_text(inst: &Instrument) -> String {
    text_with_curve(inst, |abs| abs.display().to_string())
}

/// The config text with the measured curve's path given by `curve_path` of its absolute
/// path, and the header comment.
fn text_with_curve(inst: &Instrument, curve_path: impl Fn(&Path) -> String) -> String {
    let mut file = inst.to_file();
    if let MaterialChoice::Curve { resolved, .. } = inst.material()
        && let Some(material) = &mut file.material
    {
        let abs = resolved.canonicalize().unwrap_or_else(|_| resolved.clone());
        material.curve_csv = Some(curve_path(&abs));
    }
    // The source may hold any character (a newline in a path would end the comment).
    format!(
        "# Written by sidenotch {} from {}.\n{}",
        env!("CARGO_PKG_VERSION"),
        sidenotch_files::quoted(inst.source()),
        file.to_toml_string()
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_text_reads_back_as_the_same_instrument() {
        let inst = sidenotch_model::samples::instrument("sample-2").expect("embedded sample");
        let text = config_text(&inst, Path::new("out/design.toml"));
        assert!(text.starts_with("# Written by sidenotch "), "{text}");
        let back = Instrument::from_toml_str(&text, "design.toml", Path::new("out"), "design")
            .expect("the written text is a valid config");
        assert_eq!(back.notches(), inst.notches());
        assert_eq!(back.tube(), inst.tube());
        assert_eq!(back.mu(), inst.mu());
    }

    #[test]
    fn a_source_with_a_newline_stays_in_the_comment() {
        let inst = sidenotch_model::samples::instrument("sample-1")
            .expect("embedded sample")
            .to_builder()
            .source("a\nb.toml".to_string())
            .build()
            .expect("valid");
        let text = config_text(&inst, Path::new("x.toml"));
        assert!(text.lines().next().is_some_and(|l| l.starts_with('#')));
        assert!(
            !text.lines().nth(1).is_some_and(|l| l.starts_with("b.toml")),
            "{text}"
        );
    }
}
