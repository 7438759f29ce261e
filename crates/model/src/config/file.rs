//! The serde mirror of the instrument config (docs/formats.md §1 and §5): what users write,
//! every unknown key refused. [`super::Instrument`] validates it.

use serde::{Deserialize, Serialize};

use crate::friction::BetaMode;
use crate::model::SectionLaw;
use crate::model::{ContactMoment, SolverKind};
use crate::section::{Cut, SectionInertia, SegmentSeries};

/// The TOML file as written by users (field docs give unit and range).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ConfigFile {
    /// Instrument name (optional; defaults to the file stem).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// The tube.
    pub tube: TubeFile,
    /// Notches, j = 1 (distal) first.
    pub notches: Vec<NotchFile>,
    /// Material (default: superelastic preset `niti-annealed`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub material: Option<MaterialFile>,
    /// Options of the model.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub model: Option<ModelFile>,
    /// The pull wire from the actuator to the wrist (stroke input, docs/model.md §10 B5).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wire: Option<WireFile>,
    /// Effects: a table present = effect on.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub effects: Option<toml::Table>,
    /// What the bench had that the model could be asked to explain (`diagnose` credits
    /// an insert or a tip contact only where the bench declares one).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bench: Option<Bench>,
}

/// `[bench]`: the measurement set-up, as far as it decides which effects are physically
/// possible. Absent keys are `false`: nothing in the lumen, nothing touching the tip.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq, Default)]
#[serde(deny_unknown_fields)]
pub struct Bench {
    /// A device (fibre, tool, tube) was inside the lumen during the measurements.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub insert: bool,
    /// Something touched or loaded the tip (tissue, a gauge, a weight).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub tip_contact: bool,
}

/// `[tube]`.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct TubeFile {
    /// Outer diameter \[mm\], > 0.
    pub outer_diameter_mm: f64,
    /// Inner diameter \[mm\], 0 < ID < OD.
    pub inner_diameter_mm: f64,
    /// `planar` (wire-EDM, default) or `on-axis` (laser, radial cut faces).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cut: Option<CutFile>,
}

/// One `[[notches]]` table.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct NotchFile {
    /// Depth g_j from the wire-side outer wall \[mm\], wall < g < OD.
    pub depth_mm: f64,
    /// Beam length (notch opening) L_j \[mm\], > 0.
    pub beam_length_mm: f64,
    /// Tooth height h_j, distal of beam j \[mm\], > 0.
    pub tooth_height_mm: f64,
}

/// `[material]`.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct MaterialFile {
    /// `superelastic` or `linear`.
    pub kind: MaterialKindFile,
    /// Superelastic preset name.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub preset: Option<String>,
    /// Measured curve, path relative to the config file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub curve_csv: Option<String>,
    /// Multiplies every stress of the curve (default 1), > 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub plateau_scale: Option<f64>,
    /// Young's modulus of a linear material \[MPa\], > 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub youngs_modulus_mpa: Option<f64>,
    /// Compressive over tensile transformation stress r_c (fiber law; default 1), in (0, 10].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub compression_ratio: Option<f64>,
    /// Measured compression curve (fiber law), same format as `curve_csv`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub compression_curve_csv: Option<String>,
    /// Temperature of use \[°C\] (default: the reference temperature).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub temperature_c: Option<f64>,
    /// Temperature the law was measured or calibrated at \[°C\] (default 20).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reference_temperature_c: Option<f64>,
    /// Rise of the plateaus per kelvin \[MPa/K\] (Clausius–Clapeyron; default 6.5).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stress_rate_mpa_per_k: Option<f64>,
}

/// Material kinds of the config.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum MaterialKindFile {
    /// Superelastic (preset or curve).
    Superelastic,
    /// Linear elastic.
    Linear,
}

/// `[model]`: the options of the paper's model and of the solver.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct ModelFile {
    /// `paper` (Eq. 24, default) or `fiber` (the real section, tension ≠ compression).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub section_law: Option<SectionLawFile>,
    /// `centroidal` (default) or `paper-eq15`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub section_inertia: Option<SectionInertiaFile>,
    /// `statics` (default) or `algorithm1`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub contact_moment: Option<ContactMomentFile>,
    /// `signed` (default) or `unsigned`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub beta: Option<BetaFile>,
    /// `path` (default) or `sequential`; `algorithm1` implies `sequential`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub solver: Option<SolverFile>,
    /// Small-angle branch of Eq. (12): `exact` (default) or `paper-fit`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub eq12_series: Option<SeriesFile>,
}

/// `[wire]`: the pull wire between the actuator and the wrist base.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct WireFile {
    /// Free length from the capstan or motor to the wrist base \[mm\] (default 0:
    /// inextensible), ≥ 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub length_mm: Option<f64>,
    /// Wire diameter \[mm\], > 0 (needed when `length_mm` > 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub diameter_mm: Option<f64>,
    /// Young's modulus of the wire \[MPa\] (default 200 000, steel), > 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub modulus_mpa: Option<f64>,
}

macro_rules! option_enum {
    ($name:ident => $target:ty { $($variant:ident = $text:literal => $value:expr),* $(,)? }) => {
        #[doc = concat!("Config spelling of [`", stringify!($target), "`].")]
        #[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
        pub enum $name {
            $(#[doc = $text] #[serde(rename = $text)] $variant),*
        }
        impl From<$name> for $target {
            fn from(v: $name) -> $target {
                match v { $($name::$variant => $value),* }
            }
        }
        impl From<$target> for $name {
            fn from(v: $target) -> $name {
                $(if v == $value { return $name::$variant; })*
                unreachable!("every variant is listed")
            }
        }
    };
}

option_enum!(SectionInertiaFile => SectionInertia {
    Centroidal = "centroidal" => SectionInertia::Centroidal,
    PaperEq15 = "paper-eq15" => SectionInertia::PaperEq15,
});
option_enum!(ContactMomentFile => ContactMoment {
    Statics = "statics" => ContactMoment::Statics,
    Algorithm1 = "algorithm1" => ContactMoment::Algorithm1,
});
option_enum!(BetaFile => BetaMode {
    Signed = "signed" => BetaMode::Signed,
    Unsigned = "unsigned" => BetaMode::Unsigned,
});
option_enum!(SolverFile => SolverKind {
    Path = "path" => SolverKind::Path,
    Sequential = "sequential" => SolverKind::Sequential,
});
option_enum!(SeriesFile => SegmentSeries {
    Exact = "exact" => SegmentSeries::Exact,
    PaperFit = "paper-fit" => SegmentSeries::PaperFit,
});
option_enum!(SectionLawFile => SectionLaw {
    Paper = "paper" => SectionLaw::Paper,
    Fiber = "fiber" => SectionLaw::Fiber,
});
option_enum!(CutFile => Cut {
    Planar = "planar" => Cut::Planar,
    OnAxis = "on-axis" => Cut::OnAxis,
});
