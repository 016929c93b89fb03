//! Hands nobody has seen: a seeded generator of the hands a designer might write, shared by the
//! static model's and the rig's campaigns, and an independent static reference that checks the
//! static model on them.
//!
//! | file | what |
//! |---|---|
//! | [`hands`] | the seeded random-hand generator and each hand's scenario file |
//! | [`mod@reference`] | a brute-force static model (its own equations and search) for the checks |
//! | [`check`] | the static model against the reference on random hands, and the campaign's figures |

pub mod check;
pub mod hands;
pub mod reference;

pub use check::{check_hand, run_campaign, CampaignReport, HandCheck};
pub use hands::{random_hand, random_hands, RandomHand, HAND_RANGES};
