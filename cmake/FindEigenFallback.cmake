# Find Eigen 3.4: the system's first (Debian's libeigen3-dev), else the cmeel-eigen wheel that
# [build-system].requires installs into the build environment. Its config lives under
# site-packages/cmeel.prefix/share/eigen3/cmake, which find_package does not search by itself.
find_package(Eigen3 CONFIG QUIET)
if(Eigen3_FOUND)
  set(BEAMEQUIP_EIGEN_SOURCE "system")
else()
  if(NOT Python_EXECUTABLE)
    find_package(Python COMPONENTS Interpreter QUIET)
  endif()
  set(_cmeel_prefix "")
  if(Python_EXECUTABLE)
    execute_process(
      COMMAND "${Python_EXECUTABLE}" -c
        "import os, sys; print(next((os.path.join(p, 'cmeel.prefix') for p in sys.path if os.path.isdir(os.path.join(p, 'cmeel.prefix', 'share', 'eigen3', 'cmake'))), ''))"
      OUTPUT_VARIABLE _cmeel_prefix OUTPUT_STRIP_TRAILING_WHITESPACE)
  endif()
  if(_cmeel_prefix)
    find_package(Eigen3 CONFIG REQUIRED PATHS "${_cmeel_prefix}/share/eigen3/cmake" NO_DEFAULT_PATH)
    set(BEAMEQUIP_EIGEN_SOURCE "cmeel")
  else()
    message(FATAL_ERROR "Eigen 3.4 not found: install libeigen3-dev (apt-get install libeigen3-dev) "
                        "or the Python package cmeel-eigen (pip install cmeel-eigen).")
  endif()
endif()
if(Eigen3_VERSION VERSION_LESS 3.4)
  message(FATAL_ERROR "beamequip needs Eigen >= 3.4, found ${Eigen3_VERSION} in ${Eigen3_DIR}")
endif()
message(STATUS "beamequip: Eigen ${Eigen3_VERSION} (${BEAMEQUIP_EIGEN_SOURCE}) from ${Eigen3_DIR}")
