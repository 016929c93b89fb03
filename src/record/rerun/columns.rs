//! The file's samples, kept as columns and sent in batches of [`ROWS_PER_BATCH`]
//! (`send_columns`): one chunk per entity and batch instead of one row per entity and sample, so
//! that writing the `.rrd` costs little beside the pull. The styling that does not change
//! (colours, radii, labels) is logged static.
//!
//! The plots get every sample. The rig view (`rig/...`) gets a sample's frame when something in
//! it moved by more than [`SCENE_TOLERANCE_MM`] since the last frame it got, when its contacts
//! change, and at the last sample: the quasi-static pull moves the carriage 0.0176 mm per sample
//! at 100 Hz, so the view gets about every sixth sample, and every sample of a snap.

use super::{outline_color, p, Outline, ARROW_MM_PER_N};
use crate::rig::RigSample;
use re_sdk_types::archetypes::{Arrows2D, Ellipses2D, LineStrips2D, Points2D, Scalars};
use re_sdk_types::components::Color;
use rerun::log::TimeColumn;
use rerun::{RecordingStream, RecordingStreamResult};

/// How far something in the rig view may move before the view gets a new frame (view mm): under
/// half a pixel of a 1000-pixel view across the rig's 250 mm.
pub const SCENE_TOLERANCE_MM: f32 = 0.1;

/// One sample's rig view.
struct Frame {
    t_s: f64,
    u_um: i64,
    outlines: Vec<(&'static str, Outline)>,
    disc: [f32; 2],
    carriage: [f32; 2],
    /// The touching contacts' points and force arrows.
    contact_points: Vec<[f32; 2]>,
    contact_arrows: Vec<[f32; 2]>,
}

impl Frame {
    /// Whether the view of `self` differs from `last`'s by more than [`SCENE_TOLERANCE_MM`] or
    /// in its contacts.
    fn moved_from(&self, last: &Frame) -> bool {
        if self.contact_points.len() != last.contact_points.len() {
            return true;
        }
        let far = |a: [f32; 2], b: [f32; 2]| {
            (a[0] - b[0]).abs() > SCENE_TOLERANCE_MM || (a[1] - b[1]).abs() > SCENE_TOLERANCE_MM
        };
        let tip = |p: [f32; 2], a: [f32; 2]| [p[0] + a[0], p[1] + a[1]];
        let outlines = self.outlines.iter().zip(&last.outlines);
        far(self.disc, last.disc)
            || far(self.carriage, last.carriage)
            || outlines
                .flat_map(|((_, a), (_, b))| a.iter().zip(b))
                .any(|(a, b)| far(*a, *b))
            || self
                .contact_points
                .iter()
                .zip(&last.contact_points)
                .any(|(a, b)| far(*a, *b))
            || (self.contact_points.iter().zip(&self.contact_arrows))
                .zip(last.contact_points.iter().zip(&last.contact_arrows))
                .any(|((p, a), (q, b))| far(tip(*p, *a), tip(*q, *b)))
    }
}

/// Every sample's values, per entity.
#[derive(Default)]
pub(super) struct Columns {
    t_s: Vec<f64>,
    u_um: Vec<i64>,
    /// The times of the rig view's frames.
    scene_t_s: Vec<f64>,
    scene_u_um: Vec<i64>,
    /// Per phalanx entity: one outline per frame.
    outlines: Vec<(&'static str, Vec<Outline>)>,
    disc: Vec<[f32; 2]>,
    carriage: Vec<[f32; 2]>,
    /// The touching contacts of all frames, flattened, and how many each frame has.
    contact_points: Vec<[f32; 2]>,
    contact_arrows: Vec<[f32; 2]>,
    contact_counts: Vec<usize>,
    force_rig: Vec<f64>,
    /// The static model's force where it is defined, with its own times.
    static_t_s: Vec<f64>,
    static_u_um: Vec<i64>,
    force_static: Vec<f64>,
    /// Per phalanx plot entity: its contact force at every sample.
    phalanx_forces: Vec<(String, Vec<f64>)>,
    /// Per finger and joint plot entity: the cable tension (N) or the spring torque (N·mm) at
    /// every sample.
    drive: Vec<(String, Vec<f64>)>,
    /// The last sample's displacement (µm), kept across batches.
    last_u_um: Option<i64>,
    /// The rig view's last frame, and the last sample's when the view has not got it.
    last_frame: Option<Frame>,
    unsent_frame: Option<Frame>,
    /// The static styling has been sent with the first batch.
    styled: bool,
}

/// Samples kept before they are sent as one batch of columns: the recording's background
/// threads encode and write a batch while the pull goes on.
pub(super) const ROWS_PER_BATCH: usize = 1024;

impl Columns {
    /// The last sample's displacement (µm), if any.
    pub(super) fn last_u_um(&self) -> Option<i64> {
        self.last_u_um
    }

    /// Samples kept and not yet sent.
    pub(super) fn len(&self) -> usize {
        self.t_s.len()
    }

    /// Forget the sent samples, keeping the entities.
    fn clear_rows(&mut self) {
        self.t_s.clear();
        self.u_um.clear();
        self.scene_t_s.clear();
        self.scene_u_um.clear();
        self.outlines.iter_mut().for_each(|(_, c)| c.clear());
        self.disc.clear();
        self.carriage.clear();
        self.contact_points.clear();
        self.contact_arrows.clear();
        self.contact_counts.clear();
        self.force_rig.clear();
        self.static_t_s.clear();
        self.static_u_um.clear();
        self.force_static.clear();
        self.phalanx_forces.iter_mut().for_each(|(_, c)| c.clear());
        self.drive.iter_mut().for_each(|(_, c)| c.clear());
    }

    /// Keep one sample: its phalanx outlines and the static force at its displacement.
    pub(super) fn push(
        &mut self,
        s: &RigSample,
        outlines: Vec<(&'static str, Outline)>,
        static_force_n: Option<f64>,
    ) {
        let u_um = (s.u_m * 1e6).round() as i64;
        self.last_u_um = Some(u_um);
        self.t_s.push(s.t_s);
        self.u_um.push(u_um);
        let touching = s.contacts.iter().flatten().filter(|c| c.force_n > 0.0);
        let frame = Frame {
            t_s: s.t_s,
            u_um,
            outlines,
            disc: p(s.object),
            carriage: p(s.carriage),
            contact_points: touching.clone().map(|c| p(c.point)).collect(),
            contact_arrows: touching
                .map(|c| {
                    [
                        (c.force.x * ARROW_MM_PER_N) as f32,
                        -(c.force.y * ARROW_MM_PER_N) as f32,
                    ]
                })
                .collect(),
        };
        self.offer_frame(frame);
        self.force_rig.push(s.force_u_n);
        if let Some(f) = static_force_n {
            self.static_t_s.push(s.t_s);
            self.static_u_um.push(u_um);
            self.force_static.push(f);
        }
        if self.phalanx_forces.is_empty() {
            // The entities, named once from the first sample.
            self.phalanx_forces = s
                .contacts
                .iter()
                .enumerate()
                .flat_map(|(fi, side)| {
                    (0..side.len()).map(move |j| {
                        let name = format!("plots/contacts/{}{}", ["L", "R"][fi], j + 1);
                        (name, Vec::new())
                    })
                })
                .collect();
            self.drive = Self::drive_entities(s)
                .into_iter()
                .map(|e| (e, Vec::new()))
                .collect();
        }
        let forces = s.contacts.iter().flatten().map(|c| c.force_n);
        for ((_, column), f) in self.phalanx_forces.iter_mut().zip(forces) {
            column.push(f);
        }
        let drive = (0..2).flat_map(|fi| {
            let springs = s.spring_torques_nm[fi].iter().map(|t| t * 1e3);
            std::iter::once(s.cable_tension_n[fi]).chain(springs)
        });
        for ((_, column), v) in self.drive.iter_mut().zip(drive) {
            column.push(v);
        }
    }

    /// Give the rig view `frame` if it moved from the last one, else hold it back.
    fn offer_frame(&mut self, frame: Frame) {
        if self
            .last_frame
            .as_ref()
            .is_none_or(|last| frame.moved_from(last))
        {
            self.keep_frame(frame);
        } else {
            self.unsent_frame = Some(frame);
        }
    }

    /// Give the rig view `frame`.
    fn keep_frame(&mut self, frame: Frame) {
        self.scene_t_s.push(frame.t_s);
        self.scene_u_um.push(frame.u_um);
        if self.outlines.is_empty() {
            self.outlines = frame
                .outlines
                .iter()
                .map(|(e, _)| (*e, Vec::new()))
                .collect();
        }
        for ((_, column), (_, outline)) in self.outlines.iter_mut().zip(&frame.outlines) {
            column.push(*outline);
        }
        self.disc.push(frame.disc);
        self.carriage.push(frame.carriage);
        self.contact_counts.push(frame.contact_points.len());
        self.contact_points.extend(&frame.contact_points);
        self.contact_arrows.extend(&frame.contact_arrows);
        self.unsent_frame = None;
        self.last_frame = Some(frame);
    }

    /// Give the rig view the last sample's frame if it has not got it (before the last send).
    pub(super) fn keep_last_frame(&mut self) {
        if let Some(frame) = self.unsent_frame.take() {
            self.keep_frame(frame);
        }
    }

    /// The plot entities of each finger's cable tension (N) and its joints' spring torques
    /// (N·mm), in the order `push` fills them.
    fn drive_entities(s: &RigSample) -> Vec<String> {
        let mut out = Vec::new();
        for (fi, side) in ["L", "R"].into_iter().enumerate() {
            out.push(format!("plots/cable/{side}"));
            for j in 0..s.spring_torques_nm[fi].len() {
                out.push(format!("plots/springs/{side}{}", j + 1));
            }
        }
        out
    }

    /// The two timelines of the samples (or of the static force's samples).
    fn times(t_s: &[f64], u_um: &[i64]) -> [TimeColumn; 2] {
        [
            TimeColumn::new_duration_secs("sim_time", t_s.iter().copied()),
            TimeColumn::new_sequence("u_um", u_um.iter().copied()),
        ]
    }

    /// Send the kept samples to `rec` as columns (with the rig view's static styling the first
    /// time), and forget them.
    pub(super) fn send(
        &mut self,
        rec: &RecordingStream,
        radius_mm: f32,
        pull: [f32; 2],
    ) -> RecordingStreamResult<()> {
        if !self.styled {
            self.send_styling(rec)?;
            self.styled = true;
        }
        if !self.scene_t_s.is_empty() {
            self.send_rig(rec, radius_mm, pull)?;
        }
        if !self.t_s.is_empty() {
            self.send_plots(rec)?;
        }
        self.clear_rows();
        Ok(())
    }

    /// What does not change: colours, radii, the pull's label.
    fn send_styling(&self, rec: &RecordingStream) -> RecordingStreamResult<()> {
        for (entity, _) in &self.outlines {
            rec.log_static(
                *entity,
                &LineStrips2D::update_fields()
                    .with_radii([0.4])
                    .with_colors([outline_color(entity)]),
            )?;
        }
        rec.log_static(
            "rig/disc",
            &Ellipses2D::update_fields().with_colors([Color::from_rgb(240, 200, 40)]),
        )?;
        rec.log_static(
            "rig/carriage",
            &Points2D::update_fields()
                .with_radii([2.0])
                .with_colors([Color::from_rgb(0, 0, 0)]),
        )?;
        rec.log_static(
            "rig/contacts",
            &Points2D::update_fields()
                .with_radii([1.5])
                .with_colors([Color::from_rgb(255, 0, 0)]),
        )?;
        rec.log_static(
            "rig/contact_forces",
            &Arrows2D::update_fields().with_colors([Color::from_rgb(255, 120, 0)]),
        )?;
        rec.log_static(
            "rig/pull",
            &Arrows2D::update_fields()
                .with_colors([Color::from_rgb(0, 160, 0)])
                .with_labels(["pull"]),
        )
    }

    /// The rig view's columns: phalanges, disc, carriage, contacts, pull.
    fn send_rig(
        &self,
        rec: &RecordingStream,
        radius_mm: f32,
        pull: [f32; 2],
    ) -> RecordingStreamResult<()> {
        let n = self.scene_t_s.len();
        let times = || Self::times(&self.scene_t_s, &self.scene_u_um);
        let unit = || std::iter::repeat_n(1usize, n);
        for (entity, strips) in &self.outlines {
            let strips = strips.iter().map(|o| o.to_vec());
            rec.send_columns(*entity, times(), LineStrips2D::new(strips).columns(unit())?)?;
        }
        let discs = Ellipses2D::from_centers_and_half_sizes(
            self.disc.clone(),
            vec![(radius_mm, radius_mm); n],
        );
        rec.send_columns("rig/disc", times(), discs.columns(unit())?)?;
        rec.send_columns(
            "rig/carriage",
            times(),
            Points2D::new(self.carriage.clone()).columns(unit())?,
        )?;
        let counts = self.contact_counts.iter().copied();
        let points = Points2D::new(self.contact_points.clone());
        rec.send_columns("rig/contacts", times(), points.columns(counts.clone())?)?;
        let arrows = Arrows2D::from_vectors(self.contact_arrows.clone())
            .with_origins(self.contact_points.clone());
        rec.send_columns("rig/contact_forces", times(), arrows.columns(counts)?)?;
        let arrows = Arrows2D::from_vectors(vec![pull; n]).with_origins(self.carriage.clone());
        rec.send_columns("rig/pull", times(), arrows.columns(unit())?)
    }

    /// The plots: load cell, static model, each phalanx's contact force, the cable tensions and
    /// the spring torques.
    fn send_plots(&self, rec: &RecordingStream) -> RecordingStreamResult<()> {
        let times = || Self::times(&self.t_s, &self.u_um);
        let scalars = |v: &[f64]| Scalars::new(v.iter().copied()).columns_of_unit_batches();
        rec.send_columns("plots/force/rig", times(), scalars(&self.force_rig)?)?;
        if !self.force_static.is_empty() {
            let static_times = Self::times(&self.static_t_s, &self.static_u_um);
            rec.send_columns(
                "plots/force/static",
                static_times,
                scalars(&self.force_static)?,
            )?;
        }
        for (entity, values) in self.phalanx_forces.iter().chain(&self.drive) {
            rec.send_columns(entity.as_str(), times(), scalars(values)?)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A frame at sample `k` with the carriage (and disc) at x = `x_mm` and one contact.
    fn frame(k: usize, x_mm: f32, arrow: [f32; 2]) -> Frame {
        Frame {
            t_s: k as f64 * 0.01,
            u_um: k as i64 * 18,
            outlines: vec![("rig/phalanges/R1", [[x_mm, 0.0]; 5])],
            disc: [x_mm, 10.0],
            carriage: [x_mm, 20.0],
            contact_points: vec![[x_mm, 5.0]],
            contact_arrows: vec![arrow],
        }
    }

    #[test]
    fn a_frame_moved_when_anything_moved_beyond_the_tolerance_or_its_contacts_changed() {
        let a = frame(0, 0.0, [1.0, 0.0]);
        assert!(!frame(1, 0.0, [1.0, 0.0]).moved_from(&a));
        assert!(!frame(1, 0.09, [1.0, 0.0]).moved_from(&a));
        assert!(frame(1, 0.11, [1.0, 0.0]).moved_from(&a));
        // The arrow's tip alone.
        assert!(frame(1, 0.0, [1.2, 0.0]).moved_from(&a));
        let mut no_contact = frame(1, 0.0, [1.0, 0.0]);
        no_contact.contact_points.clear();
        no_contact.contact_arrows.clear();
        assert!(no_contact.moved_from(&a));
    }

    #[test]
    fn the_rig_view_gets_a_frame_per_tolerance_of_motion_and_the_last_sample() {
        let mut c = Columns::default();
        let step_mm = 0.0176; // the pull's 1.76 mm/s at 100 Hz
        for k in 0..100 {
            c.offer_frame(frame(k, k as f32 * step_mm, [1.0, 0.0]));
        }
        c.keep_last_frame();
        let kept: Vec<usize> = c.scene_u_um.iter().map(|u| (*u / 18) as usize).collect();
        // 0.1 mm is passed after 6 samples (0.1056 mm); the 99th comes last.
        let every_sixth: Vec<usize> = (0..100).step_by(6).chain([99]).collect();
        assert_eq!(kept, every_sixth);
        assert_eq!(c.carriage.len(), kept.len());
        assert_eq!(c.contact_counts, vec![1; kept.len()]);
        // A jump gets its frame at once.
        c.offer_frame(frame(100, 5.0, [1.0, 0.0]));
        assert_eq!(c.scene_u_um.last(), Some(&1800));
    }
}
