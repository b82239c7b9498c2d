# shearlab_engine: the physics, no GL, no JSON; Eigen and OpenMP only.
add_library(shearlab_engine STATIC
  analysis/gap_profiles.cc
  analysis/rigidity.cc
  analysis/steady_report.cc
  analysis/steady_state.cc
  boundaries.cc
  checkpoint.cc
  contacts.cc
  guards.cc
  integrators.cc
  neighbors.cc
  observables.cc
  prepare.cc
  scene.cc
  scene_schema.cc
  simulation.cc
  snapshot.cc
  state.cc
  wall_strips.cc
)
target_include_directories(shearlab_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(shearlab_engine PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX)
target_compile_definitions(shearlab_engine PUBLIC SHEARLAB_VERSION="${PROJECT_VERSION}")

# shearlab_io: presets, logs, summaries and XYZ files (nlohmann-json).
add_library(shearlab_io STATIC
  io/append_file.cc
  io/observable_log.cc
  io/preset.cc
  io/schedule.cc
  io/profiles_json.cc
  io/summary.cc
  io/trajectory.cc
  io/xyz.cc
)
target_link_libraries(shearlab_io PUBLIC shearlab_engine nlohmann_json::nlohmann_json)

# shearlab_run: one run in its folder (simulation, guards, log with events, checkpoints, frames,
# final files), driven by `shearlab run` and by the interactive engine thread alike.
add_library(shearlab_run STATIC
  run/engine_thread.cc
  run/estimate.cc
  run/run.cc
  run/replay.cc
  run/run_history.cc
)
find_package(Threads REQUIRED)
target_link_libraries(shearlab_run PUBLIC shearlab_io Threads::Threads)
