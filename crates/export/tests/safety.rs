//! Hostile input to the export: user text with CR, LF, non-ASCII and comment delimiters
//! comes out of every file as printable ASCII, with no block injected and the replacement
//! reported; dialect codes that could end a block are refused; lengths beyond the limits
//! are refused before anything grows with them (peak allocation measured by a counting
//! allocator on this thread).

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use sidenotch_export::dialect::CommentStyle;
use sidenotch_export::dxf_file::{self, LayerSegment};
use sidenotch_export::geometry::{Pt, Segment};
use sidenotch_export::limits::{MAX_PART_LENGTH_MM, MAX_WIRE_PATH_MM};
use sidenotch_export::{
    Compensation, CutSettings, Dialect, Export, Format, Machine, Profile, Sanitized, export, gcode,
    toolpath,
};
use sidenotch_model::{Instrument, InstrumentBuilder};

// ---- peak allocation of the current thread ----

struct Counting;

thread_local! {
    static NOW: Cell<usize> = const { Cell::new(0) };
    static PEAK: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = NOW.try_with(|n| {
            n.set(n.get() + layout.size());
            let _ = PEAK.try_with(|p| p.set(p.get().max(n.get())));
        });
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        let _ = NOW.try_with(|n| n.set(n.get().saturating_sub(layout.size())));
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// Run `f`; return its value, the most bytes it held at once beyond what was held
/// before, and the seconds it took.
fn measured<T>(f: impl FnOnce() -> T) -> (T, usize, f64) {
    let before = NOW.with(Cell::get);
    PEAK.with(|p| p.set(before));
    let t = std::time::Instant::now();
    let out = f();
    let secs = t.elapsed().as_secs_f64();
    let peak = PEAK.with(Cell::get);
    (out, peak.saturating_sub(before), secs)
}

// ---- helpers ----

const HOSTILE: &str = "x\rG00 X-50 Y-50\n(y); %é\u{202e}<script>&\"'|`/";

fn sample(name: &str) -> Instrument {
    sidenotch_model::samples::instrument(name).unwrap()
}

/// The sample `name` with its parts changed by `edit`, built (and so checked).
fn edited(
    name: &str,
    edit: impl FnOnce(&mut InstrumentBuilder),
) -> sidenotch_model::Result<Instrument> {
    let mut parts = sample(name).to_builder();
    edit(&mut parts);
    parts.build()
}

fn hostile(name: &str) -> Instrument {
    edited(name, |p| {
        p.name = HOSTILE.to_string();
        p.source = "conf\rM30\n(a).toml".to_string();
    })
    .unwrap()
}

fn file<'a>(e: &'a Export, ext: &str) -> &'a str {
    let f = e
        .files
        .iter()
        .find(|f| f.name.ends_with(ext))
        .unwrap_or_else(|| panic!("no {ext}"));
    std::str::from_utf8(&f.bytes).unwrap()
}

fn printable(line: &str) -> bool {
    line.chars().all(|c| (' '..='~').contains(&c))
}

/// Every line (split at LF, with a CR allowed only right before it) is printable ASCII.
fn assert_printable_lines(text: &str, what: &str, crlf: bool) {
    for (i, l) in text.split('\n').enumerate() {
        let l = if crlf {
            l.strip_suffix('\r').unwrap_or(l)
        } else {
            l
        };
        assert!(printable(l), "{what} line {}: {l:?}", i + 1);
    }
}

/// No control character but the line end, anywhere.
fn assert_no_controls(text: &str, what: &str) {
    if let Some(c) = text.chars().find(|&c| c.is_control() && c != '\n') {
        panic!("{what}: control character {c:?}");
    }
}

fn all(inst: &Instrument, d: &Dialect) -> Export {
    let p = Profile::new(inst, &CutSettings::default()).unwrap();
    export(&p, d, &Format::ALL, "part").unwrap()
}

// ---- safe text ----

#[test]
fn a_hostile_name_gives_a_program_of_printable_lines_with_no_block_injected() {
    for style in [CommentStyle::Parens, CommentStyle::Semicolon] {
        for dialect in ["iso", "fanuc"] {
            let d = Dialect {
                comment: style,
                ..Dialect::built_in(dialect).unwrap()
            };
            let plain = all(&sample("sample-2"), &d);
            let e = all(&hostile("sample-2"), &d);
            let nc = file(&e, ".nc");
            assert!(nc.is_ascii());
            assert_printable_lines(nc, "G-code", false);
            // The same blocks as with an ordinary name: only comments differ.
            let code = |t: &str| -> Vec<String> {
                t.lines()
                    .filter(|l| !l.starts_with('(') && !l.starts_with(';'))
                    .map(String::from)
                    .collect()
            };
            assert_eq!(code(nc), code(file(&plain, ".nc")));
            assert_eq!(nc.lines().count(), file(&plain, ".nc").lines().count());
            assert!(!nc.lines().any(|l| l.trim_start().starts_with("G00 X-50")));
            // Every comment is one comment: no delimiter inside.
            for l in nc.lines() {
                let body = match style {
                    CommentStyle::Parens if l.starts_with('(') => {
                        assert!(l.ends_with(')'), "{l}");
                        &l[1..l.len() - 1]
                    }
                    CommentStyle::Semicolon if l.starts_with(';') => &l[1..],
                    _ => {
                        assert!(!l.contains(['(', ')', ';']), "{l}");
                        continue;
                    }
                };
                assert!(!body.contains(['(', ')', ';', '%']), "{l}");
            }
            assert!(
                nc.contains(
                    "design x_G00 X-50 Y-50__y__ ___<script>&\"'|`/ from conf_M30__a_.toml"
                ),
                "{nc}"
            );
            // The reader runs it and finds the design's comment whole.
            let run = Machine::new().run(nc).unwrap();
            assert!(run.comments.iter().any(|c| c.starts_with("design x_G00")));
            // Reported: the name's and the source's non-printable characters, and the
            // delimiters.
            let g: Vec<&Sanitized> = e
                .sanitized
                .iter()
                .filter(|s| s.format == Format::Gcode)
                .collect();
            assert_eq!(
                g.iter().map(|s| s.field.as_str()).collect::<Vec<_>>(),
                ["name", "source"]
            );
            assert_eq!((g[0].non_printable, g[0].reserved), (4, 4));
            assert_eq!((g[1].non_printable, g[1].reserved), (2, 2));
            assert_eq!(g[0].original_chars, HOSTILE.chars().count());
        }
    }
}

#[test]
fn the_replacements_are_reported_for_every_file_and_worded_once_per_field() {
    let e = all(&hostile("sample-1"), &Dialect::default());
    let w = e.warnings();
    assert_eq!(
        w[0], "name: 4 characters outside printable ASCII replaced by '_'",
        "{w:#?}"
    );
    assert!(
        w.contains(
            &"name: 4 characters reserved in G-code comments (`(` `)` `;` `%`) replaced by '_'"
                .to_string()
        )
    );
    assert!(w.contains(
        &"name: 3 characters reserved in the cut sheet (`|` `<` `>`) replaced by '_'".to_string()
    ));
    assert!(
        w.contains(&"source: 2 characters outside printable ASCII replaced by '_'".to_string())
    );
    let formats: std::collections::BTreeSet<Format> = e
        .sanitized
        .iter()
        .filter(|s| s.field == "name")
        .map(|s| s.format)
        .collect();
    assert_eq!(
        formats.into_iter().collect::<Vec<_>>(),
        [Format::Gcode, Format::Svg, Format::Sheet]
    );
    // Ordinary names: nothing replaced, nothing reported.
    for name in ["sample-1", "sample-2", "sample-3", "sample-4"] {
        let e = all(&sample(name), &Dialect::default());
        assert!(e.sanitized.is_empty() && e.warnings().is_empty(), "{name}");
    }
    // A program not handed out is not reported.
    let p = Profile::new(&hostile("sample-1"), &CutSettings::default()).unwrap();
    let e = export(&p, &Dialect::default(), &[Format::Svg], "part").unwrap();
    assert!(e.sanitized.iter().all(|s| s.format == Format::Svg));
}

#[test]
fn the_drawing_and_the_sheet_hold_the_name_escaped_and_on_one_line() {
    let plain = all(&sample("sample-3"), &Dialect::default());
    let e = all(&hostile("sample-3"), &Dialect::default());
    let svg = file(&e, ".svg");
    assert_no_controls(svg, "SVG");
    assert!(!svg.contains("<script") && !svg.contains('\u{202e}'));
    assert!(
        svg.contains(
            ">x_G00 X-50 Y-50_(y); %__&lt;script&gt;&amp;&quot;&apos;|`/: side profile for wire-EDM"
        ),
        "{svg}"
    );
    assert_eq!(svg.lines().count(), file(&plain, ".svg").lines().count());
    // The drawing's title is printable ASCII; its own notes may use ± and −.
    let title = svg.lines().find(|l| l.contains("side profile")).unwrap();
    assert!(printable(title), "{title}");
    let md = file(&e, "-sheet.md");
    assert_no_controls(md, "sheet");
    assert_eq!(
        md.lines().count(),
        file(&plain, "-sheet.md").lines().count()
    );
    let row = |t: &str| {
        t.lines()
            .find(|l| l.starts_with("| Part |"))
            .unwrap()
            .to_string()
    };
    let part = row(md);
    assert!(printable(&part), "{part}");
    assert_eq!(
        part.matches('|').count(),
        row(file(&plain, "-sheet.md")).matches('|').count()
    );
    assert!(
        md.starts_with("# Cut sheet: x_G00 X-50 Y-50_(y); %___script_&\"'_`/\n"),
        "{md}"
    );
    // The name does not enter the DXF, nor the CSV: the same bytes.
    for ext in [".dxf", "-sheet.csv"] {
        assert_eq!(file(&e, ext), file(&plain, ext), "{ext}");
    }
    assert_printable_lines(file(&e, ".dxf"), "DXF", true);
}

#[test]
fn dxf_layer_names_are_printable_ascii_and_reported() {
    let seg = Segment::line(Pt::new(0.0, 0.0), Pt::new(1.0, 0.0));
    let segs = [
        LayerSegment {
            layer: "CUT".into(),
            seg,
        },
        LayerSegment {
            layer: "A\r\n  0\r\nLINE é/|".into(),
            seg,
        },
    ];
    let mut report = Vec::new();
    let bytes = dxf_file::write(&segs, &mut report).unwrap();
    let text = std::str::from_utf8(&bytes).unwrap();
    assert_printable_lines(text, "DXF", true);
    assert!(text.contains("\r\nA__  0__LINE ___\r\n"), "{text}");
    assert_eq!(
        report,
        [Sanitized {
            format: Format::Dxf,
            field: "layer".into(),
            original_chars: 16,
            non_printable: 5,
            reserved: 2,
        }]
    );
    // It reads back with exactly the two entities written (nothing injected).
    let back = dxf_file::read(&bytes).unwrap();
    assert_eq!(back.len(), 2);
    assert_eq!(back[1].layer, "A__  0__LINE ___");
}

#[test]
fn a_dialect_that_was_never_validated_cannot_inject_a_block_either() {
    // `gcode::write` called directly, with a code that `Dialect::validate` refuses.
    let p = Profile::new(&sample("sample-2"), &CutSettings::default()).unwrap();
    let d = Dialect {
        after_notch: vec!["M00\rG00 X-50 Y-50".into()],
        name: "shop)\nM30".into(),
        ..Dialect::default()
    };
    let mut report = Vec::new();
    let nc = gcode::write(&p, &toolpath::toolpath(&p), &d, &mut report);
    assert_printable_lines(&nc, "G-code", false);
    assert!(nc.contains("\nM00_G00 X-50 Y-50\n") && nc.contains("\n(dialect shop__M30)\n"));
    let fields: Vec<&str> = report.iter().map(|s| s.field.as_str()).collect();
    assert_eq!(fields, ["dialect.name", "block"]);
    // Through `export` it is refused, naming the field.
    let e = export(&p, &d, &[Format::Gcode], "part").unwrap_err();
    assert!(e.is_input_error());
    let text = e.to_string();
    assert!(
        text.starts_with(
            "--dialect: after_notch[1]: `M00\\rG00 X-50 Y-50` contains a carriage return (CR)"
        ),
        "{text}"
    );
}

#[test]
fn a_stem_that_is_not_a_plain_file_name_is_refused() {
    let p = Profile::new(&sample("sample-1"), &CutSettings::default()).unwrap();
    for stem in ["../x", "a\\b", "a\nb", "c:d"] {
        let e = export(&p, &Dialect::default(), &[Format::Sheet], stem).unwrap_err();
        assert!(
            e.is_input_error() && e.to_string().starts_with("file stem: "),
            "{e}"
        );
    }
}

// ---- limits ----

/// Refused as an input error within 0.1 s and 64 KiB, with every needle in the message.
fn assert_refused_cheaply<T: std::fmt::Debug>(
    f: impl FnOnce() -> sidenotch_export::Result<T>,
    needles: &[&str],
) {
    let (r, bytes, secs) = measured(f);
    let e = r.unwrap_err();
    assert!(e.is_input_error(), "{e}");
    let text = e.to_string();
    for n in needles {
        assert!(text.contains(n), "`{n}` not in: {text}");
    }
    assert!(bytes < 64 * 1024, "{bytes} bytes held for: {text}");
    assert!(secs < 0.1, "{secs} s for: {text}");
}

#[test]
fn a_huge_lead_in_is_refused_before_anything_is_built() {
    let inst = sample("sample-1");
    for (s, needles) in [
        (
            CutSettings {
                lead_in_mm: 1e9,
                ..CutSettings::default()
            },
            ["--lead-in: the lead-in 1e9 mm: at most 100 mm"],
        ),
        (
            CutSettings {
                lead_out_mm: 1e9,
                ..CutSettings::default()
            },
            ["--lead-out: the lead-out 1e9 mm: at most 100 mm"],
        ),
        (
            CutSettings {
                clearance_mm: 1e9,
                ..CutSettings::default()
            },
            ["--clearance: the clearance 1e9 mm: at most 100 mm"],
        ),
        (
            CutSettings {
                clamp_length_mm: 1e9,
                ..CutSettings::default()
            },
            ["--clamp: the clamp length 1e9 mm: at most 1000 mm"],
        ),
    ] {
        assert_refused_cheaply(|| Profile::new(&inst, &s), &needles);
    }
}

#[test]
fn a_beam_of_a_kilometre_is_refused_naming_its_field() {
    let inst = edited("sample-2", |p| {
        p.source = "long.toml".into();
        p.notches[2].beam_length_mm = 1e6;
    })
    .unwrap();
    assert_refused_cheaply(
        || Profile::new(&inst, &CutSettings::default()),
        &["long.toml: notches[3].beam_length_mm: opening 1e6 mm: at most 2000 mm"],
    );
    // A NaN tooth or a 1 km tube is no instrument at all: refused when it is built,
    // before anything could cut it.
    let e = edited("sample-2", |p| p.notches[0].tooth_height_mm = f64::NAN).unwrap_err();
    assert!(
        e.to_string().contains("notches[1].tooth_height_mm: NaN"),
        "{e}"
    );
    let e = edited("sample-2", |p| p.tube.outer_diameter_mm = 1e6).unwrap_err();
    assert!(e.to_string().contains("notches[1].depth_mm"), "{e}");
    // A tube the model takes but no wire-EDM fixture holds: refused by the export.
    let inst = edited("sample-2", |p| {
        p.tube.outer_diameter_mm = 60.0;
        p.tube.inner_diameter_mm = 59.6;
        for n in &mut p.notches {
            n.depth_mm = 59.8;
        }
    })
    .unwrap();
    assert_refused_cheaply(
        || Profile::new(&inst, &CutSettings::default()),
        &["tube.outer_diameter_mm: a 60 mm tube: at most 50 mm"],
    );
    // Each piece within the limit, the part not.
    let inst = edited("sample-2", |p| {
        for n in &mut p.notches {
            n.beam_length_mm = 150.0;
            n.tooth_height_mm = 200.0;
            assert!(n.tooth_height_mm < MAX_PART_LENGTH_MM);
        }
    })
    .unwrap();
    assert_refused_cheaply(
        || Profile::new(&inst, &CutSettings::default()),
        &[
            "notches: part length 2110 mm (2100 mm of notches and teeth + 10 mm clamp): at most 2000 mm",
        ],
    );
}

#[test]
fn a_wire_path_beyond_the_limit_is_refused_with_its_parts() {
    // 64 deep notches entered through a high clearance: every piece allowed, the path not.
    let inst = edited("sample-2", |p| p.notches = vec![p.notches[0]; 64]).unwrap();
    let s = CutSettings {
        clearance_mm: 60.0,
        ..CutSettings::default()
    };
    let (r, bytes, secs) = measured(|| Profile::new(&inst, &s));
    let text = r.unwrap_err().to_string();
    assert!(
        text.starts_with("--clearance: wire path 8")
            && text.contains(&format!(
                ": at most {MAX_WIRE_PATH_MM} mm (the program would hold "
            ))
            && text.contains("64 notches entered through the 60.000 mm clearance 7680 mm"),
        "{text}"
    );
    // The check builds the route (a few hundred blocks), never the sampled path.
    assert!(bytes < 1 << 20 && secs < 0.5, "{bytes} bytes, {secs} s");
    // Below the limit the same design is cut.
    let s = CutSettings {
        clearance_mm: 5.0,
        compensation: Compensation::G41,
        ..CutSettings::default()
    };
    let p = Profile::new(&inst, &s).unwrap();
    let e = export(&p, &Dialect::default(), &[Format::Gcode], "many").unwrap();
    assert_eq!(e.inspection.notches.len(), 64);
}

#[test]
fn the_inspection_of_a_long_program_holds_no_sampled_points() {
    // A legal 1200 mm part with 6 notches: ~8·10⁶ samples, which the inspection used to
    // keep for every plunge (16 bytes each).
    let inst = edited("sample-2", |p| {
        for n in &mut p.notches {
            n.beam_length_mm = 200.0;
        }
    })
    .unwrap();
    let p = Profile::new(&inst, &CutSettings::default()).unwrap();
    let path = toolpath::toolpath(&p);
    let nc = gcode::write(&p, &path, &Dialect::default(), &mut Vec::new());
    let run = Machine::new().run(&nc).unwrap();
    let (ins, bytes, _) = measured(|| sidenotch_export::inspect::inspect(&p, &run));
    assert_eq!(ins.notches.len(), 6);
    assert!(ins.deviation(&p).within(1e-3), "{:?}", ins.deviation(&p));
    assert!(bytes < 64 * 1024, "{bytes} bytes");
}
