//! What people and programs read: the static analysis as the paper's Table 3, JSON and CSV
//! ([`statics`]), the pull test beside the static model, as a table and JSON ([`pull`]), and
//! curve comparisons as JUnit XML for CI ([`junit`]), the EURON holding test ([`accelerate`]) and the
//! other engine-only studies ([`engine`]).
//! The paper's units (mm, N, degrees) are used here and only here.

pub mod accelerate;
pub mod engine;
pub mod junit;
pub mod pull;
pub mod repeats;
pub mod statics;

pub use junit::junit_xml;

/// Metres to millimetres, for output.
pub(crate) fn mm(x: f64) -> f64 {
    x * 1e3
}

/// The runs of graspable radii of a radius search, `[[first_mm, last_mm], ...]`.
pub(crate) fn intervals_mm(s: &crate::statics::RadiusSearch) -> serde_json::Value {
    let tidy = |m: f64| crate::math::tidy(m * 1e3);
    serde_json::json!(s
        .intervals_m
        .iter()
        .map(|(a, b)| [tidy(*a), tidy(*b)])
        .collect::<Vec<_>>())
}
