//! Bodies, joints and colliders of the rig from a [`Hand`], the joint torques (cable and springs,
//! see [`Drive`]), the carriage and the load cell. One [`RigWorld`] holds the rapier world and the
//! handles into it.

use super::drive::Drive;
use super::stops::Stops;
use crate::math::Vec2;
use crate::model::{ContactModel, Hand, RigSpec, Side};
use rapier2d::prelude::*;
use std::collections::HashMap;

/// Most phalanges per finger the rig can build: two fingers of N phalanges use 2N collision
/// groups, and four more are reserved for the object, the palm and each finger as a whole.
pub const MAX_RIG_PHALANGES: usize = 14;

/// The two fingers' phalanges collide with each other (never with their own finger's): a real
/// hand's fingers cannot pass through each other, as they otherwise would once the object is
/// released and the cable curls them.
const FINGER_BITS: [u32; 2] = [1 << 28, 1 << 29];
const OBJECT_BIT: u32 = 1 << 30;
const PALM_BIT: u32 = 1 << 31;
/// The fingertips' points and the floor they stop at ([`RigSpec::fingertip_floor`]).
const TIP_BIT: u32 = 1 << 26;
const FLOOR_BIT: u32 = 1 << 27;
/// The radius of a fingertip's point (m): small against the phalanges, large against f32.
const TIP_RADIUS_M: f32 = 1e-4;
/// How every collider of the object, the phalanges and the palm combines its friction with the
/// other's: the smaller coefficient. A rolling disc (`disc_friction`) rolls on its phalanx (the
/// same coefficient) and slides frictionless on the palm (0), as the contact model says: a disc
/// pressed onto two surfaces cannot roll on both, and with the rule Max (which wins over the
/// palm's Min in rapier) the palm held a grasp resting on it by the disc's friction. Under the
/// Coulomb model each pair's coefficient is the scenario's (the disc's is the larger one).
const FRICTION_RULE: CoefficientCombineRule = CoefficientCombineRule::Min;

pub(super) fn v2(v: Vector) -> Vec2 {
    Vec2::new(v.x as f64, v.y as f64)
}

fn gv(v: Vec2) -> Vector {
    Vector::new(v.x as f32, v.y as f32)
}

/// Contact of one phalanx with the object, as read from the rapier solver.
#[derive(Clone, Copy, Debug, Default)]
pub struct PhalanxContact {
    /// Normal force on the object (N), magnitude.
    pub force_n: f64,
    /// Force vector on the object (N).
    pub force: Vec2,
    /// Contact point (m, world), averaged over the manifold's active points.
    pub point: Vec2,
    /// Deepest penetration (m), ≥ 0.
    pub penetration_m: f64,
}

/// Where a rigid body is in the rig's plane: its origin (m, world) and its rotation about z
/// (rad, counter-clockwise). A phalanx's origin is its proximal joint; its body x axis points
/// along the phalanx for the right finger and against it for the left (mirrored) finger.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BodyPose {
    /// The body's origin (m, world).
    pub position: Vec2,
    /// The body's rotation (rad).
    pub angle_rad: f64,
}

/// The rig's rapier world.
pub struct RigWorld {
    /// The rapier world (bodies, colliders, joints, integration parameters).
    pub world: PhysicsWorld,
    n: usize,
    /// l_j, for the speed bound of the phalanx tips (m).
    lengths_m: Vec<f64>,
    /// `[finger][phalanx]`: finger 0 = left, 1 = right.
    phalanges: Vec<Vec<RigidBodyHandle>>,
    collider_to_phalanx: HashMap<ColliderHandle, (usize, usize)>,
    /// The body the carriage holds (the axle, or the single disc).
    object: RigidBodyHandle,
    object_colliders: Vec<ColliderHandle>,
    /// The rolling discs (empty for the frictionless model).
    discs: Vec<RigidBodyHandle>,
    /// The cable and the springs.
    drive: Drive,
    /// τ_j of one finger, reused every step (N·m).
    torques: Vec<f64>,
    carriage: Option<(RigidBodyHandle, ImpulseJointHandle)>,
    palm_collider: ColliderHandle,
    /// The one-finger set-up's load cell: the spring along the pull between carriage and object.
    load_cell_spring: Option<LoadCellSpring>,
    /// The joints' stops, held as locks (`rig::stops`).
    stops: Stops,
}

/// The one-finger set-up's load cell: a spring of stiffness k along e_u between the carriage and
/// the object, which reads k · deflection.
#[derive(Clone, Copy, Debug)]
struct LoadCellSpring {
    stiffness_n_per_m: f64,
    /// e_u, the pull direction (world).
    axis: Vec2,
}

/// Damping of the one-finger rig's load-cell spring, as a fraction of critical for the object's
/// mass on it: spring-steel plates ring with little damping (a few per cent); at 2 % the
/// transient a contact loss starts dies out within ~1 s of pull (1.8 mm) and the quasi-static
/// reading is unaffected (the damping force is c · u̇, ~1e-4 N at 1.76 mm/s).
pub const LOAD_CELL_DAMPING_RATIO: f64 = 0.02;

/// Builds a [`RigWorld`]: the palm, then the left and right fingers, then the object, in this
/// order (rapier's handles, and so the simulation, depend on it).
struct Builder<'a> {
    world: PhysicsWorld,
    hand: &'a Hand,
    spec: &'a RigSpec,
    n: usize,
    /// Areal density of the plates (kg/m²).
    density: f32,
    rolling: bool,
    /// The friction coefficients (phalanges, palm) on the object.
    friction: (f32, f32),
    stops: Stops,
}

impl<'a> Builder<'a> {
    fn new(hand: &'a Hand, spec: &'a RigSpec) -> Builder<'a> {
        let mut world = PhysicsWorld::new();
        world.gravity = Vector::ZERO; // the real rig lies in a horizontal plane
        let soft = SpringCoefficients::new(
            spec.contact_frequency_hz as f32,
            spec.contact_damping_ratio as f32,
        );
        world.integration_parameters = IntegrationParameters {
            dt: spec.time_step() as f32,
            num_solver_iterations: spec.substeps(), // = substeps in rapier 0.36
            num_internal_pgs_iterations: spec.pgs(),
            contact_softness: soft,
            static_contact_softness: soft,
            // A recycled contact keeps a stale point while a disc slides.
            contact_recycling: false,
            ..IntegrationParameters::default()
        };
        Builder {
            world,
            hand,
            spec,
            n: hand.phalanges(),
            density: (spec.density_kg_per_m3 * spec.depth_m) as f32,
            rolling: spec.contact_model == ContactModel::RollingDiscs,
            friction: {
                let (mu, palm) = spec.object_friction();
                (mu as f32, palm as f32)
            },
            stops: Stops::default(),
        }
    }

    /// The palm: a fixed plate whose surface is y = t_p, between the proximal joints, touching
    /// only the object, without friction except under the Coulomb model. Every collider of the
    /// rig that touches it combines by the rule Min ([`FRICTION_RULE`]), so the palm's
    /// coefficient holds: the rolling discs slide on it frictionless, the Coulomb disc's
    /// coefficient is never the smaller one.
    fn palm(&mut self) -> (RigidBodyHandle, ColliderHandle) {
        let b = self.hand.half_palm_width_m as f32;
        let t = self.hand.thickness_m as f32;
        let palm = self.world.insert_body(RigidBodyBuilder::fixed());
        let collider = self.world.insert_collider(
            ColliderBuilder::cuboid(b, t)
                .friction(self.friction.1)
                .friction_combine_rule(FRICTION_RULE)
                .collision_groups(groups(PALM_BIT, OBJECT_BIT)),
            Some(palm),
        );
        (palm, collider)
    }

    /// Eq. 15 in the rig: a point (a ball of [`TIP_RADIUS_M`], massless, frictionless) on each
    /// distal phalanx's centre line at its tip, and a floor whose top is y = 0, reaching a finger
    /// length beyond the joints, that only those points touch.
    fn fingertip_floor(&mut self, palm: RigidBodyHandle, phalanges: &[Vec<RigidBodyHandle>]) {
        let reach = (self.hand.half_palm_width_m + self.hand.finger_length_m()) as f32;
        let depth = self.hand.finger_length_m() as f32;
        self.world.insert_collider(
            ColliderBuilder::cuboid(reach, depth)
                .translation(Vector::new(0.0, -depth - TIP_RADIUS_M))
                .friction(0.0)
                .collision_groups(groups(FLOOR_BIT, TIP_BIT)),
            Some(palm),
        );
        let l = self.hand.phalanx_lengths_m[self.n - 1] as f32;
        for side in Side::BOTH {
            let Some(&distal) = phalanges[side.index()].last() else {
                continue;
            };
            self.world.insert_collider(
                ColliderBuilder::ball(TIP_RADIUS_M)
                    .translation(Vector::new(side.sign() as f32 * l, 0.0))
                    .density(0.0)
                    .friction(0.0)
                    .collision_groups(groups(TIP_BIT, FLOOR_BIT)),
                Some(distal),
            );
        }
    }

    /// One finger on the palm: N phalanges on revolute joints with their limits, posed by the
    /// relative joint angles `pose` (flexion positive). Returns the bodies and their colliders.
    fn finger(
        &mut self,
        palm: RigidBodyHandle,
        side: Side,
        pose: Option<&[Vec<f64>; 2]>,
    ) -> Vec<(RigidBodyHandle, ColliderHandle)> {
        let f = side.index();
        let s = side.sign() as f32;
        let t = self.hand.thickness_m as f32;
        let b = self.hand.half_palm_width_m as f32;
        let mut prev = palm;
        let mut anchor = Vector::new(s * b, 0.0);
        let mut joint_pos = Vector::new(s * b, 0.0);
        let mut phi = 0.0f32;
        let mut out = Vec::with_capacity(self.n);
        for j in 0..self.n {
            let l = self.hand.phalanx_lengths_m[j] as f32;
            let k = f * self.n + j;
            let joint = &self.hand.joints[j];
            // The start pose inside the joint's stops.
            let theta = pose.map_or(0.0, |p| p[f][j]);
            phi += theta.clamp(joint.min_rad, joint.max_rad) as f32;
            let friction = if self.rolling {
                self.spec.disc_friction as f32
            } else {
                self.friction.0
            };
            let (body, col) = self.world.insert(
                RigidBodyBuilder::dynamic()
                    .translation(joint_pos)
                    .rotation(s * phi)
                    .can_sleep(false),
                // The phalanx: centre line along its length, contact surface at +t.
                ColliderBuilder::cuboid(l / 2.0, t)
                    .translation(Vector::new(s * l / 2.0, 0.0))
                    .density(self.density)
                    .friction(friction)
                    .friction_combine_rule(FRICTION_RULE)
                    .collision_groups(groups(
                        (1 << k) | FINGER_BITS[f],
                        (if self.rolling { 1 << k } else { OBJECT_BIT })
                            | if self.spec.finger_collisions {
                                FINGER_BITS[1 - f]
                            } else {
                                0
                            },
                    )),
            );
            let (lo, hi) = (joint.min_rad as f32, joint.max_rad as f32);
            let limits = match side {
                Side::Right => [lo, hi],
                Side::Left => [-hi, -lo],
            };
            let revolute = RevoluteJointBuilder::new()
                .local_anchor1(anchor)
                .local_anchor2(Vector::ZERO)
                .limits(limits)
                .contacts_enabled(false);
            let handle = self.world.insert_impulse_joint(prev, body, revolute);
            self.stops.add(handle, limits, f, j);
            out.push((body, col));
            prev = body;
            anchor = Vector::new(s * l, 0.0);
            joint_pos += Vector::new(s * l * phi.cos(), l * phi.sin());
        }
        out
    }

    /// The object at `start`: rolling discs on an axle (the axle carries the mass; each disc is
    /// thin, turns freely and touches only its own phalanx, on which it rolls, and the palm, on
    /// which it slides frictionless: [`FRICTION_RULE`]), or one disc that does
    /// not turn, frictionless or with Coulomb friction (its own coefficient is the larger of the
    /// phalanges' and the palm's, so that with the rule Min each pair's coefficient is the
    /// scenario's). Returns the body the carriage holds, the colliders and the discs.
    fn object(
        &mut self,
        start: Vec2,
        radius_m: f64,
    ) -> (RigidBodyHandle, Vec<ColliderHandle>, Vec<RigidBodyHandle>) {
        let r = radius_m as f32;
        let disc_area = std::f32::consts::PI * r * r;
        let body = RigidBodyBuilder::dynamic()
            .translation(gv(start))
            .lock_rotations()
            .can_sleep(false);
        if !self.rolling {
            let all_phalanx_bits: u32 = (0..2 * self.n).fold(0, |a, k| a | (1 << k));
            let (body, col) = self.world.insert(
                body,
                ColliderBuilder::ball(r)
                    .density(self.density)
                    .friction(self.friction.0.max(self.friction.1))
                    .friction_combine_rule(FRICTION_RULE)
                    .collision_groups(groups(OBJECT_BIT, all_phalanx_bits | PALM_BIT)),
            );
            return (body, vec![col], Vec::new());
        }
        let axle = self
            .world
            .insert_body(body.additional_mass(self.density * disc_area));
        let mut colliders = Vec::new();
        let mut discs = Vec::new();
        for k in 0..2 * self.n {
            let (disc, col) = self.world.insert(
                RigidBodyBuilder::dynamic()
                    .translation(gv(start))
                    .can_sleep(false),
                ColliderBuilder::ball(r)
                    .density(self.density / (2 * self.n) as f32)
                    .friction(self.spec.disc_friction as f32)
                    .friction_combine_rule(FRICTION_RULE)
                    .collision_groups(groups((1 << k) | OBJECT_BIT, (1 << k) | PALM_BIT)),
            );
            self.world.insert_impulse_joint(
                axle,
                disc,
                RevoluteJointBuilder::new()
                    .local_anchor1(Vector::ZERO)
                    .local_anchor2(Vector::ZERO)
                    .contacts_enabled(false),
            );
            colliders.push(col);
            discs.push(disc);
        }
        (axle, colliders, discs)
    }
}

/// Collision groups: membership `member`, colliding with `filter` (both must agree).
fn groups(member: u32, filter: u32) -> InteractionGroups {
    InteractionGroups::new(
        Group::from_bits_retain(member),
        Group::from_bits_retain(filter),
        InteractionTestMode::And,
    )
}

impl RigWorld {
    /// Build the rig for `hand` holding an object of radius `radius_m` centred at `object_start`,
    /// each finger posed by its relative joint angles `pose` ([left, right], flexion positive,
    /// rad); straight and open fingers when `None`.
    pub fn new(
        hand: &Hand,
        radius_m: f64,
        spec: &RigSpec,
        object_start: Vec2,
        pose: Option<&[Vec<f64>; 2]>,
    ) -> RigWorld {
        let mut b = Builder::new(hand, spec);
        let (palm, palm_collider) = b.palm();
        let mut phalanges = vec![Vec::new(), Vec::new()];
        let mut collider_to_phalanx = HashMap::new();
        for side in Side::BOTH {
            // The paper's set-up has the right finger only; the carriage takes the left's place.
            if spec.one_finger() && side == Side::Left {
                continue;
            }
            for (j, (body, col)) in b.finger(palm, side, pose).into_iter().enumerate() {
                phalanges[side.index()].push(body);
                collider_to_phalanx.insert(col, (side.index(), j));
            }
        }
        let (object, object_colliders, discs) = b.object(object_start, radius_m);
        if spec.fingertip_floor {
            b.fingertip_floor(palm, &phalanges);
        }
        RigWorld {
            world: b.world,
            n: b.n,
            lengths_m: hand.phalanx_lengths_m.clone(),
            phalanges,
            collider_to_phalanx,
            object,
            object_colliders,
            discs,
            drive: Drive::new(hand),
            torques: vec![0.0; b.n],
            carriage: None,
            palm_collider,
            load_cell_spring: None,
            stops: b.stops,
        }
    }

    /// Number of phalanges per finger.
    pub fn phalanges(&self) -> usize {
        self.n
    }

    /// The joint torques from the current joint angles: joint j gets τ_j = r_j T + k_j (θ_0,j − θ_j)
    /// in flexion ([`Drive`]), as +τ_j on phalanx j and −τ_j on the body before it (the fixed palm
    /// for j = 1), mirrored for the left finger. rapier keeps user torques until reset and holds
    /// them over the step's substeps, so this is called before every step.
    pub fn apply_joint_torques(&mut self) {
        for side in Side::BOTH {
            let (f, s) = (side.index(), side.sign());
            if self.phalanges[f].is_empty() {
                continue; // the one-finger set-up's absent left finger
            }
            let angles = self.drive.needs_angles().then(|| self.angles(f));
            self.drive
                .joint_torques(f, angles.as_deref(), &mut self.torques);
            for j in 0..self.n {
                let own = self.torques[j];
                let next = if j + 1 < self.n {
                    self.torques[j + 1]
                } else {
                    0.0
                };
                let body = &mut self.world.bodies[self.phalanges[f][j]];
                body.reset_torques(true);
                body.add_torque((s * (own - next)) as f32, true);
            }
        }
    }

    /// Hold the actuators where the fingers are now (the grasp has settled): an elastic or
    /// locked cable's tension follows the joint angles from now on. No effect for the constant
    /// tension.
    pub fn hold_actuators(&mut self) {
        let angles = [self.angles(0), self.angles(1)];
        self.drive.hold([&angles[0], &angles[1]]);
    }

    /// The cable and the springs, with what they applied last.
    pub fn drive(&self) -> &Drive {
        &self.drive
    }

    /// Set the body angular damping of every phalanx (1/s).
    pub fn set_phalanx_damping(&mut self, c: f64) {
        for f in 0..2 {
            for &h in &self.phalanges[f] {
                self.world.bodies[h].set_angular_damping(c as f32);
            }
        }
    }

    /// Clamp every phalanx of finger `f` (0 left, 1 right) where it is: the bodies become fixed,
    /// like a finger held in a vice (the friction checks hold a phalanx still this way).
    pub fn clamp_finger(&mut self, f: usize) {
        for &h in &self.phalanges[f] {
            self.world.bodies[h].set_body_type(RigidBodyType::Fixed, true);
        }
    }

    /// Set the angular damping of the rolling discs (1/s): their spin is an undamped degree of
    /// freedom that the contact friction couples to the fingers.
    pub fn set_disc_damping(&mut self, c: f64) {
        for &h in &self.discs {
            self.world.bodies[h].set_angular_damping(c as f32);
        }
    }

    /// Apply a constant external force to the object (N, world frame) until changed: rapier
    /// keeps user forces until reset, so this resets first.
    pub fn set_object_force(&mut self, f: Vec2) {
        let b = &mut self.world.bodies[self.object];
        b.reset_forces(true);
        b.add_force(gv(f), true);
    }

    /// Set the linear damping of the object (1/s).
    pub fn set_object_damping(&mut self, c: f64) {
        self.world.bodies[self.object].set_linear_damping(c as f32);
    }

    /// Relative joint angles θ_j of finger `f` (0 left, 1 right), flexion positive (rad).
    pub fn angles(&self, f: usize) -> Vec<f64> {
        let s = Side::BOTH[f].sign();
        let mut prev = 0.0;
        self.phalanges[f]
            .iter()
            .map(|&h| {
                let a = self.world.bodies[h].rotation().angle() as f64;
                let d = a - prev;
                let d = (d + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI)
                    - std::f64::consts::PI;
                let th = s * d;
                prev = a;
                th
            })
            .collect()
    }

    /// Where the phalanx bodies of finger `f` (0 left, 1 right) are, proximal first.
    pub fn phalanx_poses(&self, f: usize) -> Vec<BodyPose> {
        self.phalanges[f]
            .iter()
            .map(|&h| {
                let b = &self.world.bodies[h];
                BodyPose {
                    position: v2(b.translation()),
                    angle_rad: b.rotation().angle() as f64,
                }
            })
            .collect()
    }

    /// The object centre (m).
    pub fn object_position(&self) -> Vec2 {
        v2(self.world.bodies[self.object].translation())
    }

    /// The object's speed (m/s).
    pub fn object_speed(&self) -> f64 {
        v2(self.world.bodies[self.object].linvel()).norm()
    }

    /// Largest speed of the object or a phalanx tip (m/s), the runaway check: a phalanx's body
    /// origin is its joint, so no point of it is faster than |v| + |ω| l_j.
    pub fn max_speed(&self) -> f64 {
        let mut m = self.object_speed();
        for f in 0..2 {
            for (j, &h) in self.phalanges[f].iter().enumerate() {
                let b = &self.world.bodies[h];
                let w = (b.angvel() as f64).abs();
                m = m.max(v2(b.linvel()).norm() + w * self.lengths_m[j]);
            }
        }
        m
    }

    /// The first non-finite body state, if any: (what, value).
    pub fn non_finite(&self) -> Option<String> {
        for (h, b) in self.world.bodies.iter() {
            let p = b.translation();
            let v = b.linvel();
            let finite = [p.x, p.y, v.x, v.y, b.angvel(), b.rotation().angle()]
                .iter()
                .all(|x| x.is_finite());
            if !finite {
                return Some(format!("state of body {:?}", h.into_raw_parts()));
            }
        }
        None
    }

    /// Contacts of every phalanx with the object, `[finger][phalanx]`, and whether the object
    /// touches the palm (force on the object, N).
    pub fn contacts(&self) -> (Vec<Vec<PhalanxContact>>, Vec2) {
        let dt = self.world.integration_parameters.dt as f64;
        let mut out = vec![vec![PhalanxContact::default(); self.n]; 2];
        let mut palm = Vec2::zeros();
        let mut weights = vec![vec![0.0f64; self.n]; 2];
        for &oc in &self.object_colliders {
            for pair in self.world.contact_pairs_with(oc) {
                let obj_is_1 = pair.collider1 == oc;
                let other = if obj_is_1 {
                    pair.collider2
                } else {
                    pair.collider1
                };
                let target = self.collider_to_phalanx.get(&other).copied();
                let is_palm = other == self.palm_collider;
                if target.is_none() && !is_palm {
                    continue;
                }
                let c1 = &self.world.colliders[pair.collider1];
                for m in pair.manifolds() {
                    // The normal n points from collider 1 to collider 2: collider 1 receives
                    // −n·impulse and the friction impulse along its tangent t_1 = perp(−n)
                    // (rapier's 2D basis), collider 2 the opposite.
                    let n = v2(m.data.normal);
                    let t1 = Vec2::new(n.y, -n.x);
                    let sign = if obj_is_1 { -1.0 } else { 1.0 };
                    for p in &m.points {
                        let imp = p.data.impulse as f64;
                        if imp <= 0.0 {
                            continue;
                        }
                        let tangent = p.data.tangent_impulse[0] as f64;
                        let f = (n * imp - t1 * tangent) * (sign / dt);
                        if is_palm {
                            palm += f;
                            continue;
                        }
                        let (fi, j) = target.unwrap();
                        let c = &mut out[fi][j];
                        c.force += f;
                        let w = c1.position().transform_point(p.local_p1);
                        c.point += v2(w) * imp;
                        weights[fi][j] += imp;
                        c.penetration_m = c.penetration_m.max(-(p.dist as f64));
                    }
                }
            }
        }
        for f in 0..2 {
            for j in 0..self.n {
                let c = &mut out[f][j];
                if weights[f][j] > 0.0 {
                    c.point /= weights[f][j];
                }
                c.force_n = c.force.norm();
            }
        }
        (out, palm)
    }

    /// Attach the kinematic carriage at the object's position, joined by a prismatic joint whose
    /// free axis is e_v = (−sin W, cos W): the object is pulled along e_u and free across it.
    pub fn attach_carriage(&mut self, angle_rad: f64) {
        let p = self.world.bodies[self.object].translation();
        let carriage = self.world.insert_body(
            RigidBodyBuilder::kinematic_position_based()
                .translation(p)
                .can_sleep(false),
        );
        let ev = Vector::new(-(angle_rad.sin() as f32), angle_rad.cos() as f32);
        let joint = self.world.insert_impulse_joint(
            carriage,
            self.object,
            PrismaticJointBuilder::new(ev)
                .local_anchor1(Vector::ZERO)
                .local_anchor2(Vector::ZERO)
                .contacts_enabled(false),
        );
        self.carriage = Some((carriage, joint));
    }

    /// The one-finger set-up's carriage (section 5.2, Fig. 4): a kinematic carriage at the
    /// object's position, joined by a prismatic joint whose free axis is e_u = (cos W, sin W), so
    /// that the object is held rigidly across W, and along it through the load cell's spring of
    /// `stiffness_n_per_m` (rapier's force-based joint motor: an implicit spring, k in N/m,
    /// damped at [`LOAD_CELL_DAMPING_RATIO`] of critical for the object's mass).
    pub fn attach_load_cell(&mut self, angle_rad: f64, stiffness_n_per_m: f64) {
        let p = self.world.bodies[self.object].translation();
        let carriage = self.world.insert_body(
            RigidBodyBuilder::kinematic_position_based()
                .translation(p)
                .can_sleep(false),
        );
        let axis = Vec2::new(angle_rad.cos(), angle_rad.sin());
        let damping =
            2.0 * LOAD_CELL_DAMPING_RATIO * (stiffness_n_per_m * self.object_mass_kg()).sqrt();
        let joint = self.world.insert_impulse_joint(
            carriage,
            self.object,
            PrismaticJointBuilder::new(gv(axis))
                .local_anchor1(Vector::ZERO)
                .local_anchor2(Vector::ZERO)
                .motor_model(MotorModel::ForceBased)
                .motor_position(0.0, stiffness_n_per_m as f32, damping as f32)
                .contacts_enabled(false),
        );
        self.carriage = Some((carriage, joint));
        self.load_cell_spring = Some(LoadCellSpring {
            stiffness_n_per_m,
            axis,
        });
    }

    /// The one-finger rig's load-cell deflection along e_u: how far the carriage is ahead of
    /// the object (m); `None` in the two-finger set-up.
    pub fn load_cell_deflection_m(&self) -> Option<f64> {
        let spring = self.load_cell_spring?;
        let c = self.carriage_position()?;
        Some((c - self.object_position()).dot(&spring.axis))
    }

    /// Move the carriage to `position` by the end of the next step.
    pub fn move_carriage(&mut self, position: Vec2) {
        if let Some((c, _)) = self.carriage {
            self.world.bodies[c].set_next_kinematic_translation(gv(position));
        }
    }

    /// The carriage position (m).
    pub fn carriage_position(&self) -> Option<Vec2> {
        self.carriage
            .map(|(c, _)| v2(self.world.bodies[c].translation()))
    }

    /// The load cell: the force the carriage's joint applies to the object (N, world frame).
    /// rapier's joint `impulses` are in body 1's joint frame, on body 1, and cover only the last
    /// substep: F_object = −R(body1)·R(frame1)·impulses / (dt / substeps). In the one-finger
    /// set-up the component along W is the real rig's reading instead, the spring's
    /// k · deflection ([`RigWorld::load_cell_deflection_m`]); across W it is the joint's.
    pub fn load_cell(&self) -> Vec2 {
        let joint = self.joint_load_cell();
        match (self.load_cell_spring, self.load_cell_deflection_m()) {
            (Some(s), Some(d)) => {
                joint - s.axis * joint.dot(&s.axis) + s.axis * (s.stiffness_n_per_m * d)
            }
            _ => joint,
        }
    }

    /// The carriage joint's constraint force on the object (N, world frame).
    fn joint_load_cell(&self) -> Vec2 {
        let Some((c, j)) = self.carriage else {
            return Vec2::zeros();
        };
        let Some(joint) = self.world.impulse_joints.get(j) else {
            return Vec2::zeros();
        };
        let ip = &self.world.integration_parameters;
        let dt_sub = ip.dt as f64 / ip.num_solver_iterations.max(1) as f64;
        let imp = Vector::new(joint.impulses.x, joint.impulses.y);
        let frame = self.world.bodies[c].rotation() * joint.data.local_frame1.rotation;
        -v2(frame.transform_vector(imp)) / dt_sub
    }

    /// Step the world once, the joints on their stops locked there (`rig::stops`).
    pub fn step(&mut self) {
        let contacts = self.stops.any_locked().then(|| self.contacts().0);
        self.stops
            .hold(&mut self.world, &self.phalanges, contacts.as_deref());
        self.world.step();
    }
}

/// The palm as a moving body, for the acceleration test ([`super::accelerate`]).
impl RigWorld {
    /// The palm's body (the fingers are jointed to it).
    fn palm_body(&self) -> Option<RigidBodyHandle> {
        self.world.colliders[self.palm_collider].parent()
    }

    /// Make the palm a position-based kinematic body: it stays where it is until
    /// [`RigWorld::move_palm`] moves it, and no force moves it (a fixed palm until then).
    pub fn make_palm_kinematic(&mut self) {
        if let Some(h) = self.palm_body() {
            self.world.bodies[h].set_body_type(RigidBodyType::KinematicPositionBased, true);
        }
    }

    /// Move a kinematic palm to `position` (m, this world's frame) by the end of the next step.
    pub fn move_palm(&mut self, position: Vec2) {
        if let Some(h) = self.palm_body() {
            self.world.bodies[h].set_next_kinematic_translation(gv(position));
        }
    }

    /// The palm body's origin (m, this world's frame): the origin of the hand's frame.
    pub fn palm_position(&self) -> Vec2 {
        self.palm_body()
            .map_or(Vec2::zeros(), |h| v2(self.world.bodies[h].translation()))
    }

    /// The object's velocity (m/s).
    pub fn object_velocity(&self) -> Vec2 {
        v2(self.world.bodies[self.object].linvel())
    }

    /// Largest speed of the object or a phalanx tip relative to a frame moving at `frame_m_per_s`
    /// without turning (m/s): [`RigWorld::max_speed`] seen from a moving palm.
    pub fn max_speed_relative(&self, frame_m_per_s: Vec2) -> f64 {
        let mut m = (self.object_velocity() - frame_m_per_s).norm();
        for f in 0..2 {
            for (j, &h) in self.phalanges[f].iter().enumerate() {
                let b = &self.world.bodies[h];
                let w = (b.angvel() as f64).abs();
                m = m.max((v2(b.linvel()) - frame_m_per_s).norm() + w * self.lengths_m[j]);
            }
        }
        m
    }

    /// Translate every body by `delta` (m), velocities kept: a Galilean shift of the whole rig,
    /// which keeps the coordinates of a rig that travels far small in f32.
    pub fn shift_all(&mut self, delta: Vec2) {
        let handles: Vec<RigidBodyHandle> = self.world.bodies.iter().map(|(h, _)| h).collect();
        for h in handles {
            let b = &mut self.world.bodies[h];
            let kinematic = b.is_kinematic();
            let next = b.next_position().translation;
            let p = v2(b.translation()) + delta;
            b.set_translation(gv(p), true);
            if kinematic {
                b.set_next_kinematic_translation(gv(v2(next) + delta));
            }
        }
    }

    /// The object's mass: the axle and its discs, or the one disc (kg), as rapier has it.
    pub fn object_mass_kg(&self) -> f64 {
        let b = &self.world.bodies;
        let axle = b[self.object].mass() as f64;
        axle + self.discs.iter().map(|&d| b[d].mass() as f64).sum::<f64>()
    }

    /// The mass of finger `f`'s phalanges (0 left, 1 right) (kg).
    pub fn finger_mass_kg(&self, f: usize) -> f64 {
        self.phalanges[f]
            .iter()
            .map(|&h| self.world.bodies[h].mass() as f64)
            .sum()
    }

    /// Scale the object's mass to `mass_kg` (every part in proportion: the axle's added mass, the
    /// discs' or the disc's density). Takes effect at the next step.
    pub fn set_object_mass_kg(&mut self, mass_kg: f64) {
        // Before the first step rapier has not yet counted a body's added mass (the rolling
        // discs' axle would read 0 kg here, be scaled to nothing, and a massless dynamic body is
        // immovable): count it first.
        self.recompute_masses();
        let now = self.object_mass_kg();
        if !(now > 0.0 && mass_kg > 0.0) {
            return;
        }
        let k = (mass_kg / now) as f32;
        // The axle has no collider: its mass is all added mass.
        let axle_added = self.world.bodies[self.object].mass();
        for &c in &self.object_colliders {
            let d = self.world.colliders[c].density();
            self.world.colliders[c].set_density(d * k);
        }
        if !self.discs.is_empty() {
            self.world.bodies[self.object].set_additional_mass(axle_added * k, true);
        }
        self.recompute_masses();
    }

    /// Set the phalanges' areal density (kg/m², the material density times the depth); takes
    /// effect at once.
    pub fn set_phalanx_areal_density(&mut self, kg_per_m2: f64) {
        let cols: Vec<ColliderHandle> = self.collider_to_phalanx.keys().copied().collect();
        for c in cols {
            self.world.colliders[c].set_density(kg_per_m2 as f32);
        }
        self.recompute_masses();
    }

    /// Recompute every body's mass properties from its colliders now.
    fn recompute_masses(&mut self) {
        let PhysicsWorld {
            bodies, colliders, ..
        } = &mut self.world;
        let handles: Vec<RigidBodyHandle> = bodies.iter().map(|(h, _)| h).collect();
        for h in handles {
            bodies[h].recompute_mass_properties_from_colliders(colliders);
        }
    }
}
