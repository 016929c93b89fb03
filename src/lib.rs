//! handrig: a virtual test rig for underactuated robotic hands.
//!
//! The static grasp model of Kragten & Herder, "The ability of underactuated hands to grasp and
//! hold objects", Mechanism and Machine Theory 45 (2010) 408-425 ([`statics`]), built from a
//! scenario file ([`scenario`]) describing the hand ([`hand`]); the rapier2d twin of the paper's
//! pull-test rig ([`rig`]); recordings ([`record`]); curve shapes and their comparison
//! ([`curve`]); the paper's figures ([`figures`]).
//!
//! The data flows one way: scenario → hand → static model and rig → curves → comparison,
//! recordings, figures.
//!
//! ```
//! use handrig::scenario::Scenario;
//! use handrig::statics::{grasp::find_grasp, hold::{hold_curve, HoldOptions}, StaticModel};
//!
//! // The paper's two-phalanx hand holding the 65 mm cylinder (Table 2).
//! let s = Scenario::builtin_default();
//! let model = StaticModel::new(&s.hand, s.object_radius_m);
//! let grasp = find_grasp(&model).expect("a stable grasp");
//! assert!((grasp.state.position.y * 1e3 - 74.16).abs() < 0.01);
//! // Pulled at π/2 from the palm: F_h as Table 3 prints it (1.57 N).
//! let curve = hold_curve(&model, &grasp, std::f64::consts::FRAC_PI_2, &HoldOptions::default());
//! assert!((curve.f_h_sampled_n - 1.57).abs() < 0.01);
//! ```

// Index loops over phalanges mirror the paper's sums (Σ_j); keep them.
#![allow(clippy::needless_range_loop)]

pub mod curve;
pub mod figures;
pub mod hand;
pub mod progress;
pub mod pulltest;
pub mod record;
pub mod report;
pub mod rig;
pub mod scenario;
pub mod statics;
