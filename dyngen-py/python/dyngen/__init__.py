"""dyngen: robot dynamics from a description (DH YAML or URDF), numpy in and numpy out.

    >>> import dyngen, numpy as np
    >>> m = dyngen.Model("robots/puma560.yaml")
    >>> tau = m.inverse_dynamics(np.zeros(6), np.zeros(6), np.zeros(6))   # one state
    >>> taus = m.inverse_dynamics(q, qd, qdd)      # (N, 6) arrays: N states, on every core
    >>> print(m.text(only=["g"]))                   # the equations, as `dyngen print`

Every function of the model takes one state (1-D arrays of n values) or N states (arrays of
shape (N, n), a state a row) and returns the result's shape, with N in front for N states.
A free-flyer (``Model(urdf, floating=True)``) takes Pinocchio's q (``m.nq`` = 7 + joints) and
v, a, τ (``m.nv`` = 6 + joints).
The states are evaluated by the compiled expression graphs the code generator emits, in
parallel and without the GIL.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from . import _dyngen
from ._dyngen import DescriptionError, __version__

__all__ = ["Model", "DescriptionError", "Identification", "identify", "__version__"]


class Model(_dyngen.Model):
    """A robot model read from a description.

    ``Model(path, *, tip=None, root=None, lock=None, gravity=None, params=None,
    floating=False)``: the settings of the command line's flags (``--tip``, ``--root``,
    ``--lock``, ``--gravity``, ``--set``, ``--floating``). A description that cannot be read raises :class:`DescriptionError` with the
    command line's message (file:line:col and a hint).
    """

    # The model's functions (inertia, coriolis, gravity, friction, nonlinear_effects,
    # inverse_dynamics, forward_dynamics, inertia_inverse, forward_kinematics, jacobian,
    # jacobian_dot_qdot, kinetic_energy, potential_energy, inverse_dynamics_derivatives,
    # forward_dynamics_derivatives, gravity_jacobian, regressor, base_regressor,
    # base_parameters) are methods of the extension's class: one state or N states each.

    # --- equations ---

    def _repr_latex_(self):
        """B and g in LaTeX for Jupyter (the align* environments of ``latex(only=["B", "g"])``)."""
        import warnings

        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                doc = self.latex(only=["B", "g"])
        except Exception:  # a tree, a floating base: no closed forms to show
            return None
        body = doc.split(r"\begin{document}", 1)[-1].split(r"\end{document}", 1)[0]
        blocks = []
        rest = body
        while r"\begin{align*}" in rest:
            start = rest.index(r"\begin{align*}")
            end = rest.index(r"\end{align*}", start) + len(r"\end{align*}")
            blocks.append(rest[start:end])
            rest = rest[end:]
        if not blocks or sum(map(len, blocks)) > 200_000:
            return None
        return "\n".join(blocks)

    def sympy(self, *, symbolic=False, angles=True):
        """The closed forms as SymPy objects (SymPy must be installed).

        Returns a dict: ``"B"``, ``"C"``, ``"J"`` (Matrices), ``"g"``, ``"friction"``
        (column Matrices), ``"T"``, ``"U"`` (expressions), ``"c"`` (the Christoffel symbols,
        ``c[i][j][k]`` nested lists), ``"tau"`` = B q̈ + C q̇ + g + friction, and ``"q"``,
        ``"qd"``, ``"qdd"`` (the joint variables). Coefficients are exact rationals; the
        symbols have the names of the printed equations (``m2``, ``I1``, ``qd1``, …).

        With ``angles=True`` the cosines and sines ``c1``, ``s1`` of the printed equations
        are written ``cos(q1 + offset)``, ``sin(…)`` of the joint symbols ``q1``, … so the
        expressions can be differentiated; with ``angles=False`` they stay the symbols
        ``c1``, ``s1`` (the printed form, with s_i² = 1 − c_i² already applied).
        ``symbolic=True`` keeps every parameter a symbol (as ``dyngen print --symbolic``).
        """
        import sympy as sp

        names, entries, coords = self._closed_forms(symbolic)
        syms = [sp.Symbol(s, real=True) for s in names]

        def poly(terms):
            out = []
            for num, den, factors in terms:
                coef = sp.Float(num) if den == "" else sp.Rational(int(num), int(den))
                out.append(sp.Mul(coef, *[syms[k] ** e for k, e in factors]))
            return sp.Add(*out)

        q, qd, qdd, subs = [], [], [], {}
        for i, (kind, a, b, offset, vel, acc) in enumerate(coords):
            vel_sym = poly(vel)
            acc_sym = poly(acc)
            qi = sp.Symbol(f"q{i + 1}", real=True)
            if kind == "revolute":
                theta = qi + poly(offset)
                subs[poly(a)] = sp.cos(theta)
                subs[poly(b)] = sp.sin(theta)
            else:
                subs[poly(a)] = qi + poly(offset)
            q.append(qi)
            qd.append(vel_sym)
            qdd.append(acc_sym)

        def conv(x):
            return x.xreplace(subs) if angles else x

        out = {}
        for key in ("B", "C", "J"):
            out[key] = sp.Matrix([[conv(poly(e)) for e in row] for row in entries[key]])
        for key in ("g", "friction"):
            out[key] = sp.Matrix([conv(poly(e)) for e in entries[key]])
        out["T"] = conv(poly(entries["T"]))
        out["U"] = conv(poly(entries["U"]))
        n = len(coords)
        flat = [conv(poly(e)) for e in entries["c"]]
        out["c"] = [[[flat[(i * n + j) * n + k] for k in range(n)] for j in range(n)] for i in range(n)]
        vq, vqd, vqdd = sp.Matrix(q), sp.Matrix(qd), sp.Matrix(qdd)
        out["tau"] = out["B"] * vqdd + out["C"] * vqd + out["g"] + out["friction"]
        out["q"], out["qd"], out["qdd"] = vq, vqd, vqdd
        if not angles:
            out["angles"] = subs
        return out



class Identification(NamedTuple):
    """The result of :func:`identify`."""

    names: list
    """The base parameters' names (``ZZR1``, ``MX2``, …)."""
    pib: np.ndarray
    """The estimate of the base parameters π̂_b."""
    std_err: np.ndarray
    """The standard error of each estimate (inf where the data do not determine it)."""
    cond: float
    """The condition number of the stacked base regressor."""
    residual: float
    """‖Y_b π̂_b − τ‖₂."""
    warnings: list
    """Problems with the data (poor excitation, rank deficiency)."""


def identify(model, q, qd, qdd, tau):
    """Identifies the base parameters of ``model`` by least squares from samples, each an
    array of shape (N, n) (a sample a row), as ``dyngen identify`` does from a CSV file.
    Returns an :class:`Identification` (names, pib, std_err, cond, residual, warnings)."""
    if not isinstance(model, _dyngen.Model):
        raise TypeError(f"identify: expected a dyngen.Model, got {type(model).__name__}")
    return Identification(*model._identify(q, qd, qdd, tau))
