cmake_minimum_required(VERSION 3.22)
project(wbc VERSION 0.1.0 LANGUAGES C CXX)

# Humanoid whole-body control framework: component API, plugin host, plugins,
# simulator backends. See README.md and ../shared/DESIGN.md.

option(WBC_BUILD_TESTS "Build the GoogleTest suite" ON)
option(WBC_BUILD_BENCH "Build the Google Benchmark binaries in bench/" ON)
# Eigen vectorises for the instruction set it is compiled for; the default x86-64 target stops at
# SSE2. ON: tune for the build machine (the controller runs where it is built); turn OFF for
# binaries that must run on other CPUs.
option(WBC_NATIVE "Compile for the build machine's CPU (-march=native)" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(WBC_NATIVE)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native WBC_HAS_MARCH_NATIVE)
  if(WBC_HAS_MARCH_NATIVE)
    add_compile_options(-march=native)
  endif()
endif()
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
# Executables find the framework library and plugins in ../lib, in the build tree and installed.
set(CMAKE_BUILD_RPATH_USE_ORIGIN ON)
set(CMAKE_INSTALL_RPATH "$ORIGIN/../lib")
set(CMAKE_BUILD_RPATH "${CMAKE_BINARY_DIR}/lib")

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/cmake)

# ---- Dependencies (all Debian 12 packages, see README "Dependencies") ----
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(tinyxml2 REQUIRED)
find_package(mujoco REQUIRED)
# Debian's mujoco target names /usr/include/libqhull_r/, which only libqhull-dev provides and
# MuJoCo's public headers do not need: keep the include directories that exist.
get_target_property(_mj_inc mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
set(_mj_inc_ok)
foreach(_d ${_mj_inc})
  if(EXISTS ${_d})
    list(APPEND _mj_inc_ok ${_d})
  endif()
endforeach()
set_target_properties(mujoco::mujoco PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_mj_inc_ok}")
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
find_package(Threads REQUIRED)
find_program(FASTDDSGEN fastddsgen REQUIRED)
if(WBC_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(WBC_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()

include(WbcPlugin)

add_subdirectory(framework)
add_subdirectory(idl)
add_subdirectory(footsteps)
add_subdirectory(plugins)
add_subdirectory(sim_backends)
add_subdirectory(render)
add_subdirectory(apps)

if(WBC_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(WBC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# ---- Install: the SDK (headers, framework library, CMake package) and the host ----
include(CMakePackageConfigHelpers)
install(DIRECTORY framework/include/wbc DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT wbcTargets NAMESPACE wbc:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/wbc)
configure_package_config_file(cmake/wbcConfig.cmake.in
  ${CMAKE_BINARY_DIR}/wbcConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/wbc)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/wbcConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/wbcConfig.cmake ${CMAKE_BINARY_DIR}/wbcConfigVersion.cmake
  cmake/WbcPlugin.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/wbc)
install(DIRECTORY configs DESTINATION ${CMAKE_INSTALL_DATADIR}/wbc)
