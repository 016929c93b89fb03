//! What only the physics engine can test, where the static model is no reference: each study
//! has its own independent check (the guide's chapter on the engine studies).
//!
//! | file | what |
//! |---|---|
//! | [`accelerate`] | the EURON holding test: the palm accelerated until the object is lost, against the static F_h, recorded |
//! | [`friction`] | F_h against the Coulomb friction coefficient μ, per direction |
//! | [`grasp_range`] | the rig's own ability to grasp: which radii it holds, Q_grasp (Eq. 1) |
//!
//! The closed-form checks of the friction itself (drag, stick, slip) are in
//! [`rig::friction`](crate::rig::friction).

pub mod accelerate;
pub mod friction;
pub mod grasp_range;

pub use friction::{f_h_against_mu, FrictionPull, FrictionRow, FrictionStudyError, DEFAULT_MUS};
pub use grasp_range::{rig_grasp_range, RadiusTrial, RigGraspRange, Start, Verdict};
