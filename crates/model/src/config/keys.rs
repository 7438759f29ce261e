//! The config key of each quantity of a model spec: how a config names what
//! [`crate::Model::new`] refuses ([`SpecField`]).

use crate::error::{ModelError, SpecField};

/// The config key (dotted TOML path) of `field`; `rest_keys` are the keys of the effects
/// that set stress-free curvatures (`ModelSpec::rest_keys`).
pub fn toml_key(field: SpecField, rest_keys: &[&str]) -> String {
    let notch = |j: usize, key: &str| format!("notches[{}].{key}", j + 1);
    match field {
        SpecField::OuterDiameter => "tube.outer_diameter_mm".into(),
        SpecField::InnerDiameter => "tube.inner_diameter_mm".into(),
        SpecField::Notches => "notches".into(),
        SpecField::Notch(j) => format!("notches[{}]", j + 1),
        SpecField::Depth(j) => notch(j, "depth_mm"),
        SpecField::BeamLength(j) => notch(j, "beam_length_mm"),
        SpecField::ToothHeight(j) => notch(j, "tooth_height_mm"),
        SpecField::InsertStiffness(_) => "effects.insert_stiffness.ei_nmm2".into(),
        SpecField::RestAngle(_) if rest_keys.is_empty() => "effects.initial_set.theta0_deg".into(),
        SpecField::RestAngle(_) => rest_keys.join(" + "),
        SpecField::Mu => "effects.friction.mu".into(),
        SpecField::WireOffset => "effects.wire_offset.dw_mm".into(),
        SpecField::Hysteresis => "effects.hysteresis".into(),
        SpecField::Solver => "model.solver".into(),
        SpecField::Material => "material".into(),
    }
}

/// A spec error as the config error of its key; every other error unchanged.
pub fn at_config_key(e: ModelError, rest_keys: &[&str]) -> ModelError {
    match e {
        ModelError::Spec {
            file,
            field,
            message,
        } => ModelError::Config {
            file,
            field: toml_key(field, rest_keys),
            message,
        },
        other => other,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn notch_keys_are_one_based_and_rest_keys_join() {
        assert_eq!(toml_key(SpecField::Depth(0), &[]), "notches[1].depth_mm");
        assert_eq!(
            toml_key(SpecField::ToothHeight(3), &[]),
            "notches[4].tooth_height_mm"
        );
        assert_eq!(
            toml_key(SpecField::RestAngle(2), &[]),
            "effects.initial_set.theta0_deg"
        );
        assert_eq!(
            toml_key(
                SpecField::RestAngle(2),
                &[
                    "effects.initial_set.theta0_deg",
                    "effects.notch_set.theta0_deg"
                ]
            ),
            "effects.initial_set.theta0_deg + effects.notch_set.theta0_deg"
        );
    }

    #[test]
    fn a_spec_error_becomes_the_config_error_of_its_key() {
        let e = ModelError::Spec {
            file: "w.toml".into(),
            field: SpecField::Mu,
            message: "-1 must be ≥ 0".into(),
        };
        let c = at_config_key(e, &[]);
        assert!(matches!(c, ModelError::Config { .. }));
        assert_eq!(c.to_string(), "w.toml: effects.friction.mu: -1 must be ≥ 0");
    }

    #[test]
    fn the_model_names_the_quantity_and_the_builder_its_key() {
        let inst = crate::samples::instrument("sample-1").expect("embedded sample");
        let mut spec = inst.spec().clone();
        spec.notches[2].tooth_height_mm = -0.1;
        let e = crate::Model::new(spec).unwrap_err();
        assert!(
            matches!(
                e,
                ModelError::Spec {
                    field: SpecField::ToothHeight(2),
                    ..
                }
            ),
            "{e:?}"
        );
        assert!(
            e.to_string()
                .contains(": notch 3 tooth height: -0.1 must be"),
            "{e}"
        );
        let mut b = inst.to_builder();
        b.notches[2].tooth_height_mm = -0.1;
        let e = b.build().unwrap_err();
        assert!(
            e.to_string()
                .contains(": notches[3].tooth_height_mm: -0.1 must be"),
            "{e}"
        );
    }
}
