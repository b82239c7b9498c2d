find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(shearlab_tests
  test_cg_kernels.cc
  test_cli.cc
  test_contacts.cc
  test_determinism.cc
  test_energy.cc
  test_explicit_step.cc
  test_engine_thread.cc
  test_faults.cc
  test_figures_command.cc
  test_figures_fitting.cc
  test_fuzz.cc
  test_gap_profiles.cc
  test_guards.cc
  test_hard_cases.cc
  test_lees_edwards.cc
  test_accuracy_map.cc
  test_adaptive_step.cc
  test_implicit.cc
  test_inertial.cc
  test_install.cc
  test_neighbors.cc
  test_outputs.cc
  test_pair_passes.cc
  test_presets.cc
  test_rigidity.cc
  test_shipped_presets.cc
  test_regression.cc
  test_run.cc
  test_schedule.cc
  test_estimate.cc
  test_stability.cc
  test_thread_team.cc
  test_time_step.cc
  test_startup.cc
  test_steady_state.cc
  test_sweep.cc
  test_sweep_plan.cc
  test_walls.cc
  test_warm_start.cc
)
target_link_libraries(shearlab_tests PRIVATE shearlab_cli shearlab_run GTest::gtest GTest::gtest_main)
target_compile_definitions(shearlab_tests PRIVATE
  SHEARLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SHEARLAB_BINARY="$<TARGET_FILE:shearlab>"
  SHEARLAB_BUILD_DIR="${PROJECT_BINARY_DIR}")
# test_install.cc installs this build into a scratch prefix: what it should find there.
if(TARGET shearlab-gui)
  target_compile_definitions(shearlab_tests PRIVATE SHEARLAB_HAVE_GUI=1)
endif()
if(TARGET shearlab_man)
  target_compile_definitions(shearlab_tests PRIVATE SHEARLAB_HAVE_MAN=1)
  add_dependencies(shearlab_tests shearlab_man)
endif()
# Tests that step on two OpenMP threads reserve two of ctest's slots: libgomp's barriers spin
# while they wait, so beside another test on a 2-core machine each barrier waits out a time
# slice and a 1 s test took over 300 s (CI, 6ab0d95).
set(SHEARLAB_TWO_THREAD_TESTS
  "Determinism.ThreadCountDoesNotChangeTheResult:Determinism.RestoredSimulationContinuesBitIdentically:Cli.Sig*CheckpointsAndResumeIsBitIdentical:ExplicitStep.*:*/ExplicitStepIn.*")
gtest_discover_tests(shearlab_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "-${SHEARLAB_TWO_THREAD_TESTS}"
  PROPERTIES TIMEOUT 300)
gtest_discover_tests(shearlab_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "${SHEARLAB_TWO_THREAD_TESTS}"
  PROPERTIES TIMEOUT 300 PROCESSORS 2)

# Regression references (tests/data/regression_reference.json): rewritten only on purpose, with
#   shearlab_regression_reference --write tests/data/regression_reference.json
add_executable(shearlab_regression_reference regression_reference.cc)
target_link_libraries(shearlab_regression_reference PRIVATE shearlab_io)
target_compile_definitions(shearlab_regression_reference PRIVATE
  SHEARLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_subdirectory(gui)
