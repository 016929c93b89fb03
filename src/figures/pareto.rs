//! A sweep's figures: the Pareto front (Q_grasp against Q_hold, the dominated designs grey, the
//! front highlighted) and metric maps over two chosen columns (colour = Q_grasp or Q_hold), with
//! the paper's hand (the sweep's base scenario) marked on each.

use super::{axes, e2s, figure_folder, png_and_svg, DrawResult, Figure, FigureError, WIDTH};
use crate::sweep::{Front, SweepTable};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::colors::colormaps::ViridisRGB;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

const FRONT_COLOUR: RGBColor = RGBColor(214, 39, 40);
const PAPER_COLOUR: RGBColor = RGBColor(31, 119, 180);
const NO_VALUE: RGBColor = RGBColor(200, 200, 200);

/// One of the sweep's figures.
enum Plot<'a> {
    Front,
    /// A map of the metric column over the (x, y) columns.
    Map {
        x: &'a str,
        y: &'a str,
        metric: &'a str,
    },
}

/// What a figure is drawn from.
struct Sources<'a> {
    table: &'a SweepTable,
    front: &'a Front,
    title: &'a str,
}

fn column<'a>(t: &'a SweepTable, name: &str) -> Result<&'a [f64], String> {
    t.column(name)
        .map(|i| t.values[i].as_slice())
        .ok_or_else(|| format!("no column `{name}`"))
}

/// Grey dominated designs, the front in red (joined in Q_grasp order when it is the front of
/// Q_grasp and Q_hold alone), the paper's hand in blue.
fn draw_front<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, s: &Sources) -> DrawResult {
    let (g, h) = (column(s.table, "q_grasp")?, column(s.table, "q_hold")?);
    let front: Vec<(f64, f64)> = s.front.rows.iter().map(|&r| (g[r], h[r])).collect();
    let on_front: std::collections::HashSet<usize> = s.front.rows.iter().copied().collect();
    let rest: Vec<(f64, f64)> = (s.front.candidates.iter())
        .filter(|r| !on_front.contains(r))
        .map(|&r| (g[r], h[r]))
        .collect();
    let paper = s
        .front
        .paper
        .as_ref()
        .and_then(|p| Some((p.q_grasp, p.q_hold?)));
    let all = front.iter().chain(&rest).chain(paper.iter()).copied();
    let (x0, x1, y0, y1) = super::bounds(all);
    let title = format!("{}: the Pareto front", s.title);
    let mut chart = axes(
        root,
        &title,
        (x0, x1),
        (y0, y1),
        "Q_grasp (–)",
        "Q_hold (–)",
    )?;
    let grey = BLACK.mix(0.3);
    chart
        .draw_series(rest.iter().map(|&p| Circle::new(p, 3, grey.filled())))
        .map_err(e2s)?
        .label(format!("dominated ({})", rest.len()))
        .legend(move |(x, y)| Circle::new((x + 10, y), 3, grey.filled()));
    if s.front.objectives.len() == 2 {
        let mut line = front.clone();
        line.sort_by(|a, b| a.0.total_cmp(&b.0));
        chart
            .draw_series(LineSeries::new(line, FRONT_COLOUR.stroke_width(1)))
            .map_err(e2s)?;
    }
    let names: Vec<String> = s.front.objectives.iter().map(|o| o.spec()).collect();
    chart
        .draw_series(
            front
                .iter()
                .map(|&p| Circle::new(p, 5, FRONT_COLOUR.filled())),
        )
        .map_err(e2s)?
        .label(format!("front ({}): {}", front.len(), names.join(", ")))
        .legend(|(x, y)| Circle::new((x + 10, y), 5, FRONT_COLOUR.filled()));
    if let Some(p) = paper {
        draw_paper(&mut chart, p, s)?;
    }
    super::finish(root, &mut chart, SeriesLabelPosition::LowerRight)
}

/// The paper's hand: a blue cross labelled with its name.
fn draw_paper<DB: DrawingBackend>(
    chart: &mut super::Chart<'_, DB>,
    p: (f64, f64),
    s: &Sources,
) -> DrawResult {
    let name = s.front.paper.as_ref().map_or("", |p| p.name.as_str());
    chart
        .draw_series(std::iter::once(Cross::new(
            p,
            9,
            PAPER_COLOUR.stroke_width(3),
        )))
        .map_err(e2s)?
        .label(format!("the paper's hand ({name})"))
        .legend(|(x, y)| Cross::new((x + 10, y), 7, PAPER_COLOUR.stroke_width(3)));
    Ok(())
}

/// The best (largest) metric of the ok designs per distinct (x, y) (NaN where none is ok), with
/// the number of designs there.
fn cells(
    s: &Sources,
    x: &str,
    y: &str,
    metric: &str,
) -> Result<Vec<(f64, f64, f64, usize)>, String> {
    let (xs, ys, ms) = (
        column(s.table, x)?,
        column(s.table, y)?,
        column(s.table, metric)?,
    );
    let mut best: BTreeMap<(u64, u64), (f64, f64, f64, usize)> = BTreeMap::new();
    for r in 0..s.table.len() {
        if !(xs[r].is_finite() && ys[r].is_finite()) {
            continue;
        }
        let m = if s.table.ok[r] || metric == "q_grasp" {
            ms[r]
        } else {
            f64::NAN
        };
        let e =
            best.entry((xs[r].to_bits(), ys[r].to_bits()))
                .or_insert((xs[r], ys[r], f64::NAN, 0));
        e.3 += 1;
        if m.is_finite() && (e.2.is_nan() || m > e.2) {
            e.2 = m;
        }
    }
    Ok(best.into_values().collect())
}

/// The edges of the cells around sorted distinct values: midpoints, the ends mirrored.
fn edges(values: &[f64]) -> Vec<f64> {
    if values.len() < 2 {
        let v = values.first().copied().unwrap_or(0.0);
        return vec![v - 0.5, v + 0.5];
    }
    let mut e = vec![values[0] - 0.5 * (values[1] - values[0])];
    e.extend(values.windows(2).map(|w| 0.5 * (w[0] + w[1])));
    let n = values.len();
    e.push(values[n - 1] + 0.5 * (values[n - 1] - values[n - 2]));
    e
}

fn distinct(v: impl Iterator<Item = f64>) -> Vec<f64> {
    let mut d: Vec<f64> = v.collect();
    d.sort_by(f64::total_cmp);
    d.dedup();
    d
}

/// A metric map: each distinct (x, y) a cell coloured by the best metric there (grey without a
/// value), the front's designs ringed, the paper's hand crossed; a colour bar at the right.
fn draw_map<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    s: &Sources,
    (x, y, metric): (&str, &str, &str),
) -> DrawResult {
    let cells = cells(s, x, y, metric)?;
    let (dx, dy) = (
        distinct(cells.iter().map(|c| c.0)),
        distinct(cells.iter().map(|c| c.1)),
    );
    let (ex, ey) = (edges(&dx), edges(&dy));
    let grid = dx.len() * dy.len() <= 4 * cells.len();
    let (lo, hi) = cells
        .iter()
        .filter(|c| c.2.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), c| {
            (lo.min(c.2), hi.max(c.2))
        });
    let (lo, hi) = if lo.is_finite() {
        (lo, hi.max(lo + 1e-12))
    } else {
        (0.0, 1.0)
    };
    let colour = |m: f64| -> RGBColor {
        if m.is_finite() {
            ViridisRGB::get_color_normalized(m, lo, hi)
        } else {
            NO_VALUE
        }
    };
    let (main, bar) = root.split_horizontally(WIDTH - 120);
    let several = cells.iter().any(|c| c.3 > 1);
    let title = format!(
        "{}: {metric}{}",
        s.title,
        if several {
            " (best over the other inputs)"
        } else {
            ""
        }
    );
    let (x_range, y_range) = ((ex[0], ex[ex.len() - 1]), (ey[0], ey[ey.len() - 1]));
    let mut chart = axes(&main, &title, x_range, y_range, x, y)?;
    let index = |v: &[f64], x: f64| v.partition_point(|d| *d < x);
    if grid {
        let rects = cells.iter().map(|c| {
            let (i, j) = (index(&dx, c.0), index(&dy, c.1));
            Rectangle::new(
                [(ex[i], ey[j]), (ex[i + 1], ey[j + 1])],
                colour(c.2).filled(),
            )
        });
        chart.draw_series(rects).map_err(e2s)?;
    } else {
        let dots = cells
            .iter()
            .map(|c| Circle::new((c.0, c.1), 5, colour(c.2).filled()));
        chart.draw_series(dots).map_err(e2s)?;
    }
    chart
        .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
        .map_err(e2s)?
        .label("grey: no grasp of the object")
        .legend(|(x, y)| Rectangle::new([(x, y - 6), (x + 14, y + 6)], NO_VALUE.filled()));
    mark_front_and_paper(&mut chart, s, x, y)?;
    super::finish(&main, &mut chart, SeriesLabelPosition::UpperRight)?;
    colour_bar(&bar, (lo, hi), metric)
}

/// Rings at the front's designs and a cross at the paper's hand on a map over (x, y).
fn mark_front_and_paper<DB: DrawingBackend>(
    chart: &mut super::Chart<'_, DB>,
    s: &Sources,
    x: &str,
    y: &str,
) -> DrawResult {
    let (xs, ys) = (column(s.table, x)?, column(s.table, y)?);
    let ring = BLACK.stroke_width(2);
    chart
        .draw_series(
            s.front
                .rows
                .iter()
                .map(|&r| Circle::new((xs[r], ys[r]), 6, ring)),
        )
        .map_err(e2s)?
        .label("on the front")
        .legend(move |(x, y)| Circle::new((x + 10, y), 6, ring));
    let at = s
        .front
        .paper
        .as_ref()
        .and_then(|p| Some((*p.columns.get(x)?, *p.columns.get(y)?, p.name.clone())));
    if let Some((px, py, name)) = at {
        chart
            .draw_series(std::iter::once(Cross::new(
                (px, py),
                9,
                RED.stroke_width(3),
            )))
            .map_err(e2s)?
            .label(format!("the paper's hand ({name})"))
            .legend(|(x, y)| Cross::new((x + 10, y), 7, RED.stroke_width(3)));
    }
    Ok(())
}

/// A vertical colour bar over [lo, hi] with its axis labelled by the metric.
fn colour_bar<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    (lo, hi): (f64, f64),
    metric: &str,
) -> DrawResult {
    area.fill(&WHITE).map_err(e2s)?;
    let mut chart = ChartBuilder::on(area)
        .margin_top(60)
        .margin_bottom(60)
        .margin_right(10)
        .y_label_area_size(65)
        .build_cartesian_2d(0.0..1.0, lo..hi)
        .map_err(e2s)?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .disable_y_mesh()
        .disable_x_axis()
        .y_desc(metric)
        .label_style(("sans-serif", 14))
        .draw()
        .map_err(e2s)?;
    let n = 64;
    let step = (hi - lo) / n as f64;
    let bands = (0..n).map(|k| {
        let v = lo + step * k as f64;
        let c = ViridisRGB::get_color_normalized(v + 0.5 * step, lo, hi);
        Rectangle::new([(0.0, v), (1.0, v + step)], c.filled())
    });
    chart.draw_series(bands).map_err(e2s)?;
    Ok(())
}

fn draw<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, s: &Sources, p: &Plot) -> DrawResult {
    match p {
        Plot::Front => draw_front(root, s),
        Plot::Map { x, y, metric } => draw_map(root, s, (x, y, metric)),
    }
}

/// One plot of a sweep's sources.
struct SweepPlot<'a>(&'a Sources<'a>, &'a Plot<'a>);

impl Figure for SweepPlot<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult {
        draw(root, self.0, self.1)
    }
}

fn render(out: &Path, stem: &str, s: &Sources, p: &Plot) -> Result<Vec<PathBuf>, FigureError> {
    png_and_svg(out, stem, &SweepPlot(s, p))
}

/// Write the front (`front.png`, `.svg`) and, with `map = Some((x, y))`, the maps of Q_grasp
/// and Q_hold over the columns x and y (`map-q_grasp.*`, `map-q_hold.*`) into `out`; `title`
/// heads each figure. Returns the files written.
pub fn write_pareto_figures(
    table: &SweepTable,
    front: &Front,
    map: Option<(&str, &str)>,
    title: &str,
    out: &Path,
) -> Result<Vec<PathBuf>, FigureError> {
    figure_folder(out)?;
    let s = Sources {
        table,
        front,
        title,
    };
    let mut files = render(out, "front", &s, &Plot::Front)?;
    if let Some((x, y)) = map {
        for metric in ["q_grasp", "q_hold"] {
            let plot = Plot::Map { x, y, metric };
            files.extend(render(out, &format!("map-{metric}"), &s, &plot)?);
        }
    }
    Ok(files)
}
