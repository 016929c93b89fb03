//! The Pareto front of a sweep: the designs that no other design beats on every objective.
//!
//! The objectives are Q_grasp and Q_hold, maximised, plus any stated secondary objective: a
//! numeric column or a sum of them, maximised or minimised (`min:hand.phalanx_lengths_mm`, the
//! total finger length: a list key without an index is the sum of its elements, each from its
//! column when the sweep varies it and from the base scenario otherwise). Designs whose status is
//! not `ok` are excluded and counted. Design a *dominates* b when a is at least as good as b on
//! every objective and better on one; the front is the set of designs no design dominates
//! (designs with equal objectives are all on it). The sweep's base scenario, the paper's hand, is
//! evaluated with the sweep's directions and placed against the front.

use super::table::{ParetoError, SweepTable};
use super::{evaluate_scenario, Input, Sweep};
use crate::model::format_angle;
use std::collections::BTreeMap;

/// Whether an objective is to be made large or small.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Sense {
    /// Larger is better.
    Maximise,
    /// Smaller is better.
    Minimise,
}

/// One term of an objective's sum.
#[derive(Clone, Debug, PartialEq)]
enum Term {
    /// A numeric column of the table.
    Column(String),
    /// A scenario key the sweep does not vary: the base's value.
    Base(String, f64),
}

/// An objective: a column or a sum of columns, and its sense.
#[derive(Clone, Debug, PartialEq)]
pub struct Objective {
    /// As written after the sense, e.g. `q_grasp` or `hand.phalanx_lengths_mm`.
    pub expr: String,
    /// Its name as a column: the column itself, or the sum spelled out (`sum(key)`, `a + b`).
    pub name: String,
    /// Maximise or minimise.
    pub sense: Sense,
    terms: Vec<Term>,
}

impl Objective {
    /// Q_grasp and Q_hold, maximised: the two objectives of every front.
    pub fn primary() -> Vec<Objective> {
        ["q_grasp", "q_hold"]
            .map(|c| Objective {
                expr: c.into(),
                name: c.into(),
                sense: Sense::Maximise,
                terms: vec![Term::Column(c.into())],
            })
            .into()
    }

    /// Parse `max:EXPR` or `min:EXPR` against `table`. EXPR is a numeric column, or a sum
    /// `a+b+...` of them; a scenario list key without an index (`hand.phalanx_lengths_mm`) is the
    /// sum of its elements, and a scenario key the sweep does not vary is the base's value.
    pub fn parse(text: &str, table: &SweepTable) -> Result<Objective, ParetoError> {
        let bad = |why: &str| ParetoError::BadObjective {
            text: text.to_string(),
            why: why.to_string(),
        };
        let (sense, expr) = match text.split_once(':') {
            Some(("max", e)) => (Sense::Maximise, e.trim()),
            Some(("min", e)) => (Sense::Minimise, e.trim()),
            _ => {
                return Err(bad(
                    "write max:COLUMN or min:COLUMN (e.g. min:hand.phalanx_lengths_mm)",
                ))
            }
        };
        if expr.is_empty() {
            return Err(bad("no column after the sense"));
        }
        let mut terms = Vec::new();
        let mut names = Vec::new();
        for part in expr.split('+').map(str::trim) {
            let (t, name) = terms_of(part, table)?;
            terms.extend(t);
            names.push(name);
        }
        Ok(Objective {
            expr: expr.to_string(),
            name: names.join(" + "),
            sense,
            terms,
        })
    }

    /// Its value given the value of each column (`None` when a column has none).
    pub fn value(&self, column: impl Fn(&str) -> Option<f64>) -> Option<f64> {
        let mut sum = 0.0;
        for t in &self.terms {
            sum += match t {
                Term::Column(c) => column(c).filter(|x| x.is_finite())?,
                Term::Base(_, x) => *x,
            };
        }
        Some(sum)
    }

    /// Whether it is one column of the table as it is (not a sum, not a base value).
    pub fn is_column(&self) -> bool {
        matches!(self.terms.as_slice(), [Term::Column(c)] if *c == self.name)
    }

    /// `max:q_grasp`, as given on the command line.
    pub fn spec(&self) -> String {
        let s = match self.sense {
            Sense::Maximise => "max",
            Sense::Minimise => "min",
        };
        format!("{s}:{}", self.expr)
    }
}

/// The terms of one summand: a column, a whole list key, or a base value; and its name.
fn terms_of(part: &str, table: &SweepTable) -> Result<(Vec<Term>, String), ParetoError> {
    if table.column(part).is_some() {
        return Ok((vec![Term::Column(part.into())], part.into()));
    }
    let unknown = || table.unknown("--objective", part);
    if table.label(part).is_some() {
        return Err(unknown());
    }
    let Some(sweep) = &table.sweep else {
        return Err(unknown());
    };
    if !part.contains('[') {
        let n = sweep.base.hand.phalanges();
        let elements: Vec<String> = (0..n).map(|j| format!("{part}[{j}]")).collect();
        if elements.iter().all(|e| sweep.base_value(e).is_some()) {
            let terms = elements.iter().map(|e| term(e, table, sweep)).collect();
            return Ok((terms, format!("sum({part})")));
        }
    }
    match sweep.base_value(part) {
        Some(x) => Ok((vec![Term::Base(part.into(), x)], part.into())),
        None => Err(unknown()),
    }
}

fn term(key: &str, table: &SweepTable, sweep: &Sweep) -> Term {
    match table.column(key) {
        Some(_) => Term::Column(key.into()),
        None => Term::Base(key.into(), sweep.base_value(key).unwrap_or(f64::NAN)),
    }
}

/// Whether `a` dominates `b`, both in the maximising sense: at least as good everywhere and
/// better somewhere.
pub fn dominates(a: &[f64], b: &[f64]) -> bool {
    a.iter().zip(b).all(|(x, y)| x >= y) && a.iter().zip(b).any(|(x, y)| x > y)
}

/// The indices of the non-dominated points (each point in the maximising sense, finite), in
/// descending lexicographic order of their objectives. A dominator of a point comes before it in
/// that order, and a dominated point's dominators include a front member, so one pass against
/// the front found so far suffices: O(n log n + n × front).
pub fn non_dominated(points: &[Vec<f64>]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..points.len()).collect();
    order.sort_by(|&i, &j| {
        let (a, b) = (&points[i], &points[j]);
        let c = a.iter().zip(b).map(|(x, y)| y.total_cmp(x));
        c.fold(std::cmp::Ordering::Equal, |o, n| o.then(n))
            .then(i.cmp(&j))
    });
    let mut front: Vec<usize> = Vec::new();
    for i in order {
        if !front.iter().any(|&f| dominates(&points[f], &points[i])) {
            front.push(i);
        }
    }
    front
}

/// The paper's hand (the sweep's base scenario) against the front.
#[derive(Clone, Debug, serde::Serialize)]
pub struct PaperHand {
    /// The base scenario's name.
    pub name: String,
    /// Its value of each input column (`None` where it has none).
    pub inputs: Vec<(String, Option<Input>)>,
    /// Its value of every numeric column it has: the inputs and the metrics.
    pub columns: BTreeMap<String, f64>,
    /// Its Q_grasp.
    pub q_grasp: f64,
    /// Its Q_hold (`None` without a grasp).
    pub q_hold: Option<f64>,
    /// Its objectives (natural sense; `None` without a grasp).
    pub objectives: Option<Vec<f64>>,
    /// The sweep's design with the same inputs, if there is one.
    pub design_id: Option<u64>,
    /// The ok designs that dominate it.
    pub dominated_by: usize,
    /// The front members that dominate it.
    pub dominated_by_front: usize,
    /// No design dominates it.
    pub on_front: bool,
}

/// A sweep's front and what was left out.
#[derive(Clone, Debug)]
pub struct Front {
    /// The objectives, Q_grasp and Q_hold first.
    pub objectives: Vec<Objective>,
    /// The rows of ok designs with every objective (the candidates).
    pub candidates: Vec<usize>,
    /// The front's rows, by Q_grasp descending.
    pub rows: Vec<usize>,
    /// `values[k][o]`: objective o of front row k (natural sense).
    pub values: Vec<Vec<f64>>,
    /// Designs left out because their status is not `ok`.
    pub excluded_not_ok: u64,
    /// Ok designs left out because an objective has no value.
    pub excluded_no_value: u64,
    /// The paper's hand, when the parts hold their sweep.
    pub paper: Option<PaperHand>,
}

fn maximising(objectives: &[Objective], natural: &[f64]) -> Vec<f64> {
    objectives
        .iter()
        .zip(natural)
        .map(|(o, x)| if o.sense == Sense::Minimise { -x } else { *x })
        .collect()
}

/// The objectives of every row (`None` where one has no value).
fn row_objectives(table: &SweepTable, objectives: &[Objective]) -> Vec<Option<Vec<f64>>> {
    let cols: BTreeMap<&str, usize> = table
        .columns
        .iter()
        .enumerate()
        .map(|(i, c)| (c.as_str(), i))
        .collect();
    (0..table.len())
        .map(|r| {
            objectives
                .iter()
                .map(|o| o.value(|c| cols.get(c).map(|&i| table.values[i][r])))
                .collect()
        })
        .collect()
}

/// The front of `table` over Q_grasp, Q_hold and `secondary`.
pub fn pareto_front(table: &SweepTable, secondary: Vec<Objective>) -> Front {
    let mut objectives = Objective::primary();
    objectives.extend(secondary);
    let all = row_objectives(table, &objectives);
    let (mut candidates, mut points, mut natural) = (Vec::new(), Vec::new(), Vec::new());
    let (mut not_ok, mut no_value) = (0, 0);
    for (r, v) in all.into_iter().enumerate() {
        match (table.ok[r], v) {
            (false, _) => not_ok += 1,
            (true, None) => no_value += 1,
            (true, Some(v)) => {
                candidates.push(r);
                points.push(maximising(&objectives, &v));
                natural.push(v);
            }
        }
    }
    let front = non_dominated(&points);
    // The static model on the base scenario; a panic there (a bug) leaves the hand unplaced.
    let paper = table.sweep.as_ref().and_then(|s| {
        let place = || paper_hand(s, table, &objectives, &points, &front, &candidates);
        std::panic::catch_unwind(std::panic::AssertUnwindSafe(place)).ok()
    });
    Front {
        rows: front.iter().map(|&k| candidates[k]).collect(),
        values: front.iter().map(|&k| natural[k].clone()).collect(),
        candidates,
        objectives,
        excluded_not_ok: not_ok,
        excluded_no_value: no_value,
        paper,
    }
}

/// The base scenario evaluated with the sweep's directions, its inputs and objectives, and the
/// designs that dominate it.
fn paper_hand(
    sweep: &Sweep,
    table: &SweepTable,
    objectives: &[Objective],
    points: &[Vec<f64>],
    front: &[usize],
    candidates: &[usize],
) -> PaperHand {
    let m = evaluate_scenario(&sweep.base, &sweep.directions_deg, sweep.weakest);
    let inputs: Vec<(String, Option<Input>)> = sweep
        .input_columns()
        .into_iter()
        .zip(sweep.base_inputs())
        .collect();
    let mut cols: BTreeMap<String, f64> = inputs
        .iter()
        .filter_map(|(c, x)| Some((c.clone(), x.as_ref()?.as_f64()?)))
        .collect();
    let metrics = [("r_min_mm", m.r_min_mm), ("r_max_mm", m.r_max_mm)];
    cols.extend(
        metrics
            .iter()
            .filter_map(|(c, x)| x.map(|x| (c.to_string(), x))),
    );
    cols.insert("q_grasp".into(), m.q_grasp);
    for (d, f) in sweep.directions_deg.iter().zip(&m.f_h_refined_n) {
        cols.insert(format!("f_h_refined_n_w{}", format_angle(*d)), *f);
    }
    if let Some(q) = m.q_hold {
        cols.insert("q_hold".into(), q);
    }
    if let Some(w) = m.weakest {
        let values = [w.angle_deg, w.f_h_refined_n, w.q_hold];
        for (c, x) in super::output::WEAKEST_COLUMNS.iter().zip(values) {
            cols.insert(c.to_string(), x);
        }
    }
    let grasps = m.no_grasp.is_none();
    let natural: Option<Vec<f64>> = grasps
        .then(|| {
            objectives
                .iter()
                .map(|o| o.value(|c| cols.get(c).copied()))
                .collect()
        })
        .flatten();
    let me = natural.as_ref().map(|v| maximising(objectives, v));
    let beats = |k: &usize| me.as_ref().is_none_or(|p| dominates(&points[*k], p));
    let dominated_by = (0..points.len()).filter(beats).count();
    PaperHand {
        name: sweep.base.name.clone(),
        design_id: same_design(table, &inputs, candidates),
        q_grasp: m.q_grasp,
        q_hold: m.q_hold,
        dominated_by,
        dominated_by_front: front.iter().filter(|k| beats(k)).count(),
        on_front: me.is_some() && dominated_by == 0,
        objectives: natural,
        inputs,
        columns: cols,
    }
}

/// The ok design whose inputs equal `inputs` (numbers to 1e-9 relative, names and flags
/// exactly), if any.
fn same_design(
    table: &SweepTable,
    inputs: &[(String, Option<Input>)],
    candidates: &[usize],
) -> Option<u64> {
    let near = |a: f64, b: f64| (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0);
    let matches = |r: usize| {
        inputs
            .iter()
            .all(|(c, x)| match (x, table.column(c), table.label(c)) {
                (Some(Input::Number(x)), Some(i), _) => near(table.values[i][r], *x),
                (Some(x @ (Input::Text(_) | Input::Bool(_))), _, Some(l)) => {
                    l.values.text(r) == Some(x.to_string())
                }
                _ => false,
            })
    };
    candidates
        .iter()
        .find(|&&r| matches(r))
        .map(|&r| table.design_id[r])
}

impl Front {
    /// Where the paper's hand lies relative to the front, in one sentence.
    pub fn paper_statement(&self) -> Option<String> {
        let p = self.paper.as_ref()?;
        let design = p
            .design_id
            .map_or(" (not one of the sweep's designs)".to_string(), |id| {
                format!(" (design {id})")
            });
        let Some(q_hold) = p.q_hold.filter(|_| p.objectives.is_some()) else {
            return Some(format!(
                "the paper's hand `{}`{design} has no grasp of the sweep's object",
                p.name
            ));
        };
        let head = format!(
            "the paper's hand `{}`{design}: Q_grasp {:.4}, Q_hold {:.4}",
            p.name, p.q_grasp, q_hold
        );
        let n = self.candidates.len();
        Some(if p.on_front {
            format!("{head}: on the front (no one of the {n} ok designs dominates it)")
        } else {
            format!(
                "{head}: dominated by {} of the {n} ok designs ({} of the {} on the front)",
                p.dominated_by,
                p.dominated_by_front,
                self.rows.len()
            )
        })
    }
}
