//! The joint stops, held as locks.
//!
//! rapier's joint limit is a one-sided row that is active only while the joint is on or past its
//! limit at the start of a step: under a steady load a phalanx on its stop leaves it by about
//! τ h² / I within a substep h and is pushed back the next, a rattle of ~0.01° that lets a
//! frictional grasp creep (measured: μ = 0.1, the object pushed at 0.99 μN along a phalanx on its
//! stop, slid off after 2.8 s). So a joint that starts a step on or past one of its stops is
//! locked there, an equality row that does not rattle, and stays locked while the stop pushes:
//!
//! - **Release.** The stop's reaction M_s on the phalanges beyond the joint (j, j+1, ...) follows
//!   from their moment balance about the joint J_j, whose pin forces have no moment about it:
//!   M_s = Σ_i [(c_i − J_j) × m_i a_i + I_i α_i] − Σ_i [τ_i + (p_i − J_j) × F_i − c I_i ω_i],
//!   with c_i, a_i, α_i, ω_i the phalanges' centres of mass and their accelerations (from the last
//!   step's change of velocity) and angular velocity, τ_i the cable and spring torques, F_i the
//!   object's contact force on phalanx i at p_i, and c I_i ω_i the body damping. A stop can only
//!   push: the lock is released once M_s would pull by more than [`RELEASE_MOMENT_NM`], and the
//!   joint is left to rapier's limit, which still stops it, until the next step on the stop.
//! - **Exactly on the stop.** The locked chain's rows are not solved exactly in a step's
//!   iterations; under load a lock would sit short of its stop by the residual (0.057° at the
//!   distal joint of the test hand held at both stops, 4 substeps; ∝ h²). Every step the lock's
//!   target moves by half of the joint's error (within [`MAX_TARGET_SHIFT_RAD`] of the stop), so
//!   the joint sits on the stop (measured within 1e-4°).

use super::build::{v2, PhalanxContact};
use crate::math::Vec2;
use rapier2d::prelude::*;

/// How far the stop's reaction may pull before the lock lets go (N·m): 1e-3 of the friction
/// bench's cable torque (0.1 N on 10 mm), 1e-5 of the paper's hands' (F_a r_1 ≈ 0.1 N·m), above
/// the f32 noise of the moment balance. A lock let go too early only leaves the joint to rapier's
/// limit for a step; 1e-4 N·m let a phalanx pressed on by 1e-3 N·m leave 10 % late.
pub const RELEASE_MOMENT_NM: f64 = 1e-6;

/// Share of a locked joint's error its lock's target moves by in a step.
const TARGET_GAIN: f32 = 0.5;

/// How far the lock's target may lie from the stop (rad, 0.57°): ten times the largest offset
/// measured, so that a lock engaged past its stop does not wind the target up.
pub const MAX_TARGET_SHIFT_RAD: f32 = 0.01;

/// One joint's stops and its lock.
#[derive(Clone, Copy, Debug)]
struct Stop {
    joint: ImpulseJointHandle,
    /// rapier's limits, `[lower, upper]` (rad; the left finger's are mirrored).
    limits_rad: [f32; 2],
    finger: usize,
    phalanx: usize,
    locked: Option<Lock>,
}

/// A joint locked on a stop.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Lock {
    /// 0 on the lower stop, 1 on the upper.
    end: usize,
    /// The lock's angle (rad): the stop, corrected for the solver's residual.
    target_rad: f32,
}

/// The rig's joint stops and the phalanges' last velocities.
#[derive(Clone, Debug, Default)]
pub(super) struct Stops {
    stops: Vec<Stop>,
    /// `[finger][phalanx]`: the linear (m/s) and angular (rad/s) velocity before the last step,
    /// kept while a joint is locked (its release needs the phalanges' accelerations).
    velocities: Vec<Vec<(Vec2, f64)>>,
}

/// Angle of `body2` relative to `body1` (rad, wrapped to ±π).
fn relative_angle(bodies: &RigidBodySet, joint: &ImpulseJoint) -> f32 {
    let d = bodies[joint.body2()].rotation().angle() - bodies[joint.body1()].rotation().angle();
    let pi = std::f32::consts::PI;
    (d + pi).rem_euclid(2.0 * pi) - pi
}

impl Stops {
    /// Hold the stops of joint `phalanx` of `finger` (rapier's `limits_rad`).
    pub(super) fn add(
        &mut self,
        joint: ImpulseJointHandle,
        limits_rad: [f32; 2],
        finger: usize,
        phalanx: usize,
    ) {
        self.stops.push(Stop {
            joint,
            limits_rad,
            finger,
            phalanx,
            locked: None,
        });
    }

    /// Whether any joint is locked on a stop (the release then needs the contacts).
    pub(super) fn any_locked(&self) -> bool {
        self.stops.iter().any(|s| s.locked.is_some())
    }

    /// Before a step: lock the joints that start it on or past a stop, release the locks whose
    /// stop would pull, and move the others' targets onto their stops. `contacts` are the last
    /// step's (`[finger][phalanx]`), needed only while a joint is locked.
    pub(super) fn hold(
        &mut self,
        world: &mut PhysicsWorld,
        phalanges: &[Vec<RigidBodyHandle>],
        contacts: Option<&[Vec<PhalanxContact>]>,
    ) {
        let dt = world.integration_parameters.dt as f64;
        for k in 0..self.stops.len() {
            let stop = self.stops[k];
            let Some(joint) = world.impulse_joints.get(stop.joint) else {
                continue;
            };
            let angle = relative_angle(&world.bodies, joint);
            let [lo, hi] = stop.limits_rad;
            let next = match stop.locked {
                None if angle <= lo + 1e-6 => Some(Lock {
                    end: 0,
                    target_rad: lo,
                }),
                None if angle >= hi - 1e-6 => Some(Lock {
                    end: 1,
                    target_rad: hi,
                }),
                None => None,
                Some(lock) => {
                    let chain = &phalanges[stop.finger][stop.phalanx..];
                    let contacts = contacts.map(|c| &c[stop.finger][stop.phalanx..]);
                    let m_s = self.stop_moment(world, stop, chain, contacts, dt);
                    let pulls = if lock.end == 0 {
                        m_s < -RELEASE_MOMENT_NM
                    } else {
                        m_s > RELEASE_MOMENT_NM
                    };
                    (!pulls).then(|| {
                        let stop_rad = stop.limits_rad[lock.end];
                        let target = lock.target_rad + TARGET_GAIN * (stop_rad - angle);
                        Lock {
                            end: lock.end,
                            target_rad: target.clamp(
                                stop_rad - MAX_TARGET_SHIFT_RAD,
                                stop_rad + MAX_TARGET_SHIFT_RAD,
                            ),
                        }
                    })
                }
            };
            if next != stop.locked {
                self.stops[k].locked = next;
                set_lock(world, stop, next);
            }
        }
        self.velocities.resize_with(phalanges.len(), Vec::new);
        let locked = self.any_locked();
        for (kept, finger) in self.velocities.iter_mut().zip(phalanges) {
            kept.clear();
            if locked {
                let b = &world.bodies;
                kept.extend(
                    finger
                        .iter()
                        .map(|&h| (v2(b[h].linvel()), b[h].angvel() as f64)),
                );
            }
        }
    }

    /// M_s, the stop's reaction moment (N·m, counter-clockwise) on the phalanges `chain` beyond
    /// its joint, from their moment balance about the joint over the last step.
    fn stop_moment(
        &self,
        world: &PhysicsWorld,
        stop: Stop,
        chain: &[RigidBodyHandle],
        contacts: Option<&[PhalanxContact]>,
        dt: f64,
    ) -> f64 {
        let bodies = &world.bodies;
        let joint_at = v2(bodies[chain[0]].translation());
        let last = self.velocities.get(stop.finger);
        let mut m_s = 0.0;
        for (i, &h) in chain.iter().enumerate() {
            let b = &bodies[h];
            let local = &b.mass_properties().local_mprops;
            let (m, inertia) = (local.mass() as f64, local.principal_inertia() as f64);
            let (v, w) = (v2(b.linvel()), b.angvel() as f64);
            if let Some(&(v0, w0)) = last.and_then(|l| l.get(stop.phalanx + i)) {
                let r = v2(b.center_of_mass()) - joint_at;
                m_s += r.perp(&(m * (v - v0) / dt)) + inertia * (w - w0) / dt;
            }
            m_s -= b.user_torque() as f64 - b.angular_damping() as f64 * inertia * w;
            if let Some(c) = contacts.and_then(|c| c.get(i)).filter(|c| c.force_n > 0.0) {
                m_s -= (c.point - joint_at).perp(&-c.force);
            }
        }
        m_s
    }
}

/// Lock `stop`'s joint at `lock`'s target, or give it back rapier's limits.
fn set_lock(world: &mut PhysicsWorld, stop: Stop, lock: Option<Lock>) {
    let Some(joint) = world.impulse_joints.get_mut(stop.joint, true) else {
        return;
    };
    let data = &mut joint.data;
    let mut frame = data.local_frame1;
    match lock {
        Some(lock) => {
            frame.rotation = Rotation::new(lock.target_rad);
            data.set_local_frame1(frame);
            data.lock_axes(JointAxesMask::ANG_X);
            let pi = std::f32::consts::PI;
            data.set_limits(JointAxis::AngX, [-pi, pi]);
        }
        None => {
            frame.rotation = Rotation::IDENTITY;
            data.set_local_frame1(frame);
            data.locked_axes.remove(JointAxesMask::ANG_X);
            data.set_limits(JointAxis::AngX, stop.limits_rad);
        }
    }
    joint.impulses[2] = 0.0;
}
