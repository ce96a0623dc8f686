//! Gripper width regulation from the grasp state (paper 004, eq. 17).
//!
//! The paper's rule is `W_{t+1} = W_t + (g(t) - g(0))` in millimetres, with
//! `g(0) = 1` (appropriate): sliding (0) closes by 1 mm, excessive (2) opens
//! by 1 mm, extreme (3) by 2 mm. Here the step is
//! `gain * (g(t) - g(0))` mm, zero inside a deadband, limited to a rate and
//! kept within width bounds. With gain 1, no deadband, no rate limit and
//! wide bounds it is the paper's rule exactly.

use serde::{Deserialize, Serialize};

use crate::ControlError;

/// The four grasp states of paper 004, with their value `g`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GraspState {
    /// 0: the object slips.
    Sliding = 0,
    /// 1: compression at most 10 %.
    Appropriate = 1,
    /// 2: compression at most 70 %.
    Excessive = 2,
    /// 3: compression above 70 %.
    Extreme = 3,
}

impl GraspState {
    /// The state's value `g` in eq. 17.
    pub fn value(self) -> f64 {
        f64::from(self as u8)
    }

    /// The state with value `g` (0-3), or an error naming the value.
    pub fn from_value(g: u8) -> Result<Self, ControlError> {
        match g {
            0 => Ok(Self::Sliding),
            1 => Ok(Self::Appropriate),
            2 => Ok(Self::Excessive),
            3 => Ok(Self::Extreme),
            other => Err(ControlError::invalid(
                "grasp state",
                other,
                "0 (sliding), 1, 2 or 3 (extreme)",
            )),
        }
    }
}

/// Parameters of the width regulation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct WidthRegulatorConfig {
    /// Millimetres per unit of `g(t) - g(0)`; 1 in paper 004.
    pub gain_mm: f64,
    /// `|g(t) - g(0)|` at or below this makes no change; 0 in paper 004.
    pub deadband: f64,
    /// Largest change per update, mm (`inf`: none, as in paper 004).
    pub max_step_mm: f64,
    /// Narrowest width, mm (0: fully closed).
    pub min_width_mm: f64,
    /// Widest width, mm. Not in paper 004: 85 mm is a common two-finger
    /// gripper stroke; set it for the gripper in use.
    pub max_width_mm: f64,
}

impl Default for WidthRegulatorConfig {
    /// Paper 004's rule: gain 1 mm, no deadband, no rate limit.
    fn default() -> Self {
        Self {
            gain_mm: 1.0,
            deadband: 0.0,
            max_step_mm: f64::INFINITY,
            min_width_mm: 0.0,
            max_width_mm: 85.0,
        }
    }
}

impl WidthRegulatorConfig {
    /// Checks every field; `prefix` names the config section.
    pub fn validate(&self, prefix: &str) -> Result<(), ControlError> {
        if !(self.gain_mm.is_finite() && self.gain_mm > 0.0) {
            return Err(ControlError::invalid(
                format!("{prefix}.gain_mm"),
                self.gain_mm,
                "finite and > 0",
            ));
        }
        if !(self.deadband.is_finite() && (0.0..3.0).contains(&self.deadband)) {
            return Err(ControlError::invalid(
                format!("{prefix}.deadband"),
                self.deadband,
                "in [0, 3)",
            ));
        }
        if self.max_step_mm.is_nan() || self.max_step_mm <= 0.0 {
            return Err(ControlError::invalid(
                format!("{prefix}.max_step_mm"),
                self.max_step_mm,
                "> 0 (inf for none)",
            ));
        }
        if !(self.min_width_mm.is_finite() && self.min_width_mm >= 0.0) {
            return Err(ControlError::invalid(
                format!("{prefix}.min_width_mm"),
                self.min_width_mm,
                "finite and >= 0",
            ));
        }
        if !(self.max_width_mm.is_finite() && self.max_width_mm > self.min_width_mm) {
            return Err(ControlError::invalid(
                format!("{prefix}.max_width_mm"),
                self.max_width_mm,
                format!("finite and > min_width_mm ({})", self.min_width_mm),
            ));
        }
        Ok(())
    }
}

/// The width regulator: one update per grasp-state evaluation.
#[derive(Clone, Debug, PartialEq)]
pub struct WidthRegulator {
    config: WidthRegulatorConfig,
    width_mm: f64,
}

impl WidthRegulator {
    /// `g(0)`: the appropriate state.
    pub const REFERENCE_STATE: GraspState = GraspState::Appropriate;

    /// A regulator starting at `initial_width_mm` (within the bounds).
    pub fn new(config: WidthRegulatorConfig, initial_width_mm: f64) -> Result<Self, ControlError> {
        config.validate("width_regulation")?;
        if !(initial_width_mm.is_finite()
            && (config.min_width_mm..=config.max_width_mm).contains(&initial_width_mm))
        {
            return Err(ControlError::invalid(
                "initial_width_mm",
                initial_width_mm,
                format!("in [{}, {}] mm", config.min_width_mm, config.max_width_mm),
            ));
        }
        Ok(Self {
            config,
            width_mm: initial_width_mm,
        })
    }

    /// The commanded width now, mm.
    pub fn width_mm(&self) -> f64 {
        self.width_mm
    }

    /// One update from the evaluated state `g(t)`: returns `W_{t+1}`, mm.
    pub fn update(&mut self, state: GraspState) -> f64 {
        let error = state.value() - Self::REFERENCE_STATE.value();
        if error.abs() > self.config.deadband {
            let step = (self.config.gain_mm * error)
                .clamp(-self.config.max_step_mm, self.config.max_step_mm);
            self.width_mm =
                (self.width_mm + step).clamp(self.config.min_width_mm, self.config.max_width_mm);
        }
        self.width_mm
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use GraspState::*;

    /// Eq. 17 written out, independently of the regulator.
    fn paper_rule(initial_mm: f64, states: &[GraspState]) -> Vec<f64> {
        let mut w = initial_mm;
        states
            .iter()
            .map(|g| {
                w += f64::from(*g as u8) - 1.0;
                w
            })
            .collect()
    }

    #[test]
    fn gain_one_without_deadband_is_the_papers_rule_exactly() {
        // An extreme grasp easing off, then a slip, then settling (as in the
        // paper's fig. 15 and 16).
        let sequence = [
            Extreme,
            Extreme,
            Excessive,
            Excessive,
            Appropriate,
            Sliding,
            Sliding,
            Appropriate,
            Appropriate,
            Excessive,
            Appropriate,
        ];
        let mut regulator = WidthRegulator::new(WidthRegulatorConfig::default(), 40.0).unwrap();
        let widths: Vec<f64> = sequence.iter().map(|s| regulator.update(*s)).collect();
        assert_eq!(widths, paper_rule(40.0, &sequence));
        assert_eq!(
            widths,
            [42.0, 44.0, 45.0, 46.0, 46.0, 45.0, 44.0, 44.0, 44.0, 45.0, 45.0]
        );
    }

    #[test]
    fn sliding_closes_and_excessive_or_extreme_open() {
        let mut regulator = WidthRegulator::new(WidthRegulatorConfig::default(), 30.0).unwrap();
        assert_eq!(regulator.update(Sliding), 29.0);
        assert_eq!(regulator.update(Appropriate), 29.0);
        assert_eq!(regulator.update(Excessive), 30.0);
        assert_eq!(regulator.update(Extreme), 32.0);
    }

    #[test]
    fn deadband_rate_limit_and_bounds() {
        let config = WidthRegulatorConfig {
            gain_mm: 2.0,
            deadband: 1.0,
            max_step_mm: 3.0,
            min_width_mm: 10.0,
            max_width_mm: 20.0,
        };
        let mut regulator = WidthRegulator::new(config, 15.0).unwrap();
        // |g - 1| = 1 is inside the deadband: sliding and excessive do nothing.
        assert_eq!(regulator.update(Sliding), 15.0);
        assert_eq!(regulator.update(Excessive), 15.0);
        // Extreme: 2 * 2 = 4 mm, limited to 3 mm per update, then the bound.
        assert_eq!(regulator.update(Extreme), 18.0);
        assert_eq!(regulator.update(Extreme), 20.0);
        assert_eq!(regulator.update(Extreme), 20.0);
    }

    #[test]
    fn bad_configuration_and_states_are_errors() {
        let config = WidthRegulatorConfig {
            gain_mm: 0.0,
            ..Default::default()
        };
        let err = WidthRegulator::new(config, 10.0).unwrap_err().to_string();
        assert!(err.contains("width_regulation.gain_mm"), "{err}");
        assert!(WidthRegulator::new(WidthRegulatorConfig::default(), 100.0).is_err());
        assert!(GraspState::from_value(4).is_err());
        assert_eq!(GraspState::from_value(3).unwrap(), Extreme);
    }
}
