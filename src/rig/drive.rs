//! What drives the rig's joints each step: the cable tension T of each finger and the return
//! springs, both from the current relative joint angles θ_j. Joint j gets the torque
//! τ_j = r_j T + k_j (θ_0,j − θ_j) in flexion; [`RigWorld`](super::RigWorld) applies it as +τ_j on
//! phalanx j and −τ_j on the body before it.
//!
//! The tension: F_a at all times for the constant-force actuator; for an actuator that holds its
//! position (an elastic cable, or a locked one taken as a stiff elastic cable) F_a until the grasp
//! has settled, then T = max(0, F_a − k (s − s_0)) with s = Σ r_j θ_j the cable taken up by the
//! finger and s_0 its value when the actuator was held.

use crate::model::{Hand, Joint};

/// The cable tension of an actuator held at `held_m` of cable taken up (m), with `stiffness_n_per_m`
/// between them, when the finger has taken up `taken_up_m`: max(0, F_a − k (s − s_0)) (N). A cable
/// cannot push.
pub fn held_cable_tension_n(
    tension_n: f64,
    stiffness_n_per_m: f64,
    held_m: f64,
    taken_up_m: f64,
) -> f64 {
    (tension_n - stiffness_n_per_m * (taken_up_m - held_m)).max(0.0)
}

/// The cable and the springs of both fingers, and what they applied last.
#[derive(Clone, Debug)]
pub struct Drive {
    /// r_j (m).
    radii_m: Vec<f64>,
    /// F_a (N).
    tension_n: f64,
    joints: Vec<Joint>,
    /// The cable's stiffness once the actuator holds (N/m); `None` for the constant tension.
    hold_stiffness_n_per_m: Option<f64>,
    /// s_0 of [left, right] once the actuator holds (m).
    held_m: Option<[f64; 2]>,
    /// The tension applied last, [left, right] (N).
    applied_tension_n: [f64; 2],
    /// The spring torques applied last, [left, right][joint] (N·m).
    applied_spring_nm: [Vec<f64>; 2],
}

impl Drive {
    /// The drive of `hand`; a held actuator pulls through a cable of the actuation's stiffness
    /// ([`Actuation::held_stiffness_n_per_m`](crate::model::Actuation::held_stiffness_n_per_m)).
    pub fn new(hand: &Hand) -> Drive {
        let hold_stiffness_n_per_m = hand.actuation.held_stiffness_n_per_m();
        let n = hand.phalanges();
        Drive {
            radii_m: hand.pulley_radii_m.clone(),
            tension_n: hand.cable_tension_n,
            joints: hand.joints.clone(),
            hold_stiffness_n_per_m,
            held_m: None,
            applied_tension_n: [hand.cable_tension_n; 2],
            applied_spring_nm: [vec![0.0; n], vec![0.0; n]],
        }
    }

    /// Whether the torques depend on the joint angles (springs, or a held actuator).
    pub fn needs_angles(&self) -> bool {
        self.held_m.is_some() || self.joints.iter().any(|j| j.stiffness_nm_per_rad != 0.0)
    }

    /// s = Σ r_j θ_j, the cable a finger at `angles_rad` has taken up (m).
    pub fn taken_up_m(&self, angles_rad: &[f64]) -> f64 {
        self.radii_m
            .iter()
            .zip(angles_rad)
            .map(|(r, a)| r * a)
            .sum()
    }

    /// Hold the actuators where the fingers are now, `[left, right]` angles: from now on an
    /// elastic or locked cable's tension follows the angles. No effect for the constant tension.
    pub fn hold(&mut self, angles_rad: [&[f64]; 2]) {
        if self.hold_stiffness_n_per_m.is_some() {
            self.held_m = Some(angles_rad.map(|a| self.taken_up_m(a)));
        }
    }

    /// s_0 of [left, right] since the actuators hold (m).
    pub fn held_m(&self) -> Option<[f64; 2]> {
        self.held_m
    }

    /// The stiffness of the cable between a held actuator and the finger (N/m), `None` for the
    /// constant tension.
    pub fn hold_stiffness_n_per_m(&self) -> Option<f64> {
        self.hold_stiffness_n_per_m
    }

    /// The joint torques τ_j of finger `f` (0 left, 1 right) at `angles_rad` (needed only when
    /// [`Drive::needs_angles`]), flexion positive (N·m), written to `out`; what was applied is
    /// kept for [`Drive::tension_n`] and [`Drive::spring_torques_nm`].
    pub fn joint_torques(&mut self, f: usize, angles_rad: Option<&[f64]>, out: &mut [f64]) {
        let tension = match (self.held_m, self.hold_stiffness_n_per_m, angles_rad) {
            (Some(held), Some(k), Some(a)) => {
                held_cable_tension_n(self.tension_n, k, held[f], self.taken_up_m(a))
            }
            _ => self.tension_n,
        };
        self.applied_tension_n[f] = tension;
        for j in 0..out.len() {
            // r_j F_a as before the springs, bit for bit, when there is no spring.
            out[j] = self.radii_m[j] * tension;
            let joint = &self.joints[j];
            let spring = match angles_rad {
                Some(a) if joint.stiffness_nm_per_rad != 0.0 => joint.spring_torque_nm(a[j]),
                _ => 0.0,
            };
            if spring != 0.0 {
                out[j] += spring;
            }
            self.applied_spring_nm[f][j] = spring;
        }
    }

    /// The cable tension of finger `f` applied last (N).
    pub fn tension_n(&self, f: usize) -> f64 {
        self.applied_tension_n[f]
    }

    /// The spring torques of finger `f` applied last, per joint, flexion positive (N·m).
    pub fn spring_torques_nm(&self, f: usize) -> &[f64] {
        &self.applied_spring_nm[f]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Actuation;

    #[test]
    fn a_held_cable_pulls_harder_as_the_finger_opens_and_never_pushes() {
        assert_eq!(held_cable_tension_n(20.0, 1e3, 0.01, 0.01), 20.0);
        assert!((held_cable_tension_n(20.0, 1e3, 0.01, 0.008) - 22.0).abs() < 1e-12);
        assert!((held_cable_tension_n(20.0, 1e3, 0.01, 0.015) - 15.0).abs() < 1e-12);
        assert_eq!(held_cable_tension_n(20.0, 1e3, 0.01, 0.05), 0.0);
    }

    #[test]
    fn the_constant_tension_drive_is_r_times_f_a() {
        let hand = Hand::new(0.03, 0.0085, 22.0, vec![0.08, 0.08], vec![0.01, 0.005]);
        let mut d = Drive::new(&hand);
        assert!(!d.needs_angles());
        d.hold([&[0.3, 0.2], &[0.3, 0.2]]);
        assert!(d.held_m().is_none() && !d.needs_angles());
        let mut out = [0.0; 2];
        d.joint_torques(1, None, &mut out);
        assert_eq!(out, [0.01 * 22.0, 0.005 * 22.0]);
        assert_eq!(d.tension_n(1), 22.0);
    }

    #[test]
    fn springs_and_a_held_cable_follow_the_angles() {
        let mut hand = Hand::new(0.03, 0.0085, 22.0, vec![0.08, 0.08], vec![0.01, 0.005]);
        hand.joints[1].stiffness_nm_per_rad = 0.1;
        hand.joints[1].rest_angle_rad = 0.1;
        hand.actuation = Actuation::ElasticCable {
            stiffness_n_per_m: 1e3,
        };
        let mut d = Drive::new(&hand);
        assert!(d.needs_angles());
        let mut out = [0.0; 2];
        d.joint_torques(0, Some(&[0.5, 0.4]), &mut out);
        assert_eq!(d.tension_n(0), 22.0, "F_a until the actuator holds");
        d.hold([&[0.5, 0.4], &[0.5, 0.4]]);
        // The finger opens by 0.1 rad at both joints: 1.5 mm of cable, +1.5 N.
        d.joint_torques(0, Some(&[0.4, 0.3]), &mut out);
        assert!((d.tension_n(0) - 23.5).abs() < 1e-9);
        assert!((out[0] - 0.01 * 23.5).abs() < 1e-12);
        assert!((out[1] - (0.005 * 23.5 - 0.1 * 0.2)).abs() < 1e-12);
        assert!((d.spring_torques_nm(0)[1] + 0.02).abs() < 1e-12);
    }
}
