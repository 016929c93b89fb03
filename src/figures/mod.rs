//! The paper's figures from the static model (and the rig), as PNG and SVG with plotters:
//! Fig. 5 (normalised force vs displacement), Fig. 6 (rig vs static at 90° against Y_obj, with
//! measured curves), Fig. 7 (work field contours with the grasp, the pinch saddle and the
//! trajectories), Fig. 8 (per-phalanx contact forces and their resultant), Fig. 9 (contact-type
//! transition lines with the trajectories), and F_h against W with the weakest direction.
//! The font (DejaVu Sans, Bitstream Vera licence, `DejaVuSans-LICENSE.txt`) is built in so that
//! PNG text renders on a bare machine. [`pareto`]: a sweep's Pareto front and its metric maps.

use crate::curve::{Comparison, Curve, Feature};
use crate::statics::field::{Grid, WorkField, NO_CONTACTS};
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::colors::colormaps::ViridisRGB;
use std::path::{Path, PathBuf};
use std::sync::Once;

pub mod data;
pub mod pareto;

pub use data::{figure_data, FigureData, FigureRequest};
pub use pareto::write_pareto_figures;

/// Why a figure could not be written.
#[derive(Debug, thiserror::Error)]
pub enum FigureError {
    /// plotters could not draw a figure.
    #[error("{path}: {what}")]
    Draw {
        /// The file being drawn.
        path: PathBuf,
        /// What plotters said.
        what: String,
    },
    /// A figure file or its folder could not be written.
    #[error("{path}: {source}")]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// What the system said.
        #[source]
        source: std::io::Error,
    },
    /// The data of a figure could not be computed or read.
    #[error("{0}")]
    Data(String),
}

/// PNG width of every figure (px).
pub const WIDTH: u32 = 1000;
/// PNG height of every figure (px).
pub const HEIGHT: u32 = 700;

static FONT: Once = Once::new();

fn register_font() {
    FONT.call_once(|| {
        let bytes: &'static [u8] = include_bytes!("DejaVuSans.ttf");
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, bytes);
    });
}

/// Ready to draw figures into the folder `out`: the font registered, the folder made.
fn figure_folder(out: &Path) -> Result<(), FigureError> {
    register_font();
    std::fs::create_dir_all(out).map_err(|source| FigureError::Io {
        path: out.to_path_buf(),
        source,
    })
}

const SERIES: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(0, 0, 0),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
];

type DrawResult = Result<(), String>;

fn e2s<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

fn bounds(points: impl Iterator<Item = (f64, f64)>) -> (f64, f64, f64, f64) {
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for (x, y) in points {
        if x.is_finite() && y.is_finite() {
            x0 = x0.min(x);
            x1 = x1.max(x);
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
    }
    if !x0.is_finite() {
        return (0.0, 1.0, 0.0, 1.0);
    }
    let px = 0.03 * (x1 - x0).max(1e-9);
    let py = 0.08 * (y1 - y0).max(1e-9);
    (x0 - px, x1 + px, y0 - py, y1 + py)
}

/// A labelled polyline.
pub type Series = (String, Vec<(f64, f64)>);

type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// A white figure with a title, axes over [x0, x1] × [y0, y1] and their labels.
#[allow(clippy::too_many_arguments)]
fn axes<'a, DB: DrawingBackend>(
    root: &'a DrawingArea<DB, Shift>,
    title: &str,
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
    xlabel: &str,
    ylabel: &str,
) -> Result<Chart<'a, DB>, String> {
    root.fill(&WHITE).map_err(e2s)?;
    let mut chart = ChartBuilder::on(root)
        .caption(title, ("sans-serif", 24))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(65)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(e2s)?;
    chart
        .configure_mesh()
        .x_desc(xlabel)
        .y_desc(ylabel)
        .label_style(("sans-serif", 16))
        .draw()
        .map_err(e2s)?;
    Ok(chart)
}

/// The legend of the labelled series, then the figure is written out.
fn finish<'a, DB: DrawingBackend + 'a>(
    root: &'a DrawingArea<DB, Shift>,
    chart: &mut Chart<'a, DB>,
    position: SeriesLabelPosition,
) -> DrawResult {
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 16))
        .position(position)
        .draw()
        .map_err(e2s)?;
    root.present().map_err(e2s)
}

fn line_chart<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    xlabel: &str,
    ylabel: &str,
    lines: &[Series],
    markers: &[(f64, f64, String)],
) -> DrawResult {
    let (x0, x1, y0, y1) = bounds(lines.iter().flat_map(|(_, p)| p.iter().copied()));
    let mut chart = axes(root, title, (x0, x1), (y0, y1), xlabel, ylabel)?;
    if y0 < 0.0 && y1 > 0.0 {
        chart
            .draw_series(LineSeries::new(vec![(x0, 0.0), (x1, 0.0)], BLACK.mix(0.3)))
            .map_err(e2s)?;
    }
    // Repeated measurements first, in thin black as the paper draws its five (Fig. 6), so that
    // the other curves are drawn over them and keep their colours.
    let (repeats, others): (Vec<&Series>, Vec<&Series>) = lines
        .iter()
        .partition(|(name, _)| name.starts_with("repeat "));
    let styled = repeats
        .into_iter()
        .map(|l| (l, BLACK, 1))
        .chain((others.into_iter().enumerate()).map(|(i, l)| (l, SERIES[i % SERIES.len()], 2)));
    for ((name, pts), color, width) in styled {
        chart
            .draw_series(LineSeries::new(
                pts.iter().copied(),
                color.stroke_width(width),
            ))
            .map_err(e2s)?
            .label(name.as_str())
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(width))
            });
    }
    for (x, y, text) in markers {
        chart
            .draw_series(std::iter::once(Circle::new((*x, *y), 4, BLACK.filled())))
            .map_err(e2s)?;
        if !text.is_empty() {
            chart
                .draw_series(std::iter::once(Text::new(
                    text.clone(),
                    (*x, *y),
                    ("sans-serif", 18),
                )))
                .map_err(e2s)?;
        }
    }
    finish(root, &mut chart, SeriesLabelPosition::UpperRight)
}

/// Contour segments of `field` at `level` (marching squares; NaN cells are skipped).
pub fn contour_segments(field: &WorkField, level: f64) -> Vec<((f64, f64), (f64, f64))> {
    let (xs, ys) = (&field.grid.x_m, &field.grid.y_m);
    let mut out = Vec::new();
    for iy in 0..ys.len().saturating_sub(1) {
        for ix in 0..xs.len().saturating_sub(1) {
            let c = [
                (xs[ix], ys[iy], field.at(ix, iy)),
                (xs[ix + 1], ys[iy], field.at(ix + 1, iy)),
                (xs[ix + 1], ys[iy + 1], field.at(ix + 1, iy + 1)),
                (xs[ix], ys[iy + 1], field.at(ix, iy + 1)),
            ];
            if c.iter().any(|p| !p.2.is_finite()) {
                continue;
            }
            let mut cross = Vec::with_capacity(4);
            for k in 0..4 {
                let (a, b) = (c[k], c[(k + 1) % 4]);
                if (a.2 - level) * (b.2 - level) < 0.0 {
                    let s = (level - a.2) / (b.2 - a.2);
                    cross.push((a.0 + s * (b.0 - a.0), a.1 + s * (b.1 - a.1)));
                }
            }
            if cross.len() >= 2 {
                out.push((cross[0], cross[1]));
            }
            if cross.len() == 4 {
                out.push((cross[2], cross[3]));
            }
        }
    }
    out
}

/// Segments between neighbouring grid cells of different contact types (Fig. 9).
pub fn transition_segments(field: &WorkField) -> Vec<((f64, f64), (f64, f64))> {
    let (xs, ys) = (&field.grid.x_m, &field.grid.y_m);
    let nx = xs.len();
    let k = |ix: usize, iy: usize| field.contacts[iy * nx + ix];
    let mid = |v: &[f64], i: usize| 0.5 * (v[i] + v[i + 1]);
    let mut out = Vec::new();
    for iy in 0..ys.len() {
        for ix in 0..nx {
            if ix + 1 < nx
                && k(ix, iy) != k(ix + 1, iy)
                && k(ix, iy) != NO_CONTACTS
                && k(ix + 1, iy) != NO_CONTACTS
            {
                let x = mid(xs, ix);
                let ya = if iy > 0 { mid(ys, iy - 1) } else { ys[iy] };
                let yb = if iy + 1 < ys.len() {
                    mid(ys, iy)
                } else {
                    ys[iy]
                };
                out.push(((x, ya), (x, yb)));
            }
            if iy + 1 < ys.len()
                && k(ix, iy) != k(ix, iy + 1)
                && k(ix, iy) != NO_CONTACTS
                && k(ix, iy + 1) != NO_CONTACTS
            {
                let y = mid(ys, iy);
                let xa = if ix > 0 { mid(xs, ix - 1) } else { xs[ix] };
                let xb = if ix + 1 < nx { mid(xs, ix) } else { xs[ix] };
                out.push(((xa, y), (xb, y)));
            }
        }
    }
    out
}

/// Fig. 7 (`contours`: the shaded work field with contour lines) or Fig. 9 (the contact-type
/// transition lines), each with the trajectories, the stable grasp and the pinch saddle.
fn field_chart<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    d: &FigureData,
    contours: bool,
) -> DrawResult {
    let f = &d.field;
    let mm = |v: &[f64]| -> (f64, f64) { (v[0] * 1e3, v[v.len() - 1] * 1e3) };
    let mut chart = axes(
        root,
        title,
        mm(&f.grid.x_m),
        mm(&f.grid.y_m),
        "X_obj (mm)",
        "Y_obj (mm)",
    )?;
    if contours {
        shade_work(&mut chart, f)?;
    } else {
        let segs = transition_segments(f);
        draw_segments(&mut chart, segs, BLACK.stroke_width(2))?;
    }
    draw_trajectories_and_grasps(&mut chart, d)?;
    finish(root, &mut chart, SeriesLabelPosition::UpperLeft)
}

/// The work shaded (clipped at its 90th percentile), then 12 contour lines.
fn shade_work<DB: DrawingBackend>(chart: &mut Chart<'_, DB>, f: &WorkField) -> DrawResult {
    let grid: &Grid = &f.grid;
    let mut vals: Vec<f64> = f.work_j.iter().copied().filter(|v| v.is_finite()).collect();
    vals.sort_by(f64::total_cmp);
    let top = vals
        .get(vals.len() * 9 / 10)
        .copied()
        .unwrap_or(1.0)
        .max(1e-12);
    let nx = grid.x_m.len();
    let cells = (0..grid.y_m.len().saturating_sub(1)).flat_map(|iy| {
        (0..nx.saturating_sub(1)).filter_map(move |ix| {
            let w = f.work_j[iy * nx + ix];
            w.is_finite().then(|| {
                let c = ViridisRGB::get_color_normalized((w / top).clamp(0.0, 1.0), 0.0, 1.0);
                Rectangle::new(
                    [
                        (grid.x_m[ix] * 1e3, grid.y_m[iy] * 1e3),
                        (grid.x_m[ix + 1] * 1e3, grid.y_m[iy + 1] * 1e3),
                    ],
                    c.mix(0.55).filled(),
                )
            })
        })
    });
    chart.draw_series(cells).map_err(e2s)?;
    for level in (1..=12).map(|k| top * k as f64 / 12.0) {
        draw_segments(chart, contour_segments(f, level), BLACK.mix(0.6).into())?;
    }
    Ok(())
}

/// Line segments given in m, drawn in mm.
fn draw_segments<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    segs: Vec<((f64, f64), (f64, f64))>,
    style: ShapeStyle,
) -> DrawResult {
    chart
        .draw_series(segs.into_iter().map(|(a, b)| {
            PathElement::new(vec![(a.0 * 1e3, a.1 * 1e3), (b.0 * 1e3, b.1 * 1e3)], style)
        }))
        .map_err(e2s)?;
    Ok(())
}

/// The hold curves' object paths, the stable grasp (×) and the pinch saddle (○).
fn draw_trajectories_and_grasps<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    d: &FigureData,
) -> DrawResult {
    for (i, (name, pts)) in d.trajectories.iter().enumerate() {
        let color = SERIES[i % SERIES.len()];
        chart
            .draw_series(LineSeries::new(pts.iter().copied(), color.stroke_width(3)))
            .map_err(e2s)?
            .label(name.as_str())
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(3))
            });
    }
    let (gx, gy) = d.grasp_mm;
    chart
        .draw_series(std::iter::once(Cross::new(
            (gx, gy),
            7,
            RED.stroke_width(3),
        )))
        .map_err(e2s)?
        .label("stable grasp")
        .legend(|(x, y)| Cross::new((x + 10, y), 6, RED.stroke_width(3)));
    if let Some((sx, sy)) = d.saddle_mm {
        chart
            .draw_series(std::iter::once(Circle::new(
                (sx, sy),
                7,
                RED.stroke_width(3),
            )))
            .map_err(e2s)?
            .label("pinch grasp (saddle)")
            .legend(|(x, y)| Circle::new((x + 10, y), 6, RED.stroke_width(3)));
    }
    Ok(())
}

/// One figure: its file stem and how to draw it.
enum Kind {
    Fig5,
    Fig6,
    Fig7,
    Fig8(usize),
    Joints(usize),
    Fig9,
    FhVsW,
}

fn draw<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, d: &FigureData, k: &Kind) -> DrawResult {
    let name = &d.scenario;
    match k {
        Kind::Fig5 => {
            let markers: Vec<(f64, f64, String)> = d
                .fig5_events
                .iter()
                .map(|&(u, f)| (u, f, String::new()))
                .chain(d.fig5_ends.iter().map(|&(u, f)| (u, f, "*".to_string())))
                .collect();
            line_chart(
                root,
                &format!("Fig. 5 — {name}: required force vs displacement"),
                "displacement u (mm)",
                "disturbing force F L / T_a (–)",
                &d.fig5,
                &markers,
            )
        }
        Kind::Fig6 => line_chart(
            root,
            &format!("Fig. 6 — {name}: pull at 90°, rig vs static"),
            "Y_obj (mm)",
            "disturbing force F (N)",
            &d.fig6,
            &[],
        ),
        Kind::Fig7 => field_chart(
            root,
            &format!("Fig. 7 — {name}: work to displace the object (Eq. 12)"),
            d,
            true,
        ),
        Kind::Fig8(i) => {
            let (title, series) = &d.fig8[*i];
            line_chart(
                root,
                &format!("Fig. 8 — {name}: contact forces, {title}"),
                "displacement u (mm)",
                "force (N)",
                series,
                &[],
            )
        }
        Kind::Joints(i) => {
            let (title, series) = &d.joints[*i];
            line_chart(
                root,
                &format!("{name}: cable and joints, {title}"),
                "displacement u (mm)",
                "tension (N), torque (N·mm)",
                series,
                &[],
            )
        }
        Kind::Fig9 => field_chart(
            root,
            &format!("Fig. 9 — {name}: contact-type transition lines"),
            d,
            false,
        ),
        Kind::FhVsW => {
            let (w, f) = d.weakest;
            line_chart(
                root,
                &format!("{name}: F_h against the pull direction"),
                "W (degrees from the palm)",
                "F_h (N)",
                &d.fh_vs_w,
                &[(w, f, format!(" weakest: {w:.1}°, {f:.3} N"))],
            )
        }
    }
}

/// A figure that draws itself on any plotters backend.
trait Figure {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult;
}

/// Write `fig` as `out/stem.png` and `out/stem.svg`; returns the two files.
fn png_and_svg(out: &Path, stem: &str, fig: &impl Figure) -> Result<Vec<PathBuf>, FigureError> {
    let png = out.join(format!("{stem}.png"));
    let svg = out.join(format!("{stem}.svg"));
    let failed = |path: &Path| {
        let path = path.to_path_buf();
        move |what| FigureError::Draw { path, what }
    };
    {
        let root = BitMapBackend::new(&png, (WIDTH, HEIGHT)).into_drawing_area();
        fig.draw(&root).map_err(failed(&png))?;
    }
    {
        let root = SVGBackend::new(&svg, (WIDTH, HEIGHT)).into_drawing_area();
        fig.draw(&root).map_err(failed(&svg))?;
    }
    Ok(vec![png, svg])
}

/// One of the paper's figures of `FigureData`.
struct Paper<'a>(&'a FigureData, &'a Kind);

impl Figure for Paper<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult {
        draw(root, self.0, self.1)
    }
}

fn render(out: &Path, stem: &str, d: &FigureData, k: &Kind) -> Result<Vec<PathBuf>, FigureError> {
    png_and_svg(out, stem, &Paper(d, k))
}

/// Write every figure of `d` into `out` as PNG and SVG; returns the files written.
pub fn write_figures(d: &FigureData, out: &Path) -> Result<Vec<PathBuf>, FigureError> {
    figure_folder(out)?;
    let s = &d.scenario;
    let mut files = Vec::new();
    files.extend(render(out, &format!("{s}-fig5"), d, &Kind::Fig5)?);
    if !d.fig6.is_empty() {
        files.extend(render(out, &format!("{s}-fig6"), d, &Kind::Fig6)?);
    }
    files.extend(render(out, &format!("{s}-fig7"), d, &Kind::Fig7)?);
    for i in 0..d.fig8.len() {
        let stem = format!("{s}-fig8-{}", d.fig8[i].0.replace([' ', '=', '°'], ""));
        files.extend(render(out, &stem, d, &Kind::Fig8(i))?);
    }
    for i in 0..d.joints.len() {
        let stem = format!("{s}-joints-{}", d.joints[i].0.replace([' ', '=', '°'], ""));
        files.extend(render(out, &stem, d, &Kind::Joints(i))?);
    }
    files.extend(render(out, &format!("{s}-fig9"), d, &Kind::Fig9)?);
    files.extend(render(out, &format!("{s}-fh-vs-w"), d, &Kind::FhVsW)?);
    Ok(files)
}

/// Write a line figure of `lines` (each a named series of (x, y) points) as `out/stem.png` and
/// `out/stem.svg`; returns the files written.
pub fn write_line_figure(
    out: &Path,
    stem: &str,
    title: &str,
    (xlabel, ylabel): (&str, &str),
    lines: &[Series],
) -> Result<Vec<PathBuf>, FigureError> {
    figure_folder(out)?;
    png_and_svg(
        out,
        stem,
        &Lines {
            title,
            xlabel,
            ylabel,
            lines,
        },
    )
}

/// A line chart of named series.
struct Lines<'a> {
    title: &'a str,
    xlabel: &'a str,
    ylabel: &'a str,
    lines: &'a [Series],
}

impl Figure for Lines<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult {
        line_chart(root, self.title, self.xlabel, self.ylabel, self.lines, &[])
    }
}

/// Draw a comparison as PNG (or SVG, by the extension of `path`): both curves, F against u, with
/// each failed check marked at the position it is about and labelled.
pub fn write_comparison_plot(
    reference: &Curve,
    test: &Curve,
    c: &Comparison,
    path: &Path,
) -> Result<(), FigureError> {
    register_font();
    let series = |k: &Curve, name: &str| -> Series {
        let pts = k.points.iter().map(|p| (p.u_m * 1e3, p.force_n)).collect();
        (format!("{name}: {}", k.source), pts)
    };
    let lines = [series(reference, "reference"), series(test, "test")];
    let at = |u_mm: f64| {
        test.force_at(u_mm * 1e-3)
            .or_else(|| reference.force_at(u_mm * 1e-3))
            .unwrap_or(0.0)
    };
    let markers: Vec<(f64, f64, String)> = c
        .checks
        .iter()
        .filter(|k| !k.pass)
        .map(|k| {
            let u = match k.feature {
                Feature::PeakForce => Some(c.test.peak_u_m * 1e3),
                Feature::Rms | Feature::EndReason => None,
                _ => k.test.or(k.reference),
            };
            let u = u.unwrap_or(c.reference.end_u_m * 1e3);
            (u, at(u), format!(" FAIL {}", k.what))
        })
        .collect();
    let title = if c.pass {
        "curves agree".to_string()
    } else {
        format!("curves differ: {} failed checks", markers.len())
    };
    let (x, y) = ("displacement u (mm)", "force F (N)");
    let drawn = if path.extension().is_some_and(|e| e == "svg") {
        let root = SVGBackend::new(path, (WIDTH, HEIGHT)).into_drawing_area();
        line_chart(&root, &title, x, y, &lines, &markers)
    } else {
        let root = BitMapBackend::new(path, (WIDTH, HEIGHT)).into_drawing_area();
        line_chart(&root, &title, x, y, &lines, &markers)
    };
    drawn.map_err(|what| FigureError::Draw {
        path: path.to_path_buf(),
        what,
    })
}
