//! What the figures show, computed from a scenario: the curves, the work field, the grasp and
//! the pinch saddle, the trajectories, the rig's 90° pull and measured curves.

use super::{FigureError, Series};
use crate::curve::Curve;
use crate::report::{hold_options, weakest_grid_rad};
use crate::rig::pull::PullSetup;
use crate::rig::{run_pull, NoSink};
use crate::scenario::Scenario;
use crate::statics::field::{pinch_equilibrium, work_field, Grid, WorkField};
use crate::statics::grasp::find_grasp;
use crate::statics::hold::{hold_curve, weakest_direction, HoldCurve, PointKind};
use crate::statics::StaticModel;
use std::path::PathBuf;

/// What to compute for the figures.
#[derive(Clone, Debug)]
pub struct FigureRequest {
    /// Work-field grid size (Fig. 7, Fig. 9).
    pub field_nx: usize,
    pub field_ny: usize,
    /// Measured force-displacement curves to overlay on Fig. 6: CSV with `force_n` and either
    /// `y_mm` (object position, as the paper plots) or `u_mm` (displacement from the grasp).
    pub measured: Vec<PathBuf>,
    /// Run the virtual rig at 90° for Fig. 6.
    pub rig: bool,
}

impl Default for FigureRequest {
    fn default() -> Self {
        FigureRequest {
            field_nx: 200,
            field_ny: 200,
            measured: Vec::new(),
            rig: true,
        }
    }
}

/// Everything the figures draw (mm, N).
#[derive(Clone, Debug)]
pub struct FigureData {
    pub scenario: String,
    pub fig5: Vec<Series>,
    pub fig5_events: Vec<(f64, f64)>,
    pub fig5_ends: Vec<(f64, f64)>,
    pub fig6: Vec<Series>,
    pub field: WorkField,
    pub grasp_mm: (f64, f64),
    pub saddle_mm: Option<(f64, f64)>,
    /// The hold curves' own object paths (X, Y in mm), one per direction.
    pub trajectories: Vec<Series>,
    pub fig8: Vec<(String, Vec<Series>)>,
    pub fh_vs_w: Vec<Series>,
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
    let c =
        Curve::from_csv(&text, &source, column).map_err(|e| FigureError::Data(e.to_string()))?;
    // Against the object position, as the paper plots it.
    let offset = if has_y { 0.0 } else { y_grasp_mm };
    let pts: Vec<(f64, f64)> = c
        .points
        .iter()
        .map(|p| (offset + p.u_mm, p.force_n))
        .collect();
    let name = path
        .file_stem()
        .map(|s| format!("measured {}", s.to_string_lossy()))
        .unwrap_or_else(|| "measured".into());
    Ok((name, pts))
}

/// Compute the figures' data for a scenario.
pub fn figure_data(s: &Scenario, req: &FigureRequest) -> Result<FigureData, FigureError> {
    let model = StaticModel::new(&s.hand, s.object_radius_m);
    let grasp = find_grasp(&model)
        .map_err(|e| FigureError::Data(format!("scenario `{}`: no stable grasp: {e}", s.name)))?;
    let opts = hold_options(s);
    let scale = s.hand.force_scale_n();
    let mut fig5 = Vec::new();
    let mut fig5_events = Vec::new();
    let mut fig5_ends = Vec::new();
    let mut trajectories = Vec::new();
    let mut fig8 = Vec::new();
    let mut curves = Vec::new();
    let n = s.hand.phalanges();
    for &deg in &s.pull.directions_deg {
        let c = hold_curve(&model, &grasp, deg.to_radians(), &opts);
        let label = format!("W = {deg}°");
        fig5.push((
            label.clone(),
            c.points
                .iter()
                .map(|p| (p.u_m * 1e3, p.force_n / scale))
                .collect(),
        ));
        fig5_events.extend(c.events.iter().map(|e| (e.u_m * 1e3, e.force_n / scale)));
        if let Some(p) = c.points.last() {
            fig5_ends.push((p.u_m * 1e3, p.force_n / scale));
        }
        trajectories.push((
            label.clone(),
            c.points
                .iter()
                .map(|p| (p.state.position.x * 1e3, p.state.position.y * 1e3))
                .collect(),
        ));
        let mut series: Vec<Series> = Vec::new();
        for (side, name) in [(0usize, "L"), (1, "R")] {
            for j in 0..n {
                let pts: Vec<(f64, f64)> = c
                    .points
                    .iter()
                    .map(|p| {
                        let f = if side == 0 {
                            &p.state.left
                        } else {
                            &p.state.right
                        };
                        (p.u_m * 1e3, f.force[j])
                    })
                    .collect();
                if pts.iter().any(|&(_, f)| f > 0.0) {
                    series.push((format!("{name}{}", j + 1), pts));
                }
            }
        }
        series.push((
            "resultant along the pull (F)".into(),
            c.points.iter().map(|p| (p.u_m * 1e3, p.force_n)).collect(),
        ));
        fig8.push((label, series));
        curves.push(c);
    }
    // Fig. 6: the 90° pull against Y_obj, static, rig and measured.
    let mut fig6 = Vec::new();
    let y0 = grasp.state.position.y * 1e3;
    let c90 = hold_curve(&model, &grasp, std::f64::consts::FRAC_PI_2, &opts);
    fig6.push((
        "static model".to_string(),
        c90.points
            .iter()
            .filter(|p| p.kind != PointKind::End || p.u_m > 0.0)
            .map(|p| (p.state.position.y * 1e3, p.force_n))
            .collect(),
    ));
    if req.rig {
        let setup = PullSetup::for_scenario(s, std::f64::consts::FRAC_PI_2, None);
        let run =
            run_pull(&setup, &s.rig, &mut NoSink).map_err(|e| FigureError::Data(e.to_string()))?;
        fig6.push((
            format!("virtual rig ({})", s.rig.contact_model.as_str()),
            run.samples
                .iter()
                .map(|p| (p.object.y * 1e3, p.force_u_n))
                .collect(),
        ));
    }
    for m in &req.measured {
        fig6.push(read_measured(m, y0)?);
    }
    // Figs. 7 and 9.
    let grid = Grid::for_model(&model, req.field_nx, req.field_ny);
    let field = work_field(&model, &grasp, &grid);
    let saddle = pinch_equilibrium(&model, &grasp);
    // F_h against W.
    let w = weakest_direction(
        &model,
        &grasp,
        &weakest_grid_rad(s),
        1e-4f64.to_radians(),
        &opts,
    )
    .ok_or_else(|| FigureError::Data("no directions".into()))?;
    let fh_vs_w = vec![(
        "refined F_h".to_string(),
        w.grid.iter().map(|&(a, f)| (a.to_degrees(), f)).collect(),
    )];
    Ok(FigureData {
        scenario: s.name.clone(),
        fig5,
        fig5_events,
        fig5_ends,
        fig6,
        field,
        grasp_mm: (grasp.state.position.x * 1e3, grasp.state.position.y * 1e3),
        saddle_mm: saddle.map(|s| (s.position.x * 1e3, s.position.y * 1e3)),
        trajectories,
        fig8,
        fh_vs_w,
        weakest: (w.angle_rad.to_degrees(), w.f_h_refined_n),
        curves,
    })
}
