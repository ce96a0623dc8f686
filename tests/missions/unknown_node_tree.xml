<?xml version="1.0" encoding="UTF-8"?>
<!-- Test 9: a tree whose node no one registered. -->
<root BTCPP_format="4" main_tree_to_execute="Retrieve">
  <BehaviorTree ID="Retrieve">
    <Sequence>
      <ExploreBothArms/>
      <TeleportTheTarget/>
    </Sequence>
  </BehaviorTree>
</root>
