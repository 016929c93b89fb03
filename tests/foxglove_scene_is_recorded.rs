//! The Foxglove 3D scene of a pull recording: `/rig/transforms`, `/rig/scene` and
//! `/rig/scene/contacts` carry Foxglove's own schemas (protobuf, the `foxglove` crate's
//! descriptors) after the JSON channels, whose ids stay as they were; the frames are where the
//! rig's bodies are (the object where `/rig/carriage` says, the contacts on the phalanges'
//! surfaces), the fixed geometry has the hand's sizes and is sent once, and the JSON topics keep
//! their encoding. (`.ci/run` decodes the same recording with Foxglove's Python classes.)

mod common;

use foxglove::messages::{FrameTransforms, SceneUpdate};
use foxglove::Decode;
use handrig::record::mcap::{
    read_recording, Recording, CARRIAGE, CONTACTS, LOAD_CELL, SCENE, SCENE_CONTACTS, TRANSFORMS,
};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

fn pull(dir: &Path, extra: &[&str]) -> PathBuf {
    let scen = common::short_scenario(dir, 6.0);
    let out = dir.join("out");
    let (ok, _, err) = common::handrig_ok(
        &[
            "pull",
            scen.to_str().unwrap(),
            "--direction",
            "90",
            "--no-rerun",
            "--quiet",
            "--out",
            out.to_str().unwrap(),
        ]
        .into_iter()
        .chain(extra.iter().copied())
        .collect::<Vec<_>>(),
    );
    assert!(ok, "{err}");
    out.join("two_phalanx-w90.mcap")
}

fn decoded<T: Decode>(rec: &Recording, topic: &str) -> Vec<(u64, T)> {
    rec.binary[topic]
        .iter()
        .map(|(t, b)| (*t, T::decode(b.as_slice()).expect("a Foxglove message")))
        .collect()
}

/// Channel ids by topic, read with the mcap crate.
fn channel_ids(path: &Path) -> BTreeMap<String, u16> {
    let bytes = std::fs::read(path).unwrap();
    let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
    summary
        .channels
        .values()
        .map(|c| (c.topic.clone(), c.id))
        .collect()
}

#[test]
fn the_scene_has_foxglove_schemas_after_the_json_channels() {
    let dir = common::fresh_dir("fox-schemas");
    let path = pull(&dir, &[]);
    let rec = read_recording(&path).unwrap();
    for (topic, name) in [
        (TRANSFORMS, "foxglove.FrameTransforms"),
        (SCENE, "foxglove.SceneUpdate"),
        (SCENE_CONTACTS, "foxglove.SceneUpdate"),
    ] {
        assert_eq!(rec.schemas[topic], (name.into(), "protobuf".into()));
        assert_eq!(rec.message_encodings[topic], "protobuf");
    }
    for topic in [LOAD_CELL, CONTACTS, CARRIAGE] {
        assert_eq!(rec.message_encodings[topic], "json");
    }
    let ids = channel_ids(&path);
    let old = [
        "/rig/load_cell",
        "/rig/contacts",
        "/rig/joints",
        "/rig/carriage",
        "/rig/events",
        "/static/curve",
        "/rig/drive",
    ];
    for (k, topic) in old.iter().enumerate() {
        assert_eq!(ids[*topic], k as u16 + 1, "{topic} kept its channel id");
    }
    assert_eq!(ids[TRANSFORMS], 8);
    assert_eq!(ids[SCENE], 9);
    assert_eq!(ids[SCENE_CONTACTS], 10);
    let n = rec.topics[LOAD_CELL].len();
    assert_eq!(
        rec.binary[TRANSFORMS].len(),
        n,
        "one transform set per sample"
    );
    assert_eq!(rec.binary[SCENE_CONTACTS].len(), n, "contacts every sample");
    assert_eq!(rec.binary[SCENE].len(), 1, "the fixed geometry once");
}

/// The frames' transforms of one message, by child frame: (parent, x, y, angle).
fn frames(m: &FrameTransforms) -> BTreeMap<String, (String, f64, f64, f64)> {
    m.transforms
        .iter()
        .map(|t| {
            let p = t.translation.unwrap();
            let q = t.rotation.unwrap();
            assert_eq!((p.z, q.x, q.y), (0.0, 0.0, 0.0), "planar");
            assert!(
                (q.z * q.z + q.w * q.w - 1.0).abs() < 1e-6,
                "a unit quaternion"
            );
            let angle = 2.0 * q.z.atan2(q.w);
            (
                t.child_frame_id.clone(),
                (t.parent_frame_id.clone(), p.x, p.y, angle),
            )
        })
        .collect()
}

#[test]
fn the_frames_are_where_the_rig_says() {
    let dir = common::fresh_dir("fox-frames");
    let rec = read_recording(&pull(&dir, &[])).unwrap();
    let tf: Vec<(u64, FrameTransforms)> = decoded(&rec, TRANSFORMS);
    let carriage = &rec.topics[CARRIAGE];
    let contacts = &rec.topics[CONTACTS];
    let (l, t) = (0.080, 0.0085); // the built-in hand: l_j = 80 mm, t = 8.5 mm
    let mut touching = 0;
    for (((log, m), (log_c, c)), (_, cs)) in tf.iter().zip(carriage).zip(contacts) {
        assert_eq!(log, log_c);
        assert!(m
            .transforms
            .iter()
            .all(|f| f.timestamp.unwrap().total_nanos() == *log));
        let f = frames(m);
        assert_eq!(f.len(), 7, "palm, four phalanges, object, carriage");
        assert_eq!(f["palm"], ("world".into(), 0.0, 0.0, 0.0));
        let num = |k: &str| c[k].as_f64().unwrap() * 1e-3;
        let (_, ox, oy, _) = &f["object"];
        assert!((ox - num("object_x_mm")).abs() < 1e-6 && (oy - num("object_y_mm")).abs() < 1e-6);
        let (_, cx, cy, _) = &f["carriage"];
        assert!((cx - num("carriage_x_mm")).abs() < 1e-6);
        assert!((cy - num("carriage_y_mm")).abs() < 1e-6);
        for side in ["L", "R"] {
            // The distal frame sits at the proximal phalanx's tip (the joint holds, to 0.1 mm).
            let (parent, x1, y1, a1) = &f[&format!("phalanx_{side}1")];
            let (_, x2, y2, _) = &f[&format!("phalanx_{side}2")];
            assert_eq!(parent, "palm");
            let s = if side == "L" { -1.0 } else { 1.0 };
            let tip = (x1 + s * l * a1.cos(), y1 + s * l * a1.sin());
            assert!(
                (tip.0 - x2).hypot(tip.1 - y2) < 1e-4,
                "{side}2 off the tip of {side}1"
            );
        }
        // Each touching phalanx's contact point is on its contact surface, local y = +t.
        for p in cs["phalanges"].as_array().unwrap() {
            if !p["touching"].as_bool().unwrap() {
                continue;
            }
            touching += 1;
            let frame = format!("phalanx_{}{}", p["finger"].as_str().unwrap(), p["phalanx"]);
            let (_, x, y, a) = &f[&frame];
            let (px, py) = (
                p["x_mm"].as_f64().unwrap() * 1e-3,
                p["y_mm"].as_f64().unwrap() * 1e-3,
            );
            let local_y = -(px - x) * a.sin() + (py - y) * a.cos();
            assert!(
                (local_y - t).abs() < 2e-4,
                "{frame}: contact {local_y} m from its axis"
            );
        }
    }
    assert!(touching > 100, "{touching} touching contacts checked");
}

#[test]
fn the_fixed_geometry_has_the_hands_sizes_and_contacts_have_arrows() {
    let dir = common::fresh_dir("fox-geometry");
    let rec = read_recording(&pull(&dir, &[])).unwrap();
    let scene: Vec<(u64, SceneUpdate)> = decoded(&rec, SCENE);
    let entities: BTreeMap<_, _> = scene[0]
        .1
        .entities
        .iter()
        .map(|e| (e.id.as_str(), e))
        .collect();
    let ids: Vec<_> = entities.keys().copied().collect();
    let expected = [
        "carriage",
        "object",
        "palm",
        "phalanx_L1",
        "phalanx_L2",
        "phalanx_R1",
        "phalanx_R2",
    ];
    assert_eq!(ids, expected);
    for e in entities.values() {
        assert_eq!(e.frame_id, e.id, "every part in its own frame");
        assert!(e.frame_locked && e.lifetime.is_none());
    }
    let size = |id: &str| entities[id].cubes[0].size.unwrap();
    let s = size("palm");
    assert_eq!((s.x, s.y, s.z), (0.060, 0.017, 0.010), "2B, 2t, depth");
    for id in ["phalanx_L1", "phalanx_R2"] {
        let s = size(id);
        assert_eq!((s.x, s.y, s.z), (0.080, 0.017, 0.010), "{id}: l, 2t, depth");
        assert_eq!(entities[id].lines[0].points.len(), 2, "{id}: the cable");
    }
    // Rolling discs: one per phalanx, side by side along the axle, r_obj = 65 mm.
    let discs = &entities["object"].cylinders;
    assert_eq!(discs.len(), 4);
    assert!(discs.iter().all(|d| d.size.unwrap().x == 0.130));
    let depth: f64 = discs.iter().map(|d| d.size.unwrap().z).sum();
    assert!((depth - 0.010).abs() < 1e-12);
    assert_eq!(entities["carriage"].arrows.len(), 1, "the pull direction");
    // Contacts: as many points and arrows as touching phalanges, 10 mm per N.
    let updates: Vec<(u64, SceneUpdate)> = decoded(&rec, SCENE_CONTACTS);
    for ((log, u), (_, cs)) in updates.iter().zip(&rec.topics[CONTACTS]) {
        let e = &u.entities[0];
        assert_eq!((e.id.as_str(), e.frame_id.as_str()), ("contacts", "world"));
        assert_eq!(e.timestamp.unwrap().total_nanos(), *log);
        let forces: Vec<f64> = cs["phalanges"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| p["force_n"].as_f64().unwrap())
            .filter(|f| *f > 0.0)
            .collect();
        assert_eq!(e.spheres.len(), forces.len());
        assert_eq!(e.arrows.len(), forces.len());
        for (a, f) in e.arrows.iter().zip(&forces) {
            let length = a.shaft_length + a.head_length;
            assert!((length - f * 0.010).abs() < 1e-6, "{length} m for {f} N");
        }
    }
}

#[test]
fn two_runs_give_the_same_scene_and_frictionless_has_one_disc() {
    let dir = common::fresh_dir("fox-det");
    let a = read_recording(&pull(&dir.join("a"), &[])).unwrap();
    let b = read_recording(&pull(&dir.join("b"), &[])).unwrap();
    assert_eq!(a.binary, b.binary, "scene messages differ between two runs");
    let f = read_recording(&pull(&dir.join("f"), &["--contact-model", "frictionless"])).unwrap();
    let scene: Vec<(u64, SceneUpdate)> = decoded(&f, SCENE);
    let object = scene[0]
        .1
        .entities
        .iter()
        .find(|e| e.id == "object")
        .unwrap();
    assert_eq!(object.cylinders.len(), 1);
    assert_eq!(object.cylinders[0].size.unwrap().z, 0.010);
}
