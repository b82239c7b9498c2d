# Google Benchmark kernels. Run: ./build/bench/shearlab_bench (see docs/benchmarks.md).
add_executable(shearlab_bench engine_throughput.cc branch_memory.cc boundary_module.cc rigidity.cc steady_state.cc
                              bench_states.cc core_latency.cc)
target_link_libraries(shearlab_bench PRIVATE shearlab_engine benchmark::benchmark)

add_executable(shearlab_instructions instruction_count.cc bench_states.cc)
target_link_libraries(shearlab_instructions PRIVATE shearlab_engine)

add_executable(shearlab_modules module_costs.cc bench_states.cc)
target_link_libraries(shearlab_modules PRIVATE shearlab_engine)

add_executable(shearlab_implicit_solver implicit_solver.cc)
target_link_libraries(shearlab_implicit_solver PRIVATE shearlab_io)

add_executable(shearlab_adaptive_step adaptive_step.cc)
target_link_libraries(shearlab_adaptive_step PRIVATE shearlab_run)
