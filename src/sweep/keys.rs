//! The scenario keys a sweep can vary, and setting them in a scenario's TOML document.
//!
//! A key is written as in the scenario file, dotted, with list elements by their 0-based index:
//! `hand.thickness_mm`, `hand.pulley_radii_mm[1]`, `hand.joint_limits_deg[0][1]` (joint 1's
//! upper stop). Only numeric keys that change the static model's numbers can vary.

use crate::model::Joint;
use toml_edit::{Array, DocumentMut, Item, Value};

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

/// A numeric scenario key a sweep sets.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ScenarioKey {
    table: &'static str,
    name: &'static str,
    shape: Shape,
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
        let Some(&(table, name, shape)) = KEYS.iter().find(|(t, n, _)| path == format!("{t}.{n}"))
        else {
            return Err(format!(
                "is not a numeric key of the scenario format; a sweep can vary {}",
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
                Shape::Scalar => "is a single number: it takes no index".to_string(),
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

    /// The key's value in `doc`, with the scenario format's defaults for absent joint lists.
    pub fn get(&self, doc: &DocumentMut) -> Option<f64> {
        let item = doc.get(self.table)?.as_table_like()?.get(self.name);
        let Some(item) = item else {
            return self.joint.map(|j| default_element(self.name, j, self.end));
        };
        let mut v = item.as_value()?;
        for i in [self.joint, self.end].into_iter().flatten() {
            v = v.as_array()?.get(i)?;
        }
        number(v)
    }

    /// Set the key to `x` in `doc` (a scenario of `phalanges` phalanges), keeping the comments
    /// and layout; absent tables and joint lists are added with their defaults.
    pub fn set(&self, doc: &mut DocumentMut, x: f64, phalanges: usize) {
        let table = doc
            .entry(self.table)
            .or_insert_with(toml_edit::table)
            .as_table_like_mut()
            .expect("a scenario section is a table (the base was validated)");
        let Some(j) = self.joint else {
            match table.get_mut(self.name).and_then(Item::as_value_mut) {
                Some(v) => {
                    let decor = v.decor().clone();
                    *v = Value::from(x);
                    *v.decor_mut() = decor;
                }
                None => {
                    table.insert(self.name, toml_edit::value(x));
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
            .contains("not a numeric key"));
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
            .set(&mut doc, 9.25, 2);
        ScenarioKey::parse("hand.joint_limits_deg[1][0]", 2)
            .unwrap()
            .set(&mut doc, -5.0, 2);
        let text = doc.to_string();
        assert!(text.contains("thickness_mm = 9.25 # t"), "{text}");
        assert!(
            text.contains("joint_limits_deg = [[0.0, 170.0], [-5.0, 170.0]]"),
            "{text}"
        );
        let k = ScenarioKey::parse("hand.joint_stiffness_nmm_per_rad[1]", 2).unwrap();
        assert_eq!(k.get(&doc), Some(0.0));
    }
}
