// Pickling of the model's classes (Beam, Equipment, ImpactLoad, System): what a Dask cluster
// or multiprocessing sends to a worker. Each object is pickled as the arguments of its
// constructor, so an unpickled object is rebuilt by the same checks and is equal bit for bit.
#include "beamequip/beam.hpp"
#include "beamequip/equipment.hpp"
#include "beamequip/load.hpp"
#include "beamequip/system.hpp"
#include "bindings.hpp"

using beamequip::Beam;
using beamequip::Equipment;
using beamequip::ImpactLoad;
using beamequip::System;

namespace {

// The class bound by bind_model/bind_load/bind_system, to add the pickle methods to.
template <class T>
py::class_<T> bound(py::module_& m, const char* name) {
    return py::reinterpret_borrow<py::class_<T>>(m.attr(name));
}

void expect_size(const py::tuple& t, std::size_t n, const char* what) {
    if (t.size() != n) throw std::runtime_error(std::string("invalid pickled ") + what);
}

}  // namespace

void bind_pickle(py::module_& m) {
    bound<Beam>(m, "Beam").def(py::pickle(
        [](const Beam& b) { return py::make_tuple(b.EI(), b.rhoA(), b.L()); },
        [](const py::tuple& t) {
            expect_size(t, 3, "Beam");
            return Beam(t[0].cast<double>(), t[1].cast<double>(), t[2].cast<double>());
        }));
    bound<Equipment>(m, "Equipment")
        .def(py::pickle(
            [](const Equipment& e) {
                return py::make_tuple(e.mass(), e.stiffness(), e.damping(), e.x());
            },
            [](const py::tuple& t) {
                expect_size(t, 4, "Equipment");
                return Equipment(t[0].cast<double>(), t[1].cast<double>(), t[2].cast<double>(),
                                 t[3].cast<double>());
            }));
    bound<ImpactLoad>(m, "ImpactLoad")
        .def(py::pickle(
            [](const ImpactLoad& l) {
                return py::make_tuple(l.times(), l.values(), l.x(), l.kind());
            },
            [](const py::tuple& t) {
                expect_size(t, 4, "ImpactLoad");
                return ImpactLoad(t[0].cast<Eigen::VectorXd>(), t[1].cast<Eigen::VectorXd>(),
                                  t[2].cast<double>(), t[3].cast<std::string>());
            }));
    bound<System>(m, "System")
        .def(py::pickle(
            [](const System& s) {
                return py::make_tuple(s.beam(), s.equipment(), s.n_modes(),
                                      s.beam_damping_ratio());
            },
            [](const py::tuple& t) {
                expect_size(t, 4, "System");
                return System(t[0].cast<Beam>(), t[1].cast<std::vector<Equipment>>(),
                              t[2].cast<int>(), t[3].cast<double>());
            }));
}
