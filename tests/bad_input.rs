//! Bad input never panics: every config of `tests/corpus` is refused with exit code 2
//! and a one-line message naming the file and the field.

mod common;

use common::{assert_refused, root, sidenotch};

#[test]
fn every_corpus_config_is_refused_with_its_message() {
    let corpus = root().join("tests/corpus");
    let mut rdr = csv::Reader::from_path(corpus.join("expected.csv")).expect("expected.csv");
    let tmp = tempfile::tempdir().unwrap();
    let mut count = 0;
    for row in rdr.records() {
        let row = row.expect("row");
        let (file, code, needle) = (&row[0], &row[1], &row[2]);
        assert_eq!(code, "2", "{file}: every corpus case is a refusal");
        let path = corpus.join(file);
        let p = path.to_str().unwrap();
        let out = tmp.path().join(file);
        let o = sidenotch(
            tmp.path(),
            &[
                "simulate",
                "--config",
                p,
                "--no-plot",
                "--out",
                out.to_str().unwrap(),
            ],
        );
        // The message names the config, or the curve file whose line is at fault.
        let named = if needle.contains(".csv") {
            needle.to_string()
        } else {
            format!("{file}: ")
        };
        assert_refused(&o, &[&named, needle]);
        assert!(
            !out.exists(),
            "{file}: nothing may be written for a refused config"
        );
        count += 1;
    }
    assert!(count >= 30, "{count} cases");
}

#[test]
fn bad_arguments_are_refused_in_one_line() {
    let tmp = tempfile::tempdir().unwrap();
    for (args, needles) in [
        (
            vec!["simulate", "--forces", "0:2:-1"],
            vec!["--forces", "STEP"],
        ),
        (
            vec!["simulate", "--forces", "two"],
            vec!["--forces", "not a number"],
        ),
        (vec!["simulate", "--bogus"], vec!["--bogus"]),
        (
            vec!["simulate", "--config", "missing.toml"],
            vec!["missing.toml", "No such file"],
        ),
        (vec!["frobnicate"], vec!["frobnicate"]),
        (
            vec!["simulate", "--unload", "--forces", "1,0.5"],
            vec!["--unload"],
        ),
    ] {
        let o = sidenotch(tmp.path(), &args);
        assert_refused(&o, &needles);
    }
}

#[test]
fn an_output_folder_that_cannot_be_created_is_a_clear_input_error() {
    let tmp = tempfile::tempdir().unwrap();
    std::fs::write(tmp.path().join("file"), "x").unwrap();
    let o = sidenotch(
        tmp.path(),
        &[
            "simulate",
            "--forces",
            "0:1:0.5",
            "--out",
            "file/sub",
            "--no-plot",
        ],
    );
    assert_refused(&o, &["file/sub", "cannot write", "Not a directory"]);
}
