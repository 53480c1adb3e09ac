<?xml version="1.0" encoding="UTF-8"?>
<!--
  QuadSAG supervisor tree: Search, Approach, Grasp (BehaviorTree.CPP v4 format, opens in Groot2).
  Entries in {braces} are set from the supervisor options (SagOptions) at start:
  target_class, grasp_class, detect_max_age_msec, lost_timeout_msec, grasp_timeout_msec,
  max_grasps, max_grasp_attempts, max_search_rotations, max_reacquisitions, ee_object_distance,
  yaw_tolerance. The subtrees share the main blackboard (_autoremap).
-->
<root BTCPP_format="4" main_tree_to_execute="SAG">
  <BehaviorTree ID="SAG">
    <Sequence name="Mission">
      <SetBlackboard name="ClearNotFound" value="false" output_key="{not_found}"/>
      <!-- Losing the object during approach or grasp fails the attempt: search again. -->
      <RetryUntilSuccessful name="Reacquire" num_attempts="{max_reacquisitions}">
        <Fallback name="Attempt">
          <Sequence name="SearchApproachGrasp">
            <Phase phase="search">
              <SubTree ID="Search" name="Search" _autoremap="true"/>
            </Phase>
            <Phase phase="approach">
              <SubTree ID="Approach" name="Approach" _autoremap="true"/>
            </Phase>
            <Phase phase="grasp">
              <SubTree ID="Grasp" name="Grasp" _autoremap="true"/>
            </Phase>
          </Sequence>
          <!-- A search that found nothing ends the retries (and the mission, below). -->
          <CheckBool name="SearchGaveUp" value="{not_found}" expected="true"/>
        </Fallback>
      </RetryUntilSuccessful>
      <CheckBool name="ObjectWasFound" value="{not_found}" expected="false"/>
    </Sequence>
  </BehaviorTree>

  <!-- Home posture; look near (the camera down at the ground 0.7-1.3 m ahead, which home sees
       only from about 1.55 m); wrist circle to one limit, look back left and right; the same on
       the other side; then yaw the base by pi and repeat. Ends as soon as the target is detected,
       but only from the home posture on: what the camera sees on the way there (the horizon,
       from the start posture) would pick a far object over a near one. -->
  <BehaviorTree ID="Search">
    <Sequence name="Search">
      <SetDetectorTarget name="DetectTarget" class="{target_class}"/>
      <SearchSides first="{first_side}" second="{second_side}"/>
      <HomePosture/>
      <ReactiveFallback name="UntilDetected">
        <TargetVisible name="TargetDetected" within_msec="{detect_max_age_msec}"/>
        <Sequence name="Sweep">
          <Repeat name="Rotations" num_cycles="{max_search_rotations}">
            <Sequence name="SweepAndTurn">
              <LookNear name="LookNear"/>
              <WristCircle name="CircleFirst" side="{first_side}"/>
              <LookBack name="LookBackFirstLeft" side="left"/>
              <LookBack name="LookBackFirstRight" side="right"/>
              <WristCircle name="CircleSecond" side="{second_side}"/>
              <LookBack name="LookBackSecondLeft" side="left"/>
              <LookBack name="LookBackSecondRight" side="right"/>
              <RotateBasePi/>
            </Sequence>
          </Repeat>
          <SetBlackboard name="MarkNotFound" value="true" output_key="{not_found}"/>
          <AlwaysFailure name="NotFound"/>
        </Sequence>
      </ReactiveFallback>
    </Sequence>
  </BehaviorTree>

  <!-- Align (wrist to the circle/segment intersection, servoing, base yaw as the EE), then walk
       until the end-effector is ee_object_distance from the object; fails if the object is lost. -->
  <BehaviorTree ID="Approach">
    <ReactiveSequence name="Approach">
      <TargetVisible name="TargetTracked" within_msec="{lost_timeout_msec}"/>
      <Sequence name="AlignAndWalk">
        <Align yaw_tolerance="{yaw_tolerance}"/>
        <Walk ee_object_distance="{ee_object_distance}"/>
      </Sequence>
    </ReactiveSequence>
  </BehaviorTree>

  <!-- Detect the grasp class, request grasps, then try the candidates best first. -->
  <BehaviorTree ID="Grasp">
    <Sequence name="Grasp">
      <ReactiveSequence name="Prepare">
        <TargetVisible name="TargetTracked" within_msec="{lost_timeout_msec}"/>
        <Sequence name="DetectAndRequest">
          <SetDetectorTarget name="DetectGraspClass" class="{grasp_class}"/>
          <Timeout name="GraspReplyTimeout" msec="{grasp_timeout_msec}">
            <RequestGrasps class="{grasp_class}" max_grasps="{max_grasps}"/>
          </Timeout>
        </Sequence>
      </ReactiveSequence>
      <RetryUntilSuccessful name="Candidates" num_attempts="{max_grasp_attempts}">
        <Sequence name="Attempt">
          <NextGraspCandidate index="{grasp_index}"/>
          <!-- The grasp is in the world frame: placing the base and the wrist for it needs no
               fresh sighting (the camera may lose a small object while the wrist moves down). -->
          <Timeout name="PlaceTimeout" msec="20000">
            <Sequence name="PlaceBase">
              <WristAdjustHeight/>
              <MoveForwardGrasp/>
              <AdjustPitch/>
            </Sequence>
          </Timeout>
          <!-- A candidate the arm cannot reach in time is given up for the next one. -->
          <Timeout name="ReachTimeout" msec="12000">
            <ReachGrasp/>
          </Timeout>
          <Timeout name="CloseTimeout" msec="3000">
            <CloseGripper/>
          </Timeout>
          <Timeout name="LiftTimeout" msec="8000">
            <Lift/>
          </Timeout>
          <ObjectInGripper name="VerifyHeld"/>
        </Sequence>
      </RetryUntilSuccessful>
    </Sequence>
  </BehaviorTree>

  <!-- Palette for Groot2 (checked against the registered nodes when loaded). -->
  <TreeNodesModel>
    <Action ID="HomePosture"/>
    <Action ID="LookNear"/>
    <Action ID="WristCircle">
      <input_port name="side" type="Side" default="left">left or right</input_port>
    </Action>
    <Action ID="LookBack">
      <input_port name="side" type="Side" default="left">left or right</input_port>
    </Action>
    <Action ID="RotateBasePi"/>
    <Action ID="Align">
      <input_port name="yaw_tolerance" type="double" default="0.05">rad</input_port>
    </Action>
    <Action ID="Walk">
      <input_port name="ee_object_distance" type="double" default="0.6">m</input_port>
    </Action>
    <Action ID="WristAdjustHeight"/>
    <Action ID="MoveForwardGrasp"/>
    <Action ID="AdjustPitch"/>
    <Action ID="ReachGrasp"/>
    <Action ID="CloseGripper"/>
    <Action ID="Lift"/>
    <Action ID="SetDetectorTarget">
      <input_port name="class" type="string">object class</input_port>
    </Action>
    <Action ID="RequestGrasps">
      <input_port name="class" type="string">class to compute grasps for</input_port>
      <input_port name="max_grasps" type="int" default="5">top-K wanted</input_port>
    </Action>
    <Action ID="NextGraspCandidate">
      <output_port name="index" type="int">index of the selected candidate</output_port>
    </Action>
    <Action ID="SearchSides">
      <output_port name="first" type="Side">side searched first</output_port>
      <output_port name="second" type="Side">the other side</output_port>
    </Action>
    <Condition ID="TargetVisible">
      <input_port name="within_msec" type="int" default="300">max age of the latest sighting</input_port>
    </Condition>
    <Condition ID="ObjectInGripper"/>
    <Condition ID="CheckBool">
      <input_port name="value" type="bool"/>
      <input_port name="expected" type="bool" default="true"/>
    </Condition>
    <Decorator ID="Phase">
      <input_port name="phase" type="Phase">search, approach or grasp</input_port>
    </Decorator>
    <SubTree ID="Search"/>
    <SubTree ID="Approach"/>
    <SubTree ID="Grasp"/>
  </TreeNodesModel>
</root>
