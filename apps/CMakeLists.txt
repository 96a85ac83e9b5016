# The build's identity, remade at every build (cheap; rewritten only when the tree changed).
set(WBC_BUILD_VERSION_CPP ${CMAKE_CURRENT_BINARY_DIR}/build_version.cpp)
add_custom_target(wbc_build_version
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${WBC_BUILD_VERSION_CPP}
          -DVERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/BuildVersion.cmake
  BYPRODUCTS ${WBC_BUILD_VERSION_CPP}
  COMMENT "build version" VERBATIM)
add_executable(wbc_host wbc_host/main.cpp wbc_host/host_options.cpp ${WBC_BUILD_VERSION_CPP})
add_dependencies(wbc_host wbc_build_version)
target_link_libraries(wbc_host PRIVATE wbc_host_core)
install(TARGETS wbc_host RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

add_executable(wbc_simctl wbc_simctl/main.cpp)
target_link_libraries(wbc_simctl PRIVATE wbc_dds)
install(TARGETS wbc_simctl RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
add_executable(wbc_walkctl wbc_walkctl/main.cpp)
target_link_libraries(wbc_walkctl PRIVATE wbc_dds)
install(TARGETS wbc_walkctl RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# wbc_render: replays a --log directory in MuJoCo's renderer, headless (render/), encoded by ffmpeg.
add_executable(wbc_render wbc_render/main.cpp)
target_link_libraries(wbc_render PRIVATE wbc_render_core)
install(TARGETS wbc_render RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
