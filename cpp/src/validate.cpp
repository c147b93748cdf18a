#include "beamequip/validate.hpp"

#include <cstdio>

namespace beamequip {

std::string format_value(double v) {
    char buf[64];
    std::snprintf(buf, sizeof(buf), "%.6g", v);
    return buf;
}

void fail(const std::string& name, const std::string& requirement, const std::string& value) {
    throw std::invalid_argument(name + " must be " + requirement + ", got " + value);
}

void fail(const std::string& name, const std::string& requirement, double value) {
    fail(name, requirement, format_value(value));
}

void require_finite(const std::string& name, double v) {
    if (!std::isfinite(v)) fail(name, "finite", v);
}

void require_positive(const std::string& name, double v) {
    if (!std::isfinite(v) || !(v > 0.0)) fail(name, "positive and finite", v);
}

void require_non_negative(const std::string& name, double v) {
    if (!std::isfinite(v) || v < 0.0) fail(name, "non-negative and finite", v);
}

void require_in_beam(const std::string& name, double x, double length) {
    if (!std::isfinite(x) || x < 0.0 || x > length) {
        fail(name, "in [0, L] = [0, " + format_value(length) + "]", x);
    }
}

}  // namespace beamequip
