//! `sidenotch completions SHELL [--bin sidenotch-design]`: a shell completion script for
//! either binary, printed on standard output (clap_complete).

use std::io::Write;

use anyhow::Result;
use clap::{Args, CommandFactory, ValueEnum};
use clap_complete::aot::{Shell, generate};

/// The binaries a script completes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Binary {
    /// `sidenotch` and its commands.
    Sidenotch,
    /// The design search, `sidenotch-design`.
    #[value(name = "sidenotch-design")]
    SidenotchDesign,
}

/// Arguments of `completions`.
#[derive(Args, Debug)]
#[command(after_help = "Install, e.g.:
  bash: sidenotch completions bash > ~/.local/share/bash-completion/completions/sidenotch
  zsh:  sidenotch completions zsh > ~/.zfunc/_sidenotch   (with fpath+=~/.zfunc)
  fish: sidenotch completions fish > ~/.config/fish/completions/sidenotch.fish
The same with `--bin sidenotch-design` (file name sidenotch-design) completes the design search.")]
pub struct CompletionsArgs {
    /// The shell the script is for.
    #[arg(value_enum)]
    pub shell: Shell,
    /// The binary to complete.
    #[arg(long, value_enum, default_value_t = Binary::Sidenotch)]
    pub bin: Binary,
}

/// The completion script of `bin` for `shell`.
pub fn script(shell: Shell, bin: Binary) -> Vec<u8> {
    let (mut cmd, name) = match bin {
        Binary::Sidenotch => (crate::app::command(), "sidenotch"),
        Binary::SidenotchDesign => (crate::design::DesignArgs::command(), "sidenotch-design"),
    };
    let mut out = Vec::new();
    generate(shell, &mut cmd, name, &mut out);
    out
}

/// Run `completions`: the script on standard output.
pub fn run(a: CompletionsArgs) -> Result<()> {
    let text = script(a.shell, a.bin);
    // A closed pipe (e.g. `| head`) is not an error.
    let _ = std::io::stdout().lock().write_all(&text);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_shell_gets_a_script_naming_the_binary() {
        for shell in Shell::value_variants() {
            for bin in [Binary::Sidenotch, Binary::SidenotchDesign] {
                let text = String::from_utf8(script(*shell, bin)).unwrap();
                let name = match bin {
                    Binary::Sidenotch => "sidenotch",
                    Binary::SidenotchDesign => "sidenotch-design",
                };
                assert!(text.contains(name), "{shell:?} {bin:?}");
            }
        }
        let design = String::from_utf8(script(Shell::Bash, Binary::SidenotchDesign)).unwrap();
        assert!(design.contains("--target") && design.contains("--lumen"));
    }
}
