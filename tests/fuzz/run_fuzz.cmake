# Builds the graph-loader fuzzer with clang and runs it for SECONDS on a corpus seeded with every
# shipped and fixture graph. Fails on any crash or sanitizer report.
find_program(CLANGXX NAMES clang++ clang++-14 REQUIRED)
set(build ${WORK_DIR}/build)
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/fuzz -B ${build}
  -DCMAKE_CXX_COMPILER=${CLANGXX} -DWBC_SOURCE_DIR=${SOURCE_DIR} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "configuring the fuzzer failed")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${build} -j2 RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "building the fuzzer failed")
endif()
set(corpus ${WORK_DIR}/corpus)
file(MAKE_DIRECTORY ${corpus})
file(GLOB seeds ${SOURCE_DIR}/configs/graphs/*.xml ${SOURCE_DIR}/tests/fixtures/graphs/*.xml)
file(COPY ${seeds} DESTINATION ${corpus})
execute_process(COMMAND ${build}/graph_loader_fuzzer -max_total_time=${SECONDS} -timeout=10
    -rss_limit_mb=2048 -dict=${SOURCE_DIR}/tests/fuzz/graph.dict -artifact_prefix=${WORK_DIR}/
    ${corpus}
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the fuzzer found a failure (exit ${rc}); reproducer in ${WORK_DIR}")
endif()
