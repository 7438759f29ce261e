//! What a new user reads before any run: the help of every command, the shell completion
//! scripts and the manual pages of both binaries.

mod common;

use common::{assert_refused, sidenotch, sidenotch_design, stderr, stdout};

/// Every command of `sidenotch`, as `--help` lists them.
const COMMANDS: [&str; 12] = [
    "simulate",
    "compare",
    "fit",
    "diagnose",
    "calibrate",
    "synth",
    "import",
    "sweep",
    "export",
    "info",
    "completions",
    "man",
];

/// Whether a roff page starts with its title macro (after the preamble that defines the
/// apostrophe string).
fn starts_with_title(page: &str) -> bool {
    page.lines()
        .find(|l| !l.starts_with(".ie") && !l.starts_with(".el"))
        .is_some_and(|l| l.starts_with(".TH "))
}

/// The command names of the `Commands:` section of a help text.
fn listed_commands(help: &str) -> Vec<String> {
    help.lines()
        .skip_while(|l| !l.starts_with("Commands:"))
        .skip(1)
        .take_while(|l| l.starts_with("  "))
        .filter_map(|l| l.split_whitespace().next().map(str::to_string))
        .collect()
}

#[test]
fn the_top_help_names_every_command_and_the_design_binary() {
    let tmp = tempfile::tempdir().unwrap();
    let o = sidenotch(tmp.path(), &["--help"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let help = stdout(&o);
    let mut want: Vec<String> = COMMANDS.iter().map(|c| c.to_string()).collect();
    want.push("help".into());
    assert_eq!(listed_commands(&help), want, "{help}");
    // The header is true: `design` is the other binary, not a command of this one.
    let header: String = help.lines().take_while(|l| !l.is_empty()).collect();
    assert!(header.contains("`sidenotch-design`"), "{header}");
    assert!(!header.contains("diagnose, design"), "{header}");
    // sidenotch-design's header says what it does, not the crate's list of commands.
    let o = sidenotch_design(tmp.path(), &["--help"]);
    assert_eq!(o.status.code(), Some(0));
    let first = stdout(&o).lines().next().unwrap_or_default().to_string();
    assert!(
        first.starts_with("Design a side-notched tube instrument") && !first.contains("simulate"),
        "{first}"
    );
}

#[test]
fn every_command_says_what_it_does() {
    let tmp = tempfile::tempdir().unwrap();
    for c in COMMANDS {
        let o = sidenotch(tmp.path(), &[c, "--help"]);
        assert_eq!(o.status.code(), Some(0), "{c}: {}", stderr(&o));
        let help = stdout(&o);
        let about = help.lines().next().unwrap_or_default();
        assert!(
            about.len() > 20 && !about.starts_with("Usage"),
            "{c}: {help}"
        );
        assert!(
            help.contains(&format!("Usage: sidenotch {c}")),
            "{c}: {help}"
        );
    }
}

#[test]
fn completion_scripts_name_every_command() {
    let tmp = tempfile::tempdir().unwrap();
    for shell in ["bash", "zsh", "fish", "elvish", "powershell"] {
        let o = sidenotch(tmp.path(), &["completions", shell]);
        assert_eq!(o.status.code(), Some(0), "{shell}: {}", stderr(&o));
        let script = stdout(&o);
        for c in COMMANDS {
            assert!(script.contains(c), "{shell}: no `{c}`");
        }
        // Options by name (fish writes `-l forces`, the others `--forces`).
        for option in ["forces", "config", "print"] {
            assert!(script.contains(option), "{shell}: no `{option}`");
        }
        let o = sidenotch(
            tmp.path(),
            &["completions", shell, "--bin", "sidenotch-design"],
        );
        assert_eq!(o.status.code(), Some(0), "{shell}: {}", stderr(&o));
        let script = stdout(&o);
        for option in ["sidenotch-design", "target", "lumen", "max-overbend"] {
            assert!(script.contains(option), "{shell} design: no `{option}`");
        }
    }
    let o = sidenotch(tmp.path(), &["completions", "tcsh"]);
    assert_refused(&o, &["tcsh"]);
}

#[test]
fn manual_pages_name_every_command_and_are_written_once() {
    let tmp = tempfile::tempdir().unwrap();
    let o = sidenotch(tmp.path(), &["man", "--out", "man"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let dir = tmp.path().join("man");
    let page = |name: &str| {
        std::fs::read_to_string(dir.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
    };
    let top = page("sidenotch.1");
    assert!(starts_with_title(&top), "{top}");
    for c in COMMANDS {
        assert!(
            top.contains(&format!("sidenotch\\-{c}(1)")),
            "top page: no {c}"
        );
        let sub = page(&format!("sidenotch-{c}.1"));
        assert!(starts_with_title(&sub), "{c}");
        assert!(sub.contains(&format!("sidenotch\\-{c}")), "{c}");
    }
    let design = page("sidenotch-design.1");
    assert!(starts_with_title(&design) && design.contains("\\-\\-target"));
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names.len(), COMMANDS.len() + 2, "{names:?}");
    // Written like every output: not again without --force, and then nothing changes.
    std::fs::write(dir.join("sidenotch-fit.1"), "mine").unwrap();
    let o = sidenotch(tmp.path(), &["man", "--out", "man"]);
    assert_refused(&o, &["exists; use --force"]);
    assert_eq!(page("sidenotch-fit.1"), "mine");
    let o = sidenotch(tmp.path(), &["man", "--out", "man", "--force"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(starts_with_title(&page("sidenotch-fit.1")));
}
