<?xml version="1.0" encoding="UTF-8"?>
<!--
  QuadSAG supervisor tree: Search, Approach, Grasp (BehaviorTree.CPP v4 format, opens in Groot2).
  Entries in {braces} are set from the supervisor options (SagOptions) at start:
  target_class, grasp_class, detect_max_age_msec, lost_timeout_msec, grasp_timeout_msec,
  max_grasps, max_grasp_attempts, max_search_rotations, max_reacquisitions, ee_object_distance,
  yaw_tolerance, target_tolerance (YAML key target_moved_tolerance), moved_persist_msec
  (target_moved_persist_s), moved_cut_margin (target_moved_cut_margin), reobserve_timeout_msec
  (reobserve_timeout_s), hold_verify_msec (hold_verify_s), close_view_shift
  (close_view_max_shift), still_tolerance, still_msec (still_window_s), still_timeout_msec
  (still_timeout_s), still_max_offset, reach_correction, reach_max_shift, reach_tip_drop,
  reach_track_sightings, reach_from_pregrasp (reach_track_from_pregrasp), reach_stall_msec
  (reach_stall_s). The subtrees share the main blackboard (_autoremap).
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
       from the start posture) would pick a far object over a near one. A target found closer
       than 0.35 m to the end-effector (under or behind the camera, e.g. left close in front by a
       failed grasp) is first stepped back from, the camera on it, so that the approach can
       align with it instead of losing it again. -->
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
      <StepBack name="StepBackIfClose" distance="0.35" within_msec="{lost_timeout_msec}"/>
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

  <!-- Detect the grasp class and request grasps (far view), then attempts, each of which:
       - from the second attempt on, looks again first (WristAboveGrasp: the wrist back above the
         last grasp, the camera servoing; a fresh sighting; a new request): a failed close, a
         reach timeout or a drop never leads to an old view's next candidate at an empty spot;
       - places the base for the best candidate, then looks again from the close view (the wrist
         camera above the object) and takes that view's best candidate (the far one stays when
         the close view gives none), walking to it again only when its pre-grasp is more
         than close_view_shift from the one the base was placed for;
       - reaches, closes, lifts and holds the object up for hold_verify_msec before it counts.
       From the wrist above the object until the fingers close, fresh 3D sightings farther than
       target_tolerance from where it was (relative to the grasp) for moved_persist_msec mean
       the object moved: the grasp phase fails with target_moved set, and the Reacquire loop
       searches and approaches it again.
       SagOptions YAML keys (the supervisor's config file): grasp_reply_timeout_s,
       max_grasps, max_grasp_attempts, target_moved_tolerance (m), target_moved_persist_s,
       reobserve_timeout_s,
       hold_verify_s, close_view_max_shift (m), lift_height, gripper_force,
       empty_gripper_opening. -->
  <BehaviorTree ID="Grasp">
    <Sequence name="Grasp">
      <SetBlackboard name="ClearMoved" value="false" output_key="{target_moved}"/>
      <SetBlackboard name="ClearRetry" value="false" output_key="{grasp_retry}"/>
      <ReactiveSequence name="Prepare">
        <TargetVisible name="TargetTracked" within_msec="{lost_timeout_msec}"/>
        <Sequence name="DetectAndRequest">
          <SetDetectorTarget name="DetectGraspClass" class="{grasp_class}"/>
          <!-- Grasps are computed for a still object; one that slid out of reach is
               approached again (moved). -->
          <Timeout name="StillTimeout" msec="{still_timeout_msec}">
            <WaitUntilStill tolerance="{still_tolerance}" msec="{still_msec}"
                            max_offset="{still_max_offset}" moved="{target_moved}"/>
          </Timeout>
          <Timeout name="GraspReplyTimeout" msec="{grasp_timeout_msec}">
            <RequestGrasps class="{grasp_class}" max_grasps="{max_grasps}"/>
          </Timeout>
        </Sequence>
      </ReactiveSequence>
      <RetryUntilSuccessful name="Attempts" num_attempts="{max_grasp_attempts}">
        <Fallback name="AttemptUnlessMoved">
          <Sequence name="Attempt">
            <Fallback name="FreshCandidates">
              <CheckBool name="FirstAttempt" value="{grasp_retry}" expected="false"/>
              <Sequence name="Reobserve">
                <Timeout name="ReobserveTimeout" msec="20000">
                  <WristAboveGrasp/>
                </Timeout>
                <HoldPlacement name="HoldForRetryView">
                  <Sequence name="RetryView">
                    <Timeout name="RetrySightingTimeout" msec="{reobserve_timeout_msec}">
                      <WaitForSighting name="RetrySighting"/>
                    </Timeout>
                    <Timeout name="RetryReplyTimeout" msec="{grasp_timeout_msec}">
                      <RequestGrasps name="RetryRequest" class="{grasp_class}" max_grasps="{max_grasps}"/>
                    </Timeout>
                  </Sequence>
                </HoldPlacement>
              </Sequence>
            </Fallback>
            <SetBlackboard name="MarkRetry" value="true" output_key="{grasp_retry}"/>
            <SelectBestGrasp index="{grasp_index}"/>
            <!-- The grasp is in the world frame: placing the base and the wrist needs no
                 sighting (the camera may lose a small object while the wrist moves down). Once
                 the wrist camera is above the object (its centroid differs from the far view's
                 by up to 10 cm for a lying bottle), a sighting away from the grasp until the
                 fingers close ends the phase. -->
            <Timeout name="WristTimeout" msec="20000">
              <WristAdjustHeight/>
            </Timeout>
            <NoteTargetAtGrasp name="TargetFromAbove"/>
            <ReactiveSequence name="UnlessMoved">
              <TargetNearGrasp tolerance="{target_tolerance}" within_msec="{detect_max_age_msec}"
                               persist_msec="{moved_persist_msec}"
                               cut_margin="{moved_cut_margin}" moved="{target_moved}"/>
              <Sequence name="PlaceLookReach">
                <Timeout name="PlaceTimeout" msec="20000">
                  <Sequence name="PlaceBase">
                    <MoveForwardGrasp/>
                    <AdjustPitch/>
                  </Sequence>
                </Timeout>
                <!-- Without a close-view candidate the base stays as placed for the far one:
                     standing up to re-place it moves the view (the centroid by up to 7 cm). -->
                <ForceSuccess name="LookAgain">
                  <Sequence name="CloseView">
                    <HoldPlacement name="HoldForCloseView">
                      <Sequence name="CloseViewRequest">
                        <Timeout name="CloseSightingTimeout" msec="{reobserve_timeout_msec}">
                          <WaitForSighting name="CloseSighting"/>
                        </Timeout>
                        <Timeout name="CloseReplyTimeout" msec="{grasp_timeout_msec}">
                          <RequestGrasps name="CloseRequest" class="{grasp_class}" max_grasps="{max_grasps}"/>
                        </Timeout>
                      </Sequence>
                    </HoldPlacement>
                    <!-- The same grasp seen better, reached from where the base is; without
                         one the far candidate stays (walking again with the hand above the
                         object knocks it). -->
                    <SelectBestGrasp name="BestCloseView" index="{grasp_index}"
                                     near_previous="{close_view_shift}"/>
                    <AdjustPitch name="AdjustPitchCloseView"/>
                  </Sequence>
                </ForceSuccess>
                <!-- A candidate the arm cannot reach in time, or a hand stalled for
                     reach_stall_msec (against the object's rim, at a joint limit), is given up
                     and the view renewed. Closed loop (reach_correction): fresh sightings shift
                     the reach target by up to reach_max_shift; an object that moved farther or
                     tipped fails the attempt, and the next one looks again and re-plans. -->
                <Timeout name="ReachTimeout" msec="12000">
                  <ReactiveSequence name="ClosedLoopReach">
                    <TrackTarget name="CorrectReach" enabled="{reach_correction}"
                                 max_shift="{reach_max_shift}" tip_drop="{reach_tip_drop}"
                                 sightings="{reach_track_sightings}"
                                 within_msec="{detect_max_age_msec}"
                                 persist_msec="{moved_persist_msec}"
                                 from_pregrasp="{reach_from_pregrasp}"/>
                    <ReachProgressing name="NotStalled" min_motion="0.01"
                                      msec="{reach_stall_msec}"/>
                    <ReachGrasp/>
                  </ReactiveSequence>
                </Timeout>
              </Sequence>
            </ReactiveSequence>
            <Timeout name="CloseTimeout" msec="3000">
              <CloseGripper/>
            </Timeout>
            <Timeout name="LiftTimeout" msec="8000">
              <Lift/>
            </Timeout>
            <HoldLifted msec="{hold_verify_msec}"/>
            <ObjectInGripper name="VerifyHeld"/>
          </Sequence>
          <!-- A moved object ends the attempts (and the phase, below). -->
          <CheckBool name="StopIfMoved" value="{target_moved}" expected="true"/>
        </Fallback>
      </RetryUntilSuccessful>
      <CheckBool name="TargetStayed" value="{target_moved}" expected="false"/>
    </Sequence>
  </BehaviorTree>

  <!-- Palette for Groot2 (checked against the registered nodes when loaded). -->
  <TreeNodesModel>
    <Action ID="HomePosture"/>
    <Action ID="LookNear"/>
    <Action ID="StepBack">
      <input_port name="distance" type="double" default="0.35">m, end-effector to object in base xy</input_port>
      <input_port name="within_msec" type="int" default="300">max age of the latest sighting</input_port>
    </Action>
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
    <Action ID="HoldLifted">
      <input_port name="msec" type="int" default="1500">time the lifted object must stay held</input_port>
    </Action>
    <Action ID="WristAboveGrasp"/>
    <Action ID="WaitForSighting"/>
    <Action ID="WaitUntilStill">
      <input_port name="tolerance" type="double" default="0.02">m, how far a still target's sightings spread</input_port>
      <input_port name="msec" type="int" default="600">time the target must stay within tolerance</input_port>
      <input_port name="max_offset" type="double" default="0.25">m, off the approach's end distance</input_port>
      <output_port name="moved" type="bool">set true when it slid out of reach</output_port>
    </Action>
    <Action ID="SelectBestGrasp">
      <output_port name="index" type="int">the best candidate of a reply not used yet</output_port>
      <input_port name="near_previous" type="double" default="0">m; &gt; 0: only a candidate this close to the replaced one, else the replaced one</input_port>
    </Action>
    <Condition ID="TargetNearGrasp">
      <input_port name="tolerance" type="double" default="0.07">m, how far the target may move</input_port>
      <input_port name="within_msec" type="int" default="300">max age of the 3D sighting</input_port>
      <input_port name="persist_msec" type="int" default="0">time the sightings must stay beyond tolerance</input_port>
      <input_port name="cut_margin" type="double" default="0">m more for a sighting whose box the image border cuts</input_port>
      <output_port name="moved" type="bool">set true when it fails</output_port>
    </Condition>
    <Condition ID="TrackTarget">
      <input_port name="enabled" type="bool" default="true">false: always SUCCESS, no shift</input_port>
      <input_port name="max_shift" type="double" default="0.02">m, largest horizontal correction</input_port>
      <input_port name="tip_drop" type="double" default="0.04">m, a centroid this much lower: tipped</input_port>
      <input_port name="sightings" type="int" default="5">median over this many latest sightings</input_port>
      <input_port name="within_msec" type="int" default="300">max age of the 3D sighting</input_port>
      <input_port name="persist_msec" type="int" default="300">time beyond max_shift or tip_drop to fail</input_port>
      <input_port name="from_pregrasp" type="double" default="0">m; &gt; 0: tracking starts with the hand this close to the pre-grasp</input_port>
    </Condition>
    <Condition ID="ReachProgressing">
      <input_port name="min_motion" type="double" default="0.01">m the end-effector must move per window</input_port>
      <input_port name="msec" type="int" default="3000">the window; &lt;= 0: never fails</input_port>
    </Condition>
    <Action ID="NoteTargetAtGrasp"/>
    <Decorator ID="HoldPlacement"/>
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
