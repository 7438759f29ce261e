//! Bad input never panics: every config of `tests/corpus` is refused with exit code 2
//! and a one-line message naming the file and the field.

mod common;

use common::{assert_refused, root, sidenotch, stderr};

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

#[test]
fn mistyped_commands_and_options_get_a_did_you_mean() {
    let tmp = tempfile::tempdir().unwrap();
    let o = sidenotch(tmp.path(), &["simulat"]);
    assert_refused(
        &o,
        &["simulat", "tip: a similar subcommand exists: 'simulate'"],
    );
    let o = sidenotch(tmp.path(), &["simulate", "--unlaod"]);
    assert_refused(
        &o,
        &["--unlaod", "tip: a similar argument exists: '--unload'"],
    );
    // Nothing close: no tip, the message as before.
    let o = sidenotch(tmp.path(), &["xyzzy"]);
    assert_refused(&o, &["unrecognized subcommand 'xyzzy'"]);
    assert!(!stderr(&o).contains("tip:"), "{}", stderr(&o));
}

/// Sample 1 with `effects` as its `[effects]` table.
fn sample_with(effects: &str) -> String {
    let text = std::fs::read_to_string(root().join("configs/sample-1.toml")).unwrap();
    let head = text.split("[effects]").next().unwrap().to_string();
    format!("{head}[effects]\n{effects}\n")
}

#[test]
fn a_mistyped_effect_name_gets_a_did_you_mean() {
    let tmp = tempfile::tempdir().unwrap();
    std::fs::write(
        tmp.path().join("c.toml"),
        sample_with("frictoin = { mu = 0.3 }"),
    )
    .unwrap();
    let o = sidenotch(tmp.path(), &["info", "--config", "c.toml"]);
    assert_refused(
        &o,
        &[
            "c.toml: effects.frictoin: unknown effect; the library has friction, hysteresis,",
            ", tip_wrench; did you mean `friction`?",
        ],
    );
    // A name far from every effect keeps the message without a guess.
    std::fs::write(
        tmp.path().join("d.toml"),
        sample_with("magnetism = { b = 1 }"),
    )
    .unwrap();
    let o = sidenotch(tmp.path(), &["info", "--config", "d.toml"]);
    assert_refused(&o, &["effects.magnetism: unknown effect; the library has"]);
    assert!(!stderr(&o).contains("did you mean"), "{}", stderr(&o));
}

#[test]
fn a_mistyped_effect_parameter_gets_a_did_you_mean() {
    let tmp = tempfile::tempdir().unwrap();
    let config = sample_with("friction = { mu = 0.3 }\ninsert_stiffness = { ei_nm2 = 4 }");
    std::fs::write(tmp.path().join("c.toml"), config).unwrap();
    let o = sidenotch(tmp.path(), &["info", "--config", "c.toml"]);
    assert_refused(
        &o,
        &[
            "c.toml: effects.insert_stiffness.ei_nm2: unknown parameter; expected ei_nmm2; did you mean `ei_nmm2`?",
        ],
    );
    let config = sample_with("friction = { mu = 0.3, nu = 2 }");
    std::fs::write(tmp.path().join("d.toml"), config).unwrap();
    let o = sidenotch(tmp.path(), &["info", "--config", "d.toml"]);
    assert_refused(&o, &["effects.friction.nu: unknown parameter; expected mu"]);
    assert!(!stderr(&o).contains("did you mean"), "{}", stderr(&o));
}
