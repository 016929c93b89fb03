//! JUnit XML, which GitHub, GitLab and Jenkins show natively: one test suite per run, one test
//! case per curve and check (`classname` the curve, `name` the check), a failure with the values
//! and the tolerance; a curve missing on one side is one failed test case.

use super::pull::failure;
use crate::record::{NamedComparison, PairOutcome};
use std::fmt::Write as _;

/// XML text with `& < > " '` escaped.
fn esc(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c if (c as u32) < 0x20 && c != '\n' && c != '\t' => out.push(' '),
            c => out.push(c),
        }
    }
    out
}

/// The JUnit XML of `curves`, as the test suite `suite`.
pub fn junit_xml(suite: &str, curves: &[NamedComparison]) -> String {
    let mut cases = String::new();
    let (mut tests, mut failures) = (0, 0);
    for c in curves {
        let class = esc(&c.name);
        match &c.outcome {
            PairOutcome::Compared(cmp) => {
                for k in &cmp.checks {
                    tests += 1;
                    let _ = write!(
                        cases,
                        "    <testcase classname=\"{class}\" name=\"{}\"",
                        esc(&k.what)
                    );
                    if k.pass {
                        cases.push_str("/>\n");
                    } else {
                        failures += 1;
                        let msg = esc(&failure(k));
                        let _ = writeln!(
                            cases,
                            ">\n      <failure message=\"{msg}\" type=\"{:?}\">{msg}</failure>\n    </testcase>",
                            k.feature
                        );
                    }
                }
            }
            missing => {
                tests += 1;
                failures += 1;
                let side = match missing {
                    PairOutcome::MissingInTest => "the test results",
                    _ => "the reference results",
                };
                let _ = writeln!(
                    cases,
                    "    <testcase classname=\"{class}\" name=\"present\">\n      <failure message=\"missing from {side}\" type=\"Missing\">missing from {side}</failure>\n    </testcase>"
                );
            }
        }
    }
    format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites tests=\"{tests}\" failures=\"{failures}\">\n  <testsuite name=\"{}\" tests=\"{tests}\" failures=\"{failures}\" errors=\"0\" skipped=\"0\">\n{cases}  </testsuite>\n</testsuites>\n",
        esc(suite)
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_escaped_and_missing_curves_fail() {
        let xml = junit_xml(
            "a<b",
            &[NamedComparison {
                name: "x&y.mcap".into(),
                outcome: PairOutcome::MissingInTest,
            }],
        );
        assert!(xml.contains("name=\"a&lt;b\""));
        assert!(xml.contains("classname=\"x&amp;y.mcap\""));
        assert!(xml.contains("failures=\"1\""));
    }
}
