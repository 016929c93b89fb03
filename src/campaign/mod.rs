//! Hands nobody has seen: a seeded generator of the hands a designer might write, shared by the
//! static model's and the rig's campaigns, and an independent static reference that checks the
//! static model on them.
//!
//! | file | what |
//! |---|---|
//! | [`hands`] | the seeded random-hand generator and each hand's scenario file |
//! | [`mod@reference`] | a brute-force static model (its own equations and search) for the checks |
//! | [`check`] | the static model against the reference on random hands, and the campaign's figures |
//! | [`rig`] | the rig against the static model on random hands: pulls, agreements, failures |

pub mod check;
pub mod hands;
pub mod reference;
pub mod rig;

pub use check::{check_hand, run_campaign, CampaignReport, HandCheck};
pub use hands::{random_hand, random_hands, RandomHand, HAND_RANGES};
pub use rig::{pull_hand, run_rig_campaign, RigCampaignReport, StaticFinger};
