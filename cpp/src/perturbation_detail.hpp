#pragma once
// Internal (not installed): the perturbation analysis as the estimates need it, into storage
// the caller keeps (the analysis's own buffers are kept per thread), so that a repeated
// estimate allocates nothing for it.
#include "beamequip/modal.hpp"
#include "beamequip/system.hpp"

namespace beamequip::detail {

/// perturbation_modes(system, tuning_threshold) into `out` (its storage reused), without the
/// sign convention of ModalResult: each shape keeps the sign its cluster's solve gave it. For
/// the first-order pole model, whose residues ψ (ψᵀ P) and Ritz blocks do not depend on the
/// sign of a shape; the convention costs a pass over the N × N shapes per call. With
/// `ritz_refused`, a cluster with an eigenvalue that is not positive, of its first-order block
/// or after its second-order split (which perturbation_modes refuses: "gamma must be small
/// ..."), is solved on its block of the exact operator instead, a Rayleigh–Ritz approximation
/// for the pole model to refine; `strong_coupling`, if given, is set to whether any cluster
/// was.
void perturbation_modes_any_sign(const System& system, double tuning_threshold, ModalResult& out,
                                 bool ritz_refused, bool* strong_coupling = nullptr);

/// perturbation_structure(system, tuning_threshold) into `out` (its storage reused; its
/// frequencies and shapes emptied).
void perturbation_structure(const System& system, double tuning_threshold, ModalResult& out);

}  // namespace beamequip::detail
