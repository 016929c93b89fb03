//! The scenario file's raw form as TOML gives it (with spans), and its validation: one check per
//! section, every problem collected with its line, column, key, value and rule.

use super::accelerate_spec::RawAccelerate;
use super::hand::{Actuation, Hand, MAX_PHALANGES};
use super::rig_spec::{ContactModel, RigSetup, RigSpec, MAX_FRICTION_COEFFICIENT};
use super::scenario::{AnalysisSpec, Problem, PullSpec};
use serde::de::IntoDeserializer;
use serde::Deserialize;
use std::ops::Range;
use toml::Spanned;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawScenario {
    pub(super) name: Spanned<String>,
    pub(super) hand: RawHand,
    pub(super) object: RawObject,
    pub(super) pull: RawPull,
    #[serde(default)]
    pub(super) analysis: RawAnalysis,
    #[serde(default)]
    pub(super) rig: RawRig,
    #[serde(default)]
    pub(super) accelerate: RawAccelerate,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawRig {
    contact_model: Option<Spanned<String>>,
    time_step_ms: Option<Spanned<f64>>,
    substeps: Option<Spanned<i64>>,
    pgs_iterations: Option<Spanned<i64>>,
    sample_rate_hz: Option<Spanned<f64>>,
    contact_frequency_hz: Option<Spanned<f64>>,
    phalanx_damping_per_s: Option<Spanned<f64>>,
    density_kg_per_m3: Option<Spanned<f64>>,
    depth_mm: Option<Spanned<f64>>,
    friction_coefficient: Option<Spanned<f64>>,
    palm_friction_coefficient: Option<Spanned<f64>>,
    setup: Option<Spanned<String>>,
    load_cell_stiffness_n_per_mm: Option<Spanned<f64>>,
    finger_collisions: Option<bool>,
}

/// A list of number lists with their spans (`joint_limits_deg = [[min, max], ...]`).
type SpannedPairs = Spanned<Vec<Spanned<Vec<Spanned<f64>>>>>;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawHand {
    half_palm_width_mm: Spanned<f64>,
    thickness_mm: Spanned<f64>,
    cable_tension_n: Spanned<f64>,
    phalanx_lengths_mm: Spanned<Vec<Spanned<f64>>>,
    pulley_radii_mm: Spanned<Vec<Spanned<f64>>>,
    joint_stiffness_nmm_per_rad: Option<Spanned<Vec<Spanned<f64>>>>,
    joint_rest_angles_deg: Option<Spanned<Vec<Spanned<f64>>>>,
    joint_limits_deg: Option<SpannedPairs>,
    actuation: Option<Spanned<String>>,
    cable_stiffness_n_per_mm: Option<Spanned<f64>>,
    fingertip_corner: Option<bool>,
    finite_phalanges: Option<bool>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawObject {
    radius_mm: Spanned<f64>,
    pub(super) mass_g: Option<Spanned<f64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawPull {
    directions_deg: Spanned<Vec<Spanned<f64>>>,
    speed_mm_per_s: Spanned<f64>,
    max_travel_mm: Option<Spanned<f64>>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawAnalysis {
    radius_step_mm: Option<Spanned<f64>>,
    sample_step_mm: Option<Spanned<f64>>,
    weakest_step_deg: Option<Spanned<f64>>,
}

/// 1-based line and column of a byte offset.
fn line_col(src: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(src.len());
    let before = &src[..offset];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

/// The dotted key written on the line holding `offset` (the table header before it, plus the
/// key before `=`), for errors whose message does not name it.
fn key_at(src: &str, offset: usize) -> String {
    let offset = offset.min(src.len());
    let line_start = src[..offset].rfind('\n').map_or(0, |i| i + 1);
    let line_end = src[offset..].find('\n').map_or(src.len(), |i| offset + i);
    let line = &src[line_start..line_end];
    let table = src[..line_start]
        .lines()
        .rev()
        .map(str::trim)
        .find(|l| l.starts_with('[') && !l.starts_with("[["))
        .map(|l| l.trim_matches(|c| c == '[' || c == ']').trim().to_string());
    let trimmed = line.trim();
    if trimmed.starts_with('[') {
        return trimmed
            .trim_matches(|c| c == '[' || c == ']')
            .trim()
            .to_string();
    }
    let key = line.split('=').next().unwrap_or("").trim().to_string();
    match table {
        Some(t) if !key.is_empty() => format!("{t}.{key}"),
        Some(t) => t,
        None => key,
    }
}

pub(super) struct Checker<'a> {
    src: &'a str,
    pub(super) problems: Vec<Problem>,
}

impl<'a> Checker<'a> {
    /// A checker of `src` with no problems yet.
    pub(super) fn new(src: &'a str) -> Checker<'a> {
        Checker {
            src,
            problems: Vec::new(),
        }
    }
}

impl Checker<'_> {
    pub(super) fn push(&mut self, span: Range<usize>, key: &str, rule: impl Into<String>) {
        self.problems.push(problem_at(self.src, span, key, rule));
    }

    /// A finite, strictly positive number no larger than a physical bound for its unit.
    pub(super) fn positive(&mut self, v: &Spanned<f64>, key: &str) -> f64 {
        let x = *v.get_ref();
        let max = max_for(key);
        if !x.is_finite() {
            self.push(v.span(), key, "must be a finite number");
        } else if x <= 0.0 {
            self.push(v.span(), key, "must be greater than zero");
        } else if x > max {
            self.push(
                v.span(),
                key,
                format!("must be at most {max:e} (a bound for its unit)"),
            );
        }
        x
    }

    fn positive_list(&mut self, v: &Spanned<Vec<Spanned<f64>>>, key: &str) -> Vec<f64> {
        if v.get_ref().is_empty() {
            self.push(v.span(), key, "must list at least one phalanx (N >= 1)");
        }
        v.get_ref()
            .iter()
            .enumerate()
            .map(|(i, x)| self.positive(x, &format!("{key}[{i}]")))
            .collect()
    }
}

/// Upper bounds that keep every computation finite: 100 m for lengths, 1 MN for forces.
fn max_for(key: &str) -> f64 {
    let unit = key.split('[').next().unwrap_or(key);
    if unit.ends_with("_mm") {
        1e5
    } else if unit.ends_with("_n") {
        1e6
    } else if unit.ends_with("_mm_per_s") {
        1e4
    } else if unit.ends_with("_hz") {
        1e7
    } else {
        1e9
    }
}

/// A problem at byte range `span` of `src`: its line, column and the value written there.
pub fn problem_at(src: &str, span: Range<usize>, key: &str, rule: impl Into<String>) -> Problem {
    let (line, column) = line_col(src, span.start);
    let value = src.get(span).unwrap_or("").trim().to_string();
    Problem {
        line,
        column,
        key: key.to_string(),
        value,
        rule: rule.into(),
    }
}

/// The one problem of TOML text that is not TOML or does not have its format's keys and types
/// (a scenario's or a sweep's).
pub fn syntax_problem(text: &str, e: &toml::de::Error) -> Problem {
    let span = e.span().unwrap_or(0..0);
    let (line, column) = line_col(text, span.start);
    let msg = e.message().trim().to_string();
    let missing = msg.starts_with("missing field");
    let key = match msg.split('`').nth(1) {
        Some(k) if missing => {
            // The span is the table that lacks the key: its header, or the document.
            let line = text[span.start.min(text.len())..]
                .lines()
                .next()
                .unwrap_or("");
            let t = line.trim();
            if t.starts_with('[') && !t.starts_with("[[") {
                format!("{}.{k}", t.trim_matches(|c| c == '[' || c == ']').trim())
            } else {
                k.to_string()
            }
        }
        _ => key_at(text, span.start),
    };
    let value = if missing {
        String::new()
    } else {
        text.get(span)
            .unwrap_or("")
            .trim()
            .chars()
            .take(60)
            .collect()
    };
    Problem {
        line,
        column,
        key,
        value,
        rule: msg,
    }
}

const MM: f64 = 1e-3;

impl Checker<'_> {
    /// `name`: a file-name-safe word.
    pub(super) fn name(&mut self, raw: &Spanned<String>) -> String {
        let name = raw.get_ref().clone();
        let safe = |c: char| c.is_ascii_alphanumeric() || c == '_' || c == '-' || c == '.';
        if name.is_empty() || !name.chars().all(safe) {
            self.push(
                raw.span(),
                "name",
                "must be a non-empty file-name-safe word (letters, digits, _ - .)",
            );
        }
        name
    }

    /// `[hand]`: positive lengths, one radius per phalanx, at most [`MAX_PHALANGES`] (8) phalanges.
    pub(super) fn hand(&mut self, h: &RawHand) -> Hand {
        let b = self.positive(&h.half_palm_width_mm, "hand.half_palm_width_mm");
        let t = self.positive(&h.thickness_mm, "hand.thickness_mm");
        let fa = self.positive(&h.cable_tension_n, "hand.cable_tension_n");
        let lengths = self.positive_list(&h.phalanx_lengths_mm, "hand.phalanx_lengths_mm");
        let radii = self.positive_list(&h.pulley_radii_mm, "hand.pulley_radii_mm");
        if lengths.len() > MAX_PHALANGES {
            self.push(
                h.phalanx_lengths_mm.span(),
                "hand.phalanx_lengths_mm",
                format!(
                    "has {} phalanges; at most {MAX_PHALANGES} are supported",
                    lengths.len()
                ),
            );
        }
        if radii.len() != lengths.len() {
            self.push(
                h.pulley_radii_mm.span(),
                "hand.pulley_radii_mm",
                format!(
                    "must have one radius per phalanx: {} radii for {} phalanges in hand.phalanx_lengths_mm",
                    radii.len(),
                    lengths.len()
                ),
            );
        }
        let mut hand = Hand::new(
            b * MM,
            t * MM,
            fa,
            lengths.iter().map(|l| l * MM).collect(),
            radii.iter().map(|r| r * MM).collect(),
        );
        if lengths.len() <= MAX_PHALANGES {
            self.joints(h, &mut hand);
        }
        hand.actuation = self.actuation(h);
        hand.fingertip_corner = h.fingertip_corner.unwrap_or(false);
        hand.finite_phalanges = h.finite_phalanges.unwrap_or(false);
        hand
    }

    /// A per-joint list, if given, with one finite entry per phalanx.
    fn per_joint(
        &mut self,
        v: &Option<Spanned<Vec<Spanned<f64>>>>,
        key: &str,
        n: usize,
    ) -> Option<Vec<f64>> {
        let v = v.as_ref()?;
        if v.get_ref().len() != n {
            self.push(
                v.span(),
                key,
                format!(
                    "must have one value per joint: {} values for {n} phalanges in hand.phalanx_lengths_mm",
                    v.get_ref().len()
                ),
            );
            return None;
        }
        let mut out = Vec::with_capacity(n);
        for (i, x) in v.get_ref().iter().enumerate() {
            if !x.get_ref().is_finite() {
                self.push(x.span(), &format!("{key}[{i}]"), "must be a finite number");
                return None;
            }
            out.push(*x.get_ref());
        }
        Some(out)
    }

    /// `[hand]` joints: stops as [min, max] pairs with min < max inside (−180°, 180°), springs
    /// with a stiffness ≥ 0 and a rest angle between the stops.
    fn joints(&mut self, h: &RawHand, hand: &mut Hand) {
        let n = hand.phalanges();
        if let Some(limits) = &h.joint_limits_deg {
            self.limits(limits, hand);
        }
        let stiff_key = "hand.joint_stiffness_nmm_per_rad";
        if let Some(k) = self.per_joint(&h.joint_stiffness_nmm_per_rad, stiff_key, n) {
            for (j, kj) in k.into_iter().enumerate() {
                if kj < 0.0 {
                    let span = h.joint_stiffness_nmm_per_rad.as_ref().unwrap().get_ref()[j].span();
                    let key = format!("{stiff_key}[{j}]");
                    self.push(span, &key, "must be >= 0: a negative stiffness pushes the joint away from its rest angle");
                }
                // N·mm/rad to N·m/rad.
                hand.joints[j].stiffness_nm_per_rad = kj * MM;
            }
        }
        let rest_key = "hand.joint_rest_angles_deg";
        if let Some(rest) = self.per_joint(&h.joint_rest_angles_deg, rest_key, n) {
            for (j, deg) in rest.into_iter().enumerate() {
                let joint = &mut hand.joints[j];
                joint.rest_angle_rad = deg.to_radians();
                if joint.rest_angle_rad < joint.min_rad || joint.rest_angle_rad > joint.max_rad {
                    let span = h.joint_rest_angles_deg.as_ref().unwrap().get_ref()[j].span();
                    self.push(
                        span,
                        &format!("{rest_key}[{j}]"),
                        format!(
                            "must lie between joint {}'s stops [{:.3}, {:.3}] degrees (hand.joint_limits_deg)",
                            j + 1,
                            joint.min_rad.to_degrees(),
                            joint.max_rad.to_degrees()
                        ),
                    );
                }
            }
        }
    }

    /// `joint_limits_deg = [[min, max], ...]`: one pair per joint, min < max, inside (−180°, 180°).
    fn limits(&mut self, limits: &SpannedPairs, hand: &mut Hand) {
        let key = "hand.joint_limits_deg";
        let n = hand.phalanges();
        if limits.get_ref().len() != n {
            self.push(
                limits.span(),
                key,
                format!(
                    "must have one [min, max] pair per joint: {} pairs for {n} phalanges in hand.phalanx_lengths_mm",
                    limits.get_ref().len()
                ),
            );
            return;
        }
        for (j, pair) in limits.get_ref().iter().enumerate() {
            let k = format!("{key}[{j}]");
            let v: Vec<f64> = pair.get_ref().iter().map(|x| *x.get_ref()).collect();
            if v.len() != 2 {
                self.push(pair.span(), &k, "must be a pair [min, max] in degrees");
            } else if !v.iter().all(|x| x.is_finite() && x.abs() < 180.0) {
                self.push(
                    pair.span(),
                    &k,
                    "must be finite angles strictly between -180 and 180 degrees",
                );
            } else if v[0] >= v[1] {
                self.push(
                    pair.span(),
                    &k,
                    format!("min must be less than max: {} >= {} degrees", v[0], v[1]),
                );
            } else {
                hand.joints[j].min_rad = v[0].to_radians();
                hand.joints[j].max_rad = v[1].to_radians();
            }
        }
    }

    /// `actuation`: one of the three, with `cable_stiffness_n_per_mm` for (and only for) the
    /// elastic cable.
    fn actuation(&mut self, h: &RawHand) -> Actuation {
        let stiffness_key = "hand.cable_stiffness_n_per_mm";
        let kind = h.actuation.as_ref().map(|a| a.get_ref().as_str());
        let act = match kind {
            None | Some("constant_tension") => Actuation::ConstantTension,
            Some("locked") => Actuation::Locked,
            Some("elastic_cable") => match &h.cable_stiffness_n_per_mm {
                Some(k) => Actuation::ElasticCable {
                    // N/mm to N/m.
                    stiffness_n_per_m: self.positive(k, stiffness_key) / MM,
                },
                None => {
                    let span = h.actuation.as_ref().unwrap().span();
                    self.push(span, stiffness_key, "is required with actuation = \"elastic_cable\" (the cable's stiffness, N/mm)");
                    Actuation::ConstantTension
                }
            },
            Some(_) => {
                let a = h.actuation.as_ref().unwrap();
                self.push(
                    a.span(),
                    "hand.actuation",
                    "must be one of \"constant_tension\", \"elastic_cable\", \"locked\"",
                );
                Actuation::ConstantTension
            }
        };
        if let (Some(k), false) = (&h.cable_stiffness_n_per_mm, kind == Some("elastic_cable")) {
            self.push(
                k.span(),
                stiffness_key,
                "is used only with actuation = \"elastic_cable\"",
            );
        }
        act
    }

    /// `[object]`: a positive radius the hand can span (Eq. 1), and fingers that reach it.
    pub(super) fn object(&mut self, o: &RawObject, raw_hand: &RawHand, hand: &Hand) -> f64 {
        let r = self.positive(&o.radius_mm, "object.radius_mm");
        let b = hand.half_palm_width_m / MM;
        let finger = hand.finger_length_m() / MM;
        let usable = |x: f64| x.is_finite() && x > 0.0;
        let span = 2.0 * finger + 2.0 * b;
        if usable(r) && usable(finger) && b.is_finite() && std::f64::consts::PI * r > span {
            self.push(
                o.radius_mm.span(),
                "object.radius_mm",
                format!(
                    "the object is larger than the hand can span: half its circumference, π r = {:.1} mm, exceeds the span 2L + 2B = {:.1} mm (Eq. 1)",
                    std::f64::consts::PI * r,
                    span
                ),
            );
        }
        if usable(b) && usable(finger) && b >= finger {
            self.push(
                raw_hand.half_palm_width_mm.span(),
                "hand.half_palm_width_mm",
                format!(
                    "the fingers cannot reach the object at all: B = {b} mm is not less than the finger length L = {finger} mm, so straight fingers do not reach an object between them"
                ),
            );
        }
        r * MM
    }

    /// `[pull]`: directions strictly inside (0°, 180°), a positive speed and travel (default 2L).
    pub(super) fn pull(&mut self, p: &RawPull, finger_length_m: f64) -> PullSpec {
        if p.directions_deg.get_ref().is_empty() {
            self.push(
                p.directions_deg.span(),
                "pull.directions_deg",
                "must list at least one direction",
            );
        }
        let mut dirs = Vec::new();
        for (i, d) in p.directions_deg.get_ref().iter().enumerate() {
            let w = *d.get_ref();
            let key = format!("pull.directions_deg[{i}]");
            if !w.is_finite() {
                self.push(d.span(), &key, "must be a finite number");
            } else if w <= 0.0 || w >= 180.0 {
                self.push(
                    d.span(),
                    &key,
                    "must lie strictly between 0 and 180 degrees (measured from the palm surface)",
                );
            }
            dirs.push(w);
        }
        let speed = self.positive(&p.speed_mm_per_s, "pull.speed_mm_per_s");
        let max_travel_m = match &p.max_travel_mm {
            Some(v) => self.positive(v, "pull.max_travel_mm") * MM,
            None => 2.0 * finger_length_m,
        };
        PullSpec {
            directions_deg: dirs,
            speed_m_per_s: speed * MM,
            max_travel_m,
        }
    }

    /// `[analysis]`: positive grid steps (1 mm, 1 mm, 1° by default), the angle step below 90°.
    pub(super) fn analysis(&mut self, a: &RawAnalysis) -> AnalysisSpec {
        let mut opt = |v: &Option<Spanned<f64>>, key: &str| match v {
            Some(v) => self.positive(v, key),
            None => 1.0,
        };
        let radius_step = opt(&a.radius_step_mm, "analysis.radius_step_mm");
        let sample_step = opt(&a.sample_step_mm, "analysis.sample_step_mm");
        let weakest_step = opt(&a.weakest_step_deg, "analysis.weakest_step_deg");
        if let Some(v) = &a.weakest_step_deg {
            if *v.get_ref() >= 90.0 {
                self.push(
                    v.span(),
                    "analysis.weakest_step_deg",
                    "must be below 90 degrees",
                );
            }
        }
        AnalysisSpec {
            radius_step_m: radius_step * MM,
            sample_step_m: sample_step * MM,
            weakest_step_rad: weakest_step.to_radians(),
        }
    }

    /// `[rig]`: a known contact model, a step of at most 20 ms, 1-64 substeps and iterations, a
    /// DAQ period not shorter than the step, positive physical settings.
    pub(super) fn rig(&mut self, r: &RawRig) -> RigSpec {
        let mut spec = RigSpec::default();
        if let Some(m) = &r.contact_model {
            let parsed: Result<ContactModel, serde::de::value::Error> =
                ContactModel::deserialize(m.get_ref().as_str().into_deserializer());
            match parsed {
                Ok(model) => spec.contact_model = model,
                Err(e) => self.push(
                    m.span(),
                    "rig.contact_model",
                    format!("must be one of the contact models: {e}"),
                ),
            }
        }
        if let Some(v) = &r.time_step_ms {
            let dt = self.positive(v, "rig.time_step_ms");
            if dt.is_finite() && dt > 20.0 {
                self.push(
                    v.span(),
                    "rig.time_step_ms",
                    "must be at most 20 ms: the stiff contacts need a small step",
                );
            }
            spec.time_step_s = Some(dt * 1e-3);
        }
        if let Some(n) = self.count(&r.substeps, "rig.substeps", 64) {
            spec.substeps = Some(n);
        }
        spec.pgs_iterations = self.count(&r.pgs_iterations, "rig.pgs_iterations", 64);
        spec.finger_collisions = r.finger_collisions.unwrap_or(spec.finger_collisions);
        if let Some(v) = &r.sample_rate_hz {
            spec.sample_rate_hz = self.positive(v, "rig.sample_rate_hz");
        }
        self.daq_period(r, &spec);
        if let Some(v) = &r.contact_frequency_hz {
            spec.contact_frequency_hz = self.positive(v, "rig.contact_frequency_hz");
        }
        if let Some(v) = &r.phalanx_damping_per_s {
            let c = *v.get_ref();
            if !c.is_finite() || c < 0.0 {
                self.push(
                    v.span(),
                    "rig.phalanx_damping_per_s",
                    "must be a finite number >= 0",
                );
            }
            spec.phalanx_damping_per_s = c;
        }
        if let Some(v) = &r.density_kg_per_m3 {
            spec.density_kg_per_m3 = self.positive(v, "rig.density_kg_per_m3");
        }
        if let Some(v) = &r.depth_mm {
            spec.depth_m = self.positive(v, "rig.depth_mm") * 1e-3;
        }
        self.friction(r, &mut spec);
        self.setup(r, &mut spec);
        spec
    }

    /// The Coulomb friction coefficients: finite, at least 0, at most
    /// [`MAX_FRICTION_COEFFICIENT`], and only with `contact_model = "coulomb"` (the other models'
    /// object contacts have none).
    fn friction(&mut self, r: &RawRig, spec: &mut RigSpec) {
        let keys = [
            (&r.friction_coefficient, "rig.friction_coefficient"),
            (
                &r.palm_friction_coefficient,
                "rig.palm_friction_coefficient",
            ),
        ];
        for (i, (v, key)) in keys.into_iter().enumerate() {
            let Some(v) = v else { continue };
            let mu = *v.get_ref();
            if !mu.is_finite() || !(0.0..=MAX_FRICTION_COEFFICIENT).contains(&mu) {
                self.push(
                    v.span(),
                    key,
                    format!("must be a friction coefficient from 0 to {MAX_FRICTION_COEFFICIENT}"),
                );
            } else if spec.contact_model != ContactModel::Coulomb {
                self.push(
                    v.span(),
                    key,
                    format!(
                        "is used only with contact_model = \"coulomb\" (this scenario's is \"{}\")",
                        spec.contact_model
                    ),
                );
            }
            match i {
                0 => spec.friction_coefficient = mu,
                _ => spec.palm_friction_coefficient = Some(mu),
            }
        }
    }

    /// `setup`: `two_fingers` or `one_finger`, with `load_cell_stiffness_n_per_mm` (positive)
    /// for, and only for, the one-finger set-up.
    fn setup(&mut self, r: &RawRig, spec: &mut RigSpec) {
        if let Some(m) = &r.setup {
            let parsed: Result<RigSetup, serde::de::value::Error> =
                RigSetup::deserialize(m.get_ref().as_str().into_deserializer());
            match parsed {
                Ok(setup) => spec.setup = setup,
                Err(_) => self.push(
                    m.span(),
                    "rig.setup",
                    "must be one of \"two_fingers\", \"one_finger\"",
                ),
            }
        }
        let key = "rig.load_cell_stiffness_n_per_mm";
        if let Some(v) = &r.load_cell_stiffness_n_per_mm {
            // N/mm to N/m.
            spec.load_cell_stiffness_n_per_m = self.positive(v, key) / MM;
            if !spec.one_finger() {
                self.push(
                    v.span(),
                    key,
                    "is used only with rig.setup = \"one_finger\"",
                );
            }
        }
    }

    /// The one-finger set-up pulls along the symmetry line only: every direction must be 90°.
    pub(super) fn one_finger_directions(&mut self, p: &RawPull, rig: &RigSpec) {
        if !rig.one_finger() {
            return;
        }
        for (i, d) in p.directions_deg.get_ref().iter().enumerate() {
            let w = *d.get_ref();
            if w.is_finite() && w != 90.0 {
                self.push(
                    d.span(),
                    &format!("pull.directions_deg[{i}]"),
                    format!("must be 90 degrees with rig.setup = \"one_finger\": the paper's rig moves the object only along the symmetry line, with no sideways freedom (W = {w} degrees)"),
                );
            }
        }
    }

    /// An optional integer from 1 to `max`.
    fn count(&mut self, v: &Option<Spanned<i64>>, key: &str, max: i64) -> Option<usize> {
        let v = v.as_ref()?;
        let x = *v.get_ref();
        if x < 1 || x > max {
            self.push(v.span(), key, format!("must be an integer from 1 to {max}"));
            None
        } else {
            Some(x as usize)
        }
    }

    /// The DAQ sample period must not be shorter than the time step; the problem names the key
    /// the user wrote (the rate, else the step).
    fn daq_period(&mut self, r: &RawRig, spec: &RigSpec) {
        let hz = spec.sample_rate_hz;
        if !(hz.is_finite() && hz > 0.0 && 1.0 / hz < spec.time_step() * (1.0 - 1e-9)) {
            return;
        }
        let (span, key) = match (&r.sample_rate_hz, &r.time_step_ms) {
            (Some(v), _) => (v.span(), "rig.sample_rate_hz"),
            (None, Some(v)) => (v.span(), "rig.time_step_ms"),
            (None, None) => (0..0, "rig.sample_rate_hz"),
        };
        self.push(
            span,
            key,
            format!(
                "the DAQ sample period {:.3} ms is shorter than the time step {:.3} ms",
                1e3 / hz,
                spec.time_step() * 1e3
            ),
        );
    }
}
