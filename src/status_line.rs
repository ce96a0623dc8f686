//! The live one-line status of `handsight run` on stderr: phase, simulated
//! time, coverage per arm, pushes and the current belief, redrawn in place.
//! Shown only when stderr is a terminal or `--progress` asks for it; it
//! never changes what the mission does.

use std::io::{IsTerminal, Write};

use handsight_behaviors::mission::{BeliefStage, CycleRecord, MissionPhase};

/// Simulated time between redraws, s (10 Hz at real time).
const REDRAW_PERIOD_S: f64 = 0.1;

/// The phase's short name.
pub fn phase_name(phase: MissionPhase) -> &'static str {
    match phase {
        MissionPhase::Exploring => "exploring",
        MissionPhase::Classifying => "classifying",
        MissionPhase::Verifying => "verifying",
        MissionPhase::Lifting => "lifting",
        MissionPhase::Done => "done",
    }
}

/// The status line's state: the belief it shows and when it last drew.
#[derive(Debug)]
pub struct StatusLine {
    enabled: bool,
    last_drawn_s: Option<f64>,
    belief: String,
}

impl StatusLine {
    /// A status line shown if `forced` or stderr is a terminal.
    pub fn new(forced: bool) -> Self {
        Self {
            enabled: forced || std::io::stderr().is_terminal(),
            last_drawn_s: None,
            belief: "none".to_string(),
        }
    }

    /// The text for one cycle (also keeps the latest belief); `class_names`
    /// names the object indices.
    pub fn text(&mut self, cycle: &CycleRecord, class_names: &[String]) -> String {
        if let Some(b) = cycle.beliefs.last() {
            let name = class_names
                .get(b.combined.object)
                .map(String::as_str)
                .unwrap_or("?");
            let stage = match b.stage {
                BeliefStage::SingleHand => format!("push {}", b.push_index),
                BeliefStage::Verification => "verified".to_string(),
            };
            self.belief = format!(
                "#{} {} {} {:.2} ({stage})",
                b.contact_id,
                b.combined.weight.name(),
                name,
                b.combined_confidence
            );
        }
        format!(
            "{:<11} t {:>6.1} s | coverage L {:>5.1} % R {:>5.1} % | pushes {:>2} | belief {}",
            phase_name(cycle.phase),
            cycle.observation.time_s,
            cycle.coverage.left * 100.0,
            cycle.coverage.right * 100.0,
            cycle.pushes,
            self.belief
        )
    }

    /// Redraws after a cycle, at most every [`REDRAW_PERIOD_S`] of simulated
    /// time (and always when a belief arrived or the mission is done).
    pub fn update(&mut self, cycle: &CycleRecord, class_names: &[String]) {
        if !self.enabled {
            return;
        }
        let t = cycle.observation.time_s;
        let due = self
            .last_drawn_s
            .is_none_or(|last| t - last >= REDRAW_PERIOD_S || t < last);
        let text = self.text(cycle, class_names);
        if due || !cycle.beliefs.is_empty() || cycle.phase == MissionPhase::Done {
            self.last_drawn_s = Some(t);
            let mut err = std::io::stderr().lock();
            let _ = write!(err, "\r\x1b[2K{text}");
            let _ = err.flush();
        }
    }

    /// Ends the line so later output starts on a fresh one.
    pub fn finish(&mut self) {
        if self.enabled && self.last_drawn_s.is_some() {
            let mut err = std::io::stderr().lock();
            let _ = writeln!(err);
            let _ = err.flush();
        }
    }
}
