//! Time signals a scenario plays into the system inputs, already in SI units.
//!
//! The arithmetic is kept deliberately plain (one interpolation formula, one sine) because
//! the Python master in tests/python re-implements it and must produce the same bits.

#[derive(Clone, Debug, PartialEq)]
pub enum Signal {
    Constant(f64),
    /// (time, value) breakpoints, strictly increasing in time: linear between them, the
    /// first value before the first breakpoint and the last value after the last.
    Points(Vec<(f64, f64)>),
    Sine(Sine),
}

/// offset + amplitude * sin(2 pi f (t - start)) for `cycles` periods from `start`,
/// `offset` outside that window.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sine {
    pub offset: f64,
    pub amplitude: f64,
    pub frequency_hz: f64,
    pub start_s: f64,
    pub cycles: f64,
}

impl Sine {
    fn value(&self, t: f64) -> f64 {
        let end_s = self.start_s + self.cycles / self.frequency_hz;
        if t < self.start_s || t > end_s {
            self.offset
        } else {
            self.offset
                + self.amplitude * elementary::sin(2.0 * std::f64::consts::PI * self.frequency_hz * (t - self.start_s))
        }
    }

    fn scaled(&self, factor: f64) -> Sine {
        Sine {
            offset: self.offset * factor,
            amplitude: self.amplitude * factor,
            ..*self
        }
    }

    fn is_finite(&self) -> bool {
        [
            self.offset,
            self.amplitude,
            self.frequency_hz,
            self.start_s,
            self.cycles,
        ]
        .iter()
        .all(|x| x.is_finite())
    }
}

impl Signal {
    pub fn value(&self, t: f64) -> f64 {
        match self {
            Signal::Constant(v) => *v,
            Signal::Points(points) => {
                let Some(&(t_first, v_first)) = points.first() else {
                    return 0.0;
                };
                if t <= t_first {
                    return v_first;
                }
                for pair in points.windows(2) {
                    let ((t0, v0), (t1, v1)) = (pair[0], pair[1]);
                    if t <= t1 {
                        return v0 + (v1 - v0) * (t - t0) / (t1 - t0);
                    }
                }
                points[points.len() - 1].1
            }
            Signal::Sine(sine) => sine.value(t),
        }
    }

    /// The same signal with every value scaled by `factor` (unit conversion, mirroring).
    pub fn scaled(&self, factor: f64) -> Signal {
        match self {
            Signal::Constant(v) => Signal::Constant(v * factor),
            Signal::Points(points) => Signal::Points(points.iter().map(|&(t, v)| (t, v * factor)).collect()),
            Signal::Sine(sine) => Signal::Sine(sine.scaled(factor)),
        }
    }

    /// Whether every number defining the signal is finite.
    pub fn is_finite(&self) -> bool {
        match self {
            Signal::Constant(v) => v.is_finite(),
            Signal::Points(points) => points.iter().all(|(t, v)| t.is_finite() && v.is_finite()),
            Signal::Sine(sine) => sine.is_finite(),
        }
    }

    /// Whether the signal is ever non-zero (a scenario steers iff its steering is).
    pub fn is_zero(&self) -> bool {
        match self {
            Signal::Constant(v) => *v == 0.0,
            Signal::Points(points) => points.iter().all(|&(_, v)| v == 0.0),
            Signal::Sine(sine) => sine.offset == 0.0 && sine.amplitude == 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn points_interpolate_and_hold() {
        let s = Signal::Points(vec![(1.0, 0.0), (2.0, 10.0), (4.0, 10.0)]);
        assert_eq!(s.value(0.0), 0.0);
        assert_eq!(s.value(1.5), 5.0);
        assert_eq!(s.value(3.0), 10.0);
        assert_eq!(s.value(9.0), 10.0);
    }

    #[test]
    fn sine_runs_for_its_cycles_only() {
        let s = Signal::Sine(Sine {
            offset: 0.0,
            amplitude: 2.0,
            frequency_hz: 0.5,
            start_s: 1.0,
            cycles: 1.0,
        });
        assert_eq!(s.value(0.5), 0.0);
        assert!((s.value(1.5) - 2.0).abs() < 1e-12);
        assert!((s.value(2.5) + 2.0).abs() < 1e-12);
        assert_eq!(s.value(3.5), 0.0);
        assert!(s.scaled(-1.0).value(1.5) < 0.0);
    }
}
