//! Writing instrument configs that run as they are from where they are written.

use std::path::{Path, PathBuf};

use anyhow::Result;
use sidenotch_model::{Instrument, MaterialChoice};

/// Write `inst` as TOML to `path`; a measured curve's path is made to resolve from there.
/// Returns the text written.
pub fn write_config(inst: &Instrument, path: &Path) -> Result<String> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        crate::files::create_dir(dir)?;
    }
    let mut file = inst.to_file();
    if let MaterialChoice::Curve { resolved, .. } = inst.material()
        && let Some(material) = &mut file.material
    {
        let abs = resolved.canonicalize().unwrap_or_else(|_| resolved.clone());
        let dir: PathBuf = path
            .parent()
            .filter(|d| !d.as_os_str().is_empty())
            .map(|d| d.to_path_buf())
            .unwrap_or_else(|| PathBuf::from("."));
        let dir = dir.canonicalize().unwrap_or(dir);
        material.curve_csv = Some(match abs.strip_prefix(&dir) {
            Ok(r) => r.display().to_string(),
            Err(_) => abs.display().to_string(),
        });
    }
    // The source may hold any character (a newline in a path would end the comment).
    let text = format!(
        "# Written by sidenotch {} from {}.\n{}",
        env!("CARGO_PKG_VERSION"),
        sidenotch_files::quoted(inst.source()),
        file.to_toml_string()
    );
    crate::files::write(path, &text)?;
    Ok(text)
}
