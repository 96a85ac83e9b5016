# Builds the input fuzzers with clang and runs FUZZER (graph_loader, set_override, scene_loader,
# robot_file, footstep_file, command_file; default graph_loader) for SECONDS on a corpus seeded from the shipped configs and the fixtures.
# Fails on any crash or sanitizer report.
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
if(NOT FUZZER)
  set(FUZZER graph_loader)
endif()
set(corpus ${WORK_DIR}/corpus_${FUZZER})
file(MAKE_DIRECTORY ${corpus})
# File fuzzers: seeded from the shipped configs/<kind>/ and tests/fixtures/<kind>/ files.
set(seed_kind_graph_loader graphs)
set(seed_kind_scene_loader scenes)
set(seed_kind_robot_file robots)
set(seed_kind_footstep_file footsteps)
set(seed_kind_command_file commands)
if(DEFINED seed_kind_${FUZZER})
  set(kind ${seed_kind_${FUZZER}})
  file(GLOB seeds ${SOURCE_DIR}/configs/${kind}/*.xml ${SOURCE_DIR}/tests/fixtures/${kind}/*.xml)
  file(COPY ${seeds} DESTINATION ${corpus})
else()  # overrides as a user types them
  set(i 0)
  foreach(seed "c.scale=2" "a.offset=-1e308" "k.in=1" "c.rate=0" "a.offset=1,2" "x.y=z" "c.scale=nan" "c.=")
    file(WRITE ${corpus}/seed_${i} "${seed}")
    math(EXPR i "${i} + 1")
  endforeach()
endif()
set(dict ${SOURCE_DIR}/tests/fuzz/graph.dict)
if(FUZZER STREQUAL "robot_file")
  set(dict ${SOURCE_DIR}/tests/fuzz/robot.dict)
endif()
execute_process(COMMAND ${build}/${FUZZER}_fuzzer -max_total_time=${SECONDS} -timeout=10
    -rss_limit_mb=2048 -dict=${dict} -artifact_prefix=${WORK_DIR}/${FUZZER}-
    ${corpus}
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the ${FUZZER} fuzzer found a failure (exit ${rc}); reproducer in ${WORK_DIR}")
endif()
