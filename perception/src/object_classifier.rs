//! The classifier interface: one window in, two distributions out.

use crate::{PerceptionError, Posterior, Window};

/// Maps a window (with its modality availability and hand mask, both carried
/// by [`Window`]) to a distribution over the 34 object classes and one over
/// the 4 weight classes.
///
/// Two implementations: [`LearnedClassifier`](crate::LearnedClassifier), the
/// paper's network (the default everywhere), and
/// [`CalibratedClassifier`](crate::CalibratedClassifier), which samples from
/// the simulator's ground truth with configured error rates.
pub trait ObjectClassifier {
    /// Classifies one window. Errors on a malformed window (wrong shape,
    /// non-finite values) or a classifier that cannot answer.
    fn classify(&mut self, window: &Window) -> Result<Posterior, PerceptionError>;

    /// Classifies every window of a push, in order.
    fn classify_all(&mut self, windows: &[Window]) -> Result<Vec<Posterior>, PerceptionError> {
        windows.iter().map(|w| self.classify(w)).collect()
    }
}
