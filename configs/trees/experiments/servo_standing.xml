<?xml version="1.0" encoding="UTF-8"?>
<!--
  Experiment: decoupled visual servoing (thesis) with the base standing. Search, then the wrist goes to
  its servoing position while joints 5-7 centre the target in the image (IBVS); the base holds
  its pose. Succeeds when the image error is below the servo's reached_error (tools/run result
  "done"); fails if the target is lost. Built from the SAG nodes only.
-->
<root BTCPP_format="4" main_tree_to_execute="ServoStandingExperiment">
  <BehaviorTree ID="ServoStandingExperiment">
    <Sequence name="Mission">
      <Phase phase="search">
        <SubTree ID="Search" name="Search" _autoremap="true"/>
      </Phase>
      <Phase phase="approach">
        <ReactiveSequence name="Approach">
          <TargetVisible name="TargetTracked" within_msec="{lost_timeout_msec}"/>
          <ServoStanding/>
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
