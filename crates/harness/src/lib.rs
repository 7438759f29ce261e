//! The harnesses behind the fuzz targets (`fuzz/`) and the replay of their regression
//! inputs (`fuzz/regressions/`): each takes arbitrary bytes, runs one reader or the solver,
//! and checks what a result must satisfy. A bad input must give an error with a message;
//! an `Ok` must carry no NaN or infinity and meet its invariants. A violated invariant
//! panics, which is what the fuzzer looks for (so do panics inside the code under test).

use std::path::Path;

use sidenotch_model::{Instrument, LoadPoint, Model, Phase, Solver};

/// The targets, by name (the fuzz target and regression folder of each).
pub const TARGETS: [&str; 8] = [
    "config",
    "measurements",
    "curve",
    "units",
    "solver",
    "gcode",
    "wide",
    "calibrate",
];

/// Run the harness `name` on `data`; `false` for an unknown name.
pub fn run(name: &str, data: &[u8]) -> bool {
    match name {
        "config" => config(data),
        "measurements" => measurements(data),
        "curve" => curve(data),
        "units" => units(data),
        "solver" => solver(data),
        "gcode" => gcode(data),
        "wide" => wide(data),
        "calibrate" => calibrate(data),
        _ => return false,
    }
    true
}

fn text(data: &[u8]) -> String {
    String::from_utf8_lossy(data).into_owned()
}

fn refused<E: std::fmt::Display>(e: &E) {
    let m = e.to_string();
    assert!(!m.trim().is_empty(), "an error without a message");
}

/// Most characters of a message of the measurement readers: a file name, a line, a
/// column and a rule, with at most a couple of quotations of 80 characters of what the
/// user typed, whatever the size of the input.
pub const MAX_MESSAGE_CHARS: usize = 600;

/// A refusal of the measurement readers: one line, no control character, bounded length
/// (so that no content of the input is echoed beyond a quotation).
pub fn one_line<E: std::fmt::Display>(e: &E) -> String {
    let m = e.to_string();
    assert!(!m.trim().is_empty(), "an error without a message");
    assert!(
        !m.chars().any(|c| c.is_control()),
        "a control character in the message: {m:?}"
    );
    assert!(
        m.chars().count() <= MAX_MESSAGE_CHARS,
        "a message of {} characters: {m:?}",
        m.chars().count()
    );
    m
}

fn finite(what: &str, v: f64) {
    assert!(v.is_finite(), "{what} = {v} in an Ok result");
}

/// The instrument TOML reader and its validation, then the model built from it.
pub fn config(data: &[u8]) {
    let t = text(data);
    match Instrument::from_toml_str(&t, "fuzz.toml", Path::new("/nonexistent"), "fuzz") {
        Err(e) => refused(&e),
        Ok(inst) => {
            finite("outer diameter", inst.outer_diameter_mm());
            finite("inner diameter", inst.inner_diameter_mm());
            assert!(inst.inner_diameter_mm() < inst.outer_diameter_mm());
            let m = inst.model();
            finite("theta_max", m.theta_max_total());
            for n in &m.notches {
                finite("l_c", n.section.l_c_mm);
                finite("inertia", n.section.inertia_mm4);
                assert!(n.section.inertia_mm4 > 0.0 && n.theta_max > 0.0);
            }
            // What it writes, it reads back.
            let again = inst.to_toml_string();
            if let Err(e) =
                Instrument::from_toml_str(&again, "again.toml", Path::new("/nonexistent"), "fuzz")
            {
                panic!("a validated config does not read back: {e}\n{again}");
            }
        }
    }
}

/// The measurement CSV reader.
pub fn measurements(data: &[u8]) {
    let t = text(data);
    match sidenotch_measure::Measurements::parse("fuzz.csv", &t) {
        Err(e) => {
            one_line(&e);
        }
        Ok(m) => {
            for g in &m.groups {
                finite("force", g.force_n);
                assert!(g.force_n >= 0.0);
                for v in g.values.values().flatten() {
                    finite("value", v.1);
                }
            }
            assert!(m.ignored.len() <= sidenotch_measure::data::MAX_IGNORED_LISTED);
            for n in m.ignored_notes() {
                one_line(&n);
            }
            let again = m.to_csv();
            if let Err(e) = sidenotch_measure::Measurements::parse("again.csv", &again) {
                panic!("accepted measurements do not read back: {e}");
            }
        }
    }
}

/// The stress–strain curve CSV reader, then the material built from it.
pub fn curve(data: &[u8]) {
    let t = text(data);
    match sidenotch_model::material::parse_curve_csv("fuzz.csv", &t) {
        Err(e) => {
            one_line(&e);
        }
        Ok(c) => {
            for (e, s) in c.loading.iter() {
                finite("strain", *e);
                finite("stress", *s);
            }
            let m = sidenotch_model::Material::from_curve("fuzz.csv".into(), &c, 1.0);
            for k in 0..=20 {
                let eps = 0.005 * k as f64;
                finite("E_eq", m.equivalent_modulus_mpa(eps));
            }
        }
    }
}

/// The unit parsers of the command line (forces, angles, lengths, tubes, counts, lists).
pub fn units(data: &[u8]) {
    let t = text(data);
    use sidenotch_cli::quantity::{
        AngleRad, CountRange, ForceSeries, LengthMm, TubeSize, ValueSeries,
    };
    if let Ok(f) = t.parse::<ForceSeries>() {
        let f = f.newtons();
        assert!(!f.is_empty() && f.len() <= 1_000_000);
        f.iter().for_each(|v| finite("force", *v));
    }
    if let Ok(v) = t.parse::<AngleRad>() {
        finite("angle", v.rad());
    }
    if let Ok(v) = t.parse::<LengthMm>() {
        finite("length", v.mm());
    }
    if let Ok(tube) = t.parse::<TubeSize>() {
        finite("od", tube.od_mm());
        finite("id", tube.id_mm());
    }
    let _ = t.parse::<CountRange>();
    if let Ok(v) = t.parse::<ValueSeries>() {
        v.values().iter().for_each(|x| finite("value", *x));
    }
}

/// Numbers from bytes: each pair of bytes a fraction in [0, 1].
struct Fractions<'a>(std::slice::Iter<'a, u8>);

impl Fractions<'_> {
    fn next(&mut self) -> f64 {
        let a = *self.0.next().unwrap_or(&0) as f64;
        let b = *self.0.next().unwrap_or(&0) as f64;
        (a * 256.0 + b) / 65535.0
    }
}

/// A config from arbitrary numbers inside the validated ranges.
pub fn solver_config(data: &[u8]) -> (String, f64) {
    let mut f = Fractions(data.iter());
    let n = 1 + (f.next() * 11.0).round() as usize;
    let od = 1.0 + 3.0 * f.next();
    let id = od * (0.3 + 0.65 * f.next());
    let t = 0.5 * (od - id);
    let mut toml =
        format!("name = \"fuzz\"\n[tube]\nouter_diameter_mm = {od}\ninner_diameter_mm = {id}\n");
    for _ in 0..n {
        let g = t + (od - t) * (0.001 + 0.998 * f.next());
        let l = 0.05 + 2.5 * f.next();
        let h = 0.05 + 3.0 * f.next();
        toml +=
            &format!("[[notches]]\ndepth_mm = {g}\nbeam_length_mm = {l}\ntooth_height_mm = {h}\n");
    }
    let superelastic = f.next() < 0.6;
    if superelastic {
        toml += &format!(
            "[material]\nkind = \"superelastic\"\npreset = \"niti-annealed\"\nplateau_scale = {}\n",
            0.3 + 1.7 * f.next()
        );
    } else {
        toml += &format!(
            "[material]\nkind = \"linear\"\nyoungs_modulus_mpa = {}\n",
            1e3 + 2e5 * f.next()
        );
    }
    toml += "[effects]\n";
    if f.next() < 0.8 {
        toml += &format!("friction = {{ mu = {} }}\n", f.next());
    }
    if superelastic && f.next() < 0.5 {
        toml += "hysteresis = {}\n";
    }
    let f_max = 10f64.powf(-9.0 + 11.0 * f.next());
    (toml, f_max)
}

/// The solver on a 100-force load curve and back, from arbitrary numbers inside the
/// validated ranges (1–12 notches, any depth strictly inside the wall, μ ≤ 1, tensions
/// from 10⁻⁹ N to 100 N).
pub fn solver(data: &[u8]) {
    let case = solver_case(data);
    match Solver::new(&case.model).history_phased(&case.series) {
        Err(e) => refused(&e),
        Ok(points) => check_history(&case, &points),
    }
}

/// An instrument of the solver target with its load history.
pub struct SolverCase {
    /// The config, for messages.
    pub toml: String,
    /// Its model.
    pub model: Model,
    /// Loading 0 → F_max in 50 steps, then unloading back to 0.
    pub series: Vec<(Phase, f64)>,
}

/// The instrument and history that `data` stands for (a config inside the validated
/// ranges that is refused, or builds no model, is a bug).
pub fn solver_case(data: &[u8]) -> SolverCase {
    let (toml, f_max) = solver_config(data);
    let inst = match Instrument::from_toml_str(&toml, "fuzz.toml", Path::new("."), "fuzz") {
        Ok(i) => i,
        Err(e) => panic!("a config inside the validated ranges is refused: {e}\n{toml}"),
    };
    let model = inst.model().clone();
    let step = |k: usize| f_max * k as f64 / 50.0;
    let mut series: Vec<(Phase, f64)> = (0..=50).map(|k| (Phase::Load, step(k))).collect();
    series.extend((0..50).rev().map(|k| (Phase::Unload, step(k))));
    SolverCase {
        toml,
        model,
        series,
    }
}

/// `count` pseudo-random inputs of 64 bytes (xorshift from `seed`), for the examples that
/// run a harness on many instruments without the fuzzer.
pub fn pseudo_random_inputs(seed: u64, count: usize) -> impl Iterator<Item = Vec<u8>> {
    let mut state = seed.max(1);
    (0..count).map(move |_| {
        (0..64)
            .map(|_| {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                (state >> 24) as u8
            })
            .collect()
    })
}

/// What [`check_single_queries`] saw on one instrument.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct SingleQueries {
    /// Queries asked.
    pub queries: usize,
    /// States proven the only equilibrium at their tension.
    pub proven: usize,
    /// Queries refused, alike with and without the early end.
    pub refused: usize,
}

/// Single loading queries at 8 tensions of `case` (F_max/8 to F_max), each on a new
/// solver, with the early end of docs/model.md §5 ("One force from rest") and without it:
/// the same state to the last bit, or the same refusal; and no state proven the only
/// equilibrium at its tension that the whole path crosses again.
pub fn check_single_queries(case: &SolverCase) -> SingleQueries {
    use sidenotch_model::internals::{Chain, prove_unique_state, uniqueness_applies};
    let model = &case.model;
    let full = sidenotch_model::PathSettings {
        prove_single_queries: false,
        ..Default::default()
    };
    let chain = Chain::loading(model, Phase::Load);
    let f_max = case.series.iter().map(|p| p.1).fold(0.0, f64::max);
    let mut seen = SingleQueries::default();
    for k in 1..=8 {
        let f = f_max * k as f64 / 8.0;
        seen.queries += 1;
        let early = Solver::new(model).loading(f);
        let whole = Solver::with_settings(model, full).and_then(|mut s| s.loading(f));
        match (early, whole) {
            (Ok(a), Ok(b)) => {
                if uniqueness_applies(&chain) && prove_unique_state(&chain, &b).unique {
                    seen.proven += 1;
                    assert!(
                        !b.multiple_equilibria,
                        "proven unique, crossed again at {f} N\n{}",
                        case.toml
                    );
                }
                assert_eq!(a, b, "at {f} N\n{}", case.toml);
            }
            (Err(a), Err(b)) => {
                assert_eq!(a.to_string(), b.to_string(), "at {f} N\n{}", case.toml);
                seen.refused += 1;
            }
            (a, b) => panic!("at {f} N: {a:?}\nagainst {b:?}\n{}", case.toml),
        }
    }
    seen
}

/// The invariants of every solved state of a history: finite, θ_j ≤ θ_max,j, the
/// residuals of docs/model.md §5.
pub fn check_history(case: &SolverCase, points: &[LoadPoint]) {
    let toml = &case.toml;
    for p in points {
        let Some(s) = &p.state else { continue };
        finite("theta", s.theta_deg());
        finite("f_app1", s.f_app1_n);
        for (j, nt) in s.notches.iter().enumerate() {
            finite("theta_j", nt.theta_rad);
            let max = case.model.notches[j].theta_max;
            assert!(
                nt.theta_rad <= max * (1.0 + 1e-9) + 1e-12,
                "notch {} beyond closure: {} > {max}\n{toml}",
                j + 1,
                nt.theta_rad
            );
            for v in [nt.o0, nt.o1, nt.o2, nt.o3].iter().flatten() {
                finite("point", *v);
            }
        }
        assert!(
            s.residuals.ok(),
            "residuals {:?} at {} N\n{toml}",
            s.residuals,
            p.force_n
        );
    }
}

/// The G-code reader, then the inspection of what it read against sample 2.
pub fn gcode(data: &[u8]) {
    let t = text(data);
    let m = sidenotch_export::Machine::new()
        .with_offset(1, 0.145)
        .with_offset(2, 0.05);
    match m.run(&t) {
        Err(e) => refused(&e),
        Ok(run) => {
            for mv in &run.moves {
                for p in [mv.seg.start(), mv.seg.end()] {
                    finite("x", p.x);
                    finite("y", p.y);
                }
            }
            // The inspection samples every 0.2 µm: only programs of a tube's size.
            let short = run.moves.len() < 500
                && run.moves.iter().map(|m| m.seg.length()).sum::<f64>() < 60.0;
            if short
                && let Some(inst) = sidenotch_model::samples::instrument("sample-2")
                && let Ok(p) =
                    sidenotch_export::Profile::new(&inst, &sidenotch_export::CutSettings::default())
            {
                let ins = sidenotch_export::inspect::inspect(&p, &run);
                finite("cut length", ins.cut_length_mm);
            }
        }
    }
}

/// Input of the `wide` target: the first byte picks the options (notch order, phase
/// rule, units), the first line after it is the `--columns` mapping (at most
/// [`MAX_MAPPING`] bytes), the rest is the table.
pub fn wide_input(data: &[u8]) -> (u8, String, String) {
    let (flags, rest) = data.split_first().map_or((0, &[][..]), |(f, r)| (*f, r));
    let cut = rest
        .iter()
        .position(|&b| b == b'\n')
        .unwrap_or(rest.len())
        .min(MAX_MAPPING);
    let mapping = String::from_utf8_lossy(&rest[..cut]).into_owned();
    let table = String::from_utf8_lossy(rest.get(cut + 1..).unwrap_or(&[])).into_owned();
    (flags, mapping, table)
}

/// Longest `--columns` mapping the `wide` target takes \[bytes\].
pub const MAX_MAPPING: usize = 256;

/// The wide-table importer: the mapping parsed, the table imported; a refusal is one
/// line without control characters and of bounded length; an import holds finite
/// numbers, and the measurement CSV it writes reads back, to the same data, with the
/// measurement reader.
pub fn wide(data: &[u8]) {
    wide_imported(data);
}

/// [`wide`], telling whether the table was imported (true) or refused.
pub fn wide_imported(data: &[u8]) -> bool {
    use sidenotch_measure::wide::{
        AngleUnit, ColumnSpec, ForceUnit, ImportSettings, LengthUnit, NotchOrder, PhaseRule, import,
    };
    let (flags, mapping, table) = wide_input(data);
    let columns = match ColumnSpec::parse(&mapping) {
        Ok(c) => c,
        Err(e) => {
            one_line(&e);
            return false;
        }
    };
    let s = ImportSettings {
        columns,
        notch_order: match flags & 3 {
            0 => None,
            1 => Some(NotchOrder::BaseFirst),
            _ => Some(NotchOrder::DistalFirst),
        },
        force_unit: [
            None,
            Some(ForceUnit::N),
            Some(ForceUnit::MilliN),
            Some(ForceUnit::GramForce),
        ][(flags >> 2 & 3) as usize],
        angle_unit: [None, Some(AngleUnit::Deg), Some(AngleUnit::Rad), None]
            [(flags >> 4 & 3) as usize],
        length_unit: if flags & 0x40 != 0 {
            Some(LengthUnit::Um)
        } else {
            None
        },
        phase: if flags & 0x80 != 0 {
            PhaseRule::Infer
        } else {
            PhaseRule::Column
        },
        notches: None,
    };
    match import("fuzz.csv", &table, &s) {
        Err(e) => {
            one_line(&e);
            false
        }
        Ok(got) => {
            for g in &got.data.groups {
                finite("force", g.force_n);
                assert!(g.force_n >= 0.0);
                for v in g.values.values().flatten() {
                    finite("reading", v.1);
                }
            }
            for r in &got.report.rounding {
                r.step
                    .iter()
                    .chain(&r.added_sd)
                    .for_each(|x| finite("rounding", *x));
            }
            assert_eq!(
                got.report.readings,
                got.data
                    .groups
                    .iter()
                    .flat_map(|g| g.values.values())
                    .map(Vec::len)
                    .sum::<usize>()
            );
            match sidenotch_measure::Measurements::parse("again.csv", &got.csv) {
                Ok(again) => assert!(
                    again.groups == got.data.groups,
                    "the imported CSV reads back to other data"
                ),
                Err(e) => panic!("an imported table does not read back: {e}"),
            }
            for line in got.report.lines() {
                assert!(!line.contains("NaN") && !line.contains("inf"), "{line}");
            }
            true
        }
    }
}

/// Most measurement groups a `calibrate` input keeps per set (the solver work of an
/// input stays bounded: every evaluation solves every set at every group).
pub const CALIBRATE_MAX_GROUPS: usize = 8;

/// Input of the `calibrate` target: byte 0 the sets (1–3), their instruments and the
/// modes; then lines: the `--shared` names, the `--each` names, and the measurement CSV
/// of each set, the sets separated by a line `---`.
pub fn calibrate_input(data: &[u8]) -> (u8, String, String, Vec<String>) {
    let (flags, rest) = data.split_first().map_or((0, &[][..]), |(f, r)| (*f, r));
    let text = String::from_utf8_lossy(rest).into_owned();
    let mut lines = text.splitn(3, '\n');
    let shared = lines.next().unwrap_or("").to_string();
    let each = lines.next().unwrap_or("").to_string();
    let sets = lines
        .next()
        .unwrap_or("")
        .split("\n---\n")
        .map(str::to_string)
        .collect();
    (flags, shared, each, sets)
}

/// Calibration over several measurement sets with names from the input: the set list
/// checks, the names' resolution against each instrument, the joint fit (at most
/// [`CALIBRATE_MAX_GROUPS`] groups per set, two `--shared` names and one `--each`, no
/// scan, one iteration), the predictions and the leave-one-out folds (two sets, one
/// shared name). A refusal is one line without control characters; a calibration holds
/// finite numbers only.
pub fn calibrate(data: &[u8]) {
    calibrated(data);
}

/// [`calibrate`], telling whether a calibration came out (true) or was refused.
pub fn calibrated(data: &[u8]) -> bool {
    use sidenotch_measure::calibrate::{CalibrateSettings, Set, calibrate};
    let (flags, shared, each, texts) = calibrate_input(data);
    let n_sets = 1 + (flags & 3) as usize % 3;
    let mut sets = Vec::new();
    for (k, text) in texts.iter().take(n_sets + 1).enumerate() {
        let mut m = match sidenotch_measure::Measurements::parse(&format!("set{k}.csv"), text) {
            Ok(m) => m,
            Err(e) => {
                one_line(&e);
                return false;
            }
        };
        m.groups.truncate(CALIBRATE_MAX_GROUPS);
        // Bit 2 + k picks sample-2 instead of sample-1 (two sets of one sample are two
        // instruments of one name: refused).
        let sample = if flags >> (2 + k) & 1 == 1 {
            "sample-2"
        } else {
            "sample-1"
        };
        let mut instrument = sidenotch_model::samples::instrument(sample).expect("a sample");
        if flags & 0x40 != 0 {
            instrument = instrument
                .to_builder()
                .name(format!("{sample}-{k}"))
                .build()
                .expect("a sample renamed");
        }
        sets.push(Set {
            instrument,
            data: m,
        });
    }
    if sets.is_empty() {
        return false;
    }
    let predict: Vec<Set> = if sets.len() > n_sets {
        sets.split_off(n_sets)
    } else {
        Vec::new()
    };
    let names = |t: &str, n: usize| -> Vec<String> {
        t.split(',')
            .map(|s| s.trim().to_string())
            .filter(|s| !s.is_empty())
            .take(n)
            .collect()
    };
    let settings = CalibrateSettings {
        shared: names(&shared, 2),
        each: names(&each, 1),
        fit: sidenotch_measure::FitSettings {
            scan_points: 0,
            max_iter: 1,
            pin_rest_angles: flags & 0x20 != 0,
        },
    };
    let leave_one_out = flags & 0x80 != 0 && sets.len() == 2 && settings.shared.len() == 1;
    match calibrate(&sets, &predict, leave_one_out, &settings, None) {
        Err(e) => {
            one_line(&e);
            false
        }
        Ok(c) => {
            finite("chi2", c.chi2);
            finite("chi2 at the start", c.chi2_start);
            for (name, v) in &c.shared {
                finite(name, v.value);
                v.uncertainty.iter().for_each(|u| finite("uncertainty", *u));
                v.range.iter().for_each(|r| finite("range", *r));
            }
            let mut all: Vec<&sidenotch_measure::calibrate::InstrumentResult> =
                c.instruments.iter().chain(&c.predictions).collect();
            if let Some(l) = &c.leave_one_out {
                all.extend(&l.instruments);
                l.mean_angle_rmse_pct
                    .iter()
                    .for_each(|x| finite("mean pct", *x));
                l.shared
                    .iter()
                    .flat_map(|m| m.values())
                    .for_each(|x| finite("fold value", *x));
            }
            for r in all {
                [
                    r.angle_rmse_deg,
                    r.angle_rmse_pct,
                    r.position_rmse_mm,
                    r.notch_angle_rmse_deg,
                    r.prediction_floor_deg,
                    Some(r.noise_floor_deg),
                ]
                .iter()
                .flatten()
                .for_each(|x| finite("instrument metric", *x));
                r.each.values().for_each(|x| finite("own parameter", *x));
            }
            true
        }
    }
}
