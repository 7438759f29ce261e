//! The candidates of a diagnosis: every library effect the config does not have, and the
//! material candidates (`superelastic`, `asymmetry`, `temperature`), each with the
//! parameters to fit; and the check of `--exclude` names.

use sidenotch_model::{
    Compression, Instrument, InstrumentBuilder, MaterialChoice, SectionLaw, effects, material,
};

use super::{
    ASYMMETRY, ASYMMETRY_SIGNATURE, SUPERELASTIC, Skipped, TEMPERATURE, TEMPERATURE_SIGNATURE,
};
use crate::data::Measurements;
use crate::error::{MeasureError, Result};
use crate::params::ParamRef;

/// Every candidate name `diagnose` knows: the library's effects and the material ones.
pub fn names() -> Vec<&'static str> {
    let mut v = effects::names();
    v.extend([SUPERELASTIC, ASYMMETRY, TEMPERATURE]);
    v
}

/// Check `--exclude` names: each must name a candidate.
pub fn check_exclude(exclude: &[String]) -> Result<()> {
    let known = names();
    for e in exclude {
        if !known.contains(&e.as_str()) {
            return Err(MeasureError::request(
                format!("--exclude {}", crate::quote::escape_bounded(e, 80)),
                format!("not a candidate; the candidates are {}", known.join(", ")),
            ));
        }
    }
    Ok(())
}

/// A candidate to try: the instrument with the effect, and the parameters to fit.
pub(super) struct Spec {
    pub(super) name: String,
    pub(super) instrument: Instrument,
    pub(super) params: Vec<ParamRef>,
    /// Parameters set from the data (rest angles read at zero tension).
    pub(super) pinned: Vec<crate::rest::Pinned>,
    pub(super) signature: String,
}

pub(super) fn specs(
    base: &Instrument,
    data: &Measurements,
    exclude: &[String],
    pin_rest_angles: bool,
) -> (Vec<Spec>, Vec<Skipped>) {
    let mut out = Vec::new();
    let mut skipped = Vec::new();
    let mut skip = |effect: &str, reason: &str| {
        skipped.push(Skipped {
            effect: effect.to_string(),
            reason: reason.to_string(),
        })
    };
    for entry in effects::entries() {
        if base.effect(entry.name).is_some() {
            continue;
        }
        if exclude.iter().any(|e| e == entry.name) {
            skip(entry.name, "excluded");
            continue;
        }
        if entry.name == "hysteresis" {
            if !data.has_unloading() {
                skip(entry.name, "the data have no unloading series");
                continue;
            }
            if !base.spec().material.has_unloading_branch() {
                skip(entry.name, "the material has no unloading branch");
                continue;
            }
        }
        let mut inst = base.to_builder();
        let effect = (entry.make)(base.notches().len());
        let all: Vec<ParamRef> = effect
            .params()
            .iter()
            .filter(|p| !(entry.name == "tip_wrench" && p.name == "m_nmm"))
            .map(|p| ParamRef::Effect {
                effect: entry.name,
                param: p.name.clone().into_owned(),
            })
            .collect();
        inst.effects.push(effect);
        // Rest angles the data read at zero tension are set, not fitted.
        let (params, pinned) = if pin_rest_angles {
            crate::rest::pin(&mut inst, data, &all)
        } else {
            (all, Vec::new())
        };
        let inst = match inst.build() {
            Ok(inst) => inst,
            Err(e) => {
                skip(entry.name, &format!("cannot be added: {e}"));
                continue;
            }
        };
        out.push(Spec {
            name: entry.name.to_string(),
            instrument: inst,
            params,
            pinned,
            signature: entry.signature.to_string(),
        });
    }
    let mut material = |name: &str,
                        why_not: Option<&str>,
                        make: &dyn Fn(&mut InstrumentBuilder),
                        param: ParamRef,
                        signature: &str| {
        if exclude.iter().any(|e| e == name) {
            skipped.push(Skipped {
                effect: name.to_string(),
                reason: "excluded".into(),
            });
            return;
        }
        if let Some(why) = why_not {
            skipped.push(Skipped {
                effect: name.to_string(),
                reason: why.to_string(),
            });
            return;
        }
        let mut inst = base.to_builder();
        make(&mut inst);
        match inst.build() {
            Ok(inst) => out.push(Spec {
                name: name.to_string(),
                instrument: inst,
                params: vec![param],
                pinned: Vec::new(),
                signature: signature.to_string(),
            }),
            Err(e) => skipped.push(Skipped {
                effect: name.to_string(),
                reason: format!("cannot be added: {e}"),
            }),
        }
    };
    let linear = matches!(base.material(), MaterialChoice::Linear { .. });
    if linear {
        material(
            SUPERELASTIC,
            None,
            &|inst| {
                inst.material = MaterialChoice::Preset {
                    name: material::PRESET_NITI_ANNEALED.to_string(),
                    plateau_scale: 1.0,
                }
            },
            ParamRef::PlateauScale,
            "a linear law cannot follow the plateau: the tube bends far more than the model once the beams reach the plateau strain",
        );
    }
    let fiber = base.options().section_law == SectionLaw::Fiber;
    material(
        ASYMMETRY,
        if linear {
            Some("a linear material is the same in tension and compression")
        } else if fiber {
            Some("the config already uses section_law = \"fiber\" (fit material.compression_ratio)")
        } else {
            None
        },
        &|inst| {
            inst.options.section_law = SectionLaw::Fiber;
            inst.compression = Compression::Ratio(1.0);
        },
        ParamRef::CompressionRatio,
        ASYMMETRY_SIGNATURE,
    );
    material(
        TEMPERATURE,
        if !base.material().is_preset() {
            Some(
                "only a built-in preset moves with temperature (a measured curve belongs to its own temperature; a linear material has no plateau)",
            )
        } else if base.thermal().temperature_c.is_some() {
            Some("the config already gives material.temperature_c")
        } else {
            None
        },
        &|_| {},
        ParamRef::Temperature,
        TEMPERATURE_SIGNATURE,
    );
    (out, skipped)
}
