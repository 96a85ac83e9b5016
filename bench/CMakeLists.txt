# Google Benchmark binaries for the hot paths; not part of the test suite. Run e.g.
#   build/bin/bench_executor --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
add_executable(bench_executor executor_bench.cpp)
target_include_directories(bench_executor PRIVATE ${CMAKE_SOURCE_DIR}/tests)
target_link_libraries(bench_executor PRIVATE wbc_host_core benchmark::benchmark)

add_executable(bench_model model_bench.cpp)
target_link_libraries(bench_model PRIVATE wbc_model mujoco::mujoco benchmark::benchmark)
target_compile_definitions(bench_model PRIVATE WBC_BENCH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

add_executable(bench_qp qp_bench.cpp)
target_link_libraries(bench_qp PRIVATE wbc_host_core wbc_qp benchmark::benchmark)
target_compile_definitions(bench_qp PRIVATE WBC_BENCH_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  WBC_BENCH_PLUGIN_DIR="${CMAKE_LIBRARY_OUTPUT_DIRECTORY}")

add_executable(bench_walk walk_bench.cpp)
target_link_libraries(bench_walk PRIVATE wbc_host_core benchmark::benchmark)
target_compile_definitions(bench_walk PRIVATE WBC_BENCH_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  WBC_BENCH_PLUGIN_DIR="${CMAKE_LIBRARY_OUTPUT_DIRECTORY}")

add_executable(bench_dds dds_bench.cpp)
target_link_libraries(bench_dds PRIVATE wbc_dds benchmark::benchmark)
target_compile_definitions(bench_dds PRIVATE WBC_BENCH_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  WBC_BENCH_HOST="$<TARGET_FILE:wbc_host>")

add_executable(bench_sim sim_bench.cpp)
target_link_libraries(bench_sim PRIVATE wbc_model wbc_scene benchmark::benchmark)
target_compile_definitions(bench_sim PRIVATE WBC_BENCH_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  WBC_BENCH_PLUGIN_DIR="${CMAKE_LIBRARY_OUTPUT_DIRECTORY}")
add_dependencies(bench_sim wbc_simbackend_mujoco wbc_simbackend_bullet)

add_executable(bench_render render_bench.cpp)
target_link_libraries(bench_render PRIVATE wbc_render_core benchmark::benchmark)
target_compile_definitions(bench_render PRIVATE WBC_BENCH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
