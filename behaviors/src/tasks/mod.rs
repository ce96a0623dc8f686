//! The mission's task nodes (paper 003's decision flow is in
//! `configs/trees/retrieve.xml`; these are its leaves). Each starts and
//! polls skills in the shared [`crate::mission::MissionWorld`], never runs
//! a controller inside its tick, and says what it returns for each outcome
//! and what halting it does to the hands.

mod allocate_grasp_force;
mod arm_task_poll;
mod end_mission;
mod explore_lane;
mod grasp_lift_hold;
mod is_confident;
mod is_target;
mod is_undecided;
mod mark_non_target;
mod pick_revisit;
mod push_classify;
mod repush;
mod singulate;
mod task_context;
mod verify_bimanual;
mod watch_search;

pub use allocate_grasp_force::AllocateGraspForce;
pub use end_mission::EndMission;
pub use explore_lane::ExploreLane;
pub use grasp_lift_hold::GraspLiftHold;
pub use is_confident::IsConfident;
pub use is_target::IsTarget;
pub use is_undecided::IsUndecided;
pub use mark_non_target::MarkNonTarget;
pub use pick_revisit::PickRevisit;
pub use push_classify::PushClassify;
pub use repush::Repush;
pub use singulate::Singulate;
pub use task_context::mission_handle;
pub use verify_bimanual::VerifyBimanual;
pub use watch_search::{SearchComplete, WatchSearch};

use crate::tree::Registry;

/// The registration IDs of the task nodes.
pub const TASK_NODE_IDS: [&str; 15] = [
    "AllocateGraspForce",
    "EndMission",
    "ExploreLane",
    "GraspLiftHold",
    "IsConfident",
    "IsTarget",
    "IsUndecided",
    "MarkNonTarget",
    "PickRevisit",
    "PushClassify",
    "Repush",
    "SearchComplete",
    "Singulate",
    "VerifyBimanual",
    "WatchSearch",
];

/// Whether `id` is one of the task nodes.
pub fn is_task_node(id: &str) -> bool {
    TASK_NODE_IDS.contains(&id)
}

/// Registers every task node (for `handsight tree models` / Groot2 and for
/// checking trees). Built by a [`crate::mission::Mission`] the nodes find
/// the mission on the root blackboard; built anywhere else they load, and
/// a tick returns an error naming the node.
pub fn register_task_nodes(registry: &mut Registry) {
    macro_rules! stateful {
        ($t:ident, $id:literal, $ports:expr, $doc:literal) => {
            registry
                .register_stateful_action($id, $ports, $doc, |ctx| {
                    Ok($t {
                        handle: mission_handle(ctx),
                    })
                })
                .expect(concat!($id, " is registered once"))
        };
    }
    macro_rules! condition {
        ($t:ident, $id:literal, $ports:expr, $doc:literal) => {
            registry
                .register_condition($id, $ports, $doc, |ctx| {
                    Ok($t {
                        handle: mission_handle(ctx),
                    })
                })
                .expect(concat!($id, " is registered once"))
        };
    }
    macro_rules! sync {
        ($t:ident, $id:literal, $ports:expr, $doc:literal) => {
            registry
                .register_sync_action($id, $ports, $doc, |ctx| {
                    Ok($t {
                        handle: mission_handle(ctx),
                    })
                })
                .expect(concat!($id, " is registered once"))
        };
    }
    stateful!(
        ExploreLane,
        "ExploreLane",
        explore_lane::ports(),
        "One arm sweeps its zig-zag lanes (lifting over marked objects) until it meets an object"
    );
    stateful!(
        PushClassify,
        "PushClassify",
        push_classify::ports(),
        "First push (5 cm along the eq. 3 normal) at a contact, classified with one hand's tokens"
    );
    stateful!(
        Repush,
        "Repush",
        repush::ports(),
        "Go round the estimated object centre to a new side and push again, classified"
    );
    registry
        .register_stateful_action(
            "Singulate",
            singulate::ports(),
            "Push a candidate no bimanual grasp fits beside its neighbours to where one does, classified",
            |ctx| {
                Ok(Singulate {
                    handle: mission_handle(ctx),
                    hand: None,
                    moved_cloud: Vec::new(),
                })
            },
        )
        .expect("Singulate is registered once");
    condition!(
        IsConfident,
        "IsConfident",
        is_confident::ports(),
        "The contact's combined object confidence is at least tau_cls"
    );
    condition!(
        IsTarget,
        "IsTarget",
        is_target::ports(),
        "The contact's combined belief is the target (object and weight), confidently"
    );
    condition!(
        IsUndecided,
        "IsUndecided",
        is_undecided::ports(),
        "A candidate whose verification or grasp failed is still to be decided (taken up again, not marked)"
    );
    sync!(
        PickRevisit,
        "PickRevisit",
        pick_revisit::ports(),
        "Once the search is over: the contact whose evidence gives the target the most probability, to verify again"
    );
    sync!(
        MarkNonTarget,
        "MarkNonTarget",
        mark_non_target::ports(),
        "Mark the contact as a non-target collision region of the map"
    );
    stateful!(
        WatchSearch,
        "WatchSearch",
        Vec::new(),
        "RUNNING while an arm still sweeps; FAILURE once neither can"
    );
    condition!(
        SearchComplete,
        "SearchComplete",
        Vec::new(),
        "Both arms' searches are finished"
    );
    stateful!(
        VerifyBimanual,
        "VerifyBimanual",
        verify_bimanual::ports(),
        "Two-hand verification squeeze at 0.3 N, classified with both hands' tokens"
    );
    sync!(
        AllocateGraspForce,
        "AllocateGraspForce",
        allocate_grasp_force::ports(),
        "Each hand's grip force from the predicted weight class (Clarabel SOCP)"
    );
    stateful!(
        GraspLiftHold,
        "GraspLiftHold",
        grasp_lift_hold::ports(),
        "Admittance grip at the allocated force, lift 10 cm, hold 2 s"
    );
    sync!(
        EndMission,
        "EndMission",
        end_mission::ports(),
        "End the mission: retrieved | not_found"
    );
}
