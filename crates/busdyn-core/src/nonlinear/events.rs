//! Contact and stop events of a nonlinear run: per sample flags, and their counts and time
//! fractions (docs/nonlinear.md, "Outputs").

use serde::Serialize;

/// Contact state at one output sample.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ContactFlags {
    /// Tyre on the road [front, rear].
    pub tyre_contact: [bool; 2],
    /// Driver on the cushion.
    pub seat_contact: bool,
    /// Bump stop touching [front, rear, seat].
    pub bump_stop: [bool; 3],
    /// Rebound stop touching [front, rear, seat].
    pub rebound_stop: [bool; 3],
}

/// Counts and fractions of contact and stop events over a run. Counted on the output samples:
/// an event shorter than one output step can be missed (use a finer dt to resolve it).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct NonlinearEvents {
    /// Number of lift-offs (contact → airborne) per tyre [front, rear].
    pub tyre_lift_offs: [usize; 2],
    /// Fraction of samples each tyre is airborne [front, rear].
    pub tyre_airborne_fraction: [f64; 2],
    /// Number of driver–cushion separations.
    pub seat_separations: usize,
    /// Fraction of samples the driver is off the cushion.
    pub seat_separated_fraction: f64,
    /// Number of bump-stop impacts (free → touching) [front, rear, seat].
    pub bump_stop_impacts: [usize; 3],
    /// Number of rebound-stop impacts [front, rear, seat].
    pub rebound_stop_impacts: [usize; 3],
    /// Fraction of samples on the bump stop [front, rear, seat].
    pub bump_stop_fraction: [f64; 3],
}

/// Streams [`ContactFlags`] and counts events.
#[derive(Debug, Clone, Default)]
pub struct EventCounter {
    prev: Option<ContactFlags>,
    n: usize,
    airborne: [usize; 2],
    separated: usize,
    on_bump: [usize; 3],
    events: NonlinearEvents,
}

impl EventCounter {
    /// Add one sample's flags.
    pub fn push(&mut self, f: ContactFlags) {
        self.n += 1;
        let p = self.prev.unwrap_or(f);
        for i in 0..2 {
            self.airborne[i] += usize::from(!f.tyre_contact[i]);
            self.events.tyre_lift_offs[i] += usize::from(p.tyre_contact[i] && !f.tyre_contact[i]);
        }
        self.separated += usize::from(!f.seat_contact);
        self.events.seat_separations += usize::from(p.seat_contact && !f.seat_contact);
        for i in 0..3 {
            self.on_bump[i] += usize::from(f.bump_stop[i]);
            self.events.bump_stop_impacts[i] += usize::from(!p.bump_stop[i] && f.bump_stop[i]);
            self.events.rebound_stop_impacts[i] +=
                usize::from(!p.rebound_stop[i] && f.rebound_stop[i]);
        }
        self.prev = Some(f);
    }

    /// The counts and fractions of the samples seen.
    pub fn finish(&self) -> NonlinearEvents {
        let frac = |c: usize| {
            if self.n > 0 {
                c as f64 / self.n as f64
            } else {
                0.0
            }
        };
        NonlinearEvents {
            tyre_airborne_fraction: self.airborne.map(frac),
            seat_separated_fraction: frac(self.separated),
            bump_stop_fraction: self.on_bump.map(frac),
            ..self.events
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_transitions_not_samples() {
        let mut c = EventCounter::default();
        let on = ContactFlags {
            tyre_contact: [true, true],
            seat_contact: true,
            ..Default::default()
        };
        let mut off = on;
        off.tyre_contact[0] = false;
        off.bump_stop[1] = true;
        for f in [on, off, off, on, off, on] {
            c.push(f);
        }
        let e = c.finish();
        assert_eq!(e.tyre_lift_offs, [2, 0]);
        assert_eq!(e.bump_stop_impacts, [0, 2, 0]);
        assert!((e.tyre_airborne_fraction[0] - 0.5).abs() < 1e-15);
        assert_eq!(e.seat_separations, 0);
    }

    #[test]
    fn a_run_starting_airborne_is_no_lift_off() {
        let mut c = EventCounter::default();
        c.push(ContactFlags::default());
        assert_eq!(c.finish().tyre_lift_offs, [0, 0]);
        assert_eq!(c.finish().tyre_airborne_fraction, [1.0, 1.0]);
    }
}
