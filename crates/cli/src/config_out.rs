//! Writing instrument configs that run as they are from where they are written.

use std::path::Path;

use anyhow::Result;
use sidenotch::config_text::config_text;
use sidenotch_model::Instrument;

use crate::files::Session;

/// Write `inst` as TOML to `path`; a measured curve's path is made to resolve from there.
/// Returns the text written.
pub fn write_config(session: &Session, inst: &Instrument, path: &Path) -> Result<String> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        session.create_dir(dir)?;
    }
    let text = config_text(inst, path);
    session.write(path, &text)?;
    Ok(text)
}
