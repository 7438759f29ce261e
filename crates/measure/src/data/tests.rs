use super::*;

const GOOD: &str = "phase,trial,force_N,quantity,notch,value
load,1,0.5,theta_deg,,38.2
load,2,0.5,theta_deg,,39.0
load,1,0.5,x_O2_mm,1,3.5
load,1,0.5,y_O2_mm,1,10.0
load,1,0.0,theta_deg,,0.3
unload,1,0.4,theta_deg,,50
load,1,0.5,stiffness_guess,,7
load,2,0.5,stiffness_guess,,7
";

fn parse(text: &str) -> Result<Measurements> {
    Measurements::parse("d.csv", text)
}

#[test]
fn groups_trials_and_keeps_unknown_quantities() {
    let m = parse(GOOD).unwrap();
    assert_eq!(m.groups.len(), 3);
    assert_eq!((m.groups[0].phase, m.groups[0].force_n), (Phase::Load, 0.0));
    let g = &m.groups[1];
    assert_eq!(g.mean(Quantity::Theta), Some(38.6));
    assert!((g.std(Quantity::Theta).unwrap() - 0.565685).abs() < 1e-6);
    assert_eq!(g.mean_point(Corner::O2, 1), Some([3.5, 10.0]));
    assert_eq!(g.trials(), 2);
    assert_eq!(m.groups[2].phase, Phase::Unload);
    assert_eq!(
        m.ignored,
        vec![Ignored {
            quantity: "stiffness_guess".into(),
            rows: 2,
            first_line: 8
        }]
    );
    assert!(m.has_unloading());
    assert_eq!(m.max_notch(), 1);
}

#[test]
fn writes_what_it_reads() {
    let m = parse(GOOD).unwrap();
    let again = parse(&m.to_csv()).unwrap();
    assert_eq!(again.groups, m.groups);
}

#[test]
fn errors_name_line_and_column() {
    let cases = [
        (
            "phase,trial,force_N,quantity,notch,value\nlod,1,0.5,theta_deg,,1\n",
            "line 2, column phase: not a phase: the phase must be load or unload",
        ),
        (
            "phase,trial,force_N,quantity,notch,value\nload,x,0.5,theta_deg,,1\n",
            "line 2, column trial: not a trial number",
        ),
        (
            "phase,trial,force_N,quantity,notch,value\nload,1,-1,theta_deg,,1\n",
            "line 2, column force_N: -1 N",
        ),
        (
            "phase,trial,force_N,quantity,notch,value\nload,1,0.5,theta_deg,,abc\n",
            "line 2, column value: not a number",
        ),
        (
            "phase,trial,force_N,quantity,notch,value\nload,1,0.5,theta_deg,,NaN\n",
            "line 2, column value: not a finite number",
        ),
        (
            "phase,trial,force_N,quantity,notch,value\nload,1,0.5,x_O2_mm,,1\n",
            "line 2, column notch: x_O2_mm needs a notch number",
        ),
        (
            "phase,trial,force_N,quantity,notch,value\nload,1,0.5,x_O2_mm,0,1\n",
            "numbered from 1",
        ),
        (
            "phase,trial,force_N,quantity,notch,value\nload,1,0.5,theta_deg,2,1\n",
            "leave notch empty",
        ),
        (
            "phase,trial,force_mN,quantity,notch,value\n",
            "line 1, column force_N: missing column `force_N` (forces are in N, column force_N); the header must hold phase,trial,force_N,quantity,notch,value (it has 6 column(s))",
        ),
        (
            "phase,trial,force_N,quantity,value\n",
            "missing column `notch`",
        ),
        (
            "phase,trial,force_N,quantity,notch,value\n",
            "no measurements",
        ),
        ("", "empty file"),
        (
            "phase,trial,force_N,quantity,notch,value\nload,1,0.5,theta_deg,,1\nload,1,0.5,theta_deg,,2\n",
            "line 3, column quantity: duplicate row: theta_deg of trial 1 at load 0.5 N is already on line 2",
        ),
        (
            "phase,trial,force_N,quantity,notch,value\nload,1,0.5,theta_deg,,1,9\n",
            "line 2: malformed row: 7 fields, the header has 6",
        ),
        (
            "phase,trial,force_N,quantity,notch,value\nload,1,0.5,angle,,1\n",
            "line 0: no known quantity: its 1 row(s) hold 1 unknown quantity (the first on line 2)",
        ),
    ];
    for (text, needle) in cases {
        let e = parse(text).unwrap_err().to_string();
        assert!(e.starts_with("d.csv: "), "{e}");
        assert!(e.contains(needle), "`{needle}` not in `{e}`");
        assert!(!e.contains('\n'), "{e}");
    }
}

/// Messages never repeat a cell or the header: a file of secrets is refused without
/// a word of it, whatever rule it breaks.
#[test]
fn errors_never_echo_the_file() {
    let secret = "s3cr3t-Pa55";
    let h = "phase,trial,force_N,quantity,notch,value";
    let cases = [
        format!("root:{secret}:19000:0:99999:7:::\nbin:*:19000\n"),
        format!("{secret},{h}\n"),
        format!("{h},{secret}\nload,1,0.5,theta_deg,,1\n"),
        format!("{h}\n{secret},1,0.5,theta_deg,,1\n"),
        format!("{h}\nload,{secret},0.5,theta_deg,,1\n"),
        format!("{h}\nload,1,{secret},theta_deg,,1\n"),
        format!("{h}\nload,1,0.5,theta_deg,{secret},1\n"),
        format!("{h}\nload,1,0.5,theta_deg,,{secret}\n"),
        format!("{h}\nload,1,0.5,{secret},,1\n"),
        format!("{h}\nload,1,0.5,theta_deg,,1,{secret}\n"),
        format!("{h}\nload,1,0.5,theta_deg,,\"{secret}\n"),
    ];
    for text in &cases {
        let e = parse(text).unwrap_err().to_string();
        assert!(!e.contains(secret) && !e.contains("s3cr"), "{e}");
        assert!(!e.contains('\n') && e.starts_with("d.csv: line"), "{e}");
    }
    // A file name with a line break stays on one line.
    let e = Measurements::parse("a\nb.csv", "").unwrap_err().to_string();
    assert!(e.starts_with("a\\nb.csv: line 0"), "{e}");
}

#[test]
fn readings_beyond_a_million_are_refused() {
    let h = "phase,trial,force_N,quantity,notch,value";
    let e = parse(&format!("{h}\nload,1,0.5,theta_deg,,1e200\n"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("line 2, column value: 1e200: a reading must be within ±1e6"),
        "{e}"
    );
    assert!(parse(&format!("{h}\nload,1,0.5,theta_deg,,-1e6\n")).is_ok());
    // Huge tensions are a number, shortly written.
    let e = parse(&format!("{h}\nload,1,-1e300,theta_deg,,1\n"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("-1e300 N: a wire tension"), "{e}");
}

/// 200 000 rows of distinct unknown quantities are read in linear time: the first
/// MAX_IGNORED_LISTED are listed, the others counted; without a known quantity the
/// refusal counts them and names none.
#[test]
fn many_distinct_unknown_quantities_are_counted_not_listed() {
    let mut text = String::from("phase,trial,force_N,quantity,notch,value\n");
    for i in 0..MAX_ROWS {
        text += &format!("load,1,0.5,q{i},,1\n");
    }
    let e = parse(&text).unwrap_err().to_string();
    assert!(
            e.contains("no known quantity: its 200000 row(s) hold 200000 unknown quantities (the first on line 2)"),
            "{e}"
        );
    assert!(!e.contains("q0") && e.len() < 300, "{e}");
    // One known row among them: accepted, 20 listed, the rest counted.
    let text = text.replacen("q0,,1", "theta_deg,,1", 1);
    let m = parse(&text).unwrap();
    assert_eq!(m.ignored.len(), MAX_IGNORED_LISTED);
    assert_eq!(m.ignored[0].quantity, "q1");
    assert_eq!(m.ignored[0].first_line, 3);
    assert_eq!(
        m.ignored_rest,
        IgnoredRest {
            quantities: MAX_ROWS - 1 - MAX_IGNORED_LISTED,
            rows: MAX_ROWS - 1 - MAX_IGNORED_LISTED
        }
    );
    let notes = m.ignored_notes();
    assert_eq!(notes.len(), MAX_IGNORED_LISTED + 1);
    assert_eq!(
        notes[MAX_IGNORED_LISTED],
        "d.csv: ignored 199979 more unknown quantities (199979 rows)"
    );
    // Repeated unknown names are counted once each, listed or not.
    let mut text =
        String::from("phase,trial,force_N,quantity,notch,value\nload,1,0,theta_deg,,1\n");
    for i in 0..100 {
        text += &format!("load,1,0.5,q{},,1\n", i % 30);
    }
    let m = parse(&text).unwrap();
    assert_eq!(m.ignored.len(), MAX_IGNORED_LISTED);
    assert_eq!(m.ignored[0].rows, 4);
    assert_eq!(
        m.ignored_rest,
        IgnoredRest {
            quantities: 10,
            rows: 30
        }
    );
}

#[test]
fn notes_quote_what_was_ignored_safely() {
    let long = "x".repeat(300);
    let text = format!(
        "phase,trial,force_N,quantity,notch,value,{long}\nload,1,0,theta_deg,,1,a\nload,1,0,\"bad\nname\",,1,b\n"
    );
    let m = parse(&text).unwrap();
    let notes = m.ignored_notes();
    assert_eq!(notes.len(), 2, "{notes:?}");
    assert!(
        notes[0].contains("unknown quantity `bad\\nname` (first on line 3)"),
        "{}",
        notes[0]
    );
    assert!(notes[1].chars().count() < 140, "{}", notes[1]);
    assert!(notes.iter().all(|n| !n.contains('\n')));
}

#[test]
fn minus_zero_is_the_same_tension_as_zero() {
    // Found by the fuzzer: `-0` and `0` made two groups that printed alike, so the
    // written file did not read back.
    let m = parse(
        "phase,trial,force_N,quantity,notch,value\nload,1,0,theta_deg,,1\nload,1,-0,theta_deg,,2\n",
    );
    let e = m.unwrap_err().to_string();
    assert!(e.contains("duplicate row"), "{e}");
    let m = parse("phase,trial,force_N,quantity,notch,value\nload,1,-0,theta_deg,,1\nload,1,0.5,theta_deg,,2\n").unwrap();
    assert_eq!(m.groups.len(), 2);
    assert!(m.groups[0].force_n.is_sign_positive());
    let again = m.to_csv();
    assert!(parse(&again).is_ok());
}

#[test]
fn notches_beyond_the_instrument_are_refused() {
    let m = parse("phase,trial,force_N,quantity,notch,value\nload,1,0.5,x_O3_mm,7,1\nload,1,0.5,y_O3_mm,7,1\n").unwrap();
    assert!(
        m.check_notches(6)
            .unwrap_err()
            .to_string()
            .contains("notch 7, the instrument has 6")
    );
    assert!(m.check_notches(7).is_ok());
}
