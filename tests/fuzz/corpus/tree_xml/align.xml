<?xml version="1.0" encoding="UTF-8"?>
<!--
  Experiment: alignment (thesis). Search, then Align only: the wrist goes to the intersection
  of its circle with the base-object segment (clamped to the wrist limits) while the camera
  servos on the target, and the base yaws until the end-effector faces it. Succeeds when
  aligned (tools/run result "done"); fails if the target is lost.
  Run with tools/sag run on a scenario whose mission.tree names this file. Built from the SAG
  nodes only (libs/behavior/src/sag/sag_nodes.cpp); {braces} are the supervisor's options.
-->
<root BTCPP_format="4" main_tree_to_execute="AlignExperiment">
  <BehaviorTree ID="AlignExperiment">
    <Sequence name="Mission">
      <Phase phase="search">
        <SubTree ID="Search" name="Search" _autoremap="true"/>
      </Phase>
      <Phase phase="approach">
        <ReactiveSequence name="Approach">
          <TargetVisible name="TargetTracked" within_msec="{lost_timeout_msec}"/>
          <Align yaw_tolerance="{yaw_tolerance}"/>
        </ReactiveSequence>
      </Phase>
    </Sequence>
  </BehaviorTree>

  <!-- The SAG tree's search (configs/trees/sag.xml), ending in failure when nothing is found. -->
  <BehaviorTree ID="Search">
    <Sequence name="Search">
      <SetDetectorTarget name="DetectTarget" class="{target_class}"/>
      <SearchSides first="{first_side}" second="{second_side}"/>
      <ReactiveFallback name="UntilDetected">
        <TargetVisible name="TargetDetected" within_msec="{detect_max_age_msec}"/>
        <Sequence name="Sweep">
          <HomePosture/>
          <Repeat name="Rotations" num_cycles="{max_search_rotations}">
            <Sequence name="SweepAndTurn">
              <WristCircle name="CircleFirst" side="{first_side}"/>
              <LookBack name="LookBackFirstLeft" side="left"/>
              <LookBack name="LookBackFirstRight" side="right"/>
              <WristCircle name="CircleSecond" side="{second_side}"/>
              <LookBack name="LookBackSecondLeft" side="left"/>
              <LookBack name="LookBackSecondRight" side="right"/>
              <RotateBasePi/>
            </Sequence>
          </Repeat>
          <AlwaysFailure name="NotFound"/>
        </Sequence>
      </ReactiveFallback>
    </Sequence>
  </BehaviorTree>
</root>
