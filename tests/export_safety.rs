//! `sidenotch export` with hostile input, end to end (the real binary in a temporary
//! folder), found by an adversarial user: a design name with a carriage return
//! (`x\rG00 X-50 Y-50`) must not put a block into the program, nor a line break into the
//! drawing, the DXF or the sheet; a machine file whose codes hold a CR or LF is refused
//! naming the file and the field; `--lead-in 1e9mm` and a 10⁶ mm beam are refused at once,
//! naming the option or field, instead of sampling the path until memory runs out.

mod common;

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use common::{assert_refused, root, sidenotch, stderr};

/// A config from sample 2 with its `name = "sample-2"` line replaced by `name_line`
/// (TOML) and, optionally, one more replacement.
fn config(dir: &Path, file: &str, name_line: &str, also: Option<(&str, &str)>) -> PathBuf {
    let mut text = std::fs::read_to_string(root().join("configs").join("sample-2.toml"))
        .unwrap()
        .replacen("name = \"sample-2\"", name_line, 1);
    if let Some((from, to)) = also {
        assert!(text.contains(from), "{from}");
        text = text.replacen(from, to, 1);
    }
    let path = dir.join(file);
    std::fs::write(&path, text).unwrap();
    path
}

/// The files of a folder by their endings (`.nc`, `.svg`, `.dxf`, `-sheet.md`).
fn by_ending(dir: &Path, ending: &str) -> Vec<u8> {
    let mut found: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.to_string_lossy().ends_with(ending))
        .collect();
    assert_eq!(found.len(), 1, "{ending} in {}: {found:?}", dir.display());
    std::fs::read(found.pop().unwrap()).unwrap()
}

fn export(cwd: &Path, args: &[&str]) -> std::process::Output {
    let mut all = vec!["export"];
    all.extend_from_slice(args);
    sidenotch(cwd, &all)
}

fn printable(line: &str) -> bool {
    line.chars().all(|c| (' '..='~').contains(&c))
}

/// The code blocks of a program (comments left out).
fn blocks(nc: &str) -> Vec<&str> {
    nc.lines().filter(|l| !l.starts_with('(')).collect()
}

#[test]
fn a_name_with_cr_lf_and_comment_delimiters_puts_no_block_into_the_program() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let plain = d.join("plain");
    let o = export(
        d,
        &[
            "--config",
            root().join("configs/sample-2.toml").to_str().unwrap(),
            "--out",
            plain.to_str().unwrap(),
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let hostile = config(
        d,
        "hostile.toml",
        "name = \"x\\rG00 X-50 Y-50\\n(y); % \\u00e9<b>|\"",
        None,
    );
    let out = d.join("out");
    let o = export(
        d,
        &[
            "--config",
            hostile.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
    );
    if o.status.code() == Some(2) {
        // Refusing such a name when the config is read is as safe.
        assert_refused(&o, &["name"]);
        assert!(!out.exists());
        return;
    }
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let nc = String::from_utf8(by_ending(&out, ".nc")).unwrap();
    let plain_nc = String::from_utf8(by_ending(&plain, ".nc")).unwrap();
    for (i, l) in nc.split('\n').enumerate() {
        assert!(printable(l), "G-code line {}: {l:?}", i + 1);
        assert!(!l.trim_start().starts_with("G00 X-50"), "injected: {l}");
        if let Some(body) = l.strip_prefix('(') {
            let body = body.strip_suffix(')').unwrap_or_else(|| panic!("{l}"));
            assert!(!body.contains(['(', ')', ';', '%']), "{l}");
        }
    }
    // The same blocks as the ordinary sample, line for line: only comments differ.
    assert_eq!(blocks(&nc), blocks(&plain_nc));
    assert_eq!(nc.lines().count(), plain_nc.lines().count());
    assert!(
        nc.contains("(design x_G00 X-50 Y-50__y__ _ _<b>| from hostile.toml"),
        "{nc}"
    );
    // The drawing, the sheet and the DXF: no control character but line ends, the same
    // number of lines as the ordinary sample's.
    for (ending, crlf) in [(".svg", false), ("-sheet.md", false), (".dxf", true)] {
        let text = String::from_utf8(by_ending(&out, ending)).unwrap();
        let plain_text = String::from_utf8(by_ending(&plain, ending)).unwrap();
        for l in text.split('\n') {
            let l = if crlf {
                l.strip_suffix('\r').unwrap_or(l)
            } else {
                l
            };
            assert!(!l.chars().any(char::is_control), "{ending}: {l:?}");
            if crlf || l.contains("x_G00") {
                assert!(printable(l), "{ending}: {l:?}");
            }
        }
        assert_eq!(text.lines().count(), plain_text.lines().count(), "{ending}");
    }
    let svg = String::from_utf8(by_ending(&out, ".svg")).unwrap();
    assert!(
        svg.contains(">x_G00 X-50 Y-50_(y); % _&lt;b&gt;|: side profile"),
        "{svg}"
    );
    let md = String::from_utf8(by_ending(&out, "-sheet.md")).unwrap();
    assert!(
        md.starts_with("# Cut sheet: x_G00 X-50 Y-50_(y); % __b__\n"),
        "{md}"
    );
}

#[test]
fn a_machine_file_with_a_cr_or_lf_in_a_code_is_refused_naming_the_file_and_the_field() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let out = d.join("out");
    for (toml, field, what) in [
        (
            "before_cut = [\"M60\\rG00 X-50 Y-50\"]",
            "before_cut[1]",
            "carriage return (CR)",
        ),
        (
            "after_notch = [\"M00\", \"M00\\nG00 X-50 Y-50\"]",
            "after_notch[2]",
            "line feed (LF)",
        ),
        (
            "program_number = \"O1000\\r\"",
            "program_number",
            "carriage return",
        ),
        (
            "before_end = [\"M50 (cut)\"]",
            "before_end[1]",
            "comment delimiter",
        ),
        ("metric = \"G21 %\"", "metric", "`%`"),
    ] {
        let machine = d.join("shop.toml");
        std::fs::write(&machine, format!("name = \"shop\"\n{toml}\n")).unwrap();
        let o = export(
            d,
            &[
                "--dialect",
                machine.to_str().unwrap(),
                "--out",
                out.to_str().unwrap(),
            ],
        );
        assert_refused(&o, &[&format!("shop.toml: {field}: "), what]);
    }
    assert!(!out.exists(), "nothing is written for a refused request");
}

#[test]
fn huge_lengths_are_refused_at_once_naming_the_option_or_field() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let out = d.join("out");
    let o_str = out.to_str().unwrap();
    let long = config(
        d,
        "long.toml",
        "name = \"long\"",
        Some(("beam_length_mm = 1.11", "beam_length_mm = 1e6")),
    );
    let cases: Vec<(Vec<&str>, Vec<&str>)> = vec![
        (
            vec!["--lead-in", "1e9mm"],
            vec!["--lead-in", "1e9 mm: at most 100 mm"],
        ),
        (
            vec!["--lead-out", "1e9mm"],
            vec!["--lead-out", "at most 100 mm"],
        ),
        (
            vec!["--clearance", "1e9mm"],
            vec!["--clearance", "at most 100 mm"],
        ),
        (vec!["--clamp", "1e9mm"], vec!["--clamp", "at most 1000 mm"]),
        (
            vec!["--config", long.to_str().unwrap()],
            vec!["long.toml", "notches[1].beam_length_mm"],
        ),
    ];
    for (extra, needles) in cases {
        let mut args = vec!["--out", o_str];
        args.extend(extra.iter().copied());
        let t = Instant::now();
        let o = export(d, &args);
        let took = t.elapsed();
        assert_refused(&o, &needles);
        // Refused before any path is sampled: well under the time of one real export.
        assert!(took < Duration::from_secs(20), "{extra:?} took {took:?}");
    }
    assert!(!out.exists(), "nothing is written for a refused request");
}
