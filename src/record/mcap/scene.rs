//! The Foxglove 3D scene of a pull: Foxglove's well-known `foxglove.FrameTransforms` and
//! `foxglove.SceneUpdate` messages (protobuf, with the descriptors of Foxglove's own `foxglove`
//! crate), in metres, the rig's plane as x–y (z = 0) and its depth along z.
//!
//! Frames: the root [`WORLD`]; [`PALM`] in it (the identity in a pull, where the palm is the
//! world's origin; the palm's motion in the acceleration test);
//! `phalanx_L1`, `phalanx_R2`, … ([`phalanx_frame`]) in the palm, from the rig's body poses (the
//! origin at the proximal joint, x along the phalanx for the right finger and against it for the
//! mirrored left finger); [`OBJECT`] and [`CARRIAGE`] in the world.
//!
//! The geometry that does not change is sent once ([`McapScene::fixed_scene`]), each entity in its own frame
//! and `frame_locked`, so it moves with its frame's transforms: the palm and the phalanges as
//! boxes of their size (length l_j, thickness 2t, the rig's depth), the cable as a line along each
//! phalanx, the object as a cylinder (rolling discs: one disc per phalanx, stacked along the axle,
//! coloured as their phalanx), the carriage with the pull direction as an arrow. The contacts
//! change with every sample ([`McapScene::contacts_scene`]): points and force arrows
//! ([`ARROW_MM_PER_N`], as in the Rerun view).

use crate::math::Vec2;
use crate::model::{ContactModel, Hand, Scenario, Side};
use crate::record::{phalanx_rgb, ARROW_MM_PER_N};
use crate::rig::{BodyPose, RigSample};
use foxglove::messages::{
    ArrowPrimitive, Color, CubePrimitive, CylinderPrimitive, FrameTransform, FrameTransforms,
    KeyValuePair, LinePrimitive, Point3, Pose, Quaternion, SceneEntity, SceneUpdate,
    SpherePrimitive, Timestamp, Vector3,
};

/// The root frame (the 3D panel's display frame).
pub const WORLD: &str = "world";
/// The palm's frame (the identity in the world).
pub const PALM: &str = "palm";
/// The object's frame: its centre.
pub const OBJECT: &str = "object";
/// The carriage's frame: where it holds the object.
pub const CARRIAGE: &str = "carriage";

/// The frame of phalanx `j` (0 = proximal) of finger `side`: `phalanx_L1`, `phalanx_R2`, …
pub fn phalanx_frame(side: Side, j: usize) -> String {
    format!("phalanx_{}{}", side.letter(), j + 1)
}

/// What the scene draws, fixed for one pull.
#[derive(Clone, Debug)]
pub struct McapScene {
    /// The hand.
    pub hand: Hand,
    /// r_obj (m).
    pub radius_m: f64,
    /// W (rad).
    pub angle_rad: f64,
    /// The plates' depth, along z (m).
    pub depth_m: f64,
    /// Rolling discs (one per phalanx) rather than one frictionless disc.
    pub rolling_discs: bool,
    /// Only the right finger is built (the paper's one-finger set-up).
    pub one_finger: bool,
}

/// A timestamp of simulation time (s): no wall clock, so two runs give identical messages.
pub fn timestamp(t_s: f64) -> Timestamp {
    let ns = (t_s.max(0.0) * 1e9).round() as u64;
    Timestamp::new((ns / 1_000_000_000) as u32, (ns % 1_000_000_000) as u32)
}

fn v3(x: f64, y: f64, z: f64) -> Option<Vector3> {
    Some(Vector3 { x, y, z })
}

/// A rotation by `angle_rad` about z, in f32 like the rig's bodies (rapier2d computes in f32):
/// no digits the rig does not have, and a recording that compresses better.
fn about_z(angle_rad: f64) -> Option<Quaternion> {
    let h = (angle_rad / 2.0) as f32;
    Some(Quaternion {
        x: 0.0,
        y: 0.0,
        z: h.sin() as f64,
        w: h.cos() as f64,
    })
}

/// `v` to f32 precision, the rig's own (rapier2d computes in f32).
fn f32ish(v: f64) -> f64 {
    v as f32 as f64
}

fn pose(x: f64, y: f64, z: f64, angle_rad: f64) -> Option<Pose> {
    Some(Pose {
        position: v3(x, y, z),
        orientation: about_z(angle_rad),
    })
}

fn rgba([r, g, b]: [u8; 3], a: f64) -> Option<Color> {
    let c = |v: u8| v as f64 / 255.0;
    Some(Color {
        r: c(r),
        g: c(g),
        b: c(b),
        a,
    })
}

fn transform(t: &Timestamp, parent: &str, child: &str, at: Vec2, angle: f64) -> FrameTransform {
    FrameTransform {
        timestamp: Some(*t),
        parent_frame_id: parent.into(),
        child_frame_id: child.into(),
        // f64 as the samples carry them: far from the origin (the acceleration test's palm) f32
        // would move a frame by micrometres.
        translation: v3(at.x, at.y, 0.0),
        rotation: about_z(angle),
    }
}

/// The frames of one sample: world → palm, palm → each phalanx, world → object and carriage.
pub fn transforms(s: &RigSample) -> FrameTransforms {
    let t = timestamp(s.t_s);
    // The palm moves in the acceleration test; the phalanges are drawn in its frame.
    let mut out = vec![transform(&t, WORLD, PALM, s.palm, 0.0)];
    for side in Side::BOTH {
        for (
            j,
            BodyPose {
                position,
                angle_rad,
            },
        ) in s.phalanx_poses[side.index()].iter().enumerate()
        {
            let frame = phalanx_frame(side, j);
            out.push(transform(&t, PALM, &frame, *position - s.palm, *angle_rad));
        }
    }
    out.push(transform(&t, WORLD, OBJECT, s.object, 0.0));
    out.push(transform(&t, WORLD, CARRIAGE, s.carriage, 0.0));
    FrameTransforms { transforms: out }
}

/// An entity that stays (no lifetime) and follows its frame.
fn entity(t: &Timestamp, frame: &str, id: &str, part: &str) -> SceneEntity {
    SceneEntity {
        timestamp: Some(*t),
        frame_id: frame.into(),
        id: id.into(),
        frame_locked: true,
        metadata: vec![KeyValuePair {
            key: "part".into(),
            value: part.into(),
        }],
        ..Default::default()
    }
}

impl McapScene {
    /// The scene of `s`'s rig pulled (or accelerated) along W = `angle_rad`.
    pub fn of(s: &Scenario, angle_rad: f64) -> McapScene {
        McapScene {
            hand: s.hand.clone(),
            radius_m: s.object_radius_m,
            angle_rad,
            depth_m: s.rig.depth_m,
            rolling_discs: s.rig.contact_model == ContactModel::RollingDiscs,
            one_finger: s.rig.one_finger(),
        }
    }

    /// Phalanx `j` of `side` in its own frame: the box and the cable along it, on its top face.
    fn phalanx(&self, t: &Timestamp, side: Side, j: usize) -> SceneEntity {
        let frame = phalanx_frame(side, j);
        let (l, s) = (self.hand.phalanx_lengths_m[j], side.sign());
        let th = self.hand.thickness_m;
        let mut e = entity(t, &frame, &frame, "phalanx");
        e.cubes.push(CubePrimitive {
            pose: pose(s * l / 2.0, 0.0, 0.0, 0.0),
            size: v3(l, 2.0 * th, self.depth_m),
            color: rgba(phalanx_rgb(side, j), 0.8),
        });
        let z = self.depth_m / 2.0 + 0.2e-3;
        e.lines.push(LinePrimitive {
            r#type: foxglove::messages::line_primitive::Type::LineStrip as i32,
            pose: pose(0.0, 0.0, 0.0, 0.0),
            thickness: 0.6e-3,
            points: vec![
                Point3 { x: 0.0, y: 0.0, z },
                Point3 {
                    x: s * l,
                    y: 0.0,
                    z,
                },
            ],
            color: rgba([40, 40, 40], 1.0),
            ..Default::default()
        });
        e
    }

    /// The object in its frame: one disc per phalanx along the axle (rolling discs, each in its
    /// phalanx's colour, in the rig's order: left proximal first), or one disc.
    fn object(&self, t: &Timestamp) -> SceneEntity {
        let mut e = entity(t, OBJECT, OBJECT, "object");
        let d = 2.0 * self.radius_m;
        let n = self.hand.phalanges();
        let discs: Vec<(f64, [u8; 3])> = if self.rolling_discs {
            Side::BOTH
                .into_iter()
                .flat_map(|side| (0..n).map(move |j| phalanx_rgb(side, j)))
                .enumerate()
                .map(|(k, c)| ((k as f64 + 0.5) / (2 * n) as f64, c))
                .collect()
        } else {
            vec![(0.5, [240, 200, 40])]
        };
        let h = self.depth_m / discs.len() as f64;
        for (at, c) in discs {
            e.cylinders.push(CylinderPrimitive {
                pose: pose(0.0, 0.0, (at - 0.5) * self.depth_m, 0.0),
                size: v3(d, d, h),
                bottom_scale: 1.0,
                top_scale: 1.0,
                color: rgba(c, 0.6),
            });
        }
        e
    }

    /// The carriage in its frame, with the pull direction W as a 25 mm arrow.
    fn carriage(&self, t: &Timestamp) -> SceneEntity {
        let mut e = entity(t, CARRIAGE, CARRIAGE, "carriage");
        let z = self.depth_m / 2.0 + 0.5e-3;
        e.spheres.push(SpherePrimitive {
            pose: pose(0.0, 0.0, z, 0.0),
            size: v3(4e-3, 4e-3, 4e-3),
            color: rgba([0, 0, 0], 1.0),
        });
        e.arrows.push(ArrowPrimitive {
            pose: pose(0.0, 0.0, z, self.angle_rad),
            shaft_length: 20e-3,
            shaft_diameter: 1e-3,
            head_length: 5e-3,
            head_diameter: 3e-3,
            color: rgba([0, 160, 0], 1.0),
        });
        e
    }

    /// The geometry that does not change, each entity in its own frame, at time `t_s`.
    pub fn fixed_scene(&self, t_s: f64) -> SceneUpdate {
        let t = timestamp(t_s);
        let b = self.hand.half_palm_width_m;
        let mut palm = entity(&t, PALM, PALM, "palm");
        palm.cubes.push(CubePrimitive {
            pose: pose(0.0, 0.0, 0.0, 0.0),
            size: v3(2.0 * b, 2.0 * self.hand.thickness_m, self.depth_m),
            color: rgba([150, 150, 150], 0.9),
        });
        let mut entities = vec![palm];
        let built = Side::BOTH
            .into_iter()
            .filter(|&side| !self.one_finger || side == Side::Right);
        for side in built {
            for j in 0..self.hand.phalanges() {
                entities.push(self.phalanx(&t, side, j));
            }
        }
        entities.push(self.object(&t));
        entities.push(self.carriage(&t));
        SceneUpdate {
            deletions: Vec::new(),
            entities,
        }
    }

    /// The contacts of one sample, in the world: a point and a force arrow (on the object) per
    /// touching phalanx, drawn on the plates' top face. The entity replaces the previous
    /// sample's; with no contact it is empty.
    pub fn contacts_scene(&self, s: &RigSample) -> SceneUpdate {
        let t = timestamp(s.t_s);
        let mut e = entity(&t, WORLD, "contacts", "contacts");
        e.frame_locked = false;
        let z = self.depth_m / 2.0 + 0.5e-3;
        for c in s.contacts.iter().flatten().filter(|c| c.force_n > 0.0) {
            let (x, y) = (f32ish(c.point.x), f32ish(c.point.y));
            e.spheres.push(SpherePrimitive {
                pose: pose(x, y, z, 0.0),
                size: v3(3e-3, 3e-3, 3e-3),
                color: rgba([255, 0, 0], 1.0),
            });
            let length = f32ish(c.force_n * ARROW_MM_PER_N * 1e-3);
            let head = f32ish((0.4 * length).min(2e-3));
            e.arrows.push(ArrowPrimitive {
                pose: pose(x, y, z, c.force.y.atan2(c.force.x)),
                shaft_length: f32ish(length - head),
                shaft_diameter: 0.6e-3,
                head_length: head,
                head_diameter: 1.5e-3,
                color: rgba([255, 120, 0], 1.0),
            });
        }
        SceneUpdate {
            deletions: Vec::new(),
            entities: vec![e],
        }
    }
}
