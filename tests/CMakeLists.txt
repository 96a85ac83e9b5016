include(GoogleTest)

# The test components as a plugin for host tests, in a directory of their own.
set(fixture_plugin_dir ${CMAKE_BINARY_DIR}/tests/plugins)
add_library(wbc_plugin_test_components MODULE support/test_components_plugin.cpp)
set_target_properties(wbc_plugin_test_components PROPERTIES PREFIX ""
  LIBRARY_OUTPUT_DIRECTORY ${fixture_plugin_dir})
target_include_directories(wbc_plugin_test_components PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
  ${CMAKE_SOURCE_DIR}/framework)
target_link_libraries(wbc_plugin_test_components PRIVATE wbc_framework)
target_compile_definitions(wbc_plugin_test_components PRIVATE WBC_BUILD_TYPE="$<IF:$<CONFIG:>,None,$<CONFIG>>")

# Deliberately broken plugins, one directory each, for the loader's refusal tests.
set(broken_dir ${CMAKE_BINARY_DIR}/tests/broken_plugins)
set(kind 1)
foreach(name no_entry abi_mismatch compiler_mismatch duplicate_type)
  add_library(wbc_plugin_${name} MODULE fixtures/plugins/broken_plugin.cpp)
  set_target_properties(wbc_plugin_${name} PROPERTIES PREFIX ""
    LIBRARY_OUTPUT_DIRECTORY ${broken_dir}/${name})
  target_link_libraries(wbc_plugin_${name} PRIVATE wbc_framework)
  target_compile_definitions(wbc_plugin_${name} PRIVATE BROKEN_KIND=${kind}
    WBC_BUILD_TYPE="$<IF:$<CONFIG:>,None,$<CONFIG>>")
  math(EXPR kind "${kind} + 1")
endforeach()

add_executable(framework_tests
  framework/test_graph_validation.cpp
  framework/test_executor.cpp
  framework/test_plugin_loader.cpp)
target_include_directories(framework_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(framework_tests PRIVATE wbc_host_core GTest::gtest GTest::gmock GTest::gtest_main)
target_compile_definitions(framework_tests PRIVATE
  WBC_TEST_BROKEN_DIR="${broken_dir}"
  WBC_TEST_PLUGIN_DIR="${CMAKE_LIBRARY_OUTPUT_DIRECTORY}")
add_dependencies(framework_tests wbc_plugin_no_entry wbc_plugin_abi_mismatch
  wbc_plugin_compiler_mismatch wbc_plugin_duplicate_type wbc_plugin_signal_source wbc_plugin_gain_filter)
gtest_discover_tests(framework_tests DISCOVERY_TIMEOUT 30)

add_executable(host_tests host/test_host_cli.cpp host/test_host_outputs.cpp)
target_include_directories(host_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(host_tests PRIVATE wbc_host_core GTest::gtest GTest::gmock GTest::gtest_main)
target_compile_definitions(host_tests PRIVATE
  WBC_TEST_HOST="$<TARGET_FILE:wbc_host>"
  WBC_TEST_FIXTURE_PLUGIN_DIR="${fixture_plugin_dir}"
  WBC_TEST_FIXTURE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fixtures"
  WBC_TEST_CONFIG_DIR="${CMAKE_SOURCE_DIR}/configs"
  WBC_TEST_BUILD_LIB_DIR="${CMAKE_LIBRARY_OUTPUT_DIRECTORY}")
add_dependencies(host_tests wbc_host wbc_plugin_test_components wbc_plugin_signal_source wbc_plugin_gain_filter)
gtest_discover_tests(host_tests DISCOVERY_TIMEOUT 30)

# SDK: install, then build templates/plugin as a separate project with find_package(wbc) and run it.
add_test(NAME sdk.install_build_run
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DBUILD_DIR=${CMAKE_BINARY_DIR}
          -DWORK_DIR=${CMAKE_BINARY_DIR}/tests/sdk_work -DCXX=${CMAKE_CXX_COMPILER}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/sdk/test_sdk.cmake)
set_tests_properties(sdk.install_build_run PROPERTIES LABELS "sdk;slow" TIMEOUT 600)

# tools/sweep.py's command line (one short step-down run).
add_test(NAME sweep.negative_lists_after_a_space
  COMMAND /usr/bin/python3 -m unittest test_sweep_cli.SweepCommandLine.test_negative_lists_after_a_space
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/sweep)
set_tests_properties(sweep.negative_lists_after_a_space PROPERTIES LABELS "closed_loop" TIMEOUT 300
  ENVIRONMENT "WBC_TEST_HOST=$<TARGET_FILE:wbc_host>")

add_test(NAME sweep.bad_lists_are_one_line_errors
  COMMAND /usr/bin/python3 -m unittest test_sweep_cli.SweepCommandLine.test_bad_lists_are_one_line_errors_before_anything_runs
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/sweep)
set_tests_properties(sweep.bad_lists_are_one_line_errors PROPERTIES TIMEOUT 120
  ENVIRONMENT "WBC_TEST_HOST=$<TARGET_FILE:wbc_host>")

# tools/tick_tail.py on two real runs with --log-tick-times.
add_test(NAME tools.tick_tail_compares_runs_tick_by_tick
  COMMAND /usr/bin/python3 -m unittest test_tick_tail.TickTail.test_runs_of_one_graph_give_a_table_and_bad_inputs_one_line
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/tools)
set_tests_properties(tools.tick_tail_compares_runs_tick_by_tick PROPERTIES LABELS "closed_loop" TIMEOUT 300
  ENVIRONMENT "WBC_TEST_HOST=$<TARGET_FILE:wbc_host>")

# Sweeps on a real Dask distributed cluster on loopback (tools/sweep.py --scheduler), one CTest
# test per case; each starts its own scheduler and workers on a free port.
foreach(case the_local_cluster_script_gives_the_local_rows a_worker_killed_while_it_holds_runs_loses_nothing
             an_interrupted_sweep_resumes_without_running_its_done_runs_again a_worker_of_another_build_is_refused
             a_run_that_hangs_or_crashes_is_a_row_with_its_error_and_stderr an_installed_prefix_is_a_workers_build
             a_row_cut_short_by_a_killed_sweep_is_run_again a_push_sweep_and_a_monte_carlo_give_the_local_reports)
  add_test(NAME sweep.${case}
    COMMAND /usr/bin/python3 -m unittest test_sweep_cluster.SweepOnACluster.test_${case}
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/sweep)
  set_tests_properties(sweep.${case} PROPERTIES LABELS "cluster" TIMEOUT 600
    ENVIRONMENT "WBC_TEST_HOST=$<TARGET_FILE:wbc_host>;WBC_TEST_BUILD_DIR=${CMAKE_BINARY_DIR}")
endforeach()

# Input fuzzing (clang, libFuzzer, ASan + UBSan), 60 s each: graph files, --set overrides, scene
# files, robot files, footstep plans, command timelines. Not in the default run:
#   ctest -C Fuzz -L fuzz
foreach(fuzzer graph_loader set_override scene_loader robot_file footstep_file command_file)
  add_test(NAME fuzz.${fuzzer} CONFIGURATIONS Fuzz
    COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DFUZZER=${fuzzer}
            -DWORK_DIR=${CMAKE_BINARY_DIR}/tests/fuzz_work -DSECONDS=60
            -P ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run_fuzz.cmake)
  set_tests_properties(fuzz.${fuzzer} PROPERTIES LABELS "fuzz" TIMEOUT 900 RESOURCE_LOCK fuzz_build)
endforeach()

add_executable(idl_tests idl/test_idl_types.cpp)
target_link_libraries(idl_tests PRIVATE wbc_idl GTest::gtest GTest::gtest_main)
gtest_discover_tests(idl_tests DISCOVERY_TIMEOUT 30)

add_executable(model_tests model/test_dynamics_vs_mujoco.cpp model/test_leg_clearance.cpp)
target_link_libraries(model_tests PRIVATE wbc_model mujoco::mujoco GTest::gtest GTest::gtest_main)
target_compile_definitions(model_tests PRIVATE WBC_TEST_CONFIG_DIR="${CMAKE_SOURCE_DIR}/configs")
gtest_discover_tests(model_tests DISCOVERY_TIMEOUT 30)

add_executable(sim_tests sim/test_mujoco_sim.cpp sim/test_crossval.cpp)
target_include_directories(sim_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sim_tests PRIVATE wbc_host_core wbc_model wbc_scene wbc_mujoco_world GTest::gtest GTest::gmock GTest::gtest_main)
target_compile_definitions(sim_tests PRIVATE
  WBC_TEST_PLUGIN_DIR="${CMAKE_LIBRARY_OUTPUT_DIRECTORY}"
  WBC_TEST_HOST="$<TARGET_FILE:wbc_host>"
  WBC_TEST_FIXTURE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fixtures"
  WBC_TEST_CONFIG_DIR="${CMAKE_SOURCE_DIR}/configs")
add_dependencies(sim_tests wbc_host wbc_plugin_simulator wbc_simbackend_mujoco wbc_simbackend_bullet wbc_plugin_joint_pd)
gtest_discover_tests(sim_tests DISCOVERY_TIMEOUT 30)

add_executable(qp_tests qp/test_goldfarb_idnani.cpp)
target_link_libraries(qp_tests PRIVATE wbc_qp GTest::gtest GTest::gtest_main)
target_include_directories(qp_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(qp_tests PRIVATE WBC_TEST_SOURCE_DIR="${CMAKE_SOURCE_DIR}" WBC_TEST_HOST="$<TARGET_FILE:wbc_host>")
add_dependencies(qp_tests wbc_runtime)
gtest_discover_tests(qp_tests DISCOVERY_TIMEOUT 30)

# Everything wbc_host may load at run time; the tests that start the host depend on all of it.
add_custom_target(wbc_runtime)
add_dependencies(wbc_runtime wbc_host wbc_simctl wbc_walkctl wbc_render wbc_plugin_simulator wbc_simbackend_mujoco wbc_simbackend_bullet
  wbc_plugin_joint_pd wbc_plugin_task_set wbc_plugin_qp_solver wbc_plugin_lipm_planner
  wbc_plugin_impedance_compensator wbc_plugin_dds_bridge wbc_plugin_contact_estimator wbc_plugin_landing_metrics
  wbc_plugin_command_timeline wbc_plugin_reach_regulator wbc_plugin_dcm_stabilizer)

# A GoogleTest executable that runs the real host and plugins from the source tree. LABEL is one
# word (a list does not survive gtest_discover_tests' PROPERTIES); ctest -L takes a regular
# expression, so closed_loop_dds is selected by both -L closed_loop and -L dds.
# LOCK: tests sharing it run one at a time (RESOURCE_LOCK), e.g. real-time process pairs whose DDS
# discovery and deadlines suffer when two such pairs share the 2 cores. SERIAL: gtest filter of
# tests that need every core to themselves (RUN_SERIAL: nothing else runs beside them).
function(wbc_host_test name)
  cmake_parse_arguments(T "" "LABEL;LOCK;SERIAL" "SOURCES;LIBRARIES" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE wbc_host_core ${T_LIBRARIES} GTest::gtest GTest::gmock GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    WBC_TEST_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    WBC_TEST_PLUGIN_DIR="${CMAKE_LIBRARY_OUTPUT_DIRECTORY}"
    WBC_TEST_HOST="$<TARGET_FILE:wbc_host>"
    WBC_TEST_SIMCTL="$<TARGET_FILE:wbc_simctl>"
    WBC_TEST_WALKCTL="$<TARGET_FILE:wbc_walkctl>"
    WBC_TEST_RENDER="$<TARGET_FILE:wbc_render>")
  add_dependencies(${name} wbc_runtime)
  if(T_SERIAL)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30 TEST_FILTER "-${T_SERIAL}"
      PROPERTIES LABELS ${T_LABEL} RESOURCE_LOCK ${T_LOCK})
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30 TEST_FILTER "${T_SERIAL}"
      PROPERTIES LABELS ${T_LABEL} RUN_SERIAL TRUE)
  elseif(T_LOCK)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30 PROPERTIES LABELS ${T_LABEL} RESOURCE_LOCK ${T_LOCK})
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30 PROPERTIES LABELS ${T_LABEL})
  endif()
endfunction()

wbc_host_test(wbc_tests SOURCES wbc/test_stand.cpp LIBRARIES wbc_qp LABEL closed_loop)
wbc_host_test(walk_tests SOURCES wbc/test_walk.cpp LIBRARIES wbc_lipm wbc_model LABEL closed_loop)
wbc_host_test(task_set_tests SOURCES wbc/test_task_set.cpp LIBRARIES wbc_model)
wbc_host_test(reach_regulator_tests SOURCES wbc/test_reach_regulator.cpp LIBRARIES wbc_model)
wbc_host_test(footstep_tests SOURCES footsteps/test_footsteps.cpp LIBRARIES wbc_footsteps)
wbc_host_test(stabilizer_tests SOURCES wbc/test_stabilizer.cpp LIBRARIES wbc_model LABEL closed_loop)

add_executable(impedance_tests wbc/test_impedance.cpp wbc/test_contact_estimator.cpp wbc/test_trip_reflex.cpp
  ${CMAKE_SOURCE_DIR}/plugins/impedance_compensator/impedance_filter.cpp
  ${CMAKE_SOURCE_DIR}/plugins/impedance_compensator/trip_reflex.cpp)
target_include_directories(impedance_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
  ${CMAKE_SOURCE_DIR}/plugins/impedance_compensator)
target_link_libraries(impedance_tests PRIVATE wbc_host_core wbc_model wbc_lipm Eigen3::Eigen GTest::gtest GTest::gmock GTest::gtest_main)
target_compile_definitions(impedance_tests PRIVATE WBC_TEST_PLUGIN_DIR="${CMAKE_LIBRARY_OUTPUT_DIRECTORY}")
add_dependencies(impedance_tests wbc_plugin_impedance_compensator wbc_plugin_contact_estimator)
gtest_discover_tests(impedance_tests DISCOVERY_TIMEOUT 30)

# The fast lockstep pins a spinning tick thread on each CPU: another test beside it starved one of
# the two processes past dds.timeout_ms on CI ("simulator lost").
wbc_host_test(dds_tests SOURCES dds/test_dds.cpp LIBRARIES wbc_dds wbc_model LABEL closed_loop_dds LOCK dds_process_pairs
  SERIAL Distributed.SpinningAndPinnedSameTrajectory)
wbc_host_test(bullet_tests SOURCES wbc/test_bullet.cpp LIBRARIES wbc_model LABEL closed_loop_bullet)
wbc_host_test(paper_table_tests SOURCES wbc/test_paper_table.cpp LABEL closed_loop)
# The live viewer renders with llvmpipe on the CPU: beside two busy tests it drew one frame in a
# 5 s run (measured with two spinning loops), so its tests run alone.
wbc_host_test(render_tests SOURCES render/test_render.cpp LABEL render SERIAL Viewer.*)
wbc_host_test(paper_table_bullet_tests SOURCES wbc/test_paper_table.cpp LABEL closed_loop_bullet)
target_compile_definitions(paper_table_bullet_tests PRIVATE WBC_TEST_BULLET)
wbc_host_test(steering_tests SOURCES wbc/test_steering.cpp LABEL closed_loop)
wbc_host_test(steering_bullet_tests SOURCES wbc/test_steering.cpp LABEL closed_loop_bullet)
target_compile_definitions(steering_bullet_tests PRIVATE WBC_TEST_BULLET)
