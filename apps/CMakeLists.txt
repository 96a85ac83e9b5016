add_executable(wbc_host wbc_host/main.cpp wbc_host/host_options.cpp)
target_link_libraries(wbc_host PRIVATE wbc_host_core)
install(TARGETS wbc_host RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

add_executable(wbc_simctl wbc_simctl/main.cpp)
target_link_libraries(wbc_simctl PRIVATE wbc_dds)
install(TARGETS wbc_simctl RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# wbc_render: replays a --log directory in MuJoCo's renderer, headless (EGL), encoded by ffmpeg.
find_package(OpenGL REQUIRED COMPONENTS EGL)
find_package(nlohmann_json 3 REQUIRED)
add_library(wbc_render_core STATIC wbc_render/render_options.cpp wbc_render/log_replay.cpp
  wbc_render/egl_context.cpp wbc_render/log_view.cpp wbc_render/ffmpeg_writer.cpp)
target_include_directories(wbc_render_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/wbc_render)
target_link_libraries(wbc_render_core PUBLIC wbc_mujoco_world OpenGL::EGL PRIVATE nlohmann_json::nlohmann_json)
add_executable(wbc_render wbc_render/main.cpp)
target_link_libraries(wbc_render PRIVATE wbc_render_core)
install(TARGETS wbc_render RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
