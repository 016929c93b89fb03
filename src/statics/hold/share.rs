//! One finger's share of a symmetric pull: what the paper's one-finger rig (section 5.2) measures.

use super::HoldCurve;
use crate::model::{ContactSet, Contacts, Side, Stops, MAX_PHALANGES};

/// The contacts of the right finger alone: the left finger's phalanges and stops cleared and its
/// cable taut (in the one-finger set-up there is no left finger; the carriage takes its place).
pub fn right_finger_only(c: Contacts) -> Contacts {
    Contacts {
        fingers: [ContactSet(0), c.finger(Side::Right)],
        stops: [Stops::NONE, c.stops[Side::Right.index()]],
        slack: [false, c.slack[Side::Right.index()]],
        ..c
    }
}

impl HoldCurve {
    /// The right finger's share of a pull along the symmetry line (W = 90°), the static
    /// counterpart of the one-finger rig's load cell: on the symmetric path (X = 0) both fingers
    /// push the object equally along W (Eq. 4's mirror), so every force (the curve's, the palm's,
    /// F_h, the events') is halved; the left finger's contacts, stops and contact forces are
    /// cleared from the states and its cable set to `absent_tension_n` (the rig's absent finger
    /// is never slack: its phantom cable pulls with F_a), the right finger's configuration is
    /// unchanged. Off the symmetry line the halving would not be the right finger's share: the
    /// caller pulls at 90° only.
    pub fn one_finger_share(&self, absent_tension_n: f64) -> HoldCurve {
        let mut c = self.clone();
        for p in &mut c.points {
            p.force_n *= 0.5;
            p.palm_reaction_n *= 0.5;
            let left = &mut p.state.left;
            left.set = ContactSet(0);
            left.stops = Stops::NONE;
            left.force = [0.0; MAX_PHALANGES];
            left.stop_torque = [0.0; MAX_PHALANGES];
            left.tension_n = absent_tension_n;
            p.state.force = p.state.right.force_on_object();
        }
        for e in &mut c.events {
            e.force_n *= 0.5;
            e.before = right_finger_only(e.before);
            e.after = right_finger_only(e.after);
        }
        c.f_h_sampled_n *= 0.5;
        c.f_h_refined_n *= 0.5;
        c
    }
}
