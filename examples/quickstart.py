"""The README's Python example: the paper's tuned item, its modes and its peak response.

Run from a clone after ``python -m pip install .``:  python examples/quickstart.py
"""

from pathlib import Path

import beamequip as be

# The paper's beam (§5.2) in consistent imperial units: lb·in², lb·s²/in², in.
beam = be.Beam(EI=1.728e10, rhoA=0.3729, L=120.0)
# One item at L/4 tuned to beam mode 1: effective mass ratio γ = 0.01, damping ratio 0.001.
item = be.Equipment.tuned(beam, mode=1, mass_ratio=0.01, x=30.0, damping_ratio=0.001)
system = be.System(beam, [item], n_modes=20)

modes = system.modes()  # exact: K̄ψ = λM̄ψ
print("exact frequencies [rad/s]:", modes.frequencies[:3])  # 140.30 155.04 590.56
pairs = system.modes(method="perturbation").tuned_pairs  # first-order perturbation (§3.1)
print("tuned pairs:", pairs)

# A 1 lb rectangular pulse of 0.05 s at 3L/4.
pulse = be.ImpactLoad.rectangular(amplitude=1.0, duration=0.05, x=90.0)
newmark = system.peak_response(pulse, method="newmark", dt=1e-4)  # peak |u| of each item [in]
exact = system.peak_response(pulse, method="exact", dt=1e-4)  # exact state-space solution
estimate = system.peak_estimate(pulse)[0]  # response-spectrum estimate (§4)
print(
    f"peak |u|: Newmark {newmark[0]:.5e} in, exact {exact[0]:.5e} in, "
    f"estimate {estimate.estimate:.5e} in ({estimate.formula}, "
    f"{estimate.estimate / exact[0] - 1:+.2%})"
)
# The envelope estimate: the modes summed with their phases (docs/derivation.md Part IV), with
# an upper bound of the exact peak beside it.
env = system.peak_estimate(pulse, method="envelope")[0]
print(
    f"envelope estimate {env.estimate:.5e} in ({env.estimate / exact[0] - 1:+.2%}) at "
    f"t = {env.time:.4f} s, bound {env.bound:.5e} in"
)

# The same system from the input file of the command line (docs/toml.md).
from beamequip.io import load_system  # noqa: E402

system2, load2, analysis = load_system(Path(__file__).with_name("paper.toml"))
print(
    "from examples/paper.toml:",
    system2.modes().frequencies[:2],
    "rad/s;",
    f"dt = {analysis.dt:g} s, window {analysis.window(system2, load2):.3f} s",
)
