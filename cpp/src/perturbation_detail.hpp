#pragma once
// Internal (not installed): the perturbation modes as the pole model needs them.
#include "beamequip/modal.hpp"
#include "beamequip/system.hpp"

namespace beamequip::detail {

/// perturbation_modes(system, tuning_threshold) without the sign convention of ModalResult:
/// each shape keeps the sign its cluster's solve gave it. For the first-order pole model, whose
/// residues ψ (ψᵀ P) and Ritz blocks do not depend on the sign of a shape; the convention costs
/// a pass over the N × N shapes per call.
ModalResult perturbation_modes_any_sign(const System& system, double tuning_threshold);

}  // namespace beamequip::detail
