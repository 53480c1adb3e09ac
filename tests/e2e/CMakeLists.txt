# End to end: scenarios through the real process graph (tools/run), and the checks that keep the
# experiment and suite scenarios loadable.
quadsag_add_test(e2e_scenarios_test SOURCES scenarios_test.cpp
  DEPS quadsag::scenario quadsag::behavior LABELS unit)

# The full grasp of a bottle on the ground, all six processes in lockstep in a private
# namespace; fails unless SIM_TRUTH saw the bottle lifted 10 cm and held 3 s. The JSON result
# line and the reason are in the test output; the run folder (bus.lcmlog, process logs) stays in
# <build>/e2e/grasp_bottle_ground.
if(BUILD_TESTING AND TARGET quadsag_run)
  add_test(NAME e2e_grasp_bottle_ground
    COMMAND $<TARGET_FILE:quadsag_run> run
      ${PROJECT_SOURCE_DIR}/configs/scenarios/thesis/grasp_bottle_ground.yaml
      --log ${PROJECT_BINARY_DIR}/e2e/grasp_bottle_ground)
  # The graph keeps both cores of the development machine busy.
  set_tests_properties(e2e_grasp_bottle_ground PROPERTIES LABELS e2e TIMEOUT 900 PROCESSORS 2)
  foreach(tool quadsag_launch quadsag_simulator quadsag_trunk_controller quadsag_arm_controller
               quadsag_detector quadsag_grasp_generator quadsag_supervisor)
    if(TARGET ${tool})
      add_dependencies(quadsag_run ${tool})
    endif()
  endforeach()
endif()
