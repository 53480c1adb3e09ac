#pragma once
// The SAG node set: conditions over ARM_STATUS / DETECTIONS and actions that select the arm and
// base units of the arm controller (SAG_COMMAND), request grasps and switch the detector.
//
// Unit actions (StatefulAction) OR their units into this tick's SAG_COMMAND while RUNNING, so
// the command always equals the union of the running actions: a halted action simply stops
// contributing. Completion needs an ARM_STATUS that executes a command at least as new as the
// one in which the action started (sag_sequence), so stale "reached" bits never finish it.
//
//   HomePosture, WristCircle(side), LookBack(side), RotateBasePi, Align(yaw_tolerance),
//   Walk(ee_object_distance), WristAdjustHeight, MoveForwardGrasp, AdjustPitch, ReachGrasp,
//   CloseGripper(gripper_force, empty_opening), Lift, HoldLifted(msec), WristAboveGrasp
//   TargetVisible(within_msec), ObjectInGripper, CheckBool(value, expected),
//   TargetNearGrasp(tolerance, within_msec, moved)
//   SetDetectorTarget(class), RequestGrasps(class, max_grasps), NextGraspCandidate,
//   SelectBestGrasp(near_previous), NoteTargetAtGrasp, WaitForSighting, SearchSides(first, second),
//   Phase(phase) [decorator], HoldPlacement [decorator: keeps the grasp placement while its
//   child runs]
#include "quadsag/behavior/factory.hpp"
#include "quadsag/behavior/sag/sag_types.hpp"

namespace quadsag::behavior::sag {

void RegisterSagNodes(NodeFactory* factory, SagContext* context);

}  // namespace quadsag::behavior::sag
