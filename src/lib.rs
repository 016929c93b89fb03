//! handrig: a virtual test rig for underactuated robotic hands.
//!
//! The static grasp model of Kragten & Herder, "The ability of underactuated hands to grasp and
//! hold objects", Mechanism and Machine Theory 45 (2010) 408-425 (`statics`), built from a
//! scenario file (`scenario`) describing the hand (`hand`).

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
