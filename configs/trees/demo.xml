<?xml version="1.0" encoding="UTF-8"?>
<!--
  A rehearsal of the tactile retrieval mission's decision flow, made of
  BehaviorTree.CPP built-in nodes only: the hands' motions are Sleeps and the
  classifier is a script, so it runs anywhere, without a robot.

  Lanes are swept in turn; lane 2 holds an object. Push-and-classify retries
  until the confidence reaches tau_cls = 0.9 (up to four pushes, as in the
  paper: one push and three re-pushes). A confident target is then grasped
  with both hands in parallel, lifted and held for 2 s.

  handsight tree run configs/trees/demo.xml
-->
<root BTCPP_format="4" main_tree_to_execute="Demo">
  <BehaviorTree ID="Demo">
    <Sequence name="mission">
      <Script name="init" code="lane := 0; pushes := 0; confidence := 0.0; found := false; tau_cls := 0.9"/>
      <Timeout name="search_time_limit" msec="20000">
        <Fallback name="search">
          <Repeat name="lanes" num_cycles="4">
            <Sequence name="lane">
              <SubTree ID="SweepLane" _autoremap="true" _post="lane += 1"/>
              <ScriptCondition name="keep_searching" code="!found"/>
            </Sequence>
          </Repeat>
          <ScriptCondition name="target_found" code="found"/>
        </Fallback>
      </Timeout>
      <ScriptCondition name="verified" code="found &amp;&amp; confidence &gt;= tau_cls"/>
      <Parallel name="bimanual_grasp" success_count="-1">
        <Sleep name="close_left_hand" msec="300"/>
        <Sleep name="close_right_hand" msec="300"/>
      </Parallel>
      <Sleep name="lift_and_hold" msec="2000"/>
    </Sequence>
  </BehaviorTree>

  <BehaviorTree ID="SweepLane">
    <Sequence name="sweep_lane">
      <Sleep name="sweep" msec="500"/>
      <IfThenElse name="on_contact">
        <ScriptCondition name="contact" code="lane == 2"/>
        <SubTree ID="PushAndClassify" _autoremap="true"/>
        <AlwaysSuccess name="lane_clear"/>
      </IfThenElse>
    </Sequence>
  </BehaviorTree>

  <BehaviorTree ID="PushAndClassify">
    <RetryUntilSuccessful name="re_push" num_attempts="4">
      <Sequence name="push_and_classify">
        <Sleep name="push" msec="200" _onSuccess="pushes += 1; confidence = 0.45 + 0.25 * pushes"/>
        <ScriptCondition name="confident" code="confidence &gt;= tau_cls" _onSuccess="found = true"/>
      </Sequence>
    </RetryUntilSuccessful>
  </BehaviorTree>
</root>
