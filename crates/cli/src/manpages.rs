//! `sidenotch man [--out DIR]`: the manual pages (roff, clap_mangen) of `sidenotch`, one per
//! command, and of `sidenotch-design`, written as one transaction like every output.

use std::path::{Path, PathBuf};

use anyhow::Result;
use clap::{Args, CommandFactory};
use clap_mangen::Man;

use crate::files::Session;

/// Arguments of `man`.
#[derive(Args, Debug)]
#[command(
    after_help = "Read one with `man -l out/man/sidenotch-simulate.1`, or install them with \
`sudo cp out/man/*.1 /usr/local/share/man/man1/`."
)]
pub struct ManArgs {
    /// Folder for the pages. Default: out/man/.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
}

/// Every page, as `(file name, roff text)`: `sidenotch.1`, `sidenotch-<command>.1` for each
/// command, and `sidenotch-design.1`.
pub fn pages() -> Result<Vec<(String, Vec<u8>)>> {
    let mut out = Vec::new();
    let mut top = crate::app::command().disable_help_subcommand(true);
    top.build();
    collect(&top, &mut out)?;
    collect(&crate::design::DesignArgs::command(), &mut out)?;
    Ok(out)
}

/// The page of `cmd` and of each of its visible commands (their display names, e.g.
/// `sidenotch-simulate`, come from the built parent).
fn collect(cmd: &clap::Command, out: &mut Vec<(String, Vec<u8>)>) -> Result<()> {
    let man = Man::new(cmd.clone()).manual("sidenotch");
    let mut text = Vec::new();
    man.render(&mut text)
        .map_err(|e| anyhow::anyhow!("cannot render the manual page of {}: {e}", cmd.get_name()))?;
    out.push((man.get_filename(), text));
    for sub in cmd.get_subcommands().filter(|s| !s.is_hide_set()) {
        collect(sub, out)?;
    }
    Ok(())
}

/// Run `man`: every manual page into the folder.
pub fn run(a: ManArgs, session: &Session) -> Result<()> {
    let dir = a.out.unwrap_or_else(|| Path::new("out").join("man"));
    let pages = pages()?;
    let paths: Vec<PathBuf> = pages.iter().map(|(name, _)| dir.join(name)).collect();
    session.plan_all(&paths)?;
    session.create_dir(&dir)?;
    for (path, (_, text)) in paths.iter().zip(&pages) {
        session.write(path, text)?;
    }
    let shown: Vec<String> = paths.iter().map(|p| p.display().to_string()).collect();
    eprintln!("wrote {}", shown.join(", "));
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_page_per_command_and_one_for_the_design_search() {
        let pages = pages().unwrap();
        let names: Vec<&str> = pages.iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(names[0], "sidenotch.1");
        for want in [
            "sidenotch-simulate.1",
            "sidenotch-man.1",
            "sidenotch-design.1",
        ] {
            assert!(names.contains(&want), "{want} in {names:?}");
        }
        assert!(!names.iter().any(|n| n.contains("help")), "{names:?}");
        for (name, text) in &pages {
            // After the preamble defining the apostrophe string, the title macro.
            let text = String::from_utf8_lossy(text);
            let first = text
                .lines()
                .find(|l| !l.starts_with(".ie") && !l.starts_with(".el"));
            assert!(first.is_some_and(|l| l.starts_with(".TH ")), "{name}");
        }
    }
}
