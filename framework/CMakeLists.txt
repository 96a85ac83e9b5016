# wbc_framework: the SDK a plugin links (component API, parameters, summary). Shared, installed.
add_library(wbc_framework SHARED
  component/parameter.cpp
  component/interface.cpp
  component/summary.cpp
  component/data_path.cpp
  component/xml_error.cpp)
add_library(wbc::framework ALIAS wbc_framework)
target_compile_definitions(wbc_framework PRIVATE WBC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_include_directories(wbc_framework PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(wbc_framework PUBLIC cxx_std_20)
# Eigen's fixed-size types change alignment with the instruction set; everything that shares them
# with the framework (plugins built with the SDK included) must be compiled the same way.
if(WBC_NATIVE AND WBC_HAS_MARCH_NATIVE)
  target_compile_options(wbc_framework PUBLIC -march=native)
endif()
set_target_properties(wbc_framework PROPERTIES EXPORT_NAME framework)
install(TARGETS wbc_framework EXPORT wbcTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# The graph reader alone (tinyxml2), also built by the fuzz target.
set(WBC_GRAPH_FILE_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/graph/graph_file.cpp PARENT_SCOPE)

# wbc_host_core: what the host does with plugins: loader, graph, executor, logger.
add_library(wbc_host_core STATIC
  loader/plugin_loader.cpp
  graph/graph_file.cpp
  graph/graph_builder.cpp
  executor/executor.cpp
  executor/helper_thread.cpp
  log/port_logger.cpp
  output/output_file.cpp
  output/log_dir.cpp)
target_include_directories(wbc_host_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wbc_host_core PUBLIC wbc_framework tinyxml2::tinyxml2 Threads::Threads ${CMAKE_DL_LIBS})
target_compile_definitions(wbc_host_core PRIVATE WBC_BUILD_TYPE="$<IF:$<CONFIG:>,None,$<CONFIG>>")

# wbc_model: the robot description (compiled by MuJoCo) and the rigid-body dynamics.
add_library(wbc_model SHARED model/robot_description.cpp model/model.cpp model/support_polygon.cpp
  model/leg_clearance.cpp)
target_include_directories(wbc_model PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(wbc_model PUBLIC wbc_framework Eigen3::Eigen PRIVATE mujoco::mujoco tinyxml2::tinyxml2)
set_target_properties(wbc_model PROPERTIES EXPORT_NAME model)
install(TARGETS wbc_model EXPORT wbcTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
