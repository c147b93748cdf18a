// The primary structure (issue 11): Beam on four supports, ModalStructure, a structure of the
// caller's own through the interface, points by coordinate or by name.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "beamequip/analysis.hpp"
#include "beamequip/beam.hpp"
#include "beamequip/modal.hpp"
#include "beamequip/modal_structure.hpp"
#include "beamequip/structure.hpp"
#include "beamequip/system.hpp"
#include "paper.hpp"

using namespace beamequip;

namespace {

// beta_i L of the published tables (8 digits).
constexpr double kClampedClamped[] = {4.7300408, 7.8532046, 10.9956078};
constexpr double kClampedPinned[] = {3.9266023, 7.0685827, 10.2101761};
constexpr double kClampedFree[] = {1.8751041, 4.6940911, 7.8547574};

// The parameter an InvalidArgument names.
template <class F>
std::string parameter_of(F&& f) {
    try {
        f();
    } catch (const InvalidArgument& e) {
        return e.parameter();
    }
    return "(no error)";
}

// A ModalStructure of the beam's own first n modes at the given coordinates, named P0, P1, ...
ModalStructure modal_of(const Beam& b, int n, const std::vector<double>& xs) {
    std::vector<ModalStructure::NamedShapes> pts;
    for (std::size_t k = 0; k < xs.size(); ++k) {
        pts.emplace_back("P" + std::to_string(k), b.mode_shapes(n, xs[k]));
    }
    return ModalStructure(b.frequencies(n), std::move(pts));
}

// A structure of the caller's own: two modes, one point, through the interface alone (what an
// FE code with modes of its own would write).
class TwoModes final : public Structure {
public:
    int mode_count() const override { return 2; }
    double frequency(int i) const override {
        require_mode("i", i);
        return i == 1 ? 10.0 : 30.0;
    }
    double mode_shape(int i, const Point& p) const override { return mode_shapes(i, p)[i - 1]; }
    Eigen::VectorXd mode_shapes(int n, const Point& p) const override {
        require_mode("n", n);
        check_point("x", p);
        Eigen::VectorXd v(2);
        v << 0.5, -0.25;
        return v.head(n);
    }
    double mode_amplitude(int) const override { return 0.5; }
    void check_point(const std::string& name, const Point& p, int = -1) const override {
        if (!p.is_named() || p.name() != "deck") {
            throw InvalidArgument(name, "'deck'", p.to_string());
        }
    }
    std::shared_ptr<const Structure> clone() const override {
        return std::make_shared<TwoModes>(*this);
    }
};

}  // namespace

TEST(Structure, BeamRootsAgreeWithTheTables) {
    const Beam cc(1.0, 1.0, 1.0, Supports::ClampedClamped), cp(1.0, 1.0, 1.0, "clamped-pinned"),
        cf(1.0, 1.0, 1.0, "clamped-free");
    for (int i = 1; i <= 3; ++i) {
        // the tables' 8 digits: half a unit of the last one
        EXPECT_NEAR(cc.root(i), kClampedClamped[i - 1], 5e-7);
        EXPECT_NEAR(cp.root(i), kClampedPinned[i - 1], 5e-7);
        EXPECT_NEAR(cf.root(i), kClampedFree[i - 1], 5e-7);
        EXPECT_NEAR(cc.frequency(i), cc.root(i) * cc.root(i), 1e-13 * cc.frequency(i));
    }
    // the characteristic equation itself at a high mode, in its bounded form
    const double z = cc.root(60);
    EXPECT_LT(std::abs(std::cos(z) - 1.0 / std::cosh(z)), 1e-13);
}

TEST(Structure, PinnedPinnedIsThePapersBeam) {
    const Beam b = paper::beam();
    EXPECT_EQ(b.supports(), Supports::PinnedPinned);
    EXPECT_DOUBLE_EQ(b.root(3), 3.0 * kPi);
    const std::vector<double> nodes = b.nodes(3);
    ASSERT_EQ(nodes.size(), 4u);
    EXPECT_DOUBLE_EQ(nodes[1], 40.0);
}

TEST(Structure, CantileverTipAndNodes) {
    const Beam b(paper::kEI, paper::kRhoA, paper::kL, Supports::ClampedFree);
    // the free end of a mass-normalized cantilever mode: +-2/sqrt(rhoA L)
    for (int i = 1; i <= 30; ++i) {
        EXPECT_NEAR(std::abs(b.mode_shape(i, paper::kL)) * std::sqrt(paper::kRhoA * paper::kL),
                    2.0, 1e-12);
        const std::vector<double> nodes = b.nodes(i);
        ASSERT_EQ(nodes.size(), static_cast<std::size_t>(i));  // the root and i - 1 inside
        for (double x : nodes) EXPECT_TRUE(b.is_node(i, x)) << i << " " << x;
    }
}

TEST(Structure, ModalStructureOfABeamReproducesIt) {
    const Beam b(paper::kEI, paper::kRhoA, paper::kL, Supports::ClampedClamped);
    const ModalStructure m = modal_of(b, 8, {30.0, 90.0});
    const Equipment e = Equipment::tuned(b, 1, 0.01, 30.0, 0.0, 0.02);
    const System sb(b, {e}, 8);
    const System sm(m, {Equipment(e.mass(), e.stiffness(), e.damping(), "P0")}, 8);
    EXPECT_LT((sb.K() - sm.K()).cwiseAbs().maxCoeff(), 1e-12 * sb.K().cwiseAbs().maxCoeff());
    const ModalResult rb = exact_modes(sb), rm = exact_modes(sm);
    EXPECT_LT((rb.frequencies - rm.frequencies).cwiseAbs().maxCoeff(),
              1e-12 * rb.frequencies.maxCoeff());
    const ImpactLoad lb = ImpactLoad::rectangular(1.0, 0.01, 90.0);
    const ImpactLoad lm = ImpactLoad::rectangular(1.0, 0.01, "P1");
    AnalysisOptions o;
    o.t_end = 0.2;
    for (const std::string method : {"exact", "spectrum"}) {
        const double pb = peak_response(sb, lb, method, o).result.peaks[0];
        const double pm = peak_response(sm, lm, method, o).result.peaks[0];
        EXPECT_NEAR(pb, pm, 1e-12 * pb) << method;
    }
    // every mode of a structure given by its modes by default
    EXPECT_EQ(required_n_modes(m, {}, nullptr), 8);
}

TEST(Structure, AStructureOfTheCallersOwn) {
    const TwoModes deck;
    const Equipment e = Equipment::tuned(deck, 1, 0.01, "deck", 0.0, 0.01);
    EXPECT_NEAR(e.mass() * 0.25, 0.01, 1e-15);  // gamma = m phi_1^2
    const System s(deck, {e}, 2);
    const ModalResult r = exact_modes(s);
    ASSERT_EQ(r.frequencies.size(), 3);
    // the tuned pair splits around Omega_1 = 10 by about gamma^(1/2) = 10%
    EXPECT_LT(r.frequencies[0], 10.0);
    EXPECT_GT(r.frequencies[1], 10.0);
    EXPECT_EQ(parameter_of([&] { System(deck, {Equipment(1.0, 1.0, 0.0, "pier")}, 2); }),
              "equipment[0].x");
}

// mode_shapes_into writes what mode_shapes returns, exactly, whatever `out` held (a Beam of every
// support and a ModalStructure write in place, a structure of the caller's own through the
// default), and checks the same
TEST(Structure, ModeShapesIntoAreTheModeShapes) {
    std::vector<std::unique_ptr<Structure>> structures;
    for (Supports sp : {Supports::PinnedPinned, Supports::ClampedClamped, Supports::ClampedPinned,
                        Supports::ClampedFree}) {
        structures.push_back(std::make_unique<Beam>(paper::kEI, paper::kRhoA, paper::kL, sp));
    }
    const Beam b(paper::kEI, paper::kRhoA, paper::kL, Supports::ClampedClamped);
    structures.push_back(std::make_unique<ModalStructure>(modal_of(b, 8, {30.0, 90.0})));
    structures.push_back(std::make_unique<TwoModes>());
    const std::vector<Point> points[3] = {{0.0, 17.5, 60.0, paper::kL}, {"P0", "P1"}, {"deck"}};
    int checked = 0;
    for (std::size_t k = 0; k < structures.size(); ++k) {
        const Structure& st = *structures[k];
        const int n = std::min(st.mode_count(), 8);
        for (const Point& p : points[k < 4 ? 0 : k - 3]) {
            Eigen::VectorXd out = Eigen::VectorXd::Constant(3, 7.0);  // another size, other values
            st.mode_shapes_into(n, p, out);
            EXPECT_EQ(out, st.mode_shapes(n, p)) << k;
            st.mode_shapes_into(n, p, out);  // and in its own storage
            EXPECT_EQ(out, st.mode_shapes(n, p)) << k;
            ++checked;
        }
        Eigen::VectorXd out;
        const Point bad = k < 4 ? Point(2.0 * paper::kL) : Point("nowhere");
        EXPECT_EQ(parameter_of([&] { st.mode_shapes_into(n, bad, out); }), "x") << k;
    }
    EXPECT_EQ(checked, 4 * 4 + 2 + 1);
}

// Next to a pin a shape vanishes linearly, phi(L - d) = d phi_s (1 + O((beta d)^2 / 6)): its
// slope phi(L - d) / d must come out the same at d = 1e-9 L and 1e-8 L to (beta d)^2 / 6
// (7e-14 on mode 20 at 1e-8 L) and round-off: 1e-13; and on the pinned-pinned beam
// |phi_i(L - d)| = |phi_i(d)|, to round-off. The direct forms held phi there only to eps L / d,
// 2e-7 relative at 1e-9 L (docs/derivation.md Part V §3).
TEST(Structure, ShapesKeepTheirDigitsNextToAPin) {
    const double L = paper::kL;
    // the points as doubles, and their distances to the ends exactly (L - x is exact here)
    const double x1 = L - 1e-9 * L, x2 = L - 1e-8 * L, d1 = L - x1, d2 = L - x2;
    for (Supports sp : {Supports::PinnedPinned, Supports::ClampedPinned}) {
        const Beam b(paper::kEI, paper::kRhoA, L, sp);
        const Eigen::VectorXd near = b.mode_shapes(20, x1) / d1;
        const Eigen::VectorXd less_near = b.mode_shapes(20, x2) / d2;
        for (int i = 0; i < 20; ++i) {
            EXPECT_NEAR(near[i] / less_near[i], 1.0, 1e-13)
                << supports_name(sp) << " mode " << i + 1;
        }
        if (sp == Supports::PinnedPinned) {
            const Eigen::VectorXd start = b.mode_shapes(20, d1) / d1;
            for (int i = 0; i < 20; ++i) {
                EXPECT_NEAR(std::abs(near[i] / start[i]), 1.0, 1e-14) << "mode " << i + 1;
            }
        }
    }
}

TEST(Structure, ErrorsNameTheirParameter) {
    using NS = ModalStructure::NamedShapes;
    const Eigen::Vector2d w(10.0, 20.0), phi(0.1, 0.2);
    EXPECT_EQ(parameter_of([&] { ModalStructure(Eigen::Vector2d(20.0, 10.0), {NS{"A", phi}}); }),
              "frequencies[1]");
    EXPECT_EQ(parameter_of([&] { ModalStructure(Eigen::Vector2d(-1.0, 10.0), {NS{"A", phi}}); }),
              "frequencies[0]");
    EXPECT_EQ(parameter_of([&] { ModalStructure(w, {NS{"A", Eigen::Vector3d(1, 2, 3)}}); }),
              "points['A']");
    EXPECT_EQ(parameter_of([&] { ModalStructure(w, {NS{"A", phi}, NS{"A", phi}}); }), "points");
    const ModalStructure m(w, {NS{"A", phi}});
    EXPECT_EQ(parameter_of([&] { System(m, {}, 3); }), "n_modes");
    EXPECT_EQ(parameter_of([&] { m.mode_shape(1, "B"); }), "x");
    EXPECT_EQ(parameter_of([&] { m.mode_shape(1, 0.5); }), "x");
    EXPECT_EQ(parameter_of([&] { Equipment::tuned(m, 3, 0.01, "A"); }), "mode");
    const Beam b = paper::beam();
    EXPECT_EQ(parameter_of([&] { Beam(1.0, 1.0, 1.0, "fixed-fixed"); }), "supports");
    EXPECT_EQ(parameter_of([&] { b.mode_shape(1, "A"); }), "x");
    EXPECT_EQ(parameter_of([&] { Equipment::tuned(b, 2, 0.01, 60.0); }), "x");  // a node
    const ModalStructure damped(w, {NS{"A", phi}}, Eigen::Vector2d(0.01, 0.02));
    EXPECT_EQ(parameter_of([&] { System(damped, {}, 2, 0.05); }), "beam_damping_ratio");
    const System sd(damped, {}, 2);
    EXPECT_DOUBLE_EQ(sd.C()(1, 1), 2.0 * 0.02 * 20.0);
}
