# Every type that crosses a process boundary, compiled by fastddsgen at build time into wbc_idl.
set(WBC_IDL_FILES RobotState.idl JointCommand.idl ControllerStatus.idl SimControl.idl WalkCommand.idl)
set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/generated/wbc/msg)
file(MAKE_DIRECTORY ${gen_dir})
set(gen_sources)
foreach(idl ${WBC_IDL_FILES})
  get_filename_component(stem ${idl} NAME_WE)
  set(outs ${gen_dir}/${stem}.h ${gen_dir}/${stem}.cxx
           ${gen_dir}/${stem}PubSubTypes.h ${gen_dir}/${stem}PubSubTypes.cxx)
  add_custom_command(OUTPUT ${outs}
    COMMAND ${FASTDDSGEN} -replace -cs -d ${gen_dir} ${CMAKE_CURRENT_SOURCE_DIR}/${idl}
            > ${CMAKE_CURRENT_BINARY_DIR}/fastddsgen_${stem}.log
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${idl}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
    COMMENT "fastddsgen ${idl}"
    VERBATIM)
  list(APPEND gen_sources ${gen_dir}/${stem}.cxx ${gen_dir}/${stem}PubSubTypes.cxx)
endforeach()
add_library(wbc_idl SHARED ${gen_sources})
target_include_directories(wbc_idl PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(wbc_idl PUBLIC fastcdr fastrtps)
# Generated code is not ours to warn about.
target_compile_options(wbc_idl PRIVATE -w)
