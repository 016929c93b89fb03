//! The scenario keys a sweep can vary, and setting them in a scenario's TOML document.
//!
//! A key is written as in the scenario file, dotted, with list elements by their 0-based index:
//! `hand.thickness_mm`, `hand.pulley_radii_mm[1]`, `hand.joint_limits_deg[0][1]` (joint 1's
//! upper stop). Only keys that change the static model's numbers can vary: the numeric keys, and
//! two of other types, `hand.actuation` (a name) and `hand.fingertip_corner` (true or false).

use crate::model::Joint;
use toml_edit::{Array, DocumentMut, Item, Value};

/// The value a key takes in a design: a number (in the key's unit), a name or a flag.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
#[serde(untagged)]
pub enum Input {
    /// A number, in the unit the key's name gives (`_mm`, `_deg`, ...).
    Number(f64),
    /// A name, e.g. `hand.actuation = "locked"`.
    Text(String),
    /// A flag, e.g. `hand.fingertip_corner = true`.
    Bool(bool),
}

impl Input {
    /// The number, if it is one.
    pub fn as_f64(&self) -> Option<f64> {
        match self {
            Input::Number(x) => Some(*x),
            _ => None,
        }
    }
}

impl std::fmt::Display for Input {
    /// As in the CSV: a number exactly (`{:?}`), a name as it is, `true` or `false`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Input::Number(x) => write!(f, "{x:?}"),
            Input::Text(t) => f.write_str(t),
            Input::Bool(b) => write!(f, "{b}"),
        }
    }
}

/// What values a key takes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// Numbers.
    Number,
    /// One of these names.
    Text(&'static [&'static str]),
    /// `true` or `false`.
    Bool,
}

impl Kind {
    /// The values allowed, for messages: `a number`, `one of "a", "b"`, `true or false`.
    pub fn allowed(&self) -> String {
        match self {
            Kind::Number => "a number".into(),
            Kind::Text(names) => {
                let n: Vec<String> = names.iter().map(|n| format!("{n:?}")).collect();
                format!("one of {}", n.join(", "))
            }
            Kind::Bool => "true or false".into(),
        }
    }
}

/// The actuations of the scenario format (`hand.actuation`).
pub const ACTUATIONS: [&str; 3] = ["constant_tension", "elastic_cable", "locked"];

/// The keys a sweep can vary that are not numbers: (table, name, kind, the format's default).
const CHOICE_KEYS: [(&str, &str, Kind, &str); 2] = [
    (
        "hand",
        "actuation",
        Kind::Text(&ACTUATIONS),
        "constant_tension",
    ),
    ("hand", "fingertip_corner", Kind::Bool, "false"),
];

/// How a key's value is laid out in the scenario file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Shape {
    /// One number.
    Scalar,
    /// One number per joint (phalanx), `key[j]`.
    PerJoint,
    /// A `[min, max]` pair per joint, `key[j][0]` or `key[j][1]`.
    PerJointPair,
}

/// Every numeric scenario key a sweep can vary: (table, name, shape).
const KEYS: [(&str, &str, Shape); 13] = [
    ("hand", "half_palm_width_mm", Shape::Scalar),
    ("hand", "thickness_mm", Shape::Scalar),
    ("hand", "cable_tension_n", Shape::Scalar),
    ("hand", "cable_stiffness_n_per_mm", Shape::Scalar),
    ("hand", "phalanx_lengths_mm", Shape::PerJoint),
    ("hand", "pulley_radii_mm", Shape::PerJoint),
    ("hand", "joint_stiffness_nmm_per_rad", Shape::PerJoint),
    ("hand", "joint_rest_angles_deg", Shape::PerJoint),
    ("hand", "joint_limits_deg", Shape::PerJointPair),
    ("object", "radius_mm", Shape::Scalar),
    ("pull", "max_travel_mm", Shape::Scalar),
    ("analysis", "radius_step_mm", Shape::Scalar),
    ("analysis", "sample_step_mm", Shape::Scalar),
];

/// Scenario keys that exist but do not change the sweep's numbers, and why.
const NOT_SWEPT: [(&str, &str); 4] = [
    (
        "pull.directions_deg",
        "set the sweep's directions with the top-level `directions_deg`",
    ),
    (
        "pull.speed_mm_per_s",
        "the static model does not depend on the pull speed",
    ),
    (
        "analysis.weakest_step_deg",
        "the sweep does not search the weakest direction yet",
    ),
    (
        "rig",
        "the sweep runs the static model; [rig] keys do not change its numbers",
    ),
];

/// A scenario key a sweep sets.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ScenarioKey {
    table: &'static str,
    name: &'static str,
    shape: Shape,
    kind: Kind,
    /// The joint, for per-joint keys.
    joint: Option<usize>,
    /// 0 (min) or 1 (max), for the stops.
    end: Option<usize>,
}

impl std::fmt::Display for ScenarioKey {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}.{}", self.table, self.name)?;
        if let Some(j) = self.joint {
            write!(f, "[{j}]")?;
        }
        if let Some(e) = self.end {
            write!(f, "[{e}]")?;
        }
        Ok(())
    }
}

/// The keys a sweep can vary, for error messages.
fn known_keys() -> String {
    let names: Vec<String> = KEYS
        .iter()
        .map(|(t, n, s)| match s {
            Shape::Scalar => format!("{t}.{n}"),
            Shape::PerJoint => format!("{t}.{n}[j]"),
            Shape::PerJointPair => format!("{t}.{n}[j][0|1]"),
        })
        .chain(
            CHOICE_KEYS
                .iter()
                .map(|(t, n, k, _)| format!("{t}.{n} ({})", k.allowed())),
        )
        .collect();
    names.join(", ")
}

/// The `[i]` suffixes of a key, as numbers.
fn indices(rest: &str) -> Option<Vec<usize>> {
    let mut out = Vec::new();
    let mut r = rest;
    while !r.is_empty() {
        let inner = r.strip_prefix('[')?;
        let close = inner.find(']')?;
        out.push(inner[..close].trim().parse().ok()?);
        r = &inner[close + 1..];
    }
    Some(out)
}

impl ScenarioKey {
    /// Parse a dotted key for a base hand of `phalanges` phalanges; the error is the rule broken.
    pub fn parse(text: &str, phalanges: usize) -> Result<ScenarioKey, String> {
        let (path, rest) = text.split_at(text.find('[').unwrap_or(text.len()));
        if let Some((_, why)) = NOT_SWEPT
            .iter()
            .find(|(k, _)| path == *k || path.starts_with(&format!("{k}.")))
        {
            return Err(format!("cannot vary in a sweep: {why}"));
        }
        let found = KEYS
            .iter()
            .map(|&(t, n, s)| (t, n, s, Kind::Number))
            .chain(
                CHOICE_KEYS
                    .iter()
                    .map(|&(t, n, k, _)| (t, n, Shape::Scalar, k)),
            )
            .find(|(t, n, _, _)| path == format!("{t}.{n}"));
        let Some((table, name, shape, kind)) = found else {
            return Err(format!(
                "is not a key of the scenario format that a sweep can vary; a sweep can vary {}",
                known_keys()
            ));
        };
        let idx = indices(rest).ok_or("has a malformed index: write key[j] with j = 0, 1, ...")?;
        let wanted = match shape {
            Shape::Scalar => 0,
            Shape::PerJoint => 1,
            Shape::PerJointPair => 2,
        };
        if idx.len() != wanted {
            return Err(match shape {
                Shape::Scalar => "is a single value: it takes no index".to_string(),
                Shape::PerJoint => format!("is a list per joint: name one element, {path}[j]"),
                Shape::PerJointPair => {
                    format!(
                        "is a [min, max] pair per joint: name one, {path}[j][0] or {path}[j][1]"
                    )
                }
            });
        }
        if let Some(&j) = idx.first().filter(|&&j| j >= phalanges) {
            return Err(format!(
                "index {j} is out of range: the base hand has {phalanges} phalanges (0 to {})",
                phalanges - 1
            ));
        }
        if idx.get(1).is_some_and(|&e| e > 1) {
            return Err("the second index is 0 (the lower stop) or 1 (the upper stop)".into());
        }
        Ok(ScenarioKey {
            table,
            name,
            shape,
            kind,
            joint: idx.first().copied(),
            end: idx.get(1).copied(),
        })
    }

    /// The unit of the key, from its name: `mm`, `n`, `deg`, `nmm_per_rad`, `n_per_mm`.
    pub fn unit(&self) -> &'static str {
        ["nmm_per_rad", "n_per_mm", "mm", "n", "deg"]
            .into_iter()
            .find(|u| self.name.ends_with(&format!("_{u}")))
            .unwrap_or("")
    }

    /// Whether this is `hand.cable_stiffness_n_per_mm` (used only with an elastic cable).
    pub fn is_cable_stiffness(&self) -> bool {
        self.name == "cable_stiffness_n_per_mm"
    }

    /// Whether this is `hand.actuation`.
    pub fn is_actuation(&self) -> bool {
        self.name == "actuation"
    }

    /// The values the key takes.
    pub fn kind(&self) -> Kind {
        self.kind
    }

    /// The key's number in `doc`, with the scenario format's defaults for absent joint lists;
    /// `None` for a key that is not a number.
    pub fn get(&self, doc: &DocumentMut) -> Option<f64> {
        self.get_input(doc)?.as_f64()
    }

    /// The key's value in `doc`, with the scenario format's defaults for absent joint lists,
    /// actuation (constant tension) and fingertip corner (false).
    pub fn get_input(&self, doc: &DocumentMut) -> Option<Input> {
        let item = doc.get(self.table)?.as_table_like()?.get(self.name);
        let Some(item) = item else {
            return match self.kind {
                Kind::Number => self
                    .joint
                    .map(|j| Input::Number(default_element(self.name, j, self.end))),
                _ => CHOICE_KEYS
                    .iter()
                    .find(|(_, n, _, _)| *n == self.name)
                    .map(|(_, _, k, d)| match k {
                        Kind::Bool => Input::Bool(*d == "true"),
                        _ => Input::Text(d.to_string()),
                    }),
            };
        };
        let mut v = item.as_value()?;
        for i in [self.joint, self.end].into_iter().flatten() {
            v = v.as_array()?.get(i)?;
        }
        match self.kind {
            Kind::Number => number(v).map(Input::Number),
            Kind::Text(_) => v.as_str().map(|t| Input::Text(t.to_string())),
            Kind::Bool => v.as_bool().map(Input::Bool),
        }
    }

    /// Set the key to `x` in `doc` (a scenario of `phalanges` phalanges), keeping the comments
    /// and layout; absent tables and joint lists are added with their defaults.
    pub fn set(&self, doc: &mut DocumentMut, x: &Input, phalanges: usize) {
        let value = |x: &Input| match x {
            Input::Number(x) => Value::from(*x),
            Input::Text(t) => Value::from(t.as_str()),
            Input::Bool(b) => Value::from(*b),
        };
        let table = doc
            .entry(self.table)
            .or_insert_with(toml_edit::table)
            .as_table_like_mut()
            .expect("a scenario section is a table (the base was validated)");
        let Some(j) = self.joint else {
            match table.get_mut(self.name).and_then(Item::as_value_mut) {
                Some(v) => {
                    let decor = v.decor().clone();
                    *v = value(x);
                    *v.decor_mut() = decor;
                }
                None => {
                    table.insert(self.name, Item::Value(value(x)));
                }
            }
            return;
        };
        if table.get(self.name).is_none() {
            table.insert(self.name, Item::Value(default_list(self, phalanges)));
        }
        let list = table
            .get_mut(self.name)
            .and_then(Item::as_value_mut)
            .and_then(Value::as_array_mut)
            .expect("a per-joint key is a list (the base was validated)");
        let x = value(x);
        match self.end {
            None => {
                list.replace(j, x);
            }
            Some(e) => {
                let pair = list
                    .get_mut(j)
                    .and_then(Value::as_array_mut)
                    .expect("a stop is a [min, max] pair (the base was validated)");
                pair.replace(e, x);
            }
        }
    }
}

/// A TOML number as f64 (integers too).
fn number(v: &Value) -> Option<f64> {
    v.as_float().or_else(|| v.as_integer().map(|i| i as f64))
}

/// The scenario format's default of an absent per-joint value: springs of 0 N·mm/rad relaxed at
/// 0°, the stops of [`Joint::default_for`].
fn default_element(name: &str, j: usize, end: Option<usize>) -> f64 {
    let joint = Joint::default_for(j);
    match (name, end) {
        ("joint_limits_deg", Some(0)) => joint.min_rad.to_degrees(),
        ("joint_limits_deg", Some(_)) => joint.max_rad.to_degrees(),
        _ => 0.0,
    }
}

/// The default list of an absent per-joint key.
fn default_list(key: &ScenarioKey, phalanges: usize) -> Value {
    let mut list = Array::new();
    for j in 0..phalanges {
        match key.shape {
            Shape::PerJointPair => {
                let pair: Array = [Some(0), Some(1)]
                    .into_iter()
                    .map(|e| default_element(key.name, j, e))
                    .collect();
                list.push(pair);
            }
            _ => list.push(default_element(key.name, j, None)),
        }
    }
    Value::Array(list)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_parse_with_their_indices() {
        let k = ScenarioKey::parse("hand.pulley_radii_mm[1]", 2).unwrap();
        assert_eq!(k.to_string(), "hand.pulley_radii_mm[1]");
        assert_eq!(k.unit(), "mm");
        let k = ScenarioKey::parse("hand.joint_limits_deg[0][1]", 2).unwrap();
        assert_eq!(k.to_string(), "hand.joint_limits_deg[0][1]");
        assert!(ScenarioKey::parse("hand.pulley_radii_mm[2]", 2)
            .unwrap_err()
            .contains("out of range"));
        assert!(ScenarioKey::parse("hand.pulley_radii_mm", 2).is_err());
        assert!(ScenarioKey::parse("hand.thickness_mm[0]", 2).is_err());
        assert!(ScenarioKey::parse("hand.finger_colour", 2)
            .unwrap_err()
            .contains("not a key of the scenario format"));
        let k = ScenarioKey::parse("hand.actuation", 2).unwrap();
        assert_eq!(k.kind(), Kind::Text(&ACTUATIONS));
        assert!(ScenarioKey::parse("hand.fingertip_corner[0]", 2).is_err());
        assert!(ScenarioKey::parse("rig.time_step_ms", 2)
            .unwrap_err()
            .contains("[rig]"));
    }

    #[test]
    fn setting_keeps_comments_and_adds_absent_lists() {
        let mut doc: DocumentMut =
            "[hand]\nthickness_mm = 8.5 # t\nphalanx_lengths_mm = [80.0, 80.0]\n"
                .parse()
                .unwrap();
        ScenarioKey::parse("hand.thickness_mm", 2)
            .unwrap()
            .set(&mut doc, &Input::Number(9.25), 2);
        ScenarioKey::parse("hand.joint_limits_deg[1][0]", 2)
            .unwrap()
            .set(&mut doc, &Input::Number(-5.0), 2);
        let corner = ScenarioKey::parse("hand.fingertip_corner", 2).unwrap();
        assert_eq!(corner.get_input(&doc), Some(Input::Bool(false)));
        corner.set(&mut doc, &Input::Bool(true), 2);
        assert_eq!(corner.get_input(&doc), Some(Input::Bool(true)));
        let act = ScenarioKey::parse("hand.actuation", 2).unwrap();
        act.set(&mut doc, &Input::Text("locked".into()), 2);
        let text = doc.to_string();
        assert!(text.contains("thickness_mm = 9.25 # t"), "{text}");
        assert!(text.contains("fingertip_corner = true"), "{text}");
        assert!(text.contains("actuation = \"locked\""), "{text}");
        assert!(
            text.contains("joint_limits_deg = [[0.0, 170.0], [-5.0, 170.0]]"),
            "{text}"
        );
        let k = ScenarioKey::parse("hand.joint_stiffness_nmm_per_rad[1]", 2).unwrap();
        assert_eq!(k.get(&doc), Some(0.0));
    }
}
