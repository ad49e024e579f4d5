//! Input signals: one scalar signal per input channel, sampled at each tick and held.

use std::f64::consts::TAU;
use std::fmt;

use serde::{Deserialize, Serialize};

use crate::num::Num;

/// A scalar input signal `u(t)`.
///
/// On the command line: `zero`, `constant:value=0.2`, `step:at=1,before=0,after=2`,
/// `sine:amplitude=0.5,frequency=1,phase=0,offset=0`, `square:amplitude=1,period=2,duty=0.5,offset=0`
/// (frequency in Hz, phase in rad, times in s; omitted keys take the defaults shown).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Signal {
    /// `u = 0`.
    Zero,
    /// `u = value`.
    Constant {
        /// The value held.
        value: f64,
    },
    /// `u = before` for `t < at`, `after` from then on.
    Step {
        /// Switching time, s.
        at: f64,
        #[serde(default)]
        /// Value before `at`.
        before: f64,
        /// Value from `at` on.
        after: f64,
    },
    /// `u = offset + amplitude · sin(2π·frequency·t + phase)`.
    Sine {
        /// Peak amplitude.
        amplitude: f64,
        /// Frequency, Hz.
        frequency: f64,
        #[serde(default)]
        /// Phase, rad.
        phase: f64,
        #[serde(default)]
        /// Constant added.
        offset: f64,
    },
    /// `u = offset ± amplitude`: `+` for the first `duty` fraction of each `period`.
    Square {
        /// Half the peak-to-peak swing.
        amplitude: f64,
        /// Period, s.
        period: f64,
        #[serde(default = "half")]
        /// Fraction of the period spent high.
        duty: f64,
        #[serde(default)]
        /// Constant added.
        offset: f64,
    },
}

fn half() -> f64 {
    0.5
}

/// Why a signal was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("input signal '{text}': {reason}")]
pub struct SignalError {
    /// The signal as written.
    pub text: String,
    /// What is wrong with it.
    pub reason: String,
}

impl Signal {
    /// The value at time `t`.
    pub fn at(&self, t: f64) -> f64 {
        match *self {
            Signal::Zero => 0.0,
            Signal::Constant { value } => value,
            Signal::Step { at, before, after } => {
                if t < at {
                    before
                } else {
                    after
                }
            }
            Signal::Sine {
                amplitude,
                frequency,
                phase,
                offset,
            } => offset + amplitude * (TAU * frequency * t + phase).sin(),
            Signal::Square {
                amplitude,
                period,
                duty,
                offset,
            } => {
                let phase = (t / period).rem_euclid(1.0);
                if phase < duty {
                    offset + amplitude
                } else {
                    offset - amplitude
                }
            }
        }
    }

    /// True for the zero signal (the system is then free: energy is conserved if the model
    /// is conservative).
    pub fn is_zero(&self) -> bool {
        match *self {
            Signal::Zero => true,
            Signal::Constant { value } => value == 0.0,
            Signal::Step { before, after, .. } => before == 0.0 && after == 0.0,
            Signal::Sine {
                amplitude, offset, ..
            }
            | Signal::Square {
                amplitude, offset, ..
            } => amplitude == 0.0 && offset == 0.0,
        }
    }

    /// Checks that every number is finite and in range.
    pub fn validate(&self) -> Result<(), SignalError> {
        let fail = |reason: String| {
            Err(SignalError {
                text: self.to_string(),
                reason,
            })
        };
        for (key, value) in self.fields() {
            if !value.is_finite() {
                return fail(format!("{key} = {}: must be a finite number", Num(value)));
            }
        }
        match *self {
            Signal::Sine { frequency, .. } if frequency < 0.0 => {
                fail(format!("frequency = {}: must be >= 0 (Hz)", Num(frequency)))
            }
            Signal::Square { period, .. } if period <= 0.0 => {
                fail(format!("period = {}: must be > 0 (s)", Num(period)))
            }
            Signal::Square { duty, .. } if !(0.0..=1.0).contains(&duty) => {
                fail(format!("duty = {}: must be in [0, 1]", Num(duty)))
            }
            _ => Ok(()),
        }
    }

    fn kind(&self) -> &'static str {
        match self {
            Signal::Zero => "zero",
            Signal::Constant { .. } => "constant",
            Signal::Step { .. } => "step",
            Signal::Sine { .. } => "sine",
            Signal::Square { .. } => "square",
        }
    }

    fn fields(&self) -> Vec<(&'static str, f64)> {
        match *self {
            Signal::Zero => vec![],
            Signal::Constant { value } => vec![("value", value)],
            Signal::Step { at, before, after } => {
                vec![("at", at), ("before", before), ("after", after)]
            }
            Signal::Sine {
                amplitude,
                frequency,
                phase,
                offset,
            } => vec![
                ("amplitude", amplitude),
                ("frequency", frequency),
                ("phase", phase),
                ("offset", offset),
            ],
            Signal::Square {
                amplitude,
                period,
                duty,
                offset,
            } => vec![
                ("amplitude", amplitude),
                ("period", period),
                ("duty", duty),
                ("offset", offset),
            ],
        }
    }

    /// Parses the command-line form (see [`Signal`]).
    pub fn parse(text: &str) -> Result<Signal, SignalError> {
        let fail = |reason: String| SignalError {
            text: text.to_string(),
            reason,
        };
        let (kind, rest) = text.split_once(':').unwrap_or((text, ""));
        let mut pairs: Vec<(String, f64)> = Vec::new();
        for item in rest.split(',').filter(|s| !s.trim().is_empty()) {
            let (key, value) = item
                .split_once('=')
                .ok_or_else(|| fail(format!("'{item}' is not KEY=VALUE")))?;
            let key = key.trim();
            let value: f64 = value
                .trim()
                .parse()
                .map_err(|_| fail(format!("{key} = '{}' is not a number", value.trim())))?;
            if pairs.iter().any(|(k, _)| k == key) {
                return Err(fail(format!("{key} given twice")));
            }
            pairs.push((key.to_string(), value));
        }
        let keys: &[&str] = match kind.trim() {
            "zero" => &[],
            "constant" => &["value"],
            "step" => &["at", "before", "after"],
            "sine" => &["amplitude", "frequency", "phase", "offset"],
            "square" => &["amplitude", "period", "duty", "offset"],
            other => {
                return Err(fail(format!(
                    "unknown signal kind '{other}' (kinds: zero, constant, step, sine, square)"
                )));
            }
        };
        if let Some((k, _)) = pairs.iter().find(|(k, _)| !keys.contains(&k.as_str())) {
            return Err(fail(format!(
                "unknown key '{k}' for {kind} (keys: {})",
                keys.join(", ")
            )));
        }
        let get = |key: &str| pairs.iter().find(|(k, _)| k == key).map(|(_, v)| *v);
        let need = |key: &str| get(key).ok_or_else(|| fail(format!("missing key '{key}'")));
        let signal = match kind.trim() {
            "zero" => Signal::Zero,
            "constant" => Signal::Constant {
                value: need("value")?,
            },
            "step" => Signal::Step {
                at: need("at")?,
                before: get("before").unwrap_or(0.0),
                after: need("after")?,
            },
            "sine" => Signal::Sine {
                amplitude: need("amplitude")?,
                frequency: need("frequency")?,
                phase: get("phase").unwrap_or(0.0),
                offset: get("offset").unwrap_or(0.0),
            },
            _ => Signal::Square {
                amplitude: need("amplitude")?,
                period: need("period")?,
                duty: get("duty").unwrap_or(0.5),
                offset: get("offset").unwrap_or(0.0),
            },
        };
        signal.validate().map_err(|e| fail(e.reason))?;
        Ok(signal)
    }
}

impl fmt::Display for Signal {
    /// The command-line form, which [`Signal::parse`] reads back.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.kind())?;
        for (k, (key, value)) in self.fields().into_iter().enumerate() {
            write!(f, "{}{key}={}", if k == 0 { ':' } else { ',' }, Num(value))?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn display_round_trips_through_parse() {
        for text in [
            "zero",
            "constant:value=0.2",
            "step:at=1,before=0,after=2",
            "sine:amplitude=0.5,frequency=1,phase=0.25,offset=-1",
            "square:amplitude=1,period=2,duty=0.25,offset=0",
        ] {
            let s = Signal::parse(text).unwrap();
            assert_eq!(Signal::parse(&s.to_string()).unwrap(), s, "{text}");
        }
    }

    #[test]
    fn square_wave_switches_at_the_duty_fraction() {
        let s = Signal::parse("square:amplitude=1,period=2,duty=0.25").unwrap();
        assert_eq!(s.at(0.0), 1.0);
        assert_eq!(s.at(0.49), 1.0);
        assert_eq!(s.at(0.5), -1.0);
        assert_eq!(s.at(2.1), 1.0);
    }

    #[test]
    fn bad_signals_name_the_key() {
        for (text, needle) in [
            ("sine:amplitude=1", "frequency"),
            ("sine:amplitude=x,frequency=1", "amplitude"),
            ("square:amplitude=1,period=0", "period"),
            ("ramp:slope=1", "ramp"),
            ("constant:value=inf", "value"),
            ("step:at=1,after=2,bogus=3", "bogus"),
        ] {
            let e = Signal::parse(text).unwrap_err().to_string();
            assert!(e.contains(needle), "{text}: {e}");
        }
    }
}
