#include "beamequip/build_info.hpp"

#include <Eigen/Core>

#define BEAMEQUIP_STR2(x) #x
#define BEAMEQUIP_STR(x) BEAMEQUIP_STR2(x)

namespace beamequip {

BuildInfo build_info() {
    BuildInfo b;
    b.version = BEAMEQUIP_VERSION;
    b.eigen_version = BEAMEQUIP_STR(EIGEN_WORLD_VERSION) "." BEAMEQUIP_STR(
        EIGEN_MAJOR_VERSION) "." BEAMEQUIP_STR(EIGEN_MINOR_VERSION);
    b.eigen_source = BEAMEQUIP_EIGEN_SOURCE;
    b.eigen_dir = BEAMEQUIP_EIGEN_DIR;
#if defined(__clang__)
    b.compiler = "clang " __clang_version__;
#elif defined(__GNUC__)
    b.compiler = "gcc " __VERSION__;
#else
    b.compiler = "unknown";
#endif
    b.build_type = BEAMEQUIP_BUILD_TYPE;
    return b;
}

}  // namespace beamequip
