//! Beliefs on `/perception/beliefs`: each [`BeliefEvent`] is two
//! `handsight_msgs/ClassifierBelief` messages, `object` (34 labels) then
//! `weight` (4 labels), both carrying the contact, push index, stage,
//! hands and time span the belief came from; and back, for the re-run.

use anyhow::{bail, Context};
use handsight_behaviors::mission::{BeliefEvent, BeliefStage};
use handsight_bridge::mcap::msgs::builtin_interfaces::Time;
use handsight_bridge::mcap::msgs::handsight_msgs::ClassifierBelief;
use handsight_bridge::mcap::msgs::std_msgs::Header;
use handsight_bridge::mcap::{time_s_to_ns, WORLD_FRAME};
use handsight_perception::{WeightClass, OBJECT_CLASSES, WEIGHT_CLASSES};
use handsight_robot::Hand;

/// `classifier` of the object head's message.
pub const OBJECT_HEAD: &str = "object";
/// `classifier` of the weight head's message.
pub const WEIGHT_HEAD: &str = "weight";

/// The stage as recorded: `single_hand` or `verification`.
pub fn stage_name(stage: BeliefStage) -> &'static str {
    match stage {
        BeliefStage::SingleHand => "single_hand",
        BeliefStage::Verification => "verification",
    }
}

/// The two messages of one belief, stamped `t_ns` (the cycle it finished
/// in); `class_names` are the 34 object classes in classifier order.
pub fn belief_messages(
    event: &BeliefEvent,
    class_names: &[String],
    t_ns: u64,
) -> anyhow::Result<[ClassifierBelief; 2]> {
    if class_names.len() != OBJECT_CLASSES {
        bail!(
            "the mission names {} object classes, the classifier has {OBJECT_CLASSES}",
            class_names.len()
        );
    }
    let object_name = |i: usize| {
        class_names
            .get(i)
            .cloned()
            .with_context(|| format!("object class {i} is outside the {OBJECT_CLASSES} classes"))
    };
    let start = Time::from_nanos(time_s_to_ns("belief start_time_s", event.start_time_s)?);
    let end = Time::from_nanos(time_s_to_ns("belief end_time_s", event.end_time_s)?);
    let common = ClassifierBelief {
        header: Header::new(t_ns, WORLD_FRAME),
        window_count: event.windows as u32,
        contact_id: event.contact_id,
        push_index: event.push_index,
        stage: stage_name(event.stage).into(),
        hands: event.hands.iter().map(|h| h.name().to_string()).collect(),
        start,
        end,
        ..ClassifierBelief::default()
    };
    let object = ClassifierBelief {
        classifier: OBJECT_HEAD.into(),
        labels: class_names.to_vec(),
        probabilities: event.posterior.object.iter().map(|&p| p as f32).collect(),
        decision: object_name(event.decision.object)?,
        confidence: event.object_confidence as f32,
        combined_decision: object_name(event.combined.object)?,
        combined_confidence: event.combined_confidence as f32,
        ..common.clone()
    };
    let weight = ClassifierBelief {
        classifier: WEIGHT_HEAD.into(),
        labels: WeightClass::ALL
            .iter()
            .map(|w| w.name().to_string())
            .collect(),
        probabilities: event.posterior.weight.iter().map(|&p| p as f32).collect(),
        decision: event.decision.weight.name().into(),
        confidence: event.weight_confidence as f32,
        combined_decision: event.combined.weight.name().into(),
        combined_confidence: 0.0,
        ..common
    };
    Ok([object, weight])
}

/// One recorded belief as the re-run needs it: what to recompute and what
/// was decided.
#[derive(Clone, Debug, PartialEq)]
pub struct RecordedBelief {
    /// The contact.
    pub contact_id: u32,
    /// Push number (0: verification).
    pub push_index: u32,
    /// `single_hand` or `verification`.
    pub stage: String,
    /// The hands whose frames were classified.
    pub hands: Vec<Hand>,
    /// First classified frame, ns.
    pub start_ns: u64,
    /// Last classified frame, ns.
    pub end_ns: u64,
    /// Windows classified.
    pub windows: u32,
    /// Decided object class index.
    pub object: usize,
    /// Its vote confidence.
    pub object_confidence: f32,
    /// Object probabilities as recorded.
    pub object_probabilities: Vec<f32>,
    /// Decided weight class index.
    pub weight: usize,
    /// Its vote confidence.
    pub weight_confidence: f32,
    /// Weight probabilities as recorded.
    pub weight_probabilities: Vec<f32>,
    /// When it was logged, ns.
    pub log_time_ns: u64,
}

fn hands_of(names: &[String]) -> anyhow::Result<Vec<Hand>> {
    names
        .iter()
        .map(|n| match n.as_str() {
            "left" => Ok(Hand::Left),
            "right" => Ok(Hand::Right),
            other => bail!("hand {other:?}: expected \"left\" or \"right\""),
        })
        .collect()
}

fn index_of(
    labels: &[String],
    decision: &str,
    expected: usize,
    head: &str,
) -> anyhow::Result<usize> {
    if labels.len() != expected {
        bail!(
            "{head} belief has {} labels, expected {expected}",
            labels.len()
        );
    }
    labels
        .iter()
        .position(|l| l == decision)
        .with_context(|| format!("{head} decision {decision:?} is not one of its labels"))
}

/// Pairs a belief's two recorded messages (`object` then `weight`, as
/// [`belief_messages`] writes them) back into one.
pub fn recorded_belief(
    object: &ClassifierBelief,
    weight: &ClassifierBelief,
    log_time_ns: u64,
) -> anyhow::Result<RecordedBelief> {
    if object.classifier != OBJECT_HEAD || weight.classifier != WEIGHT_HEAD {
        bail!(
            "expected an object then a weight belief, found {:?} then {:?}",
            object.classifier,
            weight.classifier
        );
    }
    let same = object.contact_id == weight.contact_id
        && object.push_index == weight.push_index
        && object.start == weight.start
        && object.end == weight.end
        && object.hands == weight.hands;
    if !same {
        bail!(
            "object and weight beliefs disagree on their push (contact {} push {} vs contact {} push {})",
            object.contact_id,
            object.push_index,
            weight.contact_id,
            weight.push_index
        );
    }
    Ok(RecordedBelief {
        contact_id: object.contact_id,
        push_index: object.push_index,
        stage: object.stage.clone(),
        hands: hands_of(&object.hands)?,
        start_ns: object.start.as_nanos(),
        end_ns: object.end.as_nanos(),
        windows: object.window_count,
        object: index_of(
            &object.labels,
            &object.decision,
            OBJECT_CLASSES,
            OBJECT_HEAD,
        )?,
        object_confidence: object.confidence,
        object_probabilities: object.probabilities.clone(),
        weight: index_of(
            &weight.labels,
            &weight.decision,
            WEIGHT_CLASSES,
            WEIGHT_HEAD,
        )?,
        weight_confidence: weight.confidence,
        weight_probabilities: weight.probabilities.clone(),
        log_time_ns,
    })
}
