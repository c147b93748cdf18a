#pragma once
// Shared declarations of the pybind11 bindings: one bind_<area>() per file.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <sstream>
#include <string>

namespace py = pybind11;
using namespace pybind11::literals;

void bind_model(py::module_& m);
void bind_load(py::module_& m);
void bind_results(py::module_& m);
void bind_system(py::module_& m);
void bind_spectrum(py::module_& m);
void bind_sweep(py::module_& m);
void bind_response(py::module_& m);

/// "%.6g" as in every message of the project.
std::string fmt(double v);
