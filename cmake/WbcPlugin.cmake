# wbc_add_plugin(NAME SOURCES src... [LIBRARIES lib...])
#
# Builds a component plugin as wbc_plugin_<NAME>.so, the file name the host's loader looks for,
# in the library output directory (build/lib), and stamps it with the build type so the loader can
# compare it with the host's. Used inside this project and, after install, by find_package(wbc).
function(wbc_add_plugin name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES" ${ARGN})
  set(target wbc_plugin_${name})
  add_library(${target} MODULE ${ARG_SOURCES})
  set_target_properties(${target} PROPERTIES PREFIX "" OUTPUT_NAME wbc_plugin_${name}
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  if(TARGET wbc::framework)
    target_link_libraries(${target} PRIVATE wbc::framework ${ARG_LIBRARIES})
  else()
    target_link_libraries(${target} PRIVATE wbc_framework ${ARG_LIBRARIES})
  endif()
  target_compile_definitions(${target} PRIVATE WBC_BUILD_TYPE="$<IF:$<CONFIG:>,None,$<CONFIG>>")
  target_compile_features(${target} PRIVATE cxx_std_20)
endfunction()
