# Standalone clang builds of the input readers with libFuzzer, ASan and UBSan (see run_fuzz.cmake):
# graph files, --set overrides, scene files, robot files, footstep plans, command timelines.
cmake_minimum_required(VERSION 3.22)
project(wbc_input_fuzz LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(tinyxml2 REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
set(fw ${WBC_SOURCE_DIR}/framework)
set(graph_sources
  ${fw}/component/parameter.cpp ${fw}/component/interface.cpp ${fw}/component/summary.cpp ${fw}/component/xml_error.cpp
  ${fw}/loader/plugin_loader.cpp ${fw}/graph/graph_file.cpp ${fw}/graph/graph_builder.cpp)
set(san -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -g -O1)
foreach(fuzzer graph_loader set_override)
  add_executable(${fuzzer}_fuzzer ${fuzzer}_fuzzer.cpp ${graph_sources})
  target_include_directories(${fuzzer}_fuzzer PRIVATE ${fw}/include ${fw} ${WBC_SOURCE_DIR}/tests)
  target_compile_definitions(${fuzzer}_fuzzer PRIVATE WBC_FUZZ_BASE_DIR="${WBC_SOURCE_DIR}/tests/fixtures/graphs")
  target_link_libraries(${fuzzer}_fuzzer PRIVATE tinyxml2::tinyxml2 ${CMAKE_DL_LIBS})
endforeach()
add_executable(scene_loader_fuzzer scene_loader_fuzzer.cpp ${WBC_SOURCE_DIR}/sim_backends/scene/scene.cpp
  ${fw}/component/xml_error.cpp ${fw}/component/summary.cpp ${fw}/component/data_path.cpp)
target_include_directories(scene_loader_fuzzer PRIVATE ${fw}/include)
target_compile_definitions(scene_loader_fuzzer PRIVATE WBC_SOURCE_DIR="${WBC_SOURCE_DIR}")
target_link_libraries(scene_loader_fuzzer PRIVATE tinyxml2::tinyxml2 Eigen3::Eigen)
add_executable(footstep_file_fuzzer footstep_file_fuzzer.cpp ${WBC_SOURCE_DIR}/footsteps/footstep_file.cpp
  ${WBC_SOURCE_DIR}/footsteps/footstep_check.cpp ${fw}/component/xml_error.cpp ${fw}/component/summary.cpp)
target_include_directories(footstep_file_fuzzer PRIVATE ${fw}/include ${WBC_SOURCE_DIR}/footsteps)
target_link_libraries(footstep_file_fuzzer PRIVATE tinyxml2::tinyxml2 Eigen3::Eigen)
add_executable(command_file_fuzzer command_file_fuzzer.cpp ${WBC_SOURCE_DIR}/plugins/command_timeline/command_file.cpp
  ${fw}/component/xml_error.cpp ${fw}/component/summary.cpp)
target_include_directories(command_file_fuzzer PRIVATE ${fw}/include ${WBC_SOURCE_DIR}/plugins/command_timeline)
target_link_libraries(command_file_fuzzer PRIVATE tinyxml2::tinyxml2 Eigen3::Eigen)
# Robot files go through MuJoCo's compiler (Debian's libmujoco, not instrumented) and our checks.
find_library(MUJOCO_LIB mujoco REQUIRED)
add_executable(robot_file_fuzzer robot_file_fuzzer.cpp ${fw}/model/robot_description.cpp ${fw}/model/model.cpp
  ${fw}/component/xml_error.cpp ${fw}/component/parameter.cpp ${fw}/component/data_path.cpp
  ${fw}/component/summary.cpp)
target_include_directories(robot_file_fuzzer PRIVATE ${fw}/include)
target_compile_definitions(robot_file_fuzzer PRIVATE WBC_SOURCE_DIR="${WBC_SOURCE_DIR}")
target_link_libraries(robot_file_fuzzer PRIVATE tinyxml2::tinyxml2 Eigen3::Eigen ${MUJOCO_LIB})
foreach(fuzzer graph_loader set_override scene_loader robot_file footstep_file command_file)
  target_compile_options(${fuzzer}_fuzzer PRIVATE ${san})
  target_link_options(${fuzzer}_fuzzer PRIVATE ${san})
endforeach()
