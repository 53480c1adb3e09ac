# QuadSAG robot: HyQ-like quadruped trunk + four 3-DoF legs + Kinova Gen3 7-DoF arm with a
# 2-finger gripper and a wrist RGBD camera. This file names the part files (paths relative to
# this file) so that one path loads the whole description: model::LoadRobotDescription().
# Units SI (m, kg, rad, N, N*m, s). Numbers come from the shared reference notes (reference/robot_facts.yaml).
name: quadsag_hyq_gen3
parts:
  trunk: trunk.yaml
  legs: legs.yaml
  arm: arm.yaml
  gripper: gripper.yaml
  camera: camera.yaml
