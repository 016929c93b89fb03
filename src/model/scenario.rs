//! The scenario file format (TOML) and its validation into a [`Scenario`].
//!
//! Units are in the key names (`_mm`, `_n`, `_deg`, `_mm_per_s`); unknown keys are rejected.
//! Every problem found is reported with the file, line and column, the key, the value and the
//! rule it breaks; validation collects all problems, not only the first.
//!
//! ```toml
//! name = "two_phalanx"
//! [hand]
//! half_palm_width_mm = 30.0       # B
//! thickness_mm = 8.5              # palm and phalanges (t, t_p)
//! cable_tension_n = 22.0          # F_a
//! phalanx_lengths_mm = [80.0, 80.0]
//! pulley_radii_mm = [10.0, 5.0]   # r_1..r_N; R_j = r_j / r_1
//! [object]
//! radius_mm = 65.0
//! [pull]
//! directions_deg = [30.0, 60.0, 90.0]
//! speed_mm_per_s = 1.76
//! ```

use super::accelerate_spec::AccelerateSpec;
use super::hand::Hand;
use super::rig_spec::RigSpec;
use super::validate::{syntax_problem, Checker, RawScenario};
use std::fmt;
use std::path::Path;

/// The built-in default scenario: the paper's two-phalanx hand (Table 2).
pub const DEFAULT_SCENARIO: &str = include_str!("../../scenarios/two_phalanx.toml");
/// Name shown for the built-in scenario.
pub const DEFAULT_SCENARIO_FILE: &str = "scenarios/two_phalanx.toml (built in)";

/// What the static analysis uses besides the hand (section `[analysis]`, all optional).
#[derive(Clone, Debug, PartialEq)]
pub struct AnalysisSpec {
    /// Grid step of the radius search (m); the paper's 1 mm by default.
    pub radius_step_m: f64,
    /// Sample step of the force-displacement curves (m); the paper's 1 mm by default.
    pub sample_step_m: f64,
    /// Grid step of the weakest-direction search (rad); 1° by default.
    pub weakest_step_rad: f64,
}

/// The pull test (section `[pull]`).
#[derive(Clone, Debug, PartialEq)]
pub struct PullSpec {
    /// Pull directions W from the palm surface (degrees, as in the file).
    pub directions_deg: Vec<f64>,
    /// Linear motor speed (m/s).
    pub speed_m_per_s: f64,
    /// Longest travel of the motor (m).
    pub max_travel_m: f64,
}

/// A validated scenario, in SI units.
#[derive(Clone, Debug)]
pub struct Scenario {
    /// The scenario's name, in output file names.
    pub name: String,
    /// Where it came from (a path, or the built-in name).
    pub file: String,
    /// The file's text, verbatim (recorded with results).
    pub text: String,
    /// The hand.
    pub hand: Hand,
    /// r_obj (m).
    pub object_radius_m: f64,
    /// The pull test (section `[pull]`).
    pub pull: PullSpec,
    /// The static analysis' grids (section `[analysis]`).
    pub analysis: AnalysisSpec,
    /// The virtual rig's settings (section `[rig]`, all optional).
    pub rig: RigSpec,
    /// The object's mass (`[object] mass_g`, kg); `None`: what the rig builds from its density
    /// and depth.
    pub object_mass_kg: Option<f64>,
    /// The EURON holding test (section `[accelerate]`, all optional).
    pub accelerate: AccelerateSpec,
}

/// One problem in a scenario file.
#[derive(Clone, Debug, PartialEq)]
pub struct Problem {
    /// 1-based line of the value (or of the table that lacks a key).
    pub line: usize,
    /// 1-based column.
    pub column: usize,
    /// Dotted key, e.g. `hand.thickness_mm`.
    pub key: String,
    /// The offending value as written (empty when the key is missing).
    pub value: String,
    /// The rule broken.
    pub rule: String,
}

/// A scenario that could not be read or is invalid.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    #[error("{file}: cannot read scenario: {error}")]
    /// The file could not be read.
    Io {
        /// The file.
        file: String,
        /// What the system said.
        error: std::io::Error,
    },
    #[error("{}", render_problems(file, problems))]
    /// The file is not a valid scenario.
    Invalid {
        /// The file.
        file: String,
        /// Every problem found, in file order of the checks.
        problems: Vec<Problem>,
    },
}

impl ScenarioError {
    /// The problems found (empty for I/O errors).
    pub fn problems(&self) -> &[Problem] {
        match self {
            ScenarioError::Io { .. } => &[],
            ScenarioError::Invalid { problems, .. } => problems,
        }
    }
}

fn render_problems(file: &str, problems: &[Problem]) -> String {
    let mut s = String::new();
    for (i, p) in problems.iter().enumerate() {
        if i > 0 {
            s.push('\n');
        }
        let value = if p.value.is_empty() {
            String::new()
        } else {
            format!(" = {}", p.value)
        };
        s.push_str(&format!(
            "{file}:{}:{}: `{}`{value}: {}",
            p.line, p.column, p.key, p.rule
        ));
    }
    s
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}:{}: `{}`: {}",
            self.line, self.column, self.key, self.rule
        )
    }
}

impl Scenario {
    /// Read and validate a scenario file.
    pub fn from_file(path: &Path) -> Result<Scenario, ScenarioError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|error| ScenarioError::Io {
            file: file.clone(),
            error,
        })?;
        Scenario::from_str_named(&text, &file)
    }

    /// The built-in default scenario (the paper's two-phalanx hand).
    pub fn builtin_default() -> Scenario {
        Scenario::from_str_named(DEFAULT_SCENARIO, DEFAULT_SCENARIO_FILE)
            .expect("the built-in scenario is valid (tested)")
    }

    /// Parse and validate scenario text; `file` names it in errors. The stages: TOML syntax and
    /// keys, then each section's rules, all problems collected, then the SI scenario.
    pub fn from_str_named(text: &str, file: &str) -> Result<Scenario, ScenarioError> {
        let invalid = |problems| ScenarioError::Invalid {
            file: file.to_string(),
            problems,
        };
        let raw: RawScenario =
            toml::from_str(text).map_err(|e| invalid(vec![syntax_problem(text, &e)]))?;
        let mut ck = Checker::new(text);
        let name = ck.name(&raw.name);
        let hand = ck.hand(&raw.hand);
        let object_radius_m = ck.object(&raw.object, &raw.hand, &hand);
        let pull = ck.pull(&raw.pull, hand.finger_length_m());
        let analysis = ck.analysis(&raw.analysis);
        let mut rig = ck.rig(&raw.rig);
        ck.one_finger_directions(&raw.pull, &rig);
        rig.fit_to(&hand);
        let object_mass_kg = ck.object_mass(&raw.object.mass_g);
        let accelerate = ck.accelerate(&raw.accelerate, object_radius_m);
        if !ck.problems.is_empty() {
            return Err(invalid(ck.problems));
        }
        Ok(Scenario {
            name,
            file: file.to_string(),
            text: text.to_string(),
            hand,
            object_radius_m,
            pull,
            analysis,
            rig,
            object_mass_kg,
            accelerate,
        })
    }

    /// The file stem of this scenario's results in direction `angle_deg`: `<name>-w<deg>`, the
    /// angle written as "90", "30" or "22.5".
    pub fn curve_stem(&self, angle_deg: f64) -> String {
        format!("{}-w{}", self.name, format_angle(angle_deg))
    }
}

/// An angle for file names: "90", "30", "22.5".
pub fn format_angle(deg: f64) -> String {
    if (deg - deg.round()).abs() < 1e-9 {
        format!("{:.0}", deg)
    } else {
        format!("{}", (deg * 1e6).round() / 1e6)
    }
}
