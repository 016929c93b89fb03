//! One force-displacement curve type for every source, in SI units: the static model's, the
//! rig's, a recording's or a measured CSV file's ([`Curve`]); its shape (peak, kinks with their
//! contact changes, zero crossings, end: [`Shape`]); and the comparison of two curves shape by
//! shape ([`compare`]), for regression tests in a hand designer's own CI. Reading curves from
//! files is `record`'s job; this module never touches a file.

mod compare;
mod shape;

pub use compare::{compare, Check, Comparison, Feature, Tolerances, PAIRED_ENDS};
pub use shape::{Shape, KINK_MERGE_M, ZERO_BAND_N};

use crate::math::interpolate;
use crate::model::Contacts;
use crate::rig::RigRun;
use crate::statics::HoldCurve;

/// One point of a curve: displacement along the pull (m), force (N), and the touching contacts
/// where the source knows them.
#[derive(Clone, Debug, PartialEq)]
pub struct CurvePoint {
    /// Displacement along the pull direction from the grasp (m).
    pub u_m: f64,
    /// The pull force F (N), positive when the hand holds the object back.
    pub force_n: f64,
    /// The touching contacts, if known.
    pub contacts: Option<Contacts>,
}

/// A force-displacement curve, u increasing.
#[derive(Clone, Debug, PartialEq)]
pub struct Curve {
    /// Where it came from (for reports).
    pub source: String,
    /// The points, u not decreasing.
    pub points: Vec<CurvePoint>,
    /// Why the curve ends, if the source says (`fold`, `snap`, `released`, ...).
    pub end_reason: Option<String>,
}

impl From<&HoldCurve> for Curve {
    /// The static model's curve: its samples, events and end.
    fn from(c: &HoldCurve) -> Curve {
        Curve {
            source: format!("static model, W = {:.1}°", c.angle_rad.to_degrees()),
            points: c
                .points
                .iter()
                .map(|p| CurvePoint {
                    u_m: p.u_m,
                    force_n: p.force_n,
                    contacts: Some(p.contacts()),
                })
                .collect(),
            end_reason: Some(c.end.to_string()),
        }
    }
}

impl From<&RigRun> for Curve {
    /// A rig run's load-cell curve, up to the end of its quasi-static part (the snap or the
    /// release; the recording keeps the rest). It starts, as the static curve does, with the
    /// settled grasp at u = 0, where the carriage is attached at the object's equilibrium and
    /// the load cell reads nothing yet: a contact the first sample no longer has (the palm,
    /// left at once by a pull away from it) is then a change at the start, as in the static
    /// curve.
    fn from(r: &RigRun) -> Curve {
        let end = r.quasi_static_end_m();
        let start = CurvePoint {
            u_m: 0.0,
            force_n: 0.0,
            contacts: Some(r.grasp_contacts),
        };
        Curve {
            source: format!("rig, W = {:.1}°", r.angle_rad.to_degrees()),
            points: std::iter::once(start)
                .chain(
                    r.samples
                        .iter()
                        .take_while(|s| s.u_m <= end)
                        .map(|s| CurvePoint {
                            u_m: s.u_m,
                            force_n: s.force_u_n,
                            contacts: Some(s.contacts()),
                        }),
                )
                .collect(),
            end_reason: Some(r.end_reason()),
        }
    }
}

impl Curve {
    /// Linear interpolation of the force at `u_m`; `None` outside the curve.
    pub fn force_at(&self, u_m: f64) -> Option<f64> {
        interpolate(&self.points, u_m, |p| (p.u_m, p.force_n))
    }

    /// The last displacement (m).
    pub fn end_u_m(&self) -> f64 {
        self.points.last().map_or(0.0, |p| p.u_m)
    }
}
