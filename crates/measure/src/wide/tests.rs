use super::*;
use crate::data::Quantity;
use crate::synth::{SynthSettings, synth};
use sidenotch_model::{Phase, samples};

fn settings(columns: &str, order: Option<NotchOrder>) -> ImportSettings {
    ImportSettings {
        columns: ColumnSpec::parse(columns).unwrap(),
        notch_order: order,
        ..Default::default()
    }
}

fn err(text: &str, s: &ImportSettings) -> String {
    import("w.csv", text, s).unwrap_err().to_string()
}

/// synth → wide (either order) → import gives back the same groups, trials and values.
#[test]
fn wide_tables_round_trip_in_both_notch_orders() {
    let inst = samples::instrument("sample-2").unwrap();
    let data = synth(
        &inst,
        &SynthSettings {
            forces: (0..=8).map(|k| 0.25 * k as f64).collect(),
            unload: true,
            trials: 3,
            noise_mm: 0.05,
            noise_deg: 0.7,
            seed: 4,
            per_notch: true,
            ..Default::default()
        },
    )
    .unwrap();
    // The measurement CSV keeps 9 decimals: compare with the data read back from it.
    let data = crate::data::Measurements::parse("d.csv", &data.to_csv()).unwrap();
    for order in [NotchOrder::BaseFirst, NotchOrder::DistalFirst] {
        let (table, mapping) = to_wide(&data, order);
        let got = import("w.csv", &table, &settings(&mapping, Some(order))).unwrap();
        assert!(got.data.groups == data.groups, "{order:?}");
        assert_eq!(got.csv, data.to_csv());
        assert_eq!(got.report.trials, 3);
        assert!(got.report.tensions_repeat);
        assert_eq!(got.report.notches, inst.notches().len());
        assert_eq!(got.report.phase_rows, [27, 27]);
    }
    // Read in the wrong order, the notches come out reversed.
    let (table, mapping) = to_wide(&data, NotchOrder::BaseFirst);
    let wrong = import(
        "w.csv",
        &table,
        &settings(&mapping, Some(NotchOrder::DistalFirst)),
    )
    .unwrap();
    let n = inst.notches().len();
    let g = &data.groups[5];
    let w = &wrong.data.groups[5];
    assert_eq!(
        w.values[&Quantity::ThetaJ(1)],
        g.values[&Quantity::ThetaJ(n)]
    );
}

#[test]
fn bench_dialects_units_and_rounding() {
    // A spreadsheet export: byte-order mark, semicolons, decimal commas, mN from the header.
    let text = "\u{feff}Trial;Force (mN);Notch A;Notch B;Total\r\n1;0;1,2;0,8;2,0\r\n1;250;10,4;6,1;16,5\r\n2;0;1,1;0,9;2,0\r\n2;262;11,0;6,3;17,3\r\n";
    let s = ImportSettings {
        columns: ColumnSpec::parse(
            "trial=Trial,force=Force (mN),notch=Notch A..Notch B,theta=Total",
        )
        .unwrap(),
        notch_order: Some(NotchOrder::BaseFirst),
        notches: Some(2),
        ..Default::default()
    };
    let got = import("w.csv", text, &s).unwrap();
    let r = &got.report;
    assert!(r.bom && r.decimal_comma);
    assert_eq!(r.delimiter, "semicolon");
    assert_eq!(
        r.units["force"],
        UnitUsed {
            unit: "mN",
            source: "header"
        }
    );
    assert_eq!(r.units["angle"].source, "default");
    assert!(!r.tensions_repeat);
    assert_eq!((r.rows, r.readings, r.tensions), (4, 12, 3));
    let force = r.rounding.iter().find(|x| x.kind == "force").unwrap();
    assert_eq!(force.step, Some(0.001));
    let angle = r.rounding.iter().find(|x| x.kind == "angle").unwrap();
    assert!((angle.step.unwrap() - 0.1).abs() < 1e-12);
    assert!((angle.added_sd.unwrap() - 0.1 / 12f64.sqrt()).abs() < 1e-12);
    let g = got.data.groups.iter().find(|g| g.force_n == 0.25).unwrap();
    // Base first: Notch A is notch 2 (proximal), Notch B notch 1.
    assert_eq!(g.values[&Quantity::ThetaJ(2)], vec![(1, 10.4)]);
    assert_eq!(g.values[&Quantity::ThetaJ(1)], vec![(1, 6.1)]);
    assert!(
        got.csv.contains("load,2,0.262,theta_deg,,17.3\n"),
        "{}",
        got.csv
    );
    // Radians by flag; a flag that contradicts the header is refused.
    let rad = ImportSettings {
        columns: ColumnSpec::parse("force=F,theta=T").unwrap(),
        angle_unit: Some(AngleUnit::Rad),
        ..Default::default()
    };
    let got = import("w.csv", "F,T\n0.5,1.5707963267948966\n", &rad).unwrap();
    assert!((got.data.groups[0].mean(Quantity::Theta).unwrap() - 90.0).abs() < 1e-9);
    let e = err(
        "F (N),T\n0.5,1\n",
        &ImportSettings {
            force_unit: Some(ForceUnit::MilliN),
            columns: ColumnSpec::parse("force=F (N),theta=T").unwrap(),
            ..Default::default()
        },
    );
    assert!(e.contains("the header says N but --force-unit mN"), "{e}");
}

#[test]
fn phases_from_a_column_or_inferred_and_falls_refused() {
    let text = "trial,F,T\n1,0,0\n1,0.5,20\n1,1.0,40\n1,0.6,30\n1,0.1,4\n";
    let s = settings("trial=trial,force=F,theta=T", None);
    let e = err(text, &s);
    assert!(
        e.contains("line 5, column `F`: the tension of trial 1 falls")
            && e.contains("--phase infer"),
        "{e}"
    );
    let infer = ImportSettings {
        phase: PhaseRule::Infer,
        ..s.clone()
    };
    let got = import("w.csv", text, &infer).unwrap();
    assert_eq!(got.report.phase_rows, [3, 2]);
    assert!(got.data.has_unloading());
    let u: Vec<f64> = got.data.phase(Phase::Unload).map(|g| g.force_n).collect();
    assert_eq!(u, vec![0.6, 0.1]);
    let twice = "trial,F,T\n1,0,0\n1,1.0,40\n1,0.2,4\n1,0.8,30\n";
    assert!(err(twice, &infer).contains("rises again after its peak"));
    let col = "trial,ph,F,T\n1,Loading,0,0\n1,loading,1,40\n1,Unloading,0.5,30\n";
    let got = import(
        "w.csv",
        col,
        &settings("trial=trial,phase=ph,force=F,theta=T", None),
    )
    .unwrap();
    assert_eq!(got.report.phase_rows, [2, 1]);
}

#[test]
fn ambiguous_tables_are_refused_in_one_line() {
    let t = "Trial,F,A,B,A,Total\n1,0,1,2,3,4\n";
    let cases: Vec<(&str, ImportSettings, &str)> = vec![
        (
            "Trial,F,Total\n1,0,2\n",
            settings("trial=Trial,force=Force,theta=Total", None),
            "line 1: --columns: no column `Force` in the header (3 columns)",
        ),
        (
            t,
            settings("trial=Trial,force=F,notch=A|B", Some(NotchOrder::BaseFirst)),
            "column `A` appears 2 times in the header (columns 3, 5)",
        ),
        (
            "F,T\n0,1\n",
            settings("force=F,theta=F", None),
            "column `F` is mapped twice (force and theta)",
        ),
        (
            "F,A,B\n0,1,2\n",
            settings("force=F,notch=A..B", None),
            "--notch-order",
        ),
        (
            "F,A,B\n0,1,2\n",
            ImportSettings {
                notches: Some(3),
                ..settings("force=F,notch=A..B", Some(NotchOrder::DistalFirst))
            },
            "2 notch columns are mapped, the config has 3 notches",
        ),
        (
            "F,A,B,X\n0,1,2,3\n",
            settings("force=F,notch=A..B,x_O2=X", Some(NotchOrder::DistalFirst)),
            "notch has 2 columns but x_O2 has 1",
        ),
        (
            "trial,F,T\n1,0.5,1\n1,0.5,2\n",
            settings("trial=trial,force=F,theta=T", None),
            "trial 1 has two loading rows at 0.5 N (lines 2 and 3)",
        ),
        (
            "F;T\n1.234,5;2\n",
            settings("force=F,theta=T", None),
            "thousands separators",
        ),
        (
            "F,T\n-1,2\n",
            settings("force=F,theta=T", None),
            "line 2, column `F`: -1 N: a wire tension must be finite and ≥ 0",
        ),
        (
            "F,T\n0.5,x\n",
            settings("force=F,theta=T", None),
            "line 2, column `T`: not a finite number (a reading)",
        ),
        (
            "F,T\n0.5\n",
            settings("force=F,theta=T", None),
            "malformed row: 1 fields",
        ),
        ("F,T\n", settings("force=F,theta=T", None), "no data rows"),
        ("", settings("force=F,theta=T", None), "empty file"),
    ];
    for (text, s, needle) in cases {
        let e = err(text, &s);
        assert!(e.starts_with("w.csv") || e.starts_with("--"), "{e}");
        assert!(e.contains(needle), "`{needle}` not in `{e}`");
        assert!(!e.contains('\n'), "{e}");
    }
    for (bad, needle) in [
        ("trial=T", "map the tension column"),
        ("force=F", "at least one reading"),
        ("force=F,force=G,theta=T", "mapped twice"),
        ("force=F,angle=T", "unknown key `angle`"),
        ("force=F,notch=A..", "FIRST..LAST"),
        ("force", "not key=COLUMN"),
    ] {
        let e = ColumnSpec::parse(bad).unwrap_err().to_string();
        assert!(e.contains(needle), "{bad}: {e}");
    }
}

/// The table may be anything: no message repeats a header or a cell; the columns are
/// named as the mapping names them (quoted and shortened) or by position.
#[test]
fn messages_never_echo_the_table() {
    let secret = "s3cr3t-Pa55";
    let cases: Vec<(String, ImportSettings)> = vec![
        (
            format!("root:{secret}:0:0\n"),
            settings("force=F,theta=T", None),
        ),
        (
            format!("{secret},T\nx,1\n"),
            settings("force=#1,theta=T", None),
        ),
        (
            format!("F,T\n{secret},1\n"),
            settings("force=F,theta=T", None),
        ),
        (
            format!("F,T\n0.5,{secret}\n"),
            settings("force=#1,theta=#2", None),
        ),
        (
            format!("trial,F,T\n{secret},0.5,1\n"),
            settings("trial=trial,force=F,theta=T", None),
        ),
        (
            format!("ph,F,T\n{secret},0.5,1\n"),
            settings("phase=ph,force=F,theta=T", None),
        ),
        (
            format!("F (mN),T ({secret} rad)\n0.5,1\n"),
            ImportSettings {
                force_unit: Some(ForceUnit::N),
                ..settings("force=#1,theta=#2", None)
            },
        ),
        (
            format!("F,T,{secret}\n0.5,1\n"),
            settings("force=F,theta=T", None),
        ),
        (
            format!("F,T\n0.5,\"1\n{secret}\n"),
            settings("force=F,theta=T", None),
        ),
        (
            format!("F (N),T (deg),{secret} (rad)\n0.5,1,2\n"),
            settings("force=#1,notch=#2..#3", Some(NotchOrder::BaseFirst)),
        ),
    ];
    for (text, s) in &cases {
        let e = err(text, s);
        assert!(!e.contains("s3cr"), "{e}");
        assert!(!e.contains('\n') && e.starts_with("w.csv"), "{e}");
    }
    // A mapping name is the user's own: quoted, at most 80 characters, escaped.
    let long = format!("{}\u{1b}[2J", "L".repeat(200));
    let e = err(
        "F,T\n0,1\n",
        &ImportSettings {
            columns: ColumnSpec::parse(&format!("force={long},theta=T")).unwrap(),
            ..Default::default()
        },
    );
    assert!(!e.contains('\u{1b}') && e.contains("…`"), "{e}");
    assert!(e.chars().count() < 220, "{e}");
    let e = ColumnSpec::parse(&format!("force=F,{long}=T"))
        .unwrap_err()
        .to_string();
    assert!(!e.contains('\u{1b}') && e.chars().count() < 220, "{e}");
    let e = NotchOrder::parse("\u{1b}[31mred").unwrap_err().to_string();
    assert!(!e.contains('\u{1b}') && e.contains("\\u{1b}"), "{e}");
}

/// Readings beyond the measurement format's bound, tensions that overflow their unit and
/// more readings than a measurement file holds are refused before anything is written.
#[test]
fn out_of_range_tables_are_refused() {
    let e = err("F,T\n0.5,1e300\n", &settings("force=F,theta=T", None));
    assert!(
        e.contains("line 2, column `T`: 1e300: a reading must be within ±1e6"),
        "{e}"
    );
    let gf = ImportSettings {
        force_unit: Some(ForceUnit::GramForce),
        ..settings("force=F,theta=T", None)
    };
    let e = err("F,T\n1e308,1\n", &gf);
    assert!(e.contains("must be finite and ≥ 0"), "{e}");
    // 40 000 rows of 6 readings: 240 000 readings.
    let mut text = String::from("trial,F,A,B,C,D,E,T\n");
    for k in 0..40_000 {
        text += &format!("1,{},1,2,3,4,5,15\n", k as f64 * 1e-3);
    }
    let s = settings(
        "trial=trial,force=F,notch=A..E,theta=T",
        Some(NotchOrder::BaseFirst),
    );
    let e = err(&text, &s);
    assert!(
        e.contains("240000 readings") && e.contains("at most 200000"),
        "{e}"
    );
}

/// Many mapped names against a wide header resolve in linear time, and a name that is
/// in the header many times lists at most ten positions.
#[test]
fn wide_headers_resolve_in_linear_time() {
    let n = 20_000;
    let header: Vec<String> = (0..n).map(|k| format!("c{k}")).collect();
    let headers: Vec<String> = std::iter::once("F".to_string())
        .chain(header.iter().cloned())
        .collect();
    let names = header.join("|");
    let spec = ColumnSpec::parse(&format!("force=F,notch={names}")).unwrap();
    let r = spec.resolve("w.csv", &headers).unwrap();
    assert_eq!(r.notches(), n);
    let dup: Vec<String> = std::iter::repeat_n("A".to_string(), 50)
        .chain(["F".into()])
        .collect();
    let e = ColumnSpec::parse("force=F,theta=A")
        .unwrap()
        .resolve("w.csv", &dup)
        .err()
        .unwrap()
        .to_string();
    assert!(
        e.contains("appears 50 times in the header (columns 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, …)"),
        "{e}"
    );
}
