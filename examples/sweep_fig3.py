"""A Fig. 3 style sweep: peak of the tuned item against the detuning α, estimate and exact.

The item of examples/paper.toml (L/4, tuned to mode 1, ξ = 0.001) is swept over
α ∈ [−0.3, 0.3] for three mass ratios on all cores, with a progress bar; the result is
written to sweep_fig3.csv and plotted to sweep_fig3.png (needs matplotlib).

    python examples/sweep_fig3.py [OUTPUT_DIR]
"""

import csv
import sys
from pathlib import Path

import numpy as np

import beamequip as be
from beamequip.io import load_system

here = Path(__file__).parent
out = Path(sys.argv[1]) if len(sys.argv) > 1 else Path.cwd()
out.mkdir(parents=True, exist_ok=True)

system, load, analysis = load_system(here / "paper.toml")
alphas = np.linspace(-0.3, 0.3, 61)
gammas = (0.001, 0.01, 0.1)
res = be.sweep(
    system,
    load,
    mass_ratio=gammas,
    detuning=alphas,
    mode=1,
    methods=("spectrum", "exact"),
    dt=analysis.dt,
    progress=True,
)

with open(out / "sweep_fig3.csv", "w", newline="") as fh:
    w = csv.writer(fh)
    w.writerow(["mass_ratio", "detuning", "estimate", "exact", "formula"])
    for r in res.records():
        w.writerow([r["mass_ratio"], r["detuning"], r["spectrum"], r["exact"], r["formula"]])
print(f"wrote {out / 'sweep_fig3.csv'}")

for k, g in enumerate(gammas):
    est = res.peaks["spectrum"][k, :, 0, 0]
    ex = res.peaks["exact"][k, :, 0, 0]
    err = est / ex - 1
    j = int(np.argmax(np.abs(err)))
    print(
        f"γ = {g:g}: estimate/exact − 1 at α = 0: {err[30]:+.2%}; "
        f"largest {err[j]:+.1%} at α = {alphas[j]:+.2f}"
    )

try:
    from beamequip import plot
except ImportError:  # pragma: no cover
    sys.exit(0)
try:
    data = [
        {
            "gamma": g,
            "damping_ratio": float(res.damping_ratio[0]),
            "alpha": alphas,
            "estimate": res.peaks["spectrum"][k, :, 0, 0],
            "exact": res.peaks["exact"][k, :, 0, 0],
            "formula": res.formula[k, :, 0, 0],
        }
        for k, g in enumerate(gammas)
    ]
    fig = plot.peak_vs_detuning(
        data, units="in/lb", title="peak |u| of the item at L/4 vs detuning (ξ = 0.001)"
    )
    plot.save(fig, out / "sweep_fig3.png")
    print(f"wrote {out / 'sweep_fig3.png'}")
except ImportError as exc:
    print(f"no plot: {exc}")
