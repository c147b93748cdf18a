"""The combined structure–equipment system of Eq. 1.6 and its exact analyses."""

from __future__ import annotations

import math
from collections.abc import Iterable
from typing import Any, NoReturn

import numpy as np

from . import _advice
from . import _validate as _v
from . import analysis as _analysis
from ._constants import DEFAULT_TUNING_THRESHOLD, ENVELOPE_TOLERANCE, MAX_EIGENVALUE_SPREAD
from .beam import Beam
from .equipment import Equipment
from .load import ImpactLoad
from .results import ModalResult, TimeHistory
from .structure import Structure

__all__ = ["System"]


def _format_beyond(value: float, limit: float) -> str:
    """value with more digits than %.6g when the two would print alike (the core's
    format_beyond): "1.0000004e+12" beside a limit of 1e12."""
    s = _v.fmt(value)
    for digits in range(7, 18):
        if s != _v.fmt(limit):
            break
        s = f"{value:.{digits}g}"
        if s != f"{limit:.{digits}g}":
            break
    return s


def _spread_cause(system: System) -> str:
    """Why the eigenvalue spread is too large, in the user's terms (the core's spread_cause)."""
    st = system.structure
    beam = st if isinstance(st, Beam) else None
    noun = "beam" if beam is not None else "structure"
    W1 = st.frequency(1)
    Wn = float(st.frequencies(system.n_modes)[-1])
    w_item, r_item = 0.0, -1
    for r, e in enumerate(system.equipment):
        if e.frequency > w_item:
            w_item, r_item = e.frequency, r
    item_on_top = r_item >= 0 and w_item >= Wn
    if item_on_top:
        cause = (
            f"equipment[{r_item}] has the fixed-base frequency {_v.fmt(w_item)} rad/s, "
            f"{_v.fmt(w_item / W1)} times the {noun}'s fundamental {_v.fmt(W1)} rad/s"
        )
    else:
        n_squared = beam is not None and beam.supports == "pinned-pinned"  # Omega_n/Omega_1 = n^2
        cause = (
            f"the {system.n_modes}{' beam' if beam is not None else ''} modes retained span "
            f"Omega_n/Omega_1 = {'n^2 = ' if n_squared else ''}{_v.fmt(Wn / W1)}"
        )
    period = 2.0 * math.pi / W1
    if period > 100.0 or period < 1e-5:
        cause += (
            f"; the units look inconsistent: the {noun}'s fundamental period is "
            f"{_v.fmt(period)} s ({st._units_hint()})"
        )
    elif item_on_top:
        cause += (
            f": an item that much stiffer than the {noun} is better modelled as a rigid mass on it"
        )
    else:
        cause += f": retain fewer {'beam ' if beam is not None else ''}modes"
    return cause


class System:
    r"""A primary structure (a Beam, a ModalStructure) carrying m equipment items, in n of
    its modes.

    Parameters
    ----------
    structure : Beam or ModalStructure
        The primary structure (the paper's: a simply supported Beam).
    equipment : iterable of Equipment
        The items (may be empty); each item's x a point of the structure (in [0, L] on a
        beam, a point name of a ModalStructure).
    n_modes : int, optional
        Number n of modes kept, >= 1 and at most a ModalStructure's mode count; None
        (default): every mode of a ModalStructure, the truncation rule on a beam
        (:func:`~beamequip.reference._advice.required_n_modes` of the items and, if given,
        ``load``), as in the core.
    beam_damping_ratio : float, optional
        Modal damping ratio :math:`\zeta_b` of every mode, >= 0 and finite (the paper's
        beam is undamped: 0); must be 0 when the structure has damping ratios of its own.
    load : ImpactLoad, optional
        Only read when ``n_modes`` is None.

    Notes
    -----
    Unknowns :math:`Y = (u_1..u_m, U_1..U_n)` (equipment displacements
    relative to the fixed supports, then beam modal coordinates). The
    matrices are those of Eq. 1.6 (with the beam block
    :math:`\Omega_i^2\delta_{ij}`, printed as :math:`\delta_i^2` in the OCR):

    * :math:`\bar M = \mathrm{diag}(m_1..m_m, 1..1)`;
    * :math:`\bar K_{rr} = k_r`, :math:`\bar K_{r,m+i} = \bar K_{m+i,r} = -k_r\varphi_i(x_r)`,
      :math:`\bar K_{m+i,m+j} = \Omega_i^2\delta_{ij} + \sum_r k_r\varphi_i(x_r)\varphi_j(x_r)`;
    * :math:`\bar C`: the same pattern with :math:`c_r`, plus
      :math:`2\zeta_i\Omega_i\delta_{ij}` in the beam block (:math:`\zeta_i` the
      structure's own damping ratios, else :math:`\zeta_b` for every mode);
    * :math:`P = (0, p(t)\varphi_i(x_p))^T`.
    """

    __slots__ = (
        "_structure",
        "_eq",
        "_n",
        "_zb",
        "_zeta",
        "_own_damping",
        "_M",
        "_C",
        "_K",
        "_phi_r",
        "_modes",
    )

    def __init__(
        self,
        structure: Structure,
        equipment: Iterable[Equipment],
        n_modes: int | None = None,
        beam_damping_ratio: float = 0.0,
        *,
        load: ImpactLoad | None = None,
    ) -> None:
        if not isinstance(structure, Structure):
            raise TypeError(
                f"structure must be a Beam or a ModalStructure, got {type(structure).__name__}"
            )
        if isinstance(equipment, Equipment):
            raise TypeError(
                "equipment must be a list of Equipment, got a single Equipment (write [item])"
            )
        if isinstance(equipment, str) or not hasattr(equipment, "__iter__"):
            raise TypeError(
                f"equipment must be a list of Equipment, got {type(equipment).__name__}"
            )
        items = list(equipment)
        for r, e in enumerate(items):
            if not isinstance(e, Equipment):
                raise TypeError(f"equipment[{r}] must be an Equipment, got {type(e).__name__}")
        if n_modes is None:
            n = _advice.required_n_modes(structure, items, load)
        else:
            n = _v.integer_at_least("n_modes", n_modes, 1)
        count = structure.mode_count
        if count is not None and n > count:
            _v.fail("n_modes", f"<= {count} (the modes the structure has)", n, shown=str(n))
        zb = _v.nonnegative("beam_damping_ratio", beam_damping_ratio)
        for r, e in enumerate(items):
            structure.check_point(f"equipment[{r}].x", e.x, item=r)
        own = structure._damping_ratios(n)
        if own is not None and zb != 0.0:
            _v.fail(
                "beam_damping_ratio",
                "0 when the structure has damping ratios of its own (its damping_ratios apply)",
                zb,
            )
        zeta = np.full(n, zb) if own is None else np.asarray(own, dtype=np.float64)
        zeta.flags.writeable = False
        self._structure = structure
        self._eq = items
        self._n = n
        self._zb = zb
        self._zeta = zeta
        self._own_damping = own is not None
        self._modes: ModalResult | None = None
        self._assemble()

    # ------------------------------------------------------------------ assembly
    def _assemble(self) -> None:
        """Build M̄, C̄, K̄ of Eq. 1.6."""
        m, n = len(self._eq), self._n
        N = m + n
        omega = self._structure.frequencies(n)
        phi_r = np.array([self._structure.mode_shapes(n, e.x) for e in self._eq]).reshape(m, n)
        k = np.array([e.stiffness for e in self._eq], dtype=np.float64)
        c = np.array([e.damping for e in self._eq], dtype=np.float64)
        mass = np.array([e.mass for e in self._eq], dtype=np.float64)

        M = np.zeros((N, N))
        M[np.arange(m), np.arange(m)] = mass
        M[np.arange(m, N), np.arange(m, N)] = 1.0

        def pattern(coef: np.ndarray, beam_diag: np.ndarray) -> np.ndarray:
            A = np.zeros((N, N))
            A[np.arange(m), np.arange(m)] = coef
            coupling = -coef[:, None] * phi_r  # (m, n): -coef_r phi_i(x_r)
            A[:m, m:] = coupling
            A[m:, :m] = coupling.T
            beam_block = np.diag(beam_diag)
            for r in range(m):  # sum over items, in the order given
                beam_block = beam_block + coef[r] * np.outer(phi_r[r], phi_r[r])
            A[m:, m:] = beam_block
            return A

        K = pattern(k, omega * omega)
        C = pattern(c, 2.0 * self._zeta * omega)
        for arr in (M, C, K):
            arr.flags.writeable = False
        self._M, self._C, self._K = M, C, K
        phi_r.flags.writeable = False
        self._phi_r = phi_r

    # ------------------------------------------------------------------ attributes
    @property
    def structure(self) -> Structure:
        """The primary structure (a Beam or a ModalStructure)."""
        return self._structure

    @property
    def beam(self) -> Structure:
        """The primary structure (the paper's name for it; the same object as ``structure``)."""
        return self._structure

    @property
    def equipment(self) -> list[Equipment]:
        """The items, in the order given (a copy of the list)."""
        return list(self._eq)

    @property
    def n_modes(self) -> int:
        """Number n of beam modes."""
        return self._n

    @property
    def n_equipment(self) -> int:
        """Number m of equipment items."""
        return len(self._eq)

    @property
    def n_dof(self) -> int:
        """N = m + n."""
        return len(self._eq) + self._n

    @property
    def beam_damping_ratio(self) -> float:
        """The uniform modal damping ratio given (0 when the structure's own apply)."""
        return self._zb

    @property
    def damping_ratios(self) -> np.ndarray:
        """ζ_1..ζ_n, the damping ratio of each retained mode (n,), read-only."""
        return self._zeta

    def _damping_parameter(self, i: int) -> str:
        """The parameter mode i's damping ratio was given as (for messages)."""
        return f"damping_ratios[{i}]" if self._own_damping else "beam_damping_ratio"

    @property
    def M(self) -> np.ndarray:
        """Mass matrix :math:`\\bar M` of Eq. 1.6, (N, N), read-only."""
        return self._M

    @property
    def C(self) -> np.ndarray:
        """Damping matrix :math:`\\bar C` of Eq. 1.6, (N, N), read-only."""
        return self._C

    @property
    def K(self) -> np.ndarray:
        """Stiffness matrix :math:`\\bar K` of Eq. 1.6, (N, N), read-only."""
        return self._K

    def load_vector(self, x_p: float | str) -> np.ndarray:
        r"""The vector :math:`P/p(t) = (0..0, \varphi_1(x_p)..\varphi_n(x_p))` of Eq. 1.6.

        Parameters
        ----------
        x_p : float or str
            Load point: a coordinate in [0, L] of a beam, a point name of a ModalStructure.

        Returns
        -------
        ndarray, shape (N,)
            [1/sqrt(mass)] in the beam entries.
        """
        xs = self._structure.check_point("x_p", x_p)
        P = np.zeros(self.n_dof)
        P[self.n_equipment :] = self._structure.mode_shapes(self._n, xs)
        return P

    # ------------------------------------------------------------------ modes
    def modes(self, method: str = "exact", **kw: Any) -> ModalResult:
        r"""Natural frequencies and mode shapes of Eq. 1.7.

        Parameters
        ----------
        method : {"exact", "perturbation"}
            "exact": the generalized symmetric-definite eigenproblem
            :math:`\bar K\psi = \lambda\bar M\psi` of Eq. 1.7, solved as the
            standard problem for :math:`\bar M^{-1/2}\bar K\bar M^{-1/2}`
            (:math:`\bar M` is diagonal) with ``numpy.linalg.eigh``.
            "perturbation": the matrix-perturbation results of §2.1/§3.1,
            delegated to :func:`beamequip.reference.perturbation.perturbation_modes`.
        **kw
            Options of the chosen method ("exact" takes none).

        Returns
        -------
        ModalResult
            Frequencies ascending [rad/s], shapes with :math:`\Phi^T\bar M\Phi = I`
            and the sign convention of :class:`ModalResult`.
        """
        if method == "exact" and kw:
            raise TypeError(f"modes(method='exact') takes no options, got {sorted(kw)!r}")
        r = _analysis.modes(self, method, **kw)
        _advice.warn(r.advice)
        return r.result

    def _refuse_spread(self, spread: float, shown: str) -> NoReturn:
        _v.fail(
            "K",
            "such that lambda_max/lambda_min of M^-1/2 K M^-1/2 is <= "
            f"{_v.fmt(MAX_EIGENVALUE_SPREAD)} (beyond it the lowest modes lose "
            f"their digits; {_spread_cause(self)})",
            spread,
            shown=shown,
        )

    def _exact_modes(self) -> ModalResult:
        if self._modes is None:
            # before eigh: lambda_max >= max A_kk and lambda_min <= min A_kk (Rayleigh quotients
            # of unit vectors), so a diagonal spanning more than the limit proves the spread
            diag = np.diag(self._K) / np.diag(self._M)
            diag_spread = float(diag.max() / diag.min())
            if diag_spread > MAX_EIGENVALUE_SPREAD:
                shown = _format_beyond(diag_spread, MAX_EIGENVALUE_SPREAD)
                self._refuse_spread(diag_spread, f"at least {shown}")
            s = 1.0 / np.sqrt(np.diag(self._M))  # M^{-1/2}
            A = s[:, None] * self._K * s[None, :]
            A = 0.5 * (A + A.T)
            lam, V = np.linalg.eigh(A)  # ascending; columns orthonormal = M^{1/2} phi
            # sign convention: entry of largest |M^{1/2} phi| positive (first on ties)
            absV = np.abs(V)
            big = absV.max(axis=0)
            pick = np.argmax(absV >= big * (1.0 - 1e-12), axis=0)
            signs = np.where(V[pick, np.arange(V.shape[1])] < 0.0, -1.0, 1.0)
            V = V * signs[None, :]
            shapes = s[:, None] * V
            if not lam[0] > 0.0:
                raise RuntimeError(
                    f"exact_modes: K is not positive definite (smallest eigenvalue {_v.fmt(lam[0])})"
                )
            spread = lam[-1] / lam[0]
            if spread > MAX_EIGENVALUE_SPREAD:  # eps * 1e12: the lowest shapes keep ~4 digits
                self._refuse_spread(
                    float(spread), _format_beyond(float(spread), MAX_EIGENVALUE_SPREAD)
                )
            # the eigenvalues by the shapes' Rayleigh quotients, which keep their digits where
            # eigh's hold about eps * lambda_max (docs/derivation.md Part I §2); one that is not
            # positive keeps eigh's, and a pair that round-off reorders is put back in order
            polished = self._rayleigh_quotients(shapes)
            lam = np.where((polished > 0.0) & np.isfinite(polished), polished, lam)
            order = np.argsort(lam, kind="stable")
            freqs = np.sqrt(lam[order])
            self._modes = ModalResult(freqs, shapes[:, order], "exact", [])
        return self._modes

    def _rayleigh_quotients(self, shapes: np.ndarray) -> np.ndarray:
        """ψᵀK̄ψ / ψᵀM̄ψ of each column of ``shapes``, K̄ = diag(0, Ω²) + Σ_r k_r w_r w_rᵀ taken
        as its sum of squares (every term ≥ 0): Ω_i² U_i² over the modes and k_r (u_r − y_r)²
        over the items, y_r the structure's displacement under item r."""
        m = len(self._eq)
        omega = self._structure.frequencies(self._n)
        k = np.array([e.stiffness for e in self._eq], dtype=np.float64).reshape(m, 1)
        mass = np.array([e.mass for e in self._eq], dtype=np.float64).reshape(m, 1)
        items, modes = shapes[:m], shapes[m:]
        stretch = items - self._phi_r @ modes
        stiffness = ((omega**2)[:, None] * modes**2).sum(axis=0) + (k * stretch**2).sum(axis=0)
        inertia = (modes**2).sum(axis=0) + (mass * items**2).sum(axis=0)
        return np.asarray(stiffness / inertia)

    def default_t_end(self, load: ImpactLoad) -> float:
        r"""Default response window that contains the beat maximum of a tuned pair.

        :math:`t_{end} = t_d + \max(10 T_1, 2\pi/\Delta\omega_{min})`, capped at
        :math:`t_d + 1000 T_1`, with :math:`t_d` = ``load.duration``,
        :math:`T_1 = 2\pi/\omega_{min}` the longest exact period and
        :math:`\Delta\omega_{min}` the smallest gap between consecutive exact
        frequencies (a beat at Δω peaks half a beat period, π/Δω, after the
        impulse; the window holds a whole beat period).

        Parameters
        ----------
        load : ImpactLoad
            The load.

        Returns
        -------
        float
            [time].
        """
        if not isinstance(load, ImpactLoad):
            raise TypeError(f"load must be an ImpactLoad, got {type(load).__name__}")
        from .envelope import beat_window  # the rule's one definition in the twin

        return beat_window(self._exact_modes().frequencies, load.duration)

    # ------------------------------------------------------------------ time histories
    def _check_run(
        self, load: Any, dt: Any, t_end: Any, beta: Any, gamma: Any
    ) -> tuple[float, float, float, float, int, np.ndarray]:
        if not isinstance(load, ImpactLoad):
            raise TypeError(f"load must be an ImpactLoad, got {type(load).__name__}")
        xp = self._structure.check_point("load.x", load.x)
        n_steps = _v.step_count(dt, t_end)
        dtv, te = float(dt), float(t_end)
        b = _v.positive("beta", beta)
        g = _v.finite("gamma", gamma)
        if g < 0.5:
            _v.fail("gamma", ">= 0.5 (unconditionally unstable below)", g)
        if 2.0 * b < g:
            # conditionally stable: the history grows without bound once omega_max dt exceeds
            # 1/sqrt(gamma/2 - beta) (the undamped limit; damping only raises it)
            limit = 1.0 / math.sqrt(0.5 * g - b)
            w_max = float(np.max(self.modes().frequencies))
            if dtv * w_max > limit:
                _v.fail(
                    "dt",
                    f"<= {_v.fmt(limit / w_max)} (beta = {_v.fmt(b)} < gamma/2 is stable only "
                    f"for omega_max dt <= 1/sqrt(gamma/2 - beta) = {_v.fmt(limit)}, omega_max = "
                    f"{_v.fmt(w_max)} rad/s)",
                    dtv,
                )
        return dtv, te, b, g, n_steps, self.load_vector(xp)

    def newmark(
        self,
        load: ImpactLoad,
        dt: float,
        t_end: float,
        beta: float = 0.25,
        gamma: float = 0.5,
    ) -> TimeHistory:
        r"""Implicit Newmark integration of Eq. 1.6 from rest (see ``docs/api.md``).

        Moment-matched step loads and the acceleration jump between steps make
        every step's impulse exact for a piecewise-linear p(t).

        Parameters
        ----------
        load : ImpactLoad
            p(t) at ``load.x`` (in [0, L]).
        dt : float
            Time step [time], > 0 and finite.
        t_end : float
            End of the window [time], finite, >= dt;
            ``floor(t_end/dt + 1e-9)`` steps are taken.
        beta, gamma : float, optional
            Newmark parameters (default: average acceleration, 1/4 and 1/2);
            beta > 0, gamma >= 0.

        Returns
        -------
        TimeHistory
            Samples at :math:`t_k = k\,dt`, k = 0..n_steps.
        """
        r = _analysis.newmark_response(self, load, dt, t_end, beta, gamma)
        _advice.warn(r.advice)
        return r.result

    def peak_response(
        self,
        load: ImpactLoad,
        method: str = "newmark",
        dt: float = 1e-4,
        t_end: float | None = None,
        tuning_threshold: float = DEFAULT_TUNING_THRESHOLD,
        *,
        modes: str = "perturbation",
        tolerance: float = ENVELOPE_TOLERANCE,
    ) -> np.ndarray:
        r"""Peak :math:`\max_{0\le t\le t_{end}} |u_r(t)|` of every item [length].

        Parameters
        ----------
        load : ImpactLoad
            p(t) at ``load.x`` (in [0, L]).
        method : {"newmark", "exact", "spectrum", "envelope"}
            "newmark": :meth:`newmark` with beta = 1/4, gamma = 1/2, tracking
            the peak while stepping (no history kept: O(N) memory).
            "exact": the exact state-space solution
            (:func:`~beamequip.reference.exact.exact_peak`) sampled on the same
            grid :math:`t_k = k\,dt`, k = 0..floor(t_end/dt + 1e-9).
            "spectrum": the estimate of §4 from the response spectrum of the
            load (:meth:`peak_estimate`); ``dt`` and ``t_end`` are not used.
            "envelope": the maximum of the phased modal sum (:meth:`peak_estimate`).
        dt : float, optional
            Time step / sampling interval [time], > 0 and finite.
        t_end : float or None, optional
            End of the window [time]; None means :meth:`default_t_end`.
        tuning_threshold : float, optional
            τ of the tuned-pair rule :math:`|\alpha| \le \tau\gamma^{1/2}` (§3.1), for "spectrum".
        modes, tolerance : keyword-only
            The options of "envelope" (:meth:`peak_estimate`).

        Returns
        -------
        ndarray, shape (m,)
            One peak per item, in the order given.
        """
        if not isinstance(load, ImpactLoad):
            raise TypeError(f"load must be an ImpactLoad, got {type(load).__name__}")
        r = _analysis.peak_response(
            self, load, method, dt, t_end, tuning_threshold, modes=modes, tolerance=tolerance
        )
        _advice.warn(r.advice)
        return r.result

    def response(
        self,
        load: ImpactLoad,
        t: Any,
        method: str = "exact",
        tuning_threshold: float = DEFAULT_TUNING_THRESHOLD,
    ) -> TimeHistory:
        r"""Time history of all N unknowns at the times ``t``, from rest.

        Parameters
        ----------
        load : ImpactLoad
            p(t) at ``load.x`` (in [0, L]).
        t : array_like
            Output times [time], 1-D, finite, >= 0 ("exact": strictly increasing).
        method : {"exact", "closed_form"}
            "exact": the exact state-space solution
            (:func:`~beamequip.reference.exact.exact_response`).
            "closed_form": the first-order modal model of §2.2/§3.2 convolved
            exactly with the load
            (:func:`~beamequip.reference.response.closed_form_response`).
        tuning_threshold : float, optional
            τ of the tuned-pair rule (§3.1), for "closed_form".

        Returns
        -------
        TimeHistory
        """
        _v.choice("method", method, _analysis.RESPONSE_METHODS)
        if not isinstance(load, ImpactLoad):
            raise TypeError(f"load must be an ImpactLoad, got {type(load).__name__}")
        r = _analysis.response(self, load, t, method, tuning_threshold)
        _advice.warn(r.advice)
        return r.result

    def peak_estimate(
        self,
        load: ImpactLoad,
        tuning_threshold: float = DEFAULT_TUNING_THRESHOLD,
        spectrum: str = "residual_psv",
        method: str = "spectrum",
        *,
        modes: str = "perturbation",
        t_end: float | None = None,
        tolerance: float = ENVELOPE_TOLERANCE,
    ) -> list:
        r"""Peak displacement of every item estimated from the response spectrum (§4).

        SRSS (Eq. 4.1.1, re-derived) for detuned items, the tuned estimate
        (Eqs. 4.1.5/4.1.7, corrected) for an item of a tuned pair; see
        :func:`~beamequip.reference.response.peak_estimate`.

        Parameters
        ----------
        load : ImpactLoad
        tuning_threshold : float, optional
            τ: item r and beam mode i are tuned when :math:`|\alpha_{ri}| \le \tau\gamma_{ri}^{1/2}`.
        spectrum : {"residual_psv", "residual_sv", "psv", "sv"}
            The spectrum value S of the tuned estimate at (Ω, ξ/2).
        method : {"spectrum", "envelope"}
            The estimate method (see :mod:`.analysis`): "spectrum", the §4 estimate above;
            "envelope", the phased modal sum (:mod:`.envelope`).
        modes, t_end, tolerance : keyword-only
            The options of "envelope": its pole model ("perturbation", "exact"), window [s],
            and the share of the estimate the poles left out may carry.

        Returns
        -------
        list of PeakEstimate or of EnvelopeEstimate
            One per item, in item order.
        """
        if not isinstance(load, ImpactLoad):
            raise TypeError(f"load must be an ImpactLoad, got {type(load).__name__}")
        r = _analysis.peak_estimate(
            self, load, method, tuning_threshold, spectrum, modes, t_end, tolerance
        )
        _advice.warn(r.advice)
        return r.result

    def __repr__(self) -> str:
        return (
            f"System(structure={self._structure!r}, n_equipment={self.n_equipment}, "
            f"n_modes={self._n}, beam_damping_ratio={self._zb!r})"
        )
