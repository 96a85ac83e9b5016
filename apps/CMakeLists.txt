add_executable(wbc_host wbc_host/main.cpp wbc_host/host_options.cpp)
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
