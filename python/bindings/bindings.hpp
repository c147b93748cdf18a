#pragma once
// Shared declarations of the pybind11 bindings: one bind_<area>() per file.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace py = pybind11;
using namespace pybind11::literals;

void bind_model(py::module_& m);
void bind_load(py::module_& m);
void bind_results(py::module_& m);
void bind_system(py::module_& m);
void bind_spectrum(py::module_& m);
void bind_sweep(py::module_& m);
void bind_response(py::module_& m);
void bind_envelope(py::module_& m);

/// Issue every message as a beamequip.AccuracyWarning (the GIL must be held).
void warn_accuracy(const std::vector<std::string>& messages);

/// A float array from Python as an Eigen vector: one-dimensional (a scalar too if
/// `allow_scalar`), else ValueError "<name> must be a one-dimensional array, got shape (...)".
/// Non-numeric input fails earlier, in pybind11's conversion, as TypeError.
using FloatArray = py::array_t<double, py::array::forcecast>;
Eigen::VectorXd as_vector(const FloatArray& a, const char* name, bool allow_scalar = false);

/// "%.6g" as in every message of the project.
std::string fmt(double v);
