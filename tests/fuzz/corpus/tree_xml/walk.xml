<?xml version="1.0" encoding="UTF-8"?>
<!--
  Experiment: decoupled visual servoing with the base trotting (thesis). Search, then Walk
  with no alignment first: the base trots forward (yaw rate from the end-effector's yaw error)
  while joints 5-7 keep the target centred in the image. Succeeds at ee_object_distance.
  Run with tools/sag run on a scenario whose mission.tree names this file. Built from the SAG
  nodes only (libs/behavior/src/sag/sag_nodes.cpp); {braces} are the supervisor's options.
-->
<root BTCPP_format="4" main_tree_to_execute="WalkExperiment">
  <BehaviorTree ID="WalkExperiment">
    <Sequence name="Mission">
      <Phase phase="search">
        <SubTree ID="Search" name="Search" _autoremap="true"/>
      </Phase>
      <Phase phase="approach">
        <ReactiveSequence name="Approach">
          <TargetVisible name="TargetTracked" within_msec="{lost_timeout_msec}"/>
          <Walk ee_object_distance="{ee_object_distance}"/>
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
