//! The rig's data acquisition: load-cell samples averaged over the simulation steps between two
//! DAQ ticks (as a DAQ's anti-alias filter would), and which phalanges count as touching (with
//! hysteresis, so that solver noise on a vanishing force gives one contact change, not a flicker).

use super::build::PhalanxContact;
use crate::model::{ContactSet, Contacts};

/// Sums of the per-step readings since the last sample.
#[derive(Clone, Copy, Debug, Default)]
pub struct Daq {
    t_s: f64,
    u_m: f64,
    v_m: f64,
    force_u_n: f64,
    force_v_n: f64,
    steps: usize,
}

/// One sample: the means of the readings over its steps.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DaqMean {
    /// Time since the pull started (s).
    pub t_s: f64,
    /// Commanded carriage travel along e_u (m).
    pub u_m: f64,
    /// The object's free displacement along e_v (m).
    pub v_m: f64,
    /// Load cell along e_u (N).
    pub force_u_n: f64,
    /// Load cell along e_v (N).
    pub force_v_n: f64,
}

impl Daq {
    /// Add one step's readings.
    pub fn add(&mut self, r: DaqMean) {
        self.t_s += r.t_s;
        self.u_m += r.u_m;
        self.v_m += r.v_m;
        self.force_u_n += r.force_u_n;
        self.force_v_n += r.force_v_n;
        self.steps += 1;
    }

    /// The mean of the readings since the last call, and start again; `None` with no readings.
    pub fn take(&mut self) -> Option<DaqMean> {
        if self.steps == 0 {
            return None;
        }
        let m = self.steps as f64;
        let mean = DaqMean {
            t_s: self.t_s / m,
            u_m: self.u_m / m,
            v_m: self.v_m / m,
            force_u_n: self.force_u_n / m,
            force_v_n: self.force_v_n / m,
        };
        *self = Daq::default();
        Some(mean)
    }
}

/// Which phalanges touch the object, `[left, right][phalanx]`, with hysteresis: a phalanx starts
/// touching above `on_n` and stops below `off_n`.
#[derive(Clone, Debug, PartialEq)]
pub struct Touch {
    /// Start-touching threshold (N).
    pub on_n: f64,
    /// Stop-touching threshold (N), below `on_n`.
    pub off_n: f64,
    /// The current flags.
    pub touching: [Vec<bool>; 2],
}

impl Touch {
    /// The flags of `contacts` read fresh: every phalanx above `on_n` touches.
    pub fn new(on_n: f64, off_n: f64, contacts: &[Vec<PhalanxContact>]) -> Touch {
        let touching = [0, 1].map(|f| contacts[f].iter().map(|c| c.force_n > on_n).collect());
        Touch {
            on_n,
            off_n,
            touching,
        }
    }

    /// Update the flags from new contact forces.
    pub fn update(&mut self, contacts: &[Vec<PhalanxContact>]) {
        for (flags, side) in self.touching.iter_mut().zip(contacts) {
            for (was, c) in flags.iter_mut().zip(side) {
                *was = if *was {
                    c.force_n > self.off_n
                } else {
                    c.force_n > self.on_n
                };
            }
        }
    }

    /// The touching phalanges; `palm` when the palm pushes on the object.
    pub fn contacts(&self, palm: bool) -> Contacts {
        touching_contacts(&self.touching, palm)
    }

    /// Whether any phalanx touches.
    pub fn any(&self) -> bool {
        self.touching.iter().flatten().any(|&b| b)
    }
}

/// The contacts of `[left, right]` touching flags.
pub fn touching_contacts(touching: &[Vec<bool>; 2], palm: bool) -> Contacts {
    Contacts::new(
        touching[0].len(),
        ContactSet::from_flags(&touching[0]),
        ContactSet::from_flags(&touching[1]),
        palm,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sample_is_the_mean_of_its_steps() {
        let mut d = Daq::default();
        assert!(d.take().is_none());
        for k in 1..=4 {
            let x = k as f64;
            d.add(DaqMean {
                t_s: x,
                u_m: 2.0 * x,
                v_m: -x,
                force_u_n: 10.0 * x,
                force_v_n: 0.5,
            });
        }
        let m = d.take().unwrap();
        assert_eq!(
            (m.t_s, m.u_m, m.v_m, m.force_u_n, m.force_v_n),
            (2.5, 5.0, -2.5, 25.0, 0.5)
        );
        assert!(d.take().is_none(), "taking starts a new sample");
    }

    #[test]
    fn touching_has_hysteresis() {
        let c = |f: f64| {
            vec![
                vec![PhalanxContact {
                    force_n: f,
                    ..Default::default()
                }],
                vec![PhalanxContact::default()],
            ]
        };
        let mut t = Touch::new(2.0, 1.0, &c(1.5));
        assert!(
            !t.any(),
            "between the thresholds a new contact does not start"
        );
        t.update(&c(2.5));
        assert!(t.any());
        t.update(&c(1.5));
        assert!(t.any(), "between the thresholds a contact holds");
        t.update(&c(0.5));
        assert!(!t.any());
        assert_eq!(t.contacts(true).to_string(), "L/R/P");
    }
}
