// Exact propagator: decayed modes dropped after the load (kModeDropTolerance), the real-output
// kernel against the full state.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <vector>

#include "beamequip/beam.hpp"
#include "beamequip/poles.hpp"
#include "beamequip/propagator.hpp"

using namespace beamequip;

namespace {
// m items detuned from beam modes 1..m (alpha = 0.05), damped (xi = 0.02) so that their
// modes decay within the window.
System detuned_items(int m, int n) {
    const Beam b(1.728e10, 0.3729, 120.0);
    std::vector<Equipment> items;
    for (int r = 0; r < m; ++r) {
        const int k = r + 1, j = k / 3;
        const double x = r == 0 ? b.L() / 4 : b.L() * (2 * j + 1) / (2.0 * k);
        items.push_back(Equipment::tuned(b, k, 0.002, x, 0.05, 0.02));
    }
    return System(b, items, n, 0.01);
}
}  // namespace

TEST(ExactPropagator, DroppedModesChangeThePeaksByLessThanTheTolerance) {
    const System s = detuned_items(6, 24);
    const ImpactLoad load = ImpactLoad::rectangular(1.0, 0.05, 90.0);
    const double dt = 2e-4, t_end = 3.0;
    const int n = static_cast<int>(std::floor(t_end / dt + 1e-9));
    // Every mode kept: the reference.
    ExactPropagator all(s, load);
    ASSERT_EQ(all.kind(), "modal");
    Eigen::VectorXd ref = Eigen::VectorXd::Zero(s.n_equipment());
    for (int k = 1; k <= n; ++k) {
        all.advance_to(k * dt);
        ref = ref.cwiseMax(all.equipment_displacement().cwiseAbs());
    }
    EXPECT_EQ(all.active_modes(), s.n_dof());  // one per conjugate pair, all underdamped
    // The same loop with drops, as exact_peak runs it.
    ExactPropagator some(s, load);
    Eigen::VectorXd peak = Eigen::VectorXd::Zero(s.n_equipment());
    for (int k = 1; k <= n; ++k) {
        some.advance_to(k * dt);
        peak = peak.cwiseMax(some.equipment_displacement().cwiseAbs());
        if (k % 64 == 0) {
            const int before = some.active_modes();
            const int dropped = some.drop_negligible_modes(peak, kModeDropTolerance);
            EXPECT_EQ(some.active_modes(), before - dropped);
            if (k * dt < load.duration()) {
                EXPECT_EQ(dropped, 0);  // never while loaded
            }
        }
    }
    // The damped modes decay by e^{-xi omega t}: most are gone by the end (not vacuous).
    EXPECT_LT(some.active_modes(), s.n_dof() / 2);
    const Eigen::VectorXd direct = exact_peak(s, load, dt, t_end);
    for (int r = 0; r < s.n_equipment(); ++r) {
        // The bound of drop_negligible_modes, and the peaks it promises.
        EXPECT_LE(some.dropped_bound()[r], kModeDropTolerance * peak[r]) << r;
        EXPECT_LE(std::abs(peak[r] - ref[r]), some.dropped_bound()[r] + 1e-15 * ref[r]) << r;
        EXPECT_EQ(direct[r], peak[r]) << r;
    }
    EXPECT_THROW(some.drop_negligible_modes(Eigen::VectorXd::Zero(2), 1e-13),
                 std::invalid_argument);
}

TEST(ExactPropagator, RealOutputKernelMatchesTheStateOfTheDenseForm) {
    // The modal form's real-output products against the dense exponential: the same exact
    // solution by different arithmetic. The two forms differ by 1.4e-10 (u) and 1.8e-10 (u')
    // of the largest value here, with the complex-output kernel of before as with this one
    // (measured on both): 1e-9 holds the kernel to that, not to the algorithms' agreement.
    const System s = detuned_items(3, 10);
    const ImpactLoad load = ImpactLoad::triangular(2.0, 0.03, 70.0);
    ExactPropagator modal(s, load, PropagatorKind::modal), dense(s, load, PropagatorKind::dense);
    double err_u = 0.0, err_v = 0.0, err_e = 0.0, su = 0.0, sv = 0.0;
    for (int k = 1; k <= 800; ++k) {
        modal.advance_to(k * 1e-4);
        dense.advance_to(k * 1e-4);
        const Eigen::VectorXd u = dense.displacement(), v = dense.velocity();
        err_u = std::max(err_u, (modal.displacement() - u).cwiseAbs().maxCoeff());
        err_v = std::max(err_v, (modal.velocity() - v).cwiseAbs().maxCoeff());
        err_e = std::max(err_e, (modal.equipment_displacement() - u.head(3)).cwiseAbs().maxCoeff());
        su = std::max(su, u.cwiseAbs().maxCoeff());
        sv = std::max(sv, v.cwiseAbs().maxCoeff());
    }
    EXPECT_LT(err_u, 1e-9 * su);
    EXPECT_LT(err_e, 1e-9 * su);
    EXPECT_LT(err_v, 1e-9 * sv);
}

TEST(ExactPropagator, StructuredSetupEqualsTheGeneralEigenSolve) {
    // Undamped beam: C̄ has rank m and the complex modes come from the undamped ones by Newton
    // on a scalar secular function per mode. The same modes as the dense 2N eigen-solve, so
    // the same histories to the round-off of either (1e-10 of the largest value, the
    // agreement of the modal and dense forms above).
    const Beam b(1.728e10, 0.3729, 120.0);
    std::vector<System> systems;
    systems.push_back(System(b, {Equipment::tuned(b, 1, 0.01, 30.0, 0.0, 0.001)}, 20));
    {
        std::vector<Equipment> items;
        for (int r = 0; r < 10; ++r) {
            const int k = r + 1, j = k / 3;
            const double x = r == 0 ? b.L() / 4 : b.L() * (2 * j + 1) / (2.0 * k);
            items.push_back(Equipment::tuned(b, k, r == 0 ? 0.01 : 0.001, x, 0.03 * r, 0.002));
        }
        systems.push_back(System(b, items, 30));
    }
    // two items on one mode, one undamped, one heavily damped (xi = 0.3)
    systems.push_back(System(b, {Equipment::tuned(b, 2, 0.005, 30.0, 0.02, 0.0),
                                 Equipment::tuned(b, 2, 0.005, 90.0, -0.04, 0.3)}, 12));
    const ImpactLoad load = ImpactLoad::triangular(2.0, 0.03, 70.0);
    for (std::size_t c = 0; c < systems.size(); ++c) {
        const System& s = systems[c];
        ExactPropagator fast(s, load), slow(s, load, PropagatorKind::modal_general);
        EXPECT_EQ(fast.modal_setup(), "structured") << c;
        EXPECT_EQ(slow.modal_setup(), "general") << c;
        double err_u = 0.0, err_v = 0.0, su = 0.0, sv = 0.0;
        for (int k = 1; k <= 1500; ++k) {
            fast.advance_to(k * 2e-4);
            slow.advance_to(k * 2e-4);
            const Eigen::VectorXd u = slow.displacement(), v = slow.velocity();
            err_u = std::max(err_u, (fast.displacement() - u).cwiseAbs().maxCoeff());
            err_v = std::max(err_v, (fast.velocity() - v).cwiseAbs().maxCoeff());
            su = std::max(su, u.cwiseAbs().maxCoeff());
            sv = std::max(sv, v.cwiseAbs().maxCoeff());
        }
        EXPECT_LT(err_u, 1e-10 * su) << c;
        EXPECT_LT(err_v, 1e-10 * sv) << c;
    }
    // A damped beam has a full-rank C̄: the general set-up.
    const System damped(b, {Equipment::tuned(b, 1, 0.01, 30.0, 0.0, 0.001)}, 8, 0.02);
    EXPECT_EQ(ExactPropagator(damped, load).modal_setup(), "general");
    EXPECT_EQ(ExactPropagator(damped, load, PropagatorKind::dense).modal_setup(), "");
}

TEST(ExactPropagator, KeepsTheDigitsOfAnItemTheBeamBarelyMoves) {
    // A cantilever with item 1 at 1e-6 L from the clamped end, where phi_i(x) ~ (beta_i x)^2:
    // the item moves 1e-12 as much as the others, below the round-off the dense eigen-solves
    // leave in its entries of the other modes (eps omega_max / gap of the largest), and its
    // modal peak came out 3.6 times the true one (the dense form's, an exponential of the
    // physical state matrix with no eigenvectors). The polish (mode_polish.hpp) solves those
    // entries from Eq. 1.6's own rows and refines each pole by a Newton step. Both forms are
    // exact: what is left between them is round-off, the dense form's over its 12 000
    // products of the step's balanced exponential (about k eps relative, 3e-12) and the modal
    // form's poles and residues at a few eps; measured at most 1.4e-12 of a peak. 1e-10 leaves
    // a margin of 70; before, the modal form was off by 7.5e-7 on item 1 (the sweeps of the
    // polish, the poles of the dense solve) and the dense one by 1.4e-7 (its exponential
    // unbalanced). With an undamped beam the structured set-up runs.
    const Beam b(1.728e10, 0.3729, 120.0, Supports::ClampedFree);
    const std::vector<Equipment> items = {
        Equipment(0.011320642650536441, 32.71095197740702, 0.04269400572899962, 119.99988),
        Equipment(0.28289808890395257, 2713.1530608068283, 0.13824023667083488, 1.2e-4),
        Equipment(0.14308037110708796, 214.69689997147645, 0.24281169220994464, 120.0)};
    const ImpactLoad load = ImpactLoad::triangular(1.0, 0.002459066960418486, 26.83704785485658);
    for (const double zeta : {0.0032063411902829497, 0.0}) {
        const System s(b, items, 30, zeta);
        const Eigen::VectorXd modal = exact_peak(s, load, 5e-5, 0.6, PropagatorKind::modal);
        const Eigen::VectorXd dense = exact_peak(s, load, 5e-5, 0.6, PropagatorKind::dense);
        EXPECT_EQ(ExactPropagator(s, load).modal_setup(), zeta == 0.0 ? "structured" : "general");
        for (int r = 0; r < 3; ++r) {
            EXPECT_LT(std::abs(modal[r] - dense[r]), 1e-10 * dense[r])
                << "zeta " << zeta << " item " << r << ": " << modal[r] << " vs " << dense[r];
        }
        // Item 1's coupling to the beam, m_r phi_i(x_r)^2, is ~1e-22 of a modal mass: its pole
        // is its own, the root of m s^2 + c s + k, to that. The dense solve had it to eps
        // lambda_max of the undamped modes (~1e-10 relative on such an item); the Newton step
        // takes it to the round-off of its row, a few eps (0 and 1.5e-16 measured).
        const Equipment& e = items[1];
        const std::complex<double> own =
            (-e.damping() + std::sqrt(std::complex<double>(e.damping() * e.damping() -
                                                           4.0 * e.mass() * e.stiffness()))) /
            (2.0 * e.mass());
        const PoleModel pm = exact_pole_model(s, load.x());
        double nearest = HUGE_VAL;
        for (Eigen::Index j = 0; j < pm.poles.size(); ++j)
            nearest = std::min(nearest, std::abs(pm.poles[j] - own));
        EXPECT_LT(nearest, 1e-14 * std::abs(own)) << "zeta " << zeta;
    }
}
