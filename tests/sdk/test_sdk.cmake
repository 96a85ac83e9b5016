# The SDK as a plugin author uses it: install wbc, build templates/plugin as a separate project
# with find_package(wbc), run the installed wbc_host on the template's graph, check its result.
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(last_out "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)
run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/templates/plugin -B ${WORK_DIR}/build
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_CXX_COMPILER=${CXX})
run(${CMAKE_COMMAND} --build ${WORK_DIR}/build)
if(NOT EXISTS ${WORK_DIR}/build/wbc_plugin_my_plugin.so)
  message(FATAL_ERROR "the template did not produce wbc_plugin_my_plugin.so")
endif()
run(${prefix}/bin/wbc_host --plugin-path ${WORK_DIR}/build --describe Scaler)
if(NOT last_out MATCHES "gain +double +default=2")
  message(FATAL_ERROR "--describe Scaler does not show its parameter:\n${last_out}")
endif()
run(${prefix}/bin/wbc_host ${SOURCE_DIR}/templates/plugin/graph.xml --plugin-path ${WORK_DIR}/build
    --set scaler.gain=3 --quiet --summary ${WORK_DIR}/summary.json)
file(READ ${WORK_DIR}/summary.json summary)
# The graph feeds a unit step into the scaler: its last output is the gain.
if(NOT summary MATCHES "\"scaler_last_output\": 3[,\n]")
  message(FATAL_ERROR "unexpected summary:\n${summary}")
endif()
message(STATUS "SDK test passed")
