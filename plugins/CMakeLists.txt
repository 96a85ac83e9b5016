# One folder per plugin; each builds build/lib/wbc_plugin_<folder>.so.
wbc_add_plugin(signal_source SOURCES signal_source/signal_source.cpp signal_source/plugin.cpp)
wbc_add_plugin(gain_filter SOURCES gain_filter/gain_filter.cpp gain_filter/plugin.cpp)
wbc_add_plugin(joint_pd SOURCES joint_pd/joint_pd.cpp joint_pd/plugin.cpp LIBRARIES wbc_model)
# The QP solver library (used by its plugin, the tests and the benchmarks).
add_library(wbc_qp SHARED qp_solver/goldfarb_idnani.cpp qp_solver/qp_record.cpp)
target_include_directories(wbc_qp PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/qp_solver)
target_link_libraries(wbc_qp PUBLIC wbc_framework Eigen3::Eigen)
install(TARGETS wbc_qp LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
wbc_add_plugin(qp_solver SOURCES qp_solver/qp_solver_component.cpp qp_solver/plugin.cpp LIBRARIES wbc_qp)
target_include_directories(wbc_plugin_qp_solver PRIVATE ${CMAKE_SOURCE_DIR}/framework)
wbc_add_plugin(task_set SOURCES task_set/task_set.cpp task_set/task_torque.cpp task_set/stand_reference.cpp
  task_set/plugin.cpp LIBRARIES wbc_model)

add_library(wbc_lipm SHARED lipm_planner/preview_control.cpp lipm_planner/swing_trajectory.cpp
  lipm_planner/liftoff_reach.cpp)
target_include_directories(wbc_lipm PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/lipm_planner)
target_link_libraries(wbc_lipm PUBLIC Eigen3::Eigen PRIVATE wbc_footsteps)
install(TARGETS wbc_lipm LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
wbc_add_plugin(lipm_planner SOURCES lipm_planner/lipm_planner.cpp lipm_planner/plugin.cpp
  LIBRARIES wbc_model wbc_lipm wbc_footsteps)

wbc_add_plugin(command_timeline SOURCES command_timeline/command_timeline.cpp command_timeline/command_file.cpp command_timeline/plugin.cpp
  LIBRARIES tinyxml2::tinyxml2)

wbc_add_plugin(impedance_compensator SOURCES impedance_compensator/impedance_filter.cpp
  impedance_compensator/trip_reflex.cpp impedance_compensator/impedance_compensator.cpp
  impedance_compensator/plugin.cpp LIBRARIES wbc_model wbc_lipm)
target_include_directories(wbc_plugin_impedance_compensator PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/impedance_compensator)

wbc_add_plugin(contact_estimator SOURCES contact_estimator/contact_estimator.cpp contact_estimator/plugin.cpp
  LIBRARIES wbc_model)

wbc_add_plugin(landing_metrics SOURCES landing_metrics/landing_monitor.cpp landing_metrics/plugin.cpp
  LIBRARIES wbc_model)

wbc_add_plugin(dcm_stabilizer SOURCES dcm_stabilizer/dcm_stabilizer.cpp
  dcm_stabilizer/plugin.cpp LIBRARIES wbc_model)

wbc_add_plugin(reach_regulator SOURCES reach_regulator/reach_regulator.cpp reach_regulator/plugin.cpp
  LIBRARIES wbc_model)

# The live viewer (wbc_host --viewer): GLFW window, drawing shared with wbc_render (render/).
find_package(glfw3 3.3 REQUIRED)
wbc_add_plugin(viewer SOURCES viewer/viewer.cpp viewer/plugin.cpp LIBRARIES wbc_render_core glfw)


# Fast DDS: the link library (settings, participant and topics, converters) and its plugin.
add_library(wbc_dds SHARED dds_bridge/dds_settings.cpp dds_bridge/dds_link.cpp dds_bridge/message_convert.cpp)
target_include_directories(wbc_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/dds_bridge)
target_link_libraries(wbc_dds PUBLIC wbc_framework wbc_idl Eigen3::Eigen)
install(TARGETS wbc_dds wbc_idl LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
wbc_add_plugin(dds_bridge SOURCES dds_bridge/link_params.cpp dds_bridge/dds_sim_link.cpp
  dds_bridge/dds_controller_link.cpp dds_bridge/plugin.cpp LIBRARIES wbc_dds)

install(TARGETS wbc_plugin_signal_source wbc_plugin_gain_filter wbc_plugin_joint_pd
  wbc_plugin_qp_solver wbc_plugin_task_set wbc_plugin_lipm_planner
  wbc_plugin_impedance_compensator wbc_plugin_dds_bridge
  wbc_plugin_contact_estimator wbc_plugin_landing_metrics wbc_plugin_viewer wbc_plugin_command_timeline
  wbc_plugin_dcm_stabilizer wbc_plugin_reach_regulator LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
