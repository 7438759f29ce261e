//! The rules on the values of an instrument, checked once for configs and code alike
//! (the geometry is checked by [`crate::Model::new`]); each refusal names the config key
//! of the value at fault.

use std::path::Path;

use super::InstrumentBuilder;
use crate::config::{Compression, MaterialChoice, Thermal};
use crate::effects::check_param;
use crate::error::{ModelError, Result, short};
use crate::material::{self, CurveData};
use crate::model::{ModelOptions, PullWire, SectionLaw};
use crate::section::{Cut, SectionInertia, SegmentSeries};

/// Every value rule, in the order a config reads: material, compression, temperature,
/// options, wire, effects.
pub(super) fn check(b: &InstrumentBuilder) -> Result<()> {
    let source = b.source.as_str();
    check_material(source, &b.material)?;
    check_compression(source, &b.material, &b.compression)?;
    check_thermal(source, &b.material, &b.compression, &b.thermal)?;
    check_combinations(source, &b.options, b.tube.cut, &b.compression)?;
    if let Some(w) = &b.wire {
        PullWire::validate(w, source)?;
    }
    check_effects(b)
}

fn bad(source: &str, field: &str, message: impl Into<String>) -> ModelError {
    ModelError::config(source, field, message)
}

fn check_material(source: &str, m: &MaterialChoice) -> Result<()> {
    match m {
        MaterialChoice::Linear { youngs_modulus_mpa } => {
            let e = *youngs_modulus_mpa;
            if !(e.is_finite() && e > 0.0) {
                return Err(bad(
                    source,
                    "material.youngs_modulus_mpa",
                    format!("{e} must be a positive number of MPa"),
                ));
            }
        }
        MaterialChoice::Preset {
            name,
            plateau_scale,
        } => {
            check_scale(source, *plateau_scale)?;
            if !material::PRESETS.contains(&name.as_str()) {
                return Err(bad(
                    source,
                    "material.preset",
                    format!(
                        "unknown preset `{}`; known: {}",
                        crate::error::echo(name),
                        material::PRESETS.join(", ")
                    ),
                ));
            }
        }
        MaterialChoice::Curve {
            resolved,
            data,
            plateau_scale,
            ..
        } => {
            check_scale(source, *plateau_scale)?;
            check_rises(source, "material.curve_csv", resolved, data)?;
        }
    }
    Ok(())
}

fn check_scale(source: &str, scale: f64) -> Result<()> {
    if !(scale.is_finite() && scale > 0.0 && scale <= 10.0) {
        return Err(bad(
            source,
            "material.plateau_scale",
            format!("{scale} must lie in (0, 10]"),
        ));
    }
    Ok(())
}

/// The loading branch of a curve must rise from (0, 0): a beam whose stress stays 0 over
/// the first segment carries no moment at rest, so that every small angle is an
/// equilibrium at zero tension and the path from rest is not defined (the solver would
/// meet a singular system there).
fn check_rises(source: &str, field: &str, resolved: &Path, data: &CurveData) -> Result<()> {
    if data.loading.get(1).is_none_or(|p| p.1 > 0.0) {
        return Ok(());
    }
    let file = sidenotch_files::shown(resolved);
    let why = match data.loading.iter().position(|p| p.1 > 0.0) {
        None => format!(
            "{file}: every stress of the loading branch is 0 MPa, so the beams would carry no moment; give the measured stresses in MPa (column stress_mpa)"
        ),
        Some(k) => format!(
            "{file}: the loading branch stays at 0 MPa from strain 0 to {}, so the beams carry no moment at rest; the curve must rise from (0, 0) with a positive slope",
            short(data.loading[k - 1].0)
        ),
    };
    Err(bad(source, field, why))
}

fn check_compression(source: &str, m: &MaterialChoice, c: &Compression) -> Result<()> {
    let linear = matches!(m, MaterialChoice::Linear { .. });
    match c {
        Compression::Ratio(r) => {
            let r = *r;
            if !(r.is_finite() && r > 0.0 && r <= 10.0) {
                return Err(bad(
                    source,
                    "material.compression_ratio",
                    format!(
                        "{r} must lie in (0, 10] (compressive over tensile transformation stress; NiTi 1.2–1.6)"
                    ),
                ));
            }
            if linear && r != 1.0 {
                return Err(bad(
                    source,
                    "material.compression_ratio",
                    "a linear material is the same in tension and compression; compression_ratio applies to superelastic laws",
                ));
            }
        }
        Compression::Curve { .. } if linear => {
            return Err(bad(
                source,
                "material.compression_curve_csv",
                "applies to superelastic laws (a linear material is symmetric)",
            ));
        }
        Compression::Curve { .. } => {}
    }
    Ok(())
}

fn check_range(source: &str, field: &str, v: f64, (lo, hi): (f64, f64), unit: &str) -> Result<()> {
    if !(v.is_finite() && v >= lo && v <= hi) {
        return Err(bad(
            source,
            field,
            format!("{v} must lie in [{lo}, {hi}] {unit}"),
        ));
    }
    Ok(())
}

fn check_thermal(source: &str, m: &MaterialChoice, c: &Compression, t: &Thermal) -> Result<()> {
    for (field, v) in [
        ("material.temperature_c", t.temperature_c),
        (
            "material.reference_temperature_c",
            t.reference_temperature_c,
        ),
    ] {
        if let Some(v) = v {
            check_range(source, field, v, Thermal::RANGE_C, "°C")?;
        }
    }
    if let Some(r) = t.stress_rate_mpa_per_k {
        check_range(
            source,
            "material.stress_rate_mpa_per_k",
            r,
            Thermal::RATE_RANGE,
            "MPa/K",
        )?;
    }
    if t.delta_mpa() == 0.0 {
        return Ok(());
    }
    match m {
        MaterialChoice::Curve { .. } => {
            return Err(bad(
                source,
                "material.temperature_c",
                format!(
                    "{} °C differs from the reference {} °C, but a measured curve belongs to the temperature it was measured at: measure it there, or leave temperature_c out",
                    short(t.temperature_c()),
                    short(t.reference_c())
                ),
            ));
        }
        MaterialChoice::Linear { .. } => {
            return Err(bad(
                source,
                "material.temperature_c",
                "a linear material has no transformation plateau for the temperature to move; leave temperature_c out",
            ));
        }
        MaterialChoice::Preset { .. } => {}
    }
    if matches!(c, Compression::Curve { .. }) {
        return Err(bad(
            source,
            "material.temperature_c",
            "a measured compression curve belongs to the temperature it was measured at; leave temperature_c out",
        ));
    }
    Ok(())
}

/// Options that do not go together, refused naming the key that does not apply.
fn check_combinations(
    source: &str,
    o: &ModelOptions,
    cut: Cut,
    compression: &Compression,
) -> Result<()> {
    let fiber_only = "needs [model] section_law = \"fiber\": the paper's law (Eq. 24) assumes tension = compression";
    if o.section_law == SectionLaw::Paper {
        match compression {
            Compression::Ratio(r) if *r != 1.0 => {
                return Err(bad(source, "material.compression_ratio", fiber_only));
            }
            Compression::Curve { .. } => {
                return Err(bad(source, "material.compression_curve_csv", fiber_only));
            }
            _ => {}
        }
    }
    if o.solver == crate::SolverKind::Path && o.contact_moment == crate::ContactMoment::Algorithm1 {
        return Err(bad(
            source,
            "model.solver",
            "contact_moment = \"algorithm1\" is a rule of the sequential algorithm; use solver = \"sequential\" (or leave solver out)",
        ));
    }
    let paper_only = o.section_law == SectionLaw::Fiber || cut == Cut::OnAxis;
    let why = if o.section_law == SectionLaw::Fiber {
        "the fiber law integrates the section itself"
    } else {
        "an on-axis cut leaves an annular sector, not the segments of Eqs. 12–15"
    };
    if paper_only && o.section_inertia != SectionInertia::default() {
        return Err(bad(
            source,
            "model.section_inertia",
            format!("\"paper-eq15\" is a rule of the paper's planar segments; {why}"),
        ));
    }
    if paper_only && o.segment_series != SegmentSeries::default() {
        return Err(bad(
            source,
            "model.eq12_series",
            format!("\"paper-fit\" is a rule of the paper's planar segments; {why}"),
        ));
    }
    Ok(())
}

/// Each effect once, every parameter within its allowed range.
fn check_effects(b: &InstrumentBuilder) -> Result<()> {
    for (k, e) in b.effects.iter().enumerate() {
        if b.effects[..k].iter().any(|o| o.name() == e.name()) {
            return Err(bad(
                &b.source,
                &format!("effects.{}", e.name()),
                "given twice; an instrument has each effect once",
            ));
        }
        for p in e.params() {
            check_param(&b.source, e.name(), &p, p.value)?;
        }
    }
    Ok(())
}
