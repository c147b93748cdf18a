// Pickling of the model's classes (Beam, ModalStructure, Equipment, ImpactLoad, System): what a Dask cluster
// or multiprocessing sends to a worker. Each object is pickled as the arguments of its
// constructor, so an unpickled object is rebuilt by the same checks and is equal bit for bit.
#include "beamequip/beam.hpp"
#include "beamequip/equipment.hpp"
#include "beamequip/load.hpp"
#include "beamequip/modal_structure.hpp"
#include "beamequip/system.hpp"
#include "bindings.hpp"

using beamequip::Beam;
using beamequip::Equipment;
using beamequip::ImpactLoad;
using beamequip::ModalStructure;
using beamequip::Point;
using beamequip::Structure;
using beamequip::System;

namespace {

// The class bound by bind_model/bind_load/bind_system, to add the pickle methods to.
template <class T, class... Options>
py::class_<T, Options...> bound(py::module_& m, const char* name) {
    return py::reinterpret_borrow<py::class_<T, Options...>>(m.attr(name));
}

void expect_size(const py::tuple& t, std::size_t n, const char* what) {
    if (t.size() != n) throw std::runtime_error(std::string("invalid pickled ") + what);
}

}  // namespace

void bind_pickle(py::module_& m) {
    bound<Beam, Structure, std::shared_ptr<Beam>>(m, "Beam")
        .def(py::pickle(
            [](const Beam& b) {
                return py::make_tuple(b.EI(), b.rhoA(), b.L(),
                                      beamequip::supports_name(b.supports()));
            },
            [](const py::tuple& t) {
                expect_size(t, 4, "Beam");
                return std::make_shared<Beam>(t[0].cast<double>(), t[1].cast<double>(),
                                              t[2].cast<double>(), t[3].cast<std::string>());
            }));
    bound<ModalStructure, Structure, std::shared_ptr<ModalStructure>>(m, "ModalStructure")
        .def(py::pickle(
            [](const ModalStructure& s) {
                py::list points;
                for (std::size_t k = 0; k < s.point_names().size(); ++k) {
                    points.append(py::make_tuple(
                        s.point_names()[k],
                        Eigen::VectorXd(s.shapes().row(static_cast<Eigen::Index>(k)))));
                }
                return py::make_tuple(s.all_frequencies(), points, s.all_damping_ratios());
            },
            [](const py::tuple& t) {
                expect_size(t, 3, "ModalStructure");
                std::vector<ModalStructure::NamedShapes> points;
                for (const auto& p : t[1].cast<py::list>()) {
                    const auto pair = p.cast<py::tuple>();
                    points.emplace_back(pair[0].cast<std::string>(),
                                        pair[1].cast<Eigen::VectorXd>());
                }
                return std::make_shared<ModalStructure>(
                    t[0].cast<Eigen::VectorXd>(), std::move(points),
                    t[2].cast<std::optional<Eigen::VectorXd>>());
            }));
    bound<Equipment>(m, "Equipment")
        .def(py::pickle(
            [](const Equipment& e) {
                return py::make_tuple(e.mass(), e.stiffness(), e.damping(), e.x());
            },
            [](const py::tuple& t) {
                expect_size(t, 4, "Equipment");
                return Equipment(t[0].cast<double>(), t[1].cast<double>(), t[2].cast<double>(),
                                 t[3].cast<Point>());
            }));
    bound<ImpactLoad>(m, "ImpactLoad")
        .def(py::pickle(
            [](const ImpactLoad& l) {
                return py::make_tuple(l.times(), l.values(), l.x(), l.kind());
            },
            [](const py::tuple& t) {
                expect_size(t, 4, "ImpactLoad");
                return ImpactLoad(t[0].cast<Eigen::VectorXd>(), t[1].cast<Eigen::VectorXd>(),
                                  t[2].cast<Point>(), t[3].cast<std::string>());
            }));
    bound<System>(m, "System")
        .def(py::pickle(
            [](const System& s) {
                // the structure as its most derived Python type (Beam or ModalStructure)
                return py::make_tuple(std::const_pointer_cast<Structure>(s.shared_structure()),
                                      s.equipment(), s.n_modes(), s.beam_damping_ratio());
            },
            [](const py::tuple& t) {
                expect_size(t, 4, "System");
                return System(t[0].cast<std::shared_ptr<Structure>>(),
                              t[1].cast<std::vector<Equipment>>(), t[2].cast<int>(),
                              t[3].cast<double>());
            }));
}
