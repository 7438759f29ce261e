//! Every command example of README.md and docs/*.md runs as written, and where the page
//! shows what a command prints, the command prints that.
//!
//! How a page is read (the conventions a page follows):
//! - A ```` ```sh ```` block holds commands, one a line (a trailing `\` continues the line,
//!   `#` starts a comment). `sidenotch …`, `sidenotch-design …` and `cargo run --release
//!   --bin NAME -- …` run the binaries of this build; other `cargo` commands (install,
//!   build, test, bench) are not run; a `cargo run` of anything else, or any other command,
//!   must be in a skipped block.
//! - A ```` ```text ```` (or unlabelled) block right after a `sh` block, with only blank
//!   lines between, is what the last command of that block prints (standard output and
//!   error together, as on a terminal).
//! - A ```` ```console ```` block holds `$ ` lines, the commands, each followed by what it
//!   prints.
//! - Shown output is compared line by line, trailing spaces aside: a line `…` stands for any
//!   number of lines, `…` within a line for any text, and a number followed by ` s`, `ms`,
//!   `µs` or `/s` (a duration or a rate) for any number.
//! - HTML comments steer the test and are invisible on the page:
//!   `<!-- doc-test: cwd DIR -->` runs the commands below it from DIR (relative to the
//!   repository; default: the repository's root); `<!-- doc-test: file NAME -->` saves the
//!   next block as NAME in that folder; `<!-- doc-test: skip (reason) -->` does not run the
//!   next block.
//!
//! Each page runs in order in its own temporary copy of `configs/` and `docs/`, so later
//! commands see what earlier ones wrote and nothing is written into the repository.

mod common;

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use common::root;
use pulldown_cmark::{CodeBlockKind, Event, Parser, Tag, TagEnd};
use regex::Regex;

/// A fenced block of a page.
struct Block {
    /// Its info string (`sh`, `console`, `text`, ``).
    info: String,
    text: String,
    /// 1-based line of the opening fence.
    line: usize,
    /// Byte range of the block in the page.
    start: usize,
    end: usize,
    /// The directives (`cwd …`, `file …`, `skip …`) between the previous block and this one.
    directives: Vec<String>,
}

/// Every fenced block of `page`, with the `doc-test:` directives before each.
fn blocks(page: &str) -> Vec<Block> {
    let mut out = Vec::new();
    let mut directives = Vec::new();
    let mut open: Option<(String, usize)> = None;
    let mut text = String::new();
    for (event, range) in Parser::new(page).into_offset_iter() {
        match event {
            Event::Html(h) | Event::InlineHtml(h) => {
                for part in h.split("<!--").skip(1) {
                    let body = part.split("-->").next().unwrap_or("").trim();
                    if let Some(d) = body.strip_prefix("doc-test:") {
                        directives.push(d.trim().to_string());
                    }
                }
            }
            Event::Start(Tag::CodeBlock(CodeBlockKind::Fenced(info))) => {
                open = Some((info.to_string(), range.start));
                text.clear();
            }
            Event::Text(t) if open.is_some() => text.push_str(&t),
            Event::End(TagEnd::CodeBlock) => {
                if let Some((info, start)) = open.take() {
                    out.push(Block {
                        info: info.split_whitespace().next().unwrap_or("").to_string(),
                        text: text.clone(),
                        line: page[..start].lines().count() + 1,
                        start,
                        end: range.end,
                        directives: std::mem::take(&mut directives),
                    });
                }
            }
            _ => {}
        }
    }
    out
}

/// A command of a page and what the page shows it printing.
struct Example {
    args: Vec<String>,
    expected: Option<String>,
    line: usize,
}

/// The lines of a `sh` block, continuations joined and comments dropped.
fn sh_lines(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut current = String::new();
    for raw in text.lines() {
        // A `#` after a space (or first) and outside double quotes starts a comment.
        let line = match raw.find(" #").or(raw.starts_with('#').then_some(0)) {
            Some(k) if raw[..k].matches('"').count() % 2 == 0 => &raw[..k],
            _ => raw,
        };
        match line.trim_end().strip_suffix('\\') {
            Some(head) => current.push_str(head),
            None => {
                current.push_str(line);
                if !current.trim().is_empty() {
                    out.push(current.trim().to_string());
                }
                current.clear();
            }
        }
    }
    out
}

/// The binary a command runs and its arguments; `None` for a cargo command that is not run.
fn binary(words: &[String], at: &str) -> Option<(&'static str, Vec<String>)> {
    let bin = |name: &str| match name {
        "sidenotch" => env!("CARGO_BIN_EXE_sidenotch"),
        "sidenotch-design" => env!("CARGO_BIN_EXE_sidenotch-design"),
        other => panic!("{at}: `{other}` is not a binary of this workspace"),
    };
    match words.first().map(String::as_str) {
        Some(name @ ("sidenotch" | "sidenotch-design")) => Some((bin(name), words[1..].to_vec())),
        Some("cargo") if words.get(1).is_some_and(|w| w == "run") => {
            let k = words
                .iter()
                .position(|w| w == "--bin")
                .unwrap_or_else(|| panic!("{at}: `cargo run` of no --bin: skip the block"));
            let rest = words
                .iter()
                .position(|w| w == "--")
                .map_or(words.len(), |p| p + 1);
            Some((bin(&words[k + 1]), words[rest..].to_vec()))
        }
        Some("cargo") => None,
        _ => panic!(
            "{at}: `{}` is not a command this test runs: skip the block",
            words.join(" ")
        ),
    }
}

/// The expected text as a line pattern: `None` for a line `…` (any lines), else a regex.
fn patterns(expected: &str) -> Vec<Option<Regex>> {
    let timing = Regex::new(r"\d+(?:\.\d+)?( ?(?:s|ms|µs)\b|/s\b)").unwrap();
    expected
        .lines()
        .map(str::trim_end)
        .map(|line| {
            if line.trim() == "…" {
                return None;
            }
            let mut re = String::from("^");
            for (k, piece) in line.split('…').enumerate() {
                if k > 0 {
                    re.push_str(".*");
                }
                let mut last = 0;
                for c in timing.captures_iter(piece) {
                    let m = c.get(0).unwrap();
                    re.push_str(&regex::escape(&piece[last..m.start()]));
                    re.push_str(r"\d+(?:\.\d+)?");
                    re.push_str(&regex::escape(&c[1]));
                    last = m.end();
                }
                re.push_str(&regex::escape(&piece[last..]));
            }
            re.push('$');
            Some(Regex::new(&re).unwrap())
        })
        .collect()
}

/// Whether `actual` (its lines, trailing spaces aside) matches the patterns.
fn matches(pats: &[Option<Regex>], actual: &[&str]) -> bool {
    match pats.split_first() {
        None => actual.is_empty(),
        Some((None, rest)) => (0..=actual.len()).any(|k| matches(rest, &actual[k..])),
        Some((Some(re), rest)) => actual
            .split_first()
            .is_some_and(|(line, more)| re.is_match(line.trim_end()) && matches(rest, more)),
    }
}

/// Run `bin args` in `cwd`; (exit code, standard output and error interleaved).
fn run(bin: &str, args: &[String], cwd: &Path) -> (Option<i32>, String) {
    let (mut reader, writer) = std::io::pipe().expect("a pipe");
    let mut child = {
        let mut cmd = Command::new(bin);
        cmd.args(args)
            .current_dir(cwd)
            .stdin(std::process::Stdio::null())
            .stdout(writer.try_clone().expect("pipe"))
            .stderr(writer);
        cmd.spawn().expect("the binary runs")
    };
    let mut text = String::new();
    reader.read_to_string(&mut text).expect("output");
    (child.wait().expect("exit").code(), text)
}

/// Copy `from` into `to` (folders recursively).
fn copy_tree(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let entry = entry.unwrap();
        let target = to.join(entry.file_name());
        if entry.file_type().unwrap().is_dir() {
            copy_tree(&entry.path(), &target);
        } else {
            std::fs::copy(entry.path(), target).unwrap();
        }
    }
}

/// The examples of one page, run in order in a fresh copy: (how many ran, the failures).
fn check_page(rel: &str) -> (usize, Vec<String>) {
    let page = std::fs::read_to_string(root().join(rel)).unwrap();
    let tmp = tempfile::tempdir().unwrap();
    for dir in ["configs", "docs"] {
        copy_tree(&root().join(dir), &tmp.path().join(dir));
    }
    let mut cwd: PathBuf = tmp.path().to_path_buf();
    let blocks = blocks(&page);
    let mut ran = 0;
    let mut failures = Vec::new();
    let mut k = 0;
    while k < blocks.len() {
        let b = &blocks[k];
        let at = format!("{rel}:{}", b.line);
        let mut skip = false;
        let mut save_as = None;
        for d in &b.directives {
            if let Some(dir) = d.strip_prefix("cwd ") {
                cwd = tmp.path().join(dir.trim());
                assert!(cwd.is_dir(), "{at}: cwd {dir} is not a folder");
            } else if let Some(reason) = d.strip_prefix("skip") {
                let reason = reason.trim();
                assert!(
                    reason.starts_with('(') && reason.len() > 4,
                    "{at}: a skip says why"
                );
                skip = true;
            } else if let Some(name) = d.strip_prefix("file ") {
                save_as = Some(name.trim().to_string());
            } else {
                panic!("{at}: unknown directive `doc-test: {d}`");
            }
        }
        if let Some(name) = save_as {
            std::fs::write(cwd.join(name), &b.text).unwrap();
        }
        let shown_next = blocks.get(k + 1).filter(|n| {
            (n.info.is_empty() || n.info == "text")
                && page[b.end..n.start].trim().is_empty()
                && n.directives.is_empty()
        });
        let examples: Vec<Example> = match b.info.as_str() {
            "sh" => {
                let lines = sh_lines(&b.text);
                let n = lines.len();
                if shown_next.is_some() {
                    k += 1;
                }
                lines
                    .into_iter()
                    .enumerate()
                    .map(|(i, l)| Example {
                        args: shlex::split(&l).unwrap_or_else(|| panic!("{at}: quoting: {l}")),
                        expected: (i + 1 == n)
                            .then(|| shown_next.map(|s| s.text.clone()))
                            .flatten(),
                        line: b.line,
                    })
                    .collect()
            }
            "console" => {
                let mut v: Vec<Example> = Vec::new();
                let mut pending = String::new();
                for (i, line) in b.text.lines().enumerate() {
                    if !pending.is_empty() || line.starts_with("$ ") {
                        let l = line.strip_prefix("$ ").unwrap_or(line);
                        match l.trim_end().strip_suffix('\\') {
                            Some(head) => pending.push_str(head),
                            None => {
                                pending.push_str(l);
                                let args = shlex::split(&pending)
                                    .unwrap_or_else(|| panic!("{at}: quoting: {pending}"));
                                let line = b.line + i + 1;
                                v.push(Example {
                                    args,
                                    expected: Some(String::new()),
                                    line,
                                });
                                pending.clear();
                            }
                        }
                    } else if let Some(e) = v.last_mut().and_then(|e| e.expected.as_mut()) {
                        e.push_str(line);
                        e.push('\n');
                    } else {
                        panic!("{at}: a console block starts with `$ `");
                    }
                }
                v
            }
            _ => Vec::new(),
        };
        k += 1;
        if skip {
            continue;
        }
        for ex in examples {
            let at = format!("{rel}:{}", ex.line);
            let Some((bin, args)) = binary(&ex.args, &at) else {
                continue;
            };
            let t0 = Instant::now();
            let (code, out) = run(bin, &args, &cwd);
            eprintln!(
                "{at}: {:.1} s: {}",
                t0.elapsed().as_secs_f64(),
                ex.args.join(" ")
            );
            ran += 1;
            let shown = ex.args.join(" ");
            if code != Some(0) {
                failures.push(format!("{at}: `{shown}` exits with {code:?}:\n{out}"));
                continue;
            }
            if let Some(expected) = ex.expected.filter(|e| !e.trim().is_empty()) {
                let actual: Vec<&str> = out.lines().collect();
                if !matches(&patterns(&expected), &actual) {
                    failures.push(format!(
                        "{at}: `{shown}` prints what the page does not show.\n--- page:\n{expected}--- printed:\n{out}"
                    ));
                }
            }
        }
    }
    (ran, failures)
}

/// README.md and every page of docs/.
fn pages() -> Vec<String> {
    let mut v = vec!["README.md".to_string()];
    let mut docs: Vec<String> = std::fs::read_dir(root().join("docs"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".md"))
        .map(|n| format!("docs/{n}"))
        .collect();
    docs.sort();
    v.extend(docs);
    v
}

/// The pages with command examples, each run by a test of its own below (in parallel).
const PAGES: [&str; 9] = [
    "README.md",
    "docs/adding-an-effect.md",
    "docs/design.md",
    "docs/export.md",
    "docs/model.md",
    "docs/python.md",
    "docs/scale.md",
    "docs/tutorial-missing-effect.md",
    "docs/tutorial-real-bench.md",
];

/// Run the examples of `page`; every failure of the page is reported at once.
fn check(page: &str) {
    let t0 = Instant::now();
    let (ran, failures) = check_page(page);
    eprintln!(
        "{page}: {ran} commands in {:.1} s",
        t0.elapsed().as_secs_f64()
    );
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

#[test]
fn every_page_with_a_command_example_is_checked() {
    let with_examples: Vec<String> = pages()
        .into_iter()
        .filter(|p| {
            let text = std::fs::read_to_string(root().join(p)).unwrap();
            blocks(&text)
                .iter()
                .any(|b| b.info == "sh" || b.info == "console")
        })
        .collect();
    assert_eq!(
        with_examples, PAGES,
        "add the page to PAGES and a test for it"
    );
}

#[test]
fn readme() {
    check(PAGES[0]);
}

#[test]
fn adding_an_effect() {
    check(PAGES[1]);
}

#[test]
fn design() {
    check(PAGES[2]);
}

#[test]
fn export() {
    check(PAGES[3]);
}

#[test]
fn model() {
    check(PAGES[4]);
}

/// Its install command is skipped; its Python blocks run in the package's tests.
#[test]
fn python() {
    check(PAGES[5]);
}

/// Its cluster commands are skipped; the study runs in the package's tests at small size.
#[test]
fn scale() {
    check(PAGES[6]);
}

#[test]
fn tutorial_missing_effect() {
    check(PAGES[7]);
}

#[test]
fn tutorial_real_bench() {
    check(PAGES[8]);
}

#[test]
fn the_conventions_read_pages_as_documented() {
    let page = "<!-- doc-test: cwd docs -->\n\n```sh\nsidenotch info \\\n  --config a.toml   # why\ncargo nextest run\n```\n\n```text\nshown\n```\n\nprose\n\n```\nnot shown\n```\n";
    let b = blocks(page);
    assert_eq!(b.len(), 3);
    assert_eq!(b[0].directives, ["cwd docs"]);
    assert_eq!((b[0].info.as_str(), b[0].line), ("sh", 3));
    let lines = sh_lines(&b[0].text);
    assert_eq!(
        lines,
        ["sidenotch info   --config a.toml", "cargo nextest run"]
    );
    assert!(page[b[0].end..b[1].start].trim().is_empty());
    assert!(!page[b[1].end..b[2].start].trim().is_empty());
    let p = patterns("search: 31241 candidates in 2.9 s (10710/s on 2 threads)\n…\nwrote a, …\n");
    let line = "search: 31241 candidates in 3.4 s (9100/s on 2 threads)";
    assert!(matches(&p, &[line, "x", "y", "wrote a, b, c"]));
    assert!(matches(&p, &[line, "wrote a, b"]));
    assert!(!matches(
        &p,
        &[&line.replace("31241", "31242"), "wrote a, b"]
    ));
    assert!(!matches(&p, &[line]));
    let words = |s: &str| shlex::split(s).unwrap();
    assert!(binary(&words("cargo nextest run --workspace"), "t").is_none());
    let (bin, args) = binary(
        &words("cargo run --release --bin sidenotch -- simulate"),
        "t",
    )
    .unwrap();
    assert_eq!(bin, env!("CARGO_BIN_EXE_sidenotch"));
    assert_eq!(args, ["simulate"]);
}
