//! What the figures show, computed from a scenario: the curves, the work field, the grasp and
//! the pinch saddle, the trajectories, the rig's 90° pull and measured curves.

use super::{FigureError, Series};
use crate::model::Scenario;
use crate::progress::{silent, SharedProgress};
use crate::pulltest::{travel_average, REPEAT_SMOOTHING_M};
use crate::record::read_curve_csv;
use crate::rig::{run_pull, NoSink, Perturbation, PullSetup};
use crate::statics::analysis::WEAKEST_ANGLE_TOL_RAD;
use crate::statics::field::{pinch_equilibrium, work_field, Grid, WorkField};
use crate::statics::{
    find_grasp, hold_curve, weakest_direction, weakest_grid_rad, Grasp, HoldCurve, HoldOptions,
    PointKind, StaticModel,
};
use std::path::PathBuf;

/// What to compute for the figures.
#[derive(Clone, Debug)]
pub struct FigureRequest {
    /// Work-field grid columns (Fig. 7, Fig. 9).
    pub field_nx: usize,
    /// Work-field grid rows.
    pub field_ny: usize,
    /// Measured force-displacement curves to overlay on Fig. 6: CSV with `force_n` and either
    /// `y_mm` (object position, as the paper plots) or `u_mm` (displacement from the grasp).
    pub measured: Vec<PathBuf>,
    /// Run the virtual rig at 90° for Fig. 6.
    pub rig: bool,
    /// One-finger set-up: repeats of the rig's measurement drawn on Fig. 6 (black, as the paper
    /// draws its five measurements), seeded perturbations as `handrig pull --repeats`.
    pub repeats: usize,
    /// The repeats' seed.
    pub seed: u64,
    /// Where the work field, the weakest-direction sweep and the rig report progress.
    pub progress: SharedProgress,
}

impl Default for FigureRequest {
    fn default() -> Self {
        FigureRequest {
            field_nx: 200,
            field_ny: 200,
            measured: Vec::new(),
            rig: true,
            repeats: 5,
            seed: 1,
            progress: silent(),
        }
    }
}

/// Everything the figures draw (mm, N).
#[derive(Clone, Debug)]
pub struct FigureData {
    /// The scenario's name, the figures' file-name prefix.
    pub scenario: String,
    /// Fig. 5: F L / T_a against u (mm), one series per direction.
    pub fig5: Vec<Series>,
    /// Fig. 5's contact events (u mm, F L / T_a).
    pub fig5_events: Vec<(f64, f64)>,
    /// Fig. 5's curve ends (the paper's asterisks).
    pub fig5_ends: Vec<(f64, f64)>,
    /// Fig. 6: F (N) against Y_obj (mm): static, rig, measured.
    pub fig6: Vec<Series>,
    /// Figs. 7 and 9: the work field and contact types.
    pub field: WorkField,
    /// The stable grasp (X, Y mm).
    pub grasp_mm: (f64, f64),
    /// The pinch saddle (X, Y mm), if any.
    pub saddle_mm: Option<(f64, f64)>,
    /// The hold curves' own object paths (X, Y in mm), one per direction.
    pub trajectories: Vec<Series>,
    /// Fig. 8 per direction: its title and the per-phalanx and resultant forces against u.
    pub fig8: Vec<(String, Vec<Series>)>,
    /// Per direction, the fingers' own state against u where it is not the paper's: cable
    /// tensions (N) that change, spring torques and stop reactions (N·mm) that are ever
    /// non-zero. Empty for the paper's finger.
    pub joints: Vec<(String, Vec<Series>)>,
    /// Refined F_h (N) against W (degrees).
    pub fh_vs_w: Vec<Series>,
    /// The weakest direction (W degrees, F_h N).
    pub weakest: (f64, f64),
    /// The hold curves drawn, per direction.
    pub curves: Vec<HoldCurve>,
}

fn read_measured(path: &PathBuf, y_grasp_mm: f64) -> Result<Series, FigureError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| FigureError::Data(format!("{}: {e}", path.display())))?;
    let header = text.lines().next().unwrap_or("");
    let has_y = header.split(',').any(|c| c.trim() == "y_mm");
    let source = path.display().to_string();
    let column = if has_y { "y_mm" } else { "u_mm" };
    let c = read_curve_csv(&text, &source, column).map_err(|e| FigureError::Data(e.to_string()))?;
    // Against the object position, as the paper plots it.
    let offset = if has_y { 0.0 } else { y_grasp_mm };
    let pts: Vec<(f64, f64)> = c
        .points
        .iter()
        .map(|p| (offset + p.u_m * 1e3, p.force_n))
        .collect();
    let name = path
        .file_stem()
        .map(|s| format!("measured {}", s.to_string_lossy()))
        .unwrap_or_else(|| "measured".into());
    Ok((name, pts))
}

/// Compute the figures' data for a scenario: per direction (Figs. 5, 8 and the trajectories),
/// the 90° pull (Fig. 6), the work field (Figs. 7, 9), F_h against W.
pub fn figure_data(s: &Scenario, req: &FigureRequest) -> Result<FigureData, FigureError> {
    let model = StaticModel::new(&s.hand, s.object_radius_m);
    let grasp = find_grasp(&model)
        .map_err(|e| FigureError::Data(format!("scenario `{}`: no stable grasp: {e}", s.name)))?;
    let opts = HoldOptions::for_scenario(s);
    let mut d = Directions::default();
    for &deg in &s.pull.directions_deg {
        d.add(s, hold_curve(&model, &grasp, deg.to_radians(), &opts), deg);
    }
    let fig6 = fig6(s, req, &model, &grasp, &opts)?;
    let grid = Grid::for_model(&model, req.field_nx, req.field_ny);
    let field = work_field(&model, &grasp, &grid, &*req.progress);
    let saddle = pinch_equilibrium(&model, &grasp);
    let w = weakest_direction(
        &model,
        &grasp,
        &weakest_grid_rad(&s.analysis),
        WEAKEST_ANGLE_TOL_RAD,
        &opts,
        None, // the figure draws the whole F_h(W): every grid curve to its end
        &*req.progress,
    )
    .ok_or_else(|| FigureError::Data("no directions".into()))?;
    let fh_vs_w = vec![(
        "refined F_h".to_string(),
        w.grid
            .iter()
            .filter_map(|&(a, f)| f.map(|f| (a.to_degrees(), f)))
            .collect(),
    )];
    Ok(FigureData {
        scenario: s.name.clone(),
        fig5: d.fig5,
        fig5_events: d.fig5_events,
        fig5_ends: d.fig5_ends,
        fig6,
        field,
        grasp_mm: (grasp.state.position.x * 1e3, grasp.state.position.y * 1e3),
        saddle_mm: saddle.map(|s| (s.position.x * 1e3, s.position.y * 1e3)),
        trajectories: d.trajectories,
        fig8: d.fig8,
        joints: d.joints,
        fh_vs_w,
        weakest: (w.angle_rad.to_degrees(), w.f_h_refined_n),
        curves: d.curves,
    })
}

/// What the figures show of each direction's hold curve.
#[derive(Default)]
struct Directions {
    fig5: Vec<Series>,
    fig5_events: Vec<(f64, f64)>,
    fig5_ends: Vec<(f64, f64)>,
    trajectories: Vec<Series>,
    fig8: Vec<(String, Vec<Series>)>,
    joints: Vec<(String, Vec<Series>)>,
    curves: Vec<HoldCurve>,
}

impl Directions {
    fn add(&mut self, s: &Scenario, c: HoldCurve, deg: f64) {
        let scale = s.hand.force_scale_n();
        let label = format!("W = {deg}°");
        self.fig5.push((
            label.clone(),
            c.points
                .iter()
                .map(|p| (p.u_m * 1e3, p.force_n / scale))
                .collect(),
        ));
        self.fig5_events
            .extend(c.events.iter().map(|e| (e.u_m * 1e3, e.force_n / scale)));
        if let Some(p) = c.points.last() {
            self.fig5_ends.push((p.u_m * 1e3, p.force_n / scale));
        }
        self.trajectories.push((
            label.clone(),
            c.points
                .iter()
                .map(|p| (p.state.position.x * 1e3, p.state.position.y * 1e3))
                .collect(),
        ));
        self.fig8
            .push((label.clone(), fig8_series(&c, s.hand.phalanges())));
        let joints = joint_series(&c, s.hand.phalanges());
        if !joints.is_empty() {
            self.joints.push((label, joints));
        }
        self.curves.push(c);
    }
}

/// Fig. 8 of one curve: each phalanx's contact force that is ever non-zero, and the resultant.
fn fig8_series(c: &HoldCurve, n: usize) -> Vec<Series> {
    let mut series: Vec<Series> = Vec::new();
    for side in crate::model::Side::BOTH {
        for j in 0..n {
            let pts: Vec<(f64, f64)> = c
                .points
                .iter()
                .map(|p| (p.u_m * 1e3, p.state.finger(side).force[j]))
                .collect();
            if pts.iter().any(|&(_, f)| f > 0.0) {
                series.push((format!("{}{}", side.letter(), j + 1), pts));
            }
        }
    }
    series.push((
        "resultant along the pull (F)".into(),
        c.points.iter().map(|p| (p.u_m * 1e3, p.force_n)).collect(),
    ));
    series
}

/// The fingers' own state along one curve: each cable tension that changes (N), each spring
/// torque and stop reaction that is ever non-zero (N·mm, flexion positive).
fn joint_series(c: &HoldCurve, n: usize) -> Vec<Series> {
    let mut series: Vec<Series> = Vec::new();
    let mut add = |name: String, value: &dyn Fn(&crate::statics::HoldPoint) -> f64, keep: bool| {
        let pts: Vec<(f64, f64)> = c.points.iter().map(|p| (p.u_m * 1e3, value(p))).collect();
        if keep || pts.iter().any(|&(_, v)| v != 0.0) {
            series.push((name, pts));
        }
    };
    for side in crate::model::Side::BOTH {
        let l = side.letter();
        let tension = |p: &crate::statics::HoldPoint| p.state.finger(side).tension_n;
        let t0 = c.points.first().map_or(0.0, tension);
        if c.points.iter().any(|p| tension(p) != t0) {
            add(format!("{l} cable tension (N)"), &tension, true);
        }
        for j in 0..n {
            let spring =
                move |p: &crate::statics::HoldPoint| p.state.finger(side).spring_torque[j] * 1e3;
            add(format!("{l}{} spring (N·mm)", j + 1), &spring, false);
            let stop =
                move |p: &crate::statics::HoldPoint| p.state.finger(side).stop_torque[j] * 1e3;
            add(format!("{l}{} stop (N·mm)", j + 1), &stop, false);
        }
    }
    series
}

/// Fig. 6's repeats of the one-finger rig's measurement, "repeat k" against Y_obj: the
/// perturbations of `handrig pull --repeats` with the same seed.
fn fig6_repeats(
    s: &Scenario,
    req: &FigureRequest,
    grasp: &Grasp,
) -> Result<Vec<Series>, FigureError> {
    let palm_gap_m = grasp.state.position.y - s.object_radius_m - s.hand.thickness_m;
    let mut out = Vec::new();
    for k in 1..=req.repeats {
        let p = Perturbation::draw(req.seed, k, palm_gap_m);
        let mut hand = s.hand.clone();
        hand.cable_tension_n *= p.tension_factor;
        let setup = PullSetup {
            progress: &*req.progress,
            start_offset_m: p.start_offset_m,
            load_cell_noise: Some(p.noise),
            ..PullSetup::new(
                &s.name,
                &hand,
                s.object_radius_m,
                &s.pull,
                std::f64::consts::FRAC_PI_2,
            )
        };
        let run =
            run_pull(&setup, &s.rig, &mut NoSink).map_err(|e| FigureError::Data(e.to_string()))?;
        out.push((
            format!("repeat {k} (1 mm average)"),
            quasi_static_average(&run),
        ));
    }
    Ok(out)
}

/// A run's load cell up to its quasi-static end, averaged over [`REPEAT_SMOOTHING_M`] of travel
/// (as a repeat's F_h is read), against Y_obj (mm, N).
fn quasi_static_average(run: &crate::rig::RigRun) -> Vec<(f64, f64)> {
    let end = run.quasi_static_end_m();
    let samples: Vec<_> = run.samples.iter().take_while(|q| q.u_m <= end).collect();
    let pts: Vec<(f64, f64)> = samples.iter().map(|q| (q.u_m, q.force_u_n)).collect();
    let averaged = travel_average(&pts, REPEAT_SMOOTHING_M);
    samples
        .iter()
        .zip(averaged)
        .map(|(q, f)| (q.object.y * 1e3, f))
        .collect()
}

/// Fig. 6: the 90° pull against Y_obj, static, rig and measured.
fn fig6(
    s: &Scenario,
    req: &FigureRequest,
    model: &StaticModel,
    grasp: &Grasp,
    opts: &HoldOptions,
) -> Result<Vec<Series>, FigureError> {
    let mut fig6 = Vec::new();
    let mut c90 = hold_curve(model, grasp, std::f64::consts::FRAC_PI_2, opts);
    if s.rig.one_finger() {
        // The one-finger rig's load cell reads the right finger's share.
        c90 = c90.one_finger_share(s.hand.cable_tension_n);
    }
    fig6.push((
        "static model".to_string(),
        c90.points
            .iter()
            .filter(|p| p.kind != PointKind::End || p.u_m > 0.0)
            .map(|p| (p.state.position.y * 1e3, p.force_n))
            .collect(),
    ));
    if req.rig {
        let setup = PullSetup {
            progress: &*req.progress,
            ..PullSetup::new(
                &s.name,
                &s.hand,
                s.object_radius_m,
                &s.pull,
                std::f64::consts::FRAC_PI_2,
            )
        };
        let run =
            run_pull(&setup, &s.rig, &mut NoSink).map_err(|e| FigureError::Data(e.to_string()))?;
        // The one-finger rig up to its quasi-static end: after the release the load cell's
        // spring rings and the curling finger hits the object, which would swamp the scale.
        let end = match s.rig.one_finger() {
            true => run.quasi_static_end_m(),
            false => f64::INFINITY,
        };
        fig6.push((
            format!("virtual rig ({})", s.rig.contact_model),
            run.samples
                .iter()
                .take_while(|p| p.u_m <= end)
                .map(|p| (p.object.y * 1e3, p.force_u_n))
                .collect(),
        ));
    }
    if req.rig && s.rig.one_finger() {
        fig6.extend(fig6_repeats(s, req, grasp)?);
    }
    let y0 = grasp.state.position.y * 1e3;
    for m in &req.measured {
        fig6.push(read_measured(m, y0)?);
    }
    Ok(fig6)
}
