//! The immutable description of what is tested, in SI units: the hand ([`Hand`]), the scenario
//! file and its validation ([`Scenario`]), the rig's settings ([`RigSpec`]) and the contact
//! vocabulary every stage shares ([`Contacts`], [`ContactChange`], [`ContactEvent`]).

pub mod accelerate_spec;
pub mod contacts;
pub mod hand;
pub mod rig_spec;
pub mod scenario;
mod validate;

pub use validate::{problem_at, syntax_problem};

pub use accelerate_spec::{AccelerateSpec, DEFAULT_JERK_M_PER_S3};
pub use contacts::{
    BadContactLabel, ContactChange, ContactEvent, ContactSet, Contacts, Part, Side, Stops,
};
pub use hand::{Actuation, Hand, Joint, LOCKED_CABLE_STIFFNESS_N_PER_M, MAX_PHALANGES};
pub use rig_spec::{
    ContactModel, RigSpec, MAX_FRICTION_COEFFICIENT, STIFFEST_CABLE_AT_DEFAULT_STEP_N_PER_M,
};
pub use rig_spec::{RigSetup, DEFAULT_LOAD_CELL_STIFFNESS_N_PER_M};
pub use scenario::{
    format_angle, AnalysisSpec, Problem, PullSpec, Scenario, ScenarioError, DEFAULT_SCENARIO,
    DEFAULT_SCENARIO_FILE,
};

/// Write the name serde gives a unit enum variant (its name in scenario files, JSON and
/// recordings), so that `Display` and the file formats cannot disagree.
pub fn write_serde_name<T: serde::Serialize>(
    value: &T,
    f: &mut std::fmt::Formatter<'_>,
) -> std::fmt::Result {
    match serde_json::to_value(value) {
        Ok(serde_json::Value::String(name)) => f.pad(&name),
        _ => Err(std::fmt::Error),
    }
}
