#pragma once
/// \file build_info.hpp
/// How this copy of the core was built (Eigen found, compiler, flags).

#include <string>

namespace beamequip {

/// Facts fixed at build time.
struct BuildInfo {
    std::string version;        ///< beamequip version
    std::string eigen_version;  ///< e.g. "3.4.0"
    std::string eigen_source;   ///< "system" (find_package) or "cmeel" (the cmeel-eigen wheel)
    std::string eigen_dir;      ///< directory of the Eigen3 CMake config that was used
    std::string compiler;       ///< compiler id and version
    std::string build_type;     ///< CMake build type
};

/// The build facts of the linked core.
BuildInfo build_info();

}  // namespace beamequip
