<?xml version="1.0" encoding="UTF-8"?>
<!--
  Tactile hide-and-seek retrieval (paper 003, Fig. 2), the decision flow of
  handsight's mission. The task nodes are registered by
  handsight_behaviors::tasks::register_task_nodes and documented in
  behaviors/src/tasks/ (ports, units, return per outcome, what a halt does).

  - Both arms explore in parallel, each in its own region (ArmSearch x 2).
  - On contact, that arm pushes and classifies; while the confidence is
    below tau_cls it re-pushes, at most {max_repushes} (3) times.
  - A non-target is marked as a collision region and that arm resumes its
    lanes, lifting over it (ExploreLane re-plans over the marked regions).
  - A confident target ends the Parallel: the other arm is halted (it stops
    exploring), then both hands verify it; if still the target: force
    allocation, admittance grasp with the weight-informed grip force, lift
    10 cm, hold 2 s: retrieved. Verification names the target only at an
    object confidence of runtime.verification_threshold (0.8) or more.
  - If verification rejects it, it is marked and both arms resume (the
    outer retry starts a new attempt). If verification ended before
    classifying it (no feasible grasp, a hand touched something on the
    way) or the grasp failed after it named the target, it stays
    undecided (IsUndecided, at most runtime.max_verification_attempts
    verifications): not marked, so a sweep that meets it again takes it
    up.
  - Handsight's extension to the paper's flow (the Verify subtree): a
    verification that found no feasible grasp (its neighbours leave no
    room for a hand) has one hand push the candidate to where a grasp fits
    (Singulate, at most runtime.max_singulations per contact), then
    verifies it again.
  - A sweep that meets a known object again (recognised by its estimated
    centre) does not push it again: a decided one is marked where it
    stands and lifted over; an undecided one is taken up (ExploreLane).
  - When neither arm can sweep any more (every reachable voxel explored):
    handsight's extension to the paper's flow first makes up to
    runtime.max_revisits (2) revisits of the contacts whose evidence gave
    the target the most probability (PickRevisit; one whose verification
    named the target below the threshold may be revisited once more) and
    verifies each with both hands; only a verification naming the target
    leads to the grasp. Then not_found.

  Blackboard entries the runtime sets: evidence_policy (max_confidence |
  fused), confidence_threshold (tau_cls), verification_threshold,
  max_repushes.
-->
<root BTCPP_format="4" main_tree_to_execute="Retrieve">
  <BehaviorTree ID="Retrieve">
    <RetryUntilSuccessful name="search_again_after_a_rejection" num_attempts="-1">
      <Fallback name="finished_or_attempt">
        <Sequence name="not_found">
          <SearchComplete name="every_reachable_voxel_explored"/>
          <IfThenElse name="revisit_or_end">
            <PickRevisit name="likeliest_target_left" contact="{candidate}"/>
            <Sequence name="verify_grasp_lift_revisited">
              <SubTree ID="Verify" name="bimanual_verification_again" contact="{candidate}" verification_threshold="{verification_threshold}"/>
              <AllocateGraspForce name="force_allocation_revisited" contact="{candidate}" grip_force_left_n="{grip_force_left_n}" grip_force_right_n="{grip_force_right_n}"/>
              <GraspLiftHold name="grasp_lift_10cm_hold_2s_revisited" contact="{candidate}"/>
              <EndMission name="end_retrieved_on_revisit" outcome="retrieved"/>
            </Sequence>
            <EndMission name="end_not_found" outcome="not_found"/>
          </IfThenElse>
        </Sequence>
        <Sequence name="attempt">
          <Parallel name="bimanual_exploration" success_count="1" failure_count="1">
            <SubTree ID="ArmSearch" name="left_arm" hand="left" candidate="{candidate}" evidence_policy="{evidence_policy}" confidence_threshold="{confidence_threshold}" max_repushes="{max_repushes}"/>
            <SubTree ID="ArmSearch" name="right_arm" hand="right" candidate="{candidate}" evidence_policy="{evidence_policy}" confidence_threshold="{confidence_threshold}" max_repushes="{max_repushes}"/>
            <WatchSearch name="until_neither_arm_can_sweep"/>
          </Parallel>
          <Fallback name="retrieve_or_reject">
            <Sequence name="verify_grasp_lift">
              <SubTree ID="Verify" name="bimanual_verification" contact="{candidate}" verification_threshold="{verification_threshold}"/>
              <AllocateGraspForce name="force_allocation" contact="{candidate}" grip_force_left_n="{grip_force_left_n}" grip_force_right_n="{grip_force_right_n}"/>
              <GraspLiftHold name="grasp_lift_10cm_hold_2s" contact="{candidate}"/>
              <EndMission name="end_retrieved" outcome="retrieved"/>
            </Sequence>
            <ForceFailure name="search_on">
              <Fallback name="later_or_mark">
                <IsUndecided name="verification_or_grasp_failed_tries_left" contact="{candidate}"/>
                <MarkNonTarget name="mark_rejected" contact="{candidate}"/>
              </Fallback>
            </ForceFailure>
          </Fallback>
        </Sequence>
      </Fallback>
    </RetryUntilSuccessful>
  </BehaviorTree>

  <BehaviorTree ID="Verify">
    <Fallback name="verify_or_singulate">
      <VerifyBimanual name="verify" contact="{contact}"/>
      <Sequence name="singulate_then_verify">
        <Singulate name="push_clear_of_neighbours" contact="{contact}"/>
        <VerifyBimanual name="verify_after_singulation" contact="{contact}"/>
      </Sequence>
    </Fallback>
  </BehaviorTree>
  <BehaviorTree ID="ArmSearch">
    <RetryUntilSuccessful name="next_contact" num_attempts="-1">
      <Sequence name="contact">
        <ExploreLane name="sweep_lanes" hand="{hand}" contact="{contact}"/>
        <Fallback name="classify_or_mark">
          <Sequence name="classify">
            <PushClassify name="push" hand="{hand}" contact="{contact}"/>
            <Fallback name="confident_or_out_of_pushes">
              <IsConfident name="confident" contact="{contact}"/>
              <RetryUntilSuccessful name="re_pushes" num_attempts="{max_repushes}">
                <Sequence name="re_push">
                  <Repush name="repush" hand="{hand}" contact="{contact}"/>
                  <IsConfident name="confident_now" contact="{contact}"/>
                </Sequence>
              </RetryUntilSuccessful>
              <AlwaysSuccess name="keep_the_belief_as_it_is"/>
            </Fallback>
            <IsTarget name="is_target" contact="{contact}"/>
            <SetBlackboard name="candidate" value="{contact}" output_key="candidate"/>
          </Sequence>
          <ForceFailure name="resume_lanes">
            <MarkNonTarget name="mark_non_target" contact="{contact}"/>
          </ForceFailure>
        </Fallback>
      </Sequence>
    </RetryUntilSuccessful>
  </BehaviorTree>

  <TreeNodesModel>
    <Action ID="AllocateGraspForce">
      <input_port name="contact" type="int">the contact (object candidate) id</input_port>
      <output_port name="grip_force_left_n" type="double">left hand normal force, N</output_port>
      <output_port name="grip_force_right_n" type="double">right hand normal force, N</output_port>
    </Action>
    <Action ID="EndMission">
      <input_port name="outcome" type="std::string">retrieved | not_found</input_port>
      <input_port name="reason" type="std::string" default="">why, for the report</input_port>
    </Action>
    <Action ID="ExploreLane">
      <input_port name="hand" type="std::string">which arm: left | right</input_port>
      <output_port name="contact" type="int">the id of the contact met</output_port>
    </Action>
    <Action ID="GraspLiftHold">
      <input_port name="contact" type="int">the contact (object candidate) id</input_port>
    </Action>
    <Condition ID="IsConfident">
      <input_port name="contact" type="int">the contact (object candidate) id</input_port>
      <input_port name="threshold" type="double" default="{confidence_threshold}">tau_cls: object confidence (max softmax probability) needed, in (0, 1]</input_port>
      <input_port name="evidence_policy" type="std::string" default="{evidence_policy}">how pushes combine: max_confidence (paper 003: the most confident push) | fused (product of the pushes' posteriors, each its windows' mean; the classifier's training prior counted once)</input_port>
    </Condition>
    <Condition ID="IsTarget">
      <input_port name="contact" type="int">the contact (object candidate) id</input_port>
      <input_port name="threshold" type="double" default="{confidence_threshold}">tau_cls: object confidence (max softmax probability) needed, in (0, 1]</input_port>
      <input_port name="evidence_policy" type="std::string" default="{evidence_policy}">how pushes combine: max_confidence (paper 003: the most confident push) | fused (product of the pushes' posteriors, each its windows' mean; the classifier's training prior counted once)</input_port>
    </Condition>
    <Condition ID="IsUndecided">
      <input_port name="contact" type="int">the contact (object candidate) id</input_port>
    </Condition>
    <Action ID="MarkNonTarget">
      <input_port name="contact" type="int">the contact (object candidate) id</input_port>
      <input_port name="evidence_policy" type="std::string" default="{evidence_policy}">how pushes combine: max_confidence (paper 003: the most confident push) | fused (product of the pushes' posteriors, each its windows' mean; the classifier's training prior counted once)</input_port>
    </Action>
    <Action ID="PickRevisit">
      <output_port name="contact" type="int">the contact to revisit (the likeliest target)</output_port>
    </Action>
    <Action ID="PushClassify">
      <input_port name="hand" type="std::string">which arm: left | right</input_port>
      <input_port name="contact" type="int">the contact (object candidate) id</input_port>
    </Action>
    <Action ID="Repush">
      <input_port name="hand" type="std::string">which arm: left | right</input_port>
      <input_port name="contact" type="int">the contact (object candidate) id</input_port>
      <input_port name="max_repushes" type="int" default="{max_repushes}">re-pushes allowed per contact after the first push</input_port>
    </Action>
    <Condition ID="SearchComplete">
    </Condition>
    <Action ID="Singulate">
      <input_port name="contact" type="int">the contact (object candidate) id</input_port>
    </Action>
    <Action ID="VerifyBimanual">
      <input_port name="contact" type="int">the contact (object candidate) id</input_port>
      <input_port name="threshold" type="double" default="{verification_threshold}">object confidence verification needs to name the target, in [0, 1]</input_port>
    </Action>
    <Action ID="WatchSearch">
    </Action>
  </TreeNodesModel>
</root>
