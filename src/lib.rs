//! handrig: a virtual test rig for underactuated robotic hands.
//!
//! The static grasp model of Kragten & Herder, "The ability of underactuated hands to grasp and
//! hold objects", Mechanism and Machine Theory 45 (2010) 408-425, and a rapier2d twin of the
//! paper's grasp model built with its pull-test rig's means, which check each other.
//!
//! The modules are the stages of the data flow, each depending only on those before it:
//!
//! | stage | module | what |
//! |---|---|---|
//! | shared maths | [`math`], [`progress`] | `Vec2`, root finding, interpolation, peaks; progress display trait |
//! | what is tested | [`model`] | the hand, the scenario file and its validation, the rig's settings, the contact vocabulary |
//! | static model | [`statics`] | finger and grasp equilibrium, Q_grasp, hold curves, Q_hold (Eqs. 1-20) |
//! | virtual rig | [`rig`] | the rapier2d world and the pull test's stages |
//! | curves | [`curve`] | one curve type, its shape, the comparison of two |
//! | files | [`record`] | MCAP and Rerun recordings behind one trait; curves from files |
//! | orchestration | [`pulltest`] | rig + static curve + comparison + recording, per direction |
//! | engine-only studies | [`engine`] | the EURON holding test (`accelerate`), friction's F_h(μ), the rig's own ability to grasp |
//! | design sweeps | [`sweep`] | the static model over many designs, streamed to Parquet, sharded |
//! | hands nobody has seen | [`campaign`] | the seeded random-hand generator and an independent static reference |
//! | output | [`report`], [`figures`] | tables, JSON and CSV; the paper's figures |
//!
//! The command line (`src/main.rs`, `src/cli/`) only parses, calls these and maps errors to exit
//! codes.
//!
//! ```
//! use handrig::statics::{find_grasp, hold_curve, HoldOptions};
//! use handrig::{Curve, Scenario, StaticModel};
//!
//! // The paper's two-phalanx hand holding the 65 mm cylinder (Table 2).
//! let s = Scenario::builtin_default();
//! let model = StaticModel::new(&s.hand, s.object_radius_m);
//! let grasp = find_grasp(&model).expect("a stable grasp");
//! assert!((grasp.state.position.y * 1e3 - 74.16).abs() < 0.01);
//! // Pulled at π/2 from the palm: F_h as Table 3 prints it (1.57 N).
//! let curve = hold_curve(&model, &grasp, std::f64::consts::FRAC_PI_2, &HoldOptions::default());
//! assert!((curve.f_h_sampled_n - 1.57).abs() < 0.01);
//! // Any curve, static or measured, compares shape by shape.
//! let c = Curve::from(&curve);
//! assert!(handrig::compare(&c, &c, &Default::default()).pass);
//! ```

// Index loops over phalanges mirror the paper's sums (Σ_j); keep them.
#![allow(clippy::needless_range_loop)]

pub mod campaign;
pub mod curve;
pub mod engine;
pub mod figures;
pub mod math;
pub mod model;
pub mod progress;
pub mod pulltest;
pub mod record;
pub mod report;
pub mod rig;
pub mod statics;
pub mod sweep;

pub use curve::{compare, Comparison, Curve, Tolerances};
pub use math::Vec2;
pub use model::{
    Actuation, ContactModel, Contacts, Hand, Joint, RigSpec, Scenario, ScenarioError,
    MAX_FRICTION_COEFFICIENT,
};
pub use pulltest::{run_pull_test, PullError, PullReport, PullRequest, PullTest, RerunOutput};
pub use rig::{run_pull, RigError, RigRun};
pub use statics::{analyse, HoldCurve, StaticAnalysis, StaticModel, StaticRequest};
