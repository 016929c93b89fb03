//! The one contact vocabulary of every stage: which phalanges of which finger touch the object
//! ([`ContactSet`], [`Contacts`], shown as `L12/R12` like the paper), what changes between two of
//! them ([`ContactChange`]: `L1 lost`), and where along a pull a change happens
//! ([`ContactEvent`]). The static model's events, the rig's events and the kinks of a compared
//! curve are all [`ContactEvent`]s.

use crate::math::Vec2;
use serde::ser::SerializeMap;
use serde::{Serialize, Serializer};
use std::fmt;

/// Left or right finger. The right finger is the reference; the left is its mirror (Eq. 4).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Side {
    /// The finger whose proximal joint is at (−B, 0).
    Left,
    /// The finger whose proximal joint is at (+B, 0).
    Right,
}

impl Side {
    /// Both sides, left first: the order of every per-finger array (`[left, right]`).
    pub const BOTH: [Side; 2] = [Side::Left, Side::Right];

    /// 0 for the left finger, 1 for the right: the index into `[left, right]` arrays.
    pub fn index(self) -> usize {
        match self {
            Side::Left => 0,
            Side::Right => 1,
        }
    }

    /// `L` or `R`, as in contact labels.
    pub fn letter(self) -> char {
        match self {
            Side::Left => 'L',
            Side::Right => 'R',
        }
    }

    /// −1 for the left finger, +1 for the right: the mirror of Eq. 4 on x.
    pub fn sign(self) -> f64 {
        match self {
            Side::Left => -1.0,
            Side::Right => 1.0,
        }
    }
}

/// Which phalanges of one finger touch the object (bit j for phalanx j + 1).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ContactSet(pub u32);

impl ContactSet {
    /// The set of the phalanges whose flag is true (index j for phalanx j + 1).
    pub fn from_flags(flags: &[bool]) -> ContactSet {
        ContactSet(
            flags
                .iter()
                .enumerate()
                .filter(|(_, &on)| on)
                .fold(0, |bits, (j, _)| bits | 1 << j),
        )
    }

    /// Whether phalanx `j` (0-based) touches.
    pub fn contains(self, j: usize) -> bool {
        self.0 & (1 << j) != 0
    }

    /// Number of touching phalanges.
    pub fn count(self) -> usize {
        self.0.count_ones() as usize
    }

    /// The 1-based numbers of the touching phalanges of an `n`-phalanx finger, as in the paper
    /// ("12" for both of a two-phalanx finger; comma separated when N ≥ 10).
    pub fn label(self, n: usize) -> String {
        let parts: Vec<String> = (0..n)
            .filter(|&j| self.contains(j))
            .map(|j| (j + 1).to_string())
            .collect();
        if n >= 10 {
            parts.join(",")
        } else {
            parts.concat()
        }
    }
}

/// Which joints of one finger rest on a mechanical stop: bit j for joint j + 1, at its lower or
/// its upper stop.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Stops {
    /// Joints on their lower stop.
    pub at_min: ContactSet,
    /// Joints on their upper stop.
    pub at_max: ContactSet,
}

impl Stops {
    /// No joint on a stop.
    pub const NONE: Stops = Stops {
        at_min: ContactSet(0),
        at_max: ContactSet(0),
    };

    /// Whether no joint rests on a stop.
    pub fn is_empty(&self) -> bool {
        self.at_min.0 == 0 && self.at_max.0 == 0
    }
}

/// The touching phalanges of both fingers of an `n`-phalanx hand, whether the object rests on
/// the palm, which joints rest on their stops and whether a cable is slack. Shown as `L12/R12`,
/// with `/P` on the palm, then ` stops R1min,L2max` and ` slack L` when there are any. Two values
/// are equal when the same parts touch, the same stops hold and the same cables are slack (`n`
/// only chooses how labels are written).
#[derive(Clone, Copy, Debug, Default)]
pub struct Contacts {
    /// Phalanges per finger, N.
    pub n: usize,
    /// `[left, right]` finger's touching phalanges.
    pub fingers: [ContactSet; 2],
    /// The palm pushes on the object.
    pub palm: bool,
    /// `[left, right]` finger's joints on their stops.
    pub stops: [Stops; 2],
    /// `[left, right]` finger's cable is slack.
    pub slack: [bool; 2],
}

impl PartialEq for Contacts {
    fn eq(&self, other: &Self) -> bool {
        self.fingers == other.fingers
            && self.palm == other.palm
            && self.stops == other.stops
            && self.slack == other.slack
    }
}

impl Contacts {
    /// The contacts of an `n`-phalanx hand, no joint on a stop and both cables taut.
    pub fn new(n: usize, left: ContactSet, right: ContactSet, palm: bool) -> Contacts {
        Contacts {
            n,
            fingers: [left, right],
            palm,
            stops: [Stops::NONE; 2],
            slack: [false; 2],
        }
    }

    /// The same contacts with `[left, right]` joints on stops and slack cables.
    pub fn with_joints(self, stops: [Stops; 2], slack: [bool; 2]) -> Contacts {
        Contacts {
            stops,
            slack,
            ..self
        }
    }

    /// The touching phalanges of finger `side`.
    pub fn finger(&self, side: Side) -> ContactSet {
        self.fingers[side.index()]
    }

    /// Whether anything touches the object.
    pub fn any(&self) -> bool {
        self.palm || self.fingers.iter().any(|s| s.0 != 0)
    }

    /// What changes from `self` to `after`: left phalanges, then right, then the palm.
    pub fn changes_to(&self, after: &Contacts) -> Vec<ContactChange> {
        let mut out = Vec::new();
        for side in Side::BOTH {
            let (b, a) = (self.finger(side), after.finger(side));
            for j in 0..self.n.max(after.n) {
                if b.contains(j) != a.contains(j) {
                    out.push(ContactChange {
                        part: Part::Phalanx { side, j },
                        gained: a.contains(j),
                    });
                }
            }
        }
        if self.palm != after.palm {
            out.push(ContactChange {
                part: Part::Palm,
                gained: after.palm,
            });
        }
        for side in Side::BOTH {
            let (b, a) = (self.stops[side.index()], after.stops[side.index()]);
            for j in 0..self.n.max(after.n) {
                for (upper, was, is) in [
                    (false, b.at_min.contains(j), a.at_min.contains(j)),
                    (true, b.at_max.contains(j), a.at_max.contains(j)),
                ] {
                    if was != is {
                        out.push(ContactChange {
                            part: Part::Stop { side, j, upper },
                            gained: is,
                        });
                    }
                }
            }
        }
        for side in Side::BOTH {
            if self.slack[side.index()] != after.slack[side.index()] {
                out.push(ContactChange {
                    part: Part::Cable { side },
                    gained: after.slack[side.index()],
                });
            }
        }
        out
    }

    /// The joint suffix of a label: ` stops R1min,L2max` and ` slack LR`, empty when no joint
    /// is on a stop and both cables are taut.
    fn joint_suffix(&self) -> String {
        let mut stops = Vec::new();
        for side in Side::BOTH {
            let st = self.stops[side.index()];
            for j in 0..self.n.max(1) {
                for (set, name) in [(st.at_min, "min"), (st.at_max, "max")] {
                    if set.contains(j) {
                        stops.push(format!("{}{}{name}", side.letter(), j + 1));
                    }
                }
            }
        }
        let mut out = String::new();
        if !stops.is_empty() {
            out.push_str(" stops ");
            out.push_str(&stops.join(","));
        }
        if self.slack.iter().any(|&s| s) {
            out.push_str(" slack ");
            for side in Side::BOTH {
                if self.slack[side.index()] {
                    out.push(side.letter());
                }
            }
        }
        out
    }
}

impl fmt::Display for Contacts {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let label = format!(
            "L{}/R{}{}{}",
            self.fingers[0].label(self.n),
            self.fingers[1].label(self.n),
            if self.palm { "/P" } else { "" },
            self.joint_suffix()
        );
        f.pad(&label)
    }
}

/// A contact label that is not of the form `L12/R12[/P][ stops R1min,...][ slack L]`.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("`{0}` is not a contact label like L12/R12, L2/R2/P or L12/R2 stops R2min slack L")]
pub struct BadContactLabel(pub String);

/// Parse the ` stops R1min,L2max` list of a label into `[left, right]` stops.
fn parse_stops(
    list: &str,
    bad: impl Fn() -> BadContactLabel,
) -> Result<[Stops; 2], BadContactLabel> {
    let mut stops = [Stops::NONE; 2];
    for item in list.split(',') {
        let side = match item.chars().next() {
            Some('L') => Side::Left,
            Some('R') => Side::Right,
            _ => return Err(bad()),
        };
        let rest = &item[1..];
        let (num, upper) = if let Some(n) = rest.strip_suffix("min") {
            (n, false)
        } else if let Some(n) = rest.strip_suffix("max") {
            (n, true)
        } else {
            return Err(bad());
        };
        let j: usize = num.parse().map_err(|_| bad())?;
        if j == 0 || j > 32 {
            return Err(bad());
        }
        let st = &mut stops[side.index()];
        let set = if upper {
            &mut st.at_max
        } else {
            &mut st.at_min
        };
        set.0 |= 1 << (j - 1);
    }
    Ok(stops)
}

impl std::str::FromStr for Contacts {
    type Err = BadContactLabel;

    /// Parse a label written by [`Contacts`]' `Display`: digits per phalanx, or comma-separated
    /// numbers for hands of ten phalanges or more.
    fn from_str(s: &str) -> Result<Contacts, BadContactLabel> {
        let bad = || BadContactLabel(s.to_string());
        let mut words = s.split_whitespace();
        let base = words.next().ok_or_else(bad)?;
        let mut stops = [Stops::NONE; 2];
        let mut slack = [false; 2];
        let mut last = "";
        while let Some(word) = words.next() {
            let value = words.next().ok_or_else(bad)?;
            match word {
                "stops" if last.is_empty() => stops = parse_stops(value, bad)?,
                "slack" if last != "slack" => {
                    slack = [value.contains('L'), value.contains('R')];
                    if value.is_empty() || value.chars().any(|c| c != 'L' && c != 'R') {
                        return Err(bad());
                    }
                }
                _ => return Err(bad()),
            }
            last = word;
        }
        let mut parts = base.split('/');
        let mut n = 1;
        let mut finger =
            |part: Option<&str>, letter: char| -> Result<ContactSet, BadContactLabel> {
                let body = part.and_then(|p| p.strip_prefix(letter)).ok_or_else(bad)?;
                let numbers: Vec<&str> = if body.contains(',') {
                    n = n.max(10);
                    body.split(',').collect()
                } else {
                    body.matches(|c: char| c.is_ascii_digit()).collect()
                };
                if body.chars().any(|c| !c.is_ascii_digit() && c != ',') {
                    return Err(bad());
                }
                let mut set = ContactSet(0);
                for k in numbers {
                    let j: usize = k.parse().map_err(|_| bad())?;
                    if j == 0 || j > 32 {
                        return Err(bad());
                    }
                    n = n.max(j);
                    set.0 |= 1 << (j - 1);
                }
                Ok(set)
            };
        let left = finger(parts.next(), 'L')?;
        let right = finger(parts.next(), 'R')?;
        let palm = match parts.next() {
            None => false,
            Some("P") => true,
            Some(_) => return Err(bad()),
        };
        if parts.next().is_some() {
            return Err(bad());
        }
        Ok(Contacts::new(n, left, right, palm).with_joints(stops, slack))
    }
}

impl Serialize for Contacts {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

/// A part of the hand that can touch the object.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Part {
    /// Phalanx `j` (0-based) of finger `side`.
    Phalanx {
        /// The finger.
        side: Side,
        /// 0-based phalanx index (phalanx j + 1 in the paper's numbering).
        j: usize,
    },
    /// The palm.
    Palm,
    /// A joint's mechanical stop (`gained`: the joint reaches it).
    Stop {
        /// The finger.
        side: Side,
        /// 0-based joint index (joint j + 1).
        j: usize,
        /// The upper (flexion) stop, else the lower.
        upper: bool,
    },
    /// A finger's cable (`gained`: it goes slack).
    Cable {
        /// The finger.
        side: Side,
    },
}

/// One part starting or stopping to touch the object: `L1 lost`, `R2 gained`, `palm lost`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ContactChange {
    /// What touches or stops touching.
    pub part: Part,
    /// True when the contact starts, false when it is lost.
    pub gained: bool,
}

impl fmt::Display for ContactChange {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let what = if self.gained { "gained" } else { "lost" };
        match self.part {
            Part::Phalanx { side, j } => write!(f, "{}{} {what}", side.letter(), j + 1),
            Part::Palm => write!(f, "palm {what}"),
            Part::Stop { side, j, upper } => write!(
                f,
                "{}{} {} stop {}",
                side.letter(),
                j + 1,
                if upper { "max" } else { "min" },
                if self.gained { "reached" } else { "left" }
            ),
            Part::Cable { side } => write!(
                f,
                "{} cable {}",
                side.letter(),
                if self.gained { "slack" } else { "taut" }
            ),
        }
    }
}

impl Serialize for ContactChange {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

/// A change of the touching contacts at one displacement of a pull: a located event of the static
/// model, a change the rig's load cell saw, or a kink of a compared curve. What changed is
/// derived from `before` and `after` ([`ContactEvent::changes`]).
#[derive(Clone, Debug, PartialEq)]
pub struct ContactEvent {
    /// Displacement along the pull where the old contacts last hold (m).
    pub u_m: f64,
    /// The pull force there (N).
    pub force_n: f64,
    /// Contacts before and after.
    pub before: Contacts,
    /// Contacts after the change.
    pub after: Contacts,
    /// The object centre there (m), where the source knows it.
    pub object_m: Option<Vec2>,
    /// Time since the pull started (s), for the rig's events.
    pub t_s: Option<f64>,
}

impl ContactEvent {
    /// What changed: left phalanges, then right, then the palm.
    pub fn changes(&self) -> Vec<ContactChange> {
        self.before.changes_to(&self.after)
    }

    /// The changes as text, e.g. `L1 lost, R1 lost`.
    pub fn changes_text(&self) -> String {
        let c: Vec<String> = self.changes().iter().map(|c| c.to_string()).collect();
        c.join(", ")
    }
}

/// `{u_mm, force_n, before, after, changes}`, plus `t_s` and `x_mm`, `y_mm` where known: the
/// paper's units at the edge.
impl Serialize for ContactEvent {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(None)?;
        if let Some(t) = self.t_s {
            m.serialize_entry("t_s", &t)?;
        }
        m.serialize_entry("u_mm", &(self.u_m * 1e3))?;
        m.serialize_entry("force_n", &self.force_n)?;
        if let Some(p) = self.object_m {
            m.serialize_entry("x_mm", &(p.x * 1e3))?;
            m.serialize_entry("y_mm", &(p.y * 1e3))?;
        }
        m.serialize_entry("before", &self.before)?;
        m.serialize_entry("after", &self.after)?;
        m.serialize_entry("changes", &self.changes())?;
        m.end()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_read_back_as_the_same_contacts() {
        for label in [
            "L12/R12",
            "L2/R2/P",
            "L/R1",
            "L1,10/R1,2",
            "L3/R123/P stops R1min",
            "L2/R12 stops L2max,R1min slack LR",
            "L12/R12 slack R",
        ] {
            let c: Contacts = label.parse().unwrap();
            assert_eq!(c.to_string(), label);
        }
        for bad in [
            "",
            "R1/L1",
            "L1/R1/X",
            "L0/R1",
            "L1/R1/P/P",
            "Lx/R1",
            "L1/R1 stops",
            "L1/R1 stops R1mid",
            "L1/R1 slack X",
            "L1/R1 slack L stops R1min",
        ] {
            assert!(bad.parse::<Contacts>().is_err(), "{bad}");
        }
    }

    #[test]
    fn changes_name_the_side_the_phalanx_and_the_palm() {
        let before: Contacts = "L12/R12/P".parse().unwrap();
        let after: Contacts = "L2/R12".parse().unwrap();
        let text: Vec<String> = before
            .changes_to(&after)
            .iter()
            .map(|c| c.to_string())
            .collect();
        assert_eq!(text, ["L1 lost", "palm lost"]);
        assert_eq!(after.changes_to(&before)[0].to_string(), "L1 gained");
        let stopped: Contacts = "L2/R12 stops L2min slack R".parse().unwrap();
        let text: Vec<String> = after
            .changes_to(&stopped)
            .iter()
            .map(|c| c.to_string())
            .collect();
        assert_eq!(text, ["L2 min stop reached", "R cable slack"]);
    }
}
