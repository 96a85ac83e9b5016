# Drawing the robot in its world with MuJoCo's renderer: a log read back (log_replay), one view of
# it with the overlays (log_view), a headless OpenGL context (egl_context), frames to ffmpeg
# (ffmpeg_writer). Used by apps/wbc_render and plugins/viewer.
find_package(OpenGL REQUIRED COMPONENTS EGL)
find_package(nlohmann_json 3 REQUIRED)
add_library(wbc_render_core STATIC render_options.cpp log_replay.cpp egl_context.cpp log_view.cpp ffmpeg_writer.cpp)
set_target_properties(wbc_render_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(wbc_render_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wbc_render_core PUBLIC wbc_mujoco_world OpenGL::EGL PRIVATE nlohmann_json::nlohmann_json)
