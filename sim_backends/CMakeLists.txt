# Simulator backends: scene/ (the shared scene description), simulator/ (the Simulator component,
# backend-independent), and one folder per backend, each built as wbc_simbackend_<name>.so next
# to the plugins, loaded by the Simulator component when a graph asks for it.
# wbc_scene: what every user of a backend shares: the scene description and opening a backend.
add_library(wbc_scene SHARED scene/scene.cpp scene/open_sim_backend.cpp)
target_link_libraries(wbc_scene PUBLIC wbc_framework Eigen3::Eigen PRIVATE tinyxml2::tinyxml2 ${CMAKE_DL_LIBS})
install(TARGETS wbc_scene LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})

wbc_add_plugin(simulator SOURCES simulator/simulator.cpp simulator/plugin.cpp
  LIBRARIES wbc_model wbc_scene ${CMAKE_DL_LIBS})

# The MuJoCo world (robot + scene, and the friction reference the robot file may declare), shared
# by the backend and wbc_render.
add_library(wbc_mujoco_world STATIC mujoco/mujoco_world.cpp mujoco/friction_reference.cpp)
set_target_properties(wbc_mujoco_world PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(wbc_mujoco_world PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/mujoco)
target_link_libraries(wbc_mujoco_world PUBLIC wbc_model wbc_scene mujoco::mujoco PRIVATE tinyxml2::tinyxml2)

add_library(wbc_simbackend_mujoco MODULE mujoco/mujoco_backend.cpp)
set_target_properties(wbc_simbackend_mujoco PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden)
target_link_libraries(wbc_simbackend_mujoco PRIVATE wbc_mujoco_world)

install(TARGETS wbc_plugin_simulator wbc_simbackend_mujoco LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})

# Bullet 3 in double precision (pkg-config bullet-float64).
add_library(wbc_simbackend_bullet MODULE bullet/bullet_backend.cpp bullet/contact_spring.cpp)
set_target_properties(wbc_simbackend_bullet PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden)
target_link_libraries(wbc_simbackend_bullet PRIVATE wbc_model wbc_scene PkgConfig::BULLET)
install(TARGETS wbc_simbackend_bullet LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
