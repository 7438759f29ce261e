//! Hardening of the data readers, end to end (the real binary in a temporary folder):
//! a file of 200 000 distinct unknown quantities refused at once without listing them,
//! no message repeating the content of a file that failed to parse (a curve CSV pointed
//! at a file of secrets, a measurement file, a wide table), user-typed column names
//! quoted short and escaped, `synth` refusing its budgets before any work and writing
//! only rows its reader accepts, and no infinity or NaN in a comparison's text.

mod common;

use std::path::Path;

use common::{assert_refused, root, sidenotch, stderr, stdout};

const SECRET: &str = "s3cr3t-Pa55w0rd";

fn write(d: &Path, name: &str, text: &str) {
    std::fs::write(d.join(name), text).unwrap();
}

/// Found by an adversarial user: 200 000 distinct unknown quantities took minutes (a
/// list searched once per row). Now a linear pass: refused with the count, naming none.
#[test]
fn many_distinct_unknown_quantities_are_refused_with_a_count() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let mut text = String::from("phase,trial,force_N,quantity,notch,value\n");
    for i in 0..200_000 {
        text += &format!("load,1,0.5,unknown_{i},,1\n");
    }
    write(d, "many.csv", &text);
    let o = sidenotch(d, &["compare", "--data", "many.csv", "--no-plot"]);
    assert_refused(
        &o,
        &[
            "many.csv: line 0: no known quantity",
            "200000 unknown quantities (the first on line 2)",
        ],
    );
    assert!(!stderr(&o).contains("unknown_1"), "{}", stderr(&o));
}

/// Pointing `curve_csv` at a file of secrets printed its first line.
#[test]
fn a_curve_file_of_secrets_is_refused_without_a_word_of_it() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    write(
        d,
        "shadow",
        &format!("root:{SECRET}:19000:0:99999:7:::\ndaemon:*:19000:0:99999:7:::\n"),
    );
    let config = "[tube]\nouter_diameter_mm = 2.3\ninner_diameter_mm = 2.0\n\n[[notches]]\ndepth_mm = 2.1\nbeam_length_mm = 1.2\ntooth_height_mm = 1.5\n\n[material]\nkind = \"superelastic\"\ncurve_csv = \"shadow\"\n";
    write(d, "c.toml", config);
    let o = sidenotch(
        d,
        &["simulate", "--config", "c.toml", "--forces", "0:1:0.5"],
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let err = stderr(&o);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains("missing column `strain`"), "{err}");
    assert!(!err.contains("s3cr3t") && !err.contains("root:"), "{err}");
}

/// A measurement file that breaks a rule in a cell or the header: the message names the
/// line and the column, never the text.
#[test]
fn measurement_refusals_never_repeat_a_cell() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let h = "phase,trial,force_N,quantity,notch,value";
    let files = [
        (
            "header.csv",
            format!("{SECRET},trial\n"),
            "column phase: missing column `phase`",
        ),
        (
            "phase.csv",
            format!("{h}\n{SECRET},1,0,theta_deg,,1\n"),
            "line 2, column phase: not a phase",
        ),
        (
            "value.csv",
            format!("{h}\nload,1,0,theta_deg,,{SECRET}\n"),
            "line 2, column value: not a number",
        ),
        (
            "force.csv",
            format!("{h}\nload,1,{SECRET},theta_deg,,1\n"),
            "line 2, column force_N: not a number",
        ),
    ];
    for (name, text, needle) in &files {
        write(d, name, text);
        let o = sidenotch(d, &["compare", "--data", name, "--no-plot"]);
        assert_refused(&o, &[name, needle]);
        assert!(!stderr(&o).contains("s3cr3t"), "{}", stderr(&o));
    }
}

/// A wide table's header and cells are never repeated; a `--columns` name is quoted,
/// shortened to 80 characters and escaped.
#[test]
fn import_refusals_quote_only_what_the_user_typed() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    write(d, "w.csv", &format!("Trial,F,{SECRET}\n1,0.5,x\n"));
    let o = sidenotch(
        d,
        &[
            "import",
            "--wide",
            "w.csv",
            "--columns",
            "trial=Trial,force=F,theta=#3",
            "--out",
            "x.csv",
        ],
    );
    assert_refused(
        &o,
        &["w.csv: line 2, column #3: not a finite number (a reading)"],
    );
    assert!(!stderr(&o).contains("s3cr3t"), "{}", stderr(&o));
    let long = format!("{}\u{1b}[2J", "N".repeat(300));
    let o = sidenotch(
        d,
        &[
            "import",
            "--wide",
            "w.csv",
            "--columns",
            &format!("force={long},theta=#3"),
            "--out",
            "x.csv",
        ],
    );
    assert_refused(&o, &["w.csv", "no column `NNNN", "…`"]);
    let err = stderr(&o);
    assert!(!err.contains('\u{1b}') && !err.contains(SECRET), "{err}");
    assert!(!err.contains(&"N".repeat(81)), "{err}");
    assert!(!d.join("x.csv").exists());
}

/// Budgets before any work: a million trials, or more rows than the reader takes.
#[test]
fn synth_refuses_its_budgets_up_front() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let o = sidenotch(d, &["synth", "--trials", "1000000", "--out", "s.csv"]);
    assert_refused(&o, &["--trials: 1000000", "1000 trials"]);
    let o = sidenotch(
        d,
        &[
            "synth",
            "--forces",
            "0:100:0.001",
            "--trials",
            "3",
            "--out",
            "s.csv",
        ],
    );
    assert_refused(&o, &["rows: a measurement file may have at most 200000"]);
    assert!(!d.join("s.csv").exists());
}

/// Tensions beyond where the equilibrium path stops are left out; every row written
/// reads back with `compare`, and the comparison's text holds no infinity or NaN.
#[test]
fn synth_writes_only_rows_its_reader_accepts() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    std::fs::copy(
        root().join("crates/model/tests/regressions/tracer-stops-early.toml"),
        d.join("t.toml"),
    )
    .unwrap();
    let o = sidenotch(
        d,
        &[
            "synth", "--config", "t.toml", "--forces", "0:10:1", "--unload", "--out", "s.csv",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = std::fs::read_to_string(d.join("s.csv")).unwrap();
    for l in text.lines().skip(1) {
        let f: Vec<&str> = l.split(',').collect();
        assert!(
            f.len() == 6 && f[..4].iter().chain(&f[5..]).all(|c| !c.is_empty()),
            "an empty cell: {l}"
        );
    }
    assert!(
        !text.contains("unload"),
        "the unloading series starts beyond the path's end"
    );
    let o = sidenotch(
        d,
        &[
            "compare",
            "--config",
            "t.toml",
            "--data",
            "s.csv",
            "--no-plot",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(finite_only(&stdout(&o)), "{}", stdout(&o));
    // Nothing left: an input error, nothing written.
    let o = sidenotch(
        d,
        &[
            "synth", "--config", "t.toml", "--forces", "50:60:10", "--out", "none.csv",
        ],
    );
    assert_refused(&o, &["no solution at any of the 2 tensions"]);
    assert!(!d.join("none.csv").exists());
}

/// Found by an adversarial user: "RMSE inf°" from a reading of 1e200°, and "(inf %)"
/// from a measured angle range of a few ulp.
#[test]
fn no_infinity_reaches_the_comparison_text() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let h = "phase,trial,force_N,quantity,notch,value";
    write(
        d,
        "huge.csv",
        &format!("{h}\nload,1,0,theta_deg,,0\nload,1,0.5,theta_deg,,1e200\n"),
    );
    let o = sidenotch(d, &["compare", "--data", "huge.csv", "--no-plot"]);
    assert_refused(
        &o,
        &["huge.csv: line 3, column value: 1e200: a reading must be within ±1e6"],
    );
    write(
        d,
        "tiny.csv",
        &format!("{h}\nload,1,0,theta_deg,,0\nload,1,0.5,theta_deg,,1e-310\n"),
    );
    for (extra, out_dir) in [(&[][..], "text"), (&["--json"][..], "json")] {
        let mut args = vec![
            "compare",
            "--data",
            "tiny.csv",
            "--no-plot",
            "--out",
            out_dir,
        ];
        args.extend_from_slice(extra);
        let o = sidenotch(d, &args);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let out = stdout(&o);
        assert!(out.to_lowercase().contains("rmse"), "{out}");
        assert!(finite_only(&out), "{out}");
    }
}

/// No word of `text` is an infinity or a NaN.
fn finite_only(text: &str) -> bool {
    text.split(|c: char| !c.is_alphanumeric())
        .all(|w| !matches!(w.to_ascii_lowercase().as_str(), "inf" | "infinity" | "nan"))
}
