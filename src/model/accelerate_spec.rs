//! The EURON holding test's settings (scenario section `[accelerate]`, all optional) and the
//! object's mass (`[object] mass_g`), with their validation.
//!
//! ```toml
//! [object]
//! radius_mm = 65.0
//! mass_g = 500.0                     # default: what the rig builds from its density and depth
//! [accelerate]
//! jerk_m_per_s3 = 0.1                # J: the palm's acceleration grows as a = J t
//! loss_distance_mm = 65.0            # default: the object's radius
//! max_acceleration_m_per_s2 = 20.0   # default: F_a / m
//! phalanx_density_kg_per_m3 = 270.0  # default: the rig's density (light fingers: d'Alembert)
//! ```

use super::validate::Checker;
use serde::Deserialize;
use toml::Spanned;

/// The default jerk (m/s³): slow enough that the hold is quasi-static (m a_loss within 1.6 % of
/// a ramp three times slower, measured), and a paper hand's loss takes 15-50 s of
/// simulated time, under a second of wall time.
pub const DEFAULT_JERK_M_PER_S3: f64 = 0.1;

/// The acceleration test (section `[accelerate]`), SI units.
#[derive(Clone, Debug, PartialEq)]
pub struct AccelerateSpec {
    /// J, the rate at which the palm's acceleration grows (m/s³).
    pub jerk_m_per_s3: f64,
    /// The object counts as lost when it has moved this far from where it was held, relative to
    /// the palm (m). By default the object's radius: on its quasi-static path a held object
    /// creeps up to 45 mm out before the last contact is lost (the paper hands at 30°), so a
    /// distance of a few mm would call a held object lost.
    pub loss_distance_m: f64,
    /// The ramp stops at this acceleration without a loss (m/s²); `None`: F_a / m, the cable's
    /// tension over the object's mass, beyond any hold force of a cable-driven hand.
    pub max_acceleration_m_per_s2: Option<f64>,
    /// The phalanges' material density in this test (kg/m³); `None`: the rig's. Light fingers
    /// take the fingers' own inertia out of the test (d'Alembert).
    pub phalanx_density_kg_per_m3: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawAccelerate {
    jerk_m_per_s3: Option<Spanned<f64>>,
    loss_distance_mm: Option<Spanned<f64>>,
    max_acceleration_m_per_s2: Option<Spanned<f64>>,
    phalanx_density_kg_per_m3: Option<Spanned<f64>>,
}

impl Checker<'_> {
    /// `[object] mass_g`: if given, a positive mass (kg).
    pub(super) fn object_mass(&mut self, mass_g: &Option<Spanned<f64>>) -> Option<f64> {
        let v = mass_g.as_ref()?;
        Some(self.positive(v, "object.mass_g") * 1e-3)
    }

    /// `[accelerate]`: positive settings; the loss distance defaults to the object's radius
    /// `radius_m`.
    pub(super) fn accelerate(&mut self, a: &RawAccelerate, radius_m: f64) -> AccelerateSpec {
        let mut opt =
            |v: &Option<Spanned<f64>>, key: &str| v.as_ref().map(|v| self.positive(v, key));
        AccelerateSpec {
            jerk_m_per_s3: opt(&a.jerk_m_per_s3, "accelerate.jerk_m_per_s3")
                .unwrap_or(DEFAULT_JERK_M_PER_S3),
            loss_distance_m: opt(&a.loss_distance_mm, "accelerate.loss_distance_mm")
                .map_or(radius_m, |d| d * 1e-3),
            max_acceleration_m_per_s2: opt(
                &a.max_acceleration_m_per_s2,
                "accelerate.max_acceleration_m_per_s2",
            ),
            phalanx_density_kg_per_m3: opt(
                &a.phalanx_density_kg_per_m3,
                "accelerate.phalanx_density_kg_per_m3",
            ),
        }
    }
}
