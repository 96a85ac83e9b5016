# Standalone clang build of the graph loader with libFuzzer, ASan and UBSan (see run_fuzz.cmake).
cmake_minimum_required(VERSION 3.22)
project(wbc_graph_fuzz LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(tinyxml2 REQUIRED)
set(fw ${WBC_SOURCE_DIR}/framework)
add_executable(graph_loader_fuzzer graph_loader_fuzzer.cpp
  ${fw}/component/parameter.cpp ${fw}/component/interface.cpp ${fw}/component/summary.cpp ${fw}/component/xml_error.cpp
  ${fw}/loader/plugin_loader.cpp ${fw}/graph/graph_file.cpp ${fw}/graph/graph_builder.cpp)
target_include_directories(graph_loader_fuzzer PRIVATE ${fw}/include ${fw} ${WBC_SOURCE_DIR}/tests)
target_compile_definitions(graph_loader_fuzzer PRIVATE
  WBC_FUZZ_BASE_DIR="${WBC_SOURCE_DIR}/tests/fixtures/graphs")
set(san -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -g -O1)
target_compile_options(graph_loader_fuzzer PRIVATE ${san})
target_link_options(graph_loader_fuzzer PRIVATE ${san})
target_link_libraries(graph_loader_fuzzer PRIVATE tinyxml2::tinyxml2 ${CMAKE_DL_LIBS})
