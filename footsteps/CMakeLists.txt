# Footstep plans: the value type, plan files, the checks a plan passes before it runs, and the
# default straight-line plan (used by the planner, the tests and the tools).
add_library(wbc_footsteps SHARED footstep_file.cpp footstep_check.cpp straight_line.cpp)
target_include_directories(wbc_footsteps PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wbc_footsteps PUBLIC wbc_framework Eigen3::Eigen PRIVATE tinyxml2::tinyxml2)
install(TARGETS wbc_footsteps LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
