# shearlab_engine: the physics, no GL, no JSON; Eigen, and OpenMP only to count the cores
# (omp_get_max_threads honours OMP_NUM_THREADS); its threads are engine/physics/thread_team.
add_library(shearlab_engine STATIC
  analysis/gap_profiles.cc
  analysis/rigidity.cc
  analysis/steady_report.cc
  analysis/steady_state.cc
  io/checkpoint.cc
  physics/adaptive_step.cc
  physics/boundaries.cc
  physics/cg_kernels.cc
  physics/contacts.cc
  physics/implicit_integrator.cc
  physics/inertial_integrator.cc
  physics/inertial_observables.cc
  physics/integrators.cc
  physics/lees_edwards.cc
  physics/lees_edwards_images.cc
  physics/near_pairs.cc
  physics/neighbors.cc
  physics/observables.cc
  physics/prepare.cc
  physics/simulation.cc
  physics/state.cc
  physics/stiffest_mode.cc
  physics/thread_team.cc
  physics/wall_strips.cc
  run/guards.cc
  run/snapshot.cc
  scene/scene.cc
  scene/scene_schema.cc
)
target_include_directories(shearlab_engine PUBLIC ${PROJECT_SOURCE_DIR})
# sqrt without the errno branch and call: the results are the same bits.
target_compile_options(shearlab_engine PRIVATE -fno-math-errno)
# The force pass's two kernels inline one contact law and must give the same bits: no fma
# contraction (GCC's default with -march=native), which could differ between the copies.
set_source_files_properties(physics/contacts.cc PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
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
  run/faster_route.cc
  run/systematics.cc
  run/run.cc
  run/replay.cc
  run/run_history.cc
  run/sweep_plan.cc
  run/sweep_table.cc
)
find_package(Threads REQUIRED)
target_link_libraries(shearlab_run PUBLIC shearlab_io Threads::Threads)

# The CG kernels give the same bits on every CPU only if nothing contracts into fused
# multiply-adds (engine/physics/cg_kernels.h); their vector helpers are inlined, so GCC's note
# on passing vectors by value does not apply.
set_source_files_properties(physics/cg_kernels.cc PROPERTIES COMPILE_OPTIONS
  "-ffp-contract=off;-Wno-psabi")
# GCC's SLP vectoriser packs the row loop's running sums and maxima into vector registers and
# unpacks them on every disk: 362 against 311 million instructions for 1,000 steps of 4,000
# disks without it (callgrind, docs/benchmarks.md).
set_source_files_properties(physics/integrators.cc PROPERTIES COMPILE_OPTIONS
  "-fno-tree-slp-vectorize")
