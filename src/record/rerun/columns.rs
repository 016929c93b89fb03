//! The file's samples, kept as columns and sent once at the end (`send_columns`): one chunk per
//! entity instead of one row per entity and sample, so that writing the `.rrd` costs little
//! beside the pull. The styling that does not change (colours, radii, labels) is logged static.

use super::{outline_color, p, ARROW_MM_PER_N};
use crate::rig::RigSample;
use re_sdk_types::archetypes::{Arrows2D, Ellipses2D, LineStrips2D, Points2D, Scalars};
use re_sdk_types::components::Color;
use rerun::log::TimeColumn;
use rerun::{RecordingStream, RecordingStreamResult};

/// Every sample's values, per entity.
#[derive(Default)]
pub(super) struct Columns {
    t_s: Vec<f64>,
    u_um: Vec<i64>,
    /// Per phalanx entity: one outline per sample.
    outlines: Vec<(String, Vec<Vec<[f32; 2]>>)>,
    disc: Vec<[f32; 2]>,
    carriage: Vec<[f32; 2]>,
    /// The touching contacts of all samples, flattened, and how many each sample has.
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
}

impl Columns {
    /// The last sample's displacement (µm), if any.
    pub(super) fn last_u_um(&self) -> Option<i64> {
        self.u_um.last().copied()
    }

    /// Keep one sample: its phalanx outlines and the static force at its displacement.
    pub(super) fn push(
        &mut self,
        s: &RigSample,
        outlines: Vec<(String, Vec<[f32; 2]>)>,
        static_force_n: Option<f64>,
    ) {
        let u_um = (s.u_m * 1e6).round() as i64;
        self.t_s.push(s.t_s);
        self.u_um.push(u_um);
        if self.outlines.is_empty() {
            self.outlines = outlines
                .iter()
                .map(|(e, _)| (e.clone(), Vec::new()))
                .collect();
        }
        for ((_, column), (_, outline)) in self.outlines.iter_mut().zip(outlines) {
            column.push(outline);
        }
        self.disc.push(p(s.object));
        self.carriage.push(p(s.carriage));
        let touching: Vec<_> = s
            .contacts
            .iter()
            .flatten()
            .filter(|c| c.force_n > 0.0)
            .collect();
        self.contact_counts.push(touching.len());
        for c in touching {
            self.contact_points.push(p(c.point));
            self.contact_arrows.push([
                (c.force.x * ARROW_MM_PER_N) as f32,
                -(c.force.y * ARROW_MM_PER_N) as f32,
            ]);
        }
        self.force_rig.push(s.force_u_n);
        if let Some(f) = static_force_n {
            self.static_t_s.push(s.t_s);
            self.static_u_um.push(u_um);
            self.force_static.push(f);
        }
        let forces = s.contacts.iter().enumerate().flat_map(|(fi, side)| {
            side.iter().enumerate().map(move |(j, c)| {
                (
                    format!("plots/contacts/{}{}", ["L", "R"][fi], j + 1),
                    c.force_n,
                )
            })
        });
        if self.phalanx_forces.is_empty() {
            self.phalanx_forces = forces.clone().map(|(e, _)| (e, Vec::new())).collect();
        }
        for ((_, column), (_, f)) in self.phalanx_forces.iter_mut().zip(forces) {
            column.push(f);
        }
        let drive = Self::drive_values(s);
        if self.drive.is_empty() {
            self.drive = drive.iter().map(|(e, _)| (e.clone(), Vec::new())).collect();
        }
        for ((_, column), (_, v)) in self.drive.iter_mut().zip(drive) {
            column.push(v);
        }
    }

    /// The cable tension of each finger (N) and the torque of each joint's spring (N·mm), by
    /// plot entity.
    fn drive_values(s: &RigSample) -> Vec<(String, f64)> {
        let mut out = Vec::new();
        for (fi, side) in ["L", "R"].into_iter().enumerate() {
            out.push((format!("plots/cable/{side}"), s.cable_tension_n[fi]));
            for (j, t) in s.spring_torques_nm[fi].iter().enumerate() {
                out.push((format!("plots/springs/{side}{}", j + 1), t * 1e3));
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

    /// Send every column to `rec`, with the rig view's static styling.
    pub(super) fn send(
        &self,
        rec: &RecordingStream,
        radius_mm: f32,
        pull: [f32; 2],
    ) -> RecordingStreamResult<()> {
        let n = self.t_s.len();
        let times = || Self::times(&self.t_s, &self.u_um);
        let unit = || std::iter::repeat_n(1usize, n);
        for (entity, strips) in &self.outlines {
            rec.log_static(
                entity.as_str(),
                &LineStrips2D::update_fields()
                    .with_radii([0.4])
                    .with_colors([outline_color(entity)]),
            )?;
            rec.send_columns(
                entity.as_str(),
                times(),
                LineStrips2D::new(strips.clone()).columns(unit())?,
            )?;
        }
        rec.log_static(
            "rig/disc",
            &Ellipses2D::update_fields().with_colors([Color::from_rgb(240, 200, 40)]),
        )?;
        let discs = Ellipses2D::from_centers_and_half_sizes(
            self.disc.clone(),
            vec![(radius_mm, radius_mm); n],
        );
        rec.send_columns("rig/disc", times(), discs.columns(unit())?)?;
        rec.log_static(
            "rig/carriage",
            &Points2D::update_fields()
                .with_radii([2.0])
                .with_colors([Color::from_rgb(0, 0, 0)]),
        )?;
        rec.send_columns(
            "rig/carriage",
            times(),
            Points2D::new(self.carriage.clone()).columns(unit())?,
        )?;
        self.send_contacts(rec, &times)?;
        rec.log_static(
            "rig/pull",
            &Arrows2D::update_fields()
                .with_colors([Color::from_rgb(0, 160, 0)])
                .with_labels(["pull"]),
        )?;
        let arrows = Arrows2D::from_vectors(vec![pull; n]).with_origins(self.carriage.clone());
        rec.send_columns("rig/pull", times(), arrows.columns(unit())?)?;
        self.send_plots(rec, &times)
    }

    /// The contact points and their force arrows: a varying number per sample.
    fn send_contacts(
        &self,
        rec: &RecordingStream,
        times: &dyn Fn() -> [TimeColumn; 2],
    ) -> RecordingStreamResult<()> {
        let counts = self.contact_counts.iter().copied();
        rec.log_static(
            "rig/contacts",
            &Points2D::update_fields()
                .with_radii([1.5])
                .with_colors([Color::from_rgb(255, 0, 0)]),
        )?;
        let points = Points2D::new(self.contact_points.clone());
        rec.send_columns("rig/contacts", times(), points.columns(counts.clone())?)?;
        rec.log_static(
            "rig/contact_forces",
            &Arrows2D::update_fields().with_colors([Color::from_rgb(255, 120, 0)]),
        )?;
        let arrows = Arrows2D::from_vectors(self.contact_arrows.clone())
            .with_origins(self.contact_points.clone());
        rec.send_columns("rig/contact_forces", times(), arrows.columns(counts)?)
    }

    /// The plots: load cell, static model, each phalanx's contact force, the cable tensions and
    /// the spring torques.
    fn send_plots(
        &self,
        rec: &RecordingStream,
        times: &dyn Fn() -> [TimeColumn; 2],
    ) -> RecordingStreamResult<()> {
        let scalars = |v: &[f64]| Scalars::new(v.iter().copied()).columns_of_unit_batches();
        rec.send_columns("plots/force/rig", times(), scalars(&self.force_rig)?)?;
        let static_times = Self::times(&self.static_t_s, &self.static_u_um);
        rec.send_columns(
            "plots/force/static",
            static_times,
            scalars(&self.force_static)?,
        )?;
        for (entity, values) in self.phalanx_forces.iter().chain(&self.drive) {
            rec.send_columns(entity.as_str(), times(), scalars(values)?)?;
        }
        Ok(())
    }
}
