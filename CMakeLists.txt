cmake_minimum_required(VERSION 3.18)
# The version has one source, pyproject.toml: scikit-build-core passes it as
# SKBUILD_PROJECT_VERSION; a plain CMake build reads it from the file.
if(DEFINED SKBUILD_PROJECT_VERSION)
  set(BEAMEQUIP_VERSION_STRING "${SKBUILD_PROJECT_VERSION}")
else()
  file(STRINGS "${CMAKE_CURRENT_SOURCE_DIR}/pyproject.toml" _beamequip_version_line
       REGEX "^version = \"[^\"]+\"" LIMIT_COUNT 1)
  string(REGEX REPLACE "^version = \"([^\"]+)\".*" "\\1" BEAMEQUIP_VERSION_STRING
         "${_beamequip_version_line}")
endif()
string(REGEX MATCH "^[0-9]+(\\.[0-9]+)*" _beamequip_version_numeric "${BEAMEQUIP_VERSION_STRING}")
project(beamequip VERSION ${_beamequip_version_numeric} LANGUAGES CXX)

option(BEAMEQUIP_BUILD_PYTHON "Build the pybind11 extension beamequip._core" OFF)
option(BEAMEQUIP_BUILD_TESTS "Build the GoogleTest suite (ctest)" OFF)
option(BEAMEQUIP_BUILD_BENCH "Build the Google Benchmark programs" OFF)
option(BEAMEQUIP_WERROR "Treat compiler warnings as errors" OFF)
# Off by default: wheels and installed libraries must run on any x86-64 (or other) machine.
option(BEAMEQUIP_NATIVE "Compile the core and everything linking it with -march=native" OFF)
set(BEAMEQUIP_SANITIZE "" CACHE STRING "Sanitizers for the core and tests, e.g. address,undefined")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
include(cmake/FindEigenFallback.cmake)
find_package(Threads REQUIRED)  # the sweep's thread pool

# ---- the core library: no Python anywhere below this line -------------------------------
add_library(beamequip_core STATIC
  cpp/src/validate.cpp
  cpp/src/structure.cpp
  cpp/src/beam.cpp
  cpp/src/modal_structure.cpp
  cpp/src/equipment.cpp
  cpp/src/load.cpp
  cpp/src/system.cpp
  cpp/src/modal.cpp
  cpp/src/history.cpp
  cpp/src/mode_polish.cpp
  cpp/src/newmark.cpp
  cpp/src/propagator.cpp
  cpp/src/spectrum.cpp
  cpp/src/sweep.cpp
  cpp/src/batch.cpp
  cpp/src/advice.cpp
  cpp/src/analysis.cpp
  cpp/src/perturbation.cpp
  cpp/src/green.cpp
  cpp/src/peak.cpp
  cpp/src/poles.cpp
  cpp/src/ritz_pair.cpp
  cpp/src/characteristic.cpp
  cpp/src/envelope.cpp
  cpp/src/window.cpp
  cpp/src/build_info.cpp)
add_library(beamequip::core ALIAS beamequip_core)
set_target_properties(beamequip_core PROPERTIES
  EXPORT_NAME core OUTPUT_NAME beamequip POSITION_INDEPENDENT_CODE ON)
target_include_directories(beamequip_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/cpp/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Headers shared by the core's sources only (validate.hpp): neither installed nor visible to
# the bindings, the tests or a user of beamequip::core.
target_include_directories(beamequip_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cpp/internal)
target_link_libraries(beamequip_core PUBLIC Eigen3::Eigen Threads::Threads)
target_compile_features(beamequip_core PUBLIC cxx_std_17)
set_source_files_properties(cpp/src/build_info.cpp PROPERTIES COMPILE_DEFINITIONS
  "BEAMEQUIP_VERSION=\"${BEAMEQUIP_VERSION_STRING}\";BEAMEQUIP_EIGEN_SOURCE=\"${BEAMEQUIP_EIGEN_SOURCE}\";BEAMEQUIP_EIGEN_DIR=\"${Eigen3_DIR}\";BEAMEQUIP_BUILD_TYPE=\"${CMAKE_BUILD_TYPE}\"")

if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(beamequip_core PRIVATE -Wall -Wextra -Wpedantic)
  if(BEAMEQUIP_WERROR)
    target_compile_options(beamequip_core PRIVATE -Werror)
  endif()
  if(BEAMEQUIP_NATIVE)
    # PUBLIC: Eigen's vector width and alignment must agree between the core and its users.
    target_compile_options(beamequip_core PUBLIC -march=native)
  endif()
  if(BEAMEQUIP_SANITIZE)
    target_compile_options(beamequip_core PUBLIC -fsanitize=${BEAMEQUIP_SANITIZE}
      -fno-sanitize-recover=all -fno-omit-frame-pointer)
    target_link_options(beamequip_core PUBLIC -fsanitize=${BEAMEQUIP_SANITIZE})
  endif()
endif()

# ---- Python extension ---------------------------------------------------------------------
if(BEAMEQUIP_BUILD_PYTHON)
  find_package(Python COMPONENTS Interpreter Development.Module REQUIRED)
  find_package(pybind11 CONFIG REQUIRED)
  pybind11_add_module(_core MODULE
    python/bindings/module.cpp
    python/bindings/bind_structure.cpp
    python/bindings/bind_model.cpp
    python/bindings/bind_load.cpp
    python/bindings/bind_system.cpp
    python/bindings/bind_results.cpp
    python/bindings/bind_spectrum.cpp
    python/bindings/bind_sweep.cpp
    python/bindings/bind_response.cpp
    python/bindings/bind_envelope.cpp
    python/bindings/bind_batch.cpp
    python/bindings/bind_pickle.cpp)
  target_link_libraries(_core PRIVATE beamequip::core)
  if(SKBUILD)
    # Built by pip, the core is linked into the extension and not installed for C++ users
    # (below). Its symbols then stay inside the extension, as the bindings' do: calls between
    # its sources bind directly instead of through the PLT, and nothing of it is exported for
    # another library to interpose. With link-time optimization (where the compiler has it)
    # those calls can be inlined as well.
    set_target_properties(beamequip_core PROPERTIES
      CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
    include(CheckIPOSupported)
    check_ipo_supported(RESULT _beamequip_ipo OUTPUT _beamequip_ipo_log LANGUAGES CXX)
    if(_beamequip_ipo)
      set_target_properties(beamequip_core _core PROPERTIES INTERPROCEDURAL_OPTIMIZATION ON)
    endif()
  endif()
  install(TARGETS _core LIBRARY DESTINATION beamequip)
endif()

# ---- C++ tests and benchmarks -------------------------------------------------------------
if(BEAMEQUIP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests/cpp)
endif()
if(BEAMEQUIP_BUILD_BENCH)
  add_subdirectory(bench/cpp)
endif()

# ---- install(EXPORT) + package config for C++ users (not inside a wheel) --------------------
if(NOT SKBUILD)
  include(CMakePackageConfigHelpers)
  install(TARGETS beamequip_core EXPORT beamequipTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY cpp/include/beamequip DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT beamequipTargets NAMESPACE beamequip::
    DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/beamequip)
  configure_package_config_file(cmake/beamequipConfig.cmake.in
    ${CMAKE_CURRENT_BINARY_DIR}/beamequipConfig.cmake
    INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/beamequip)
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/beamequipConfigVersion.cmake
    COMPATIBILITY SameMinorVersion)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/beamequipConfig.cmake
    ${CMAKE_CURRENT_BINARY_DIR}/beamequipConfigVersion.cmake
    DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/beamequip)
endif()
