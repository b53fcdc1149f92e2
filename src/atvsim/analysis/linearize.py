"""Linearisation of the dynamics about an operating point, as a python-control state space.

The compiled right-hand side ``f(x, u)`` of `atvsim.core.dynamics.rhs` is
differentiated by the complex step (Squire & Trapp 1998, SIAM Review 40(1)
110-112): ``df/dx_j = Im f(x + i h e_j, u) / h`` with ``h = 1e-30``, exact to
rounding because no difference is taken. The core is written so that the same
code runs on complex states (branches compare real parts; see
`atvsim.core.ground`); the derivative is that of the smooth piece of the
regularised friction law the operating point lies on. A second method,
``"richardson"``, extrapolates central differences to fourth order for
right-hand sides that do not take complex numbers.

An operating point is a state and an input at which the retained states are
in equilibrium: straight running at a speed (`OperatingPoint.straight`) or a
steady turn from `atvsim.steady.steady_turn` (`OperatingPoint.turn`). Along
straight running the world pose enters the linear model (lateral position and
heading: their derivatives do not depend on the forward position); in a turn
the heading grows with time, so only the body-frame velocities and the
articulation are kept.

`state_space` returns a `control.StateSpace` (the python-control package,
extra ``atvsim[interop]``) in deviation variables ``dx = x - x0``,
``du = u - u0`` with named states, inputs and outputs.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from .. import _validate as v
from ..core import dynamics as cd
from ..core import params as P
from ..core import state as S
from ..errors import ConfigError
from ..model.terrain import Terrain
from ..model.vehicle import Vehicle
from ..sim.assembly import STANDARD_GRAVITY, model_array

__all__ = [
    "METHODS",
    "INPUT_NAMES",
    "OUTPUT_NAMES",
    "OperatingPoint",
    "linearize_core",
    "state_space",
    "linearize",
    "eigen_table",
    "plot_eigen_locus",
]

#: Differentiation methods of `linearize_core`.
METHODS = ("complex-step", "richardson")
#: Names of the core inputs (`atvsim.core.state`), in order: four track forces (N), steer moment (N m),
#: prescribed articulation acceleration (rad/s^2).
INPUT_NAMES = ("F1L", "F1R", "F2L", "F2R", "M", "alpha_acc")
#: Outputs `state_space` can give: yaw rate of the front unit (rad/s), side-slip angle of the front CG
#: ``atan2(v1y, v1x)`` (rad), articulation angle (rad) and rate (rad/s), lateral position of the front CG (m).
OUTPUT_NAMES = ("yaw_rate", "side_slip", "alpha", "alpha_rate", "y1")

#: Complex step, in units of the state or input (any tiny value: no difference is taken).
COMPLEX_STEP = 1e-30
#: Default relative step of the ``"richardson"`` method (error measured in docs/interop.md).
RICHARDSON_STEP = 5e-4

_STATES_STRAIGHT = ("y1", "theta1", "alpha", "v1x", "v1y", "w1", "alpha_rate")
_STATES_TURN = ("alpha", "v1x", "v1y", "w1", "alpha_rate")


def _f(p: np.ndarray, x: np.ndarray, u: np.ndarray, mode: int) -> np.ndarray:
    dx = np.zeros(S.N_STATE, dtype=x.dtype)
    z = np.zeros(S.N_UNKNOWN, dtype=x.dtype)
    if not cd.rhs(p, x, u, mode, dx, z):
        raise ConfigError("operating point: the dynamics' linear system is singular there")
    return dx


def linearize_core(
    p: np.ndarray,
    x0: np.ndarray,
    u0: np.ndarray,
    mode: int,
    *,
    method: str = "complex-step",
    step: float | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Jacobians of the core right-hand side at ``(x0, u0)``.

    Parameters
    ----------
    p : numpy.ndarray (MODEL_SIZE,)
        Flat model parameters (`atvsim.dynamics.model_array`; a built-in terrain).
    x0 : numpy.ndarray (N_STATE,)
        State (`atvsim.core.state.STATE_NAMES`).
    u0 : numpy.ndarray (N_INPUT,)
        Inputs (`INPUT_NAMES`).
    mode : int
        `atvsim.core.state.MODE_MOMENT` or `atvsim.core.state.MODE_PRESCRIBED`.
    method : str, optional
        ``"complex-step"`` (default; exact to rounding) or ``"richardson"``
        (central differences at ``h`` and ``h/2`` combined to fourth order).
    step : float, optional
        Relative step of ``"richardson"``: ``h_j = step * max(1, |x_j|)``
        (default `RICHARDSON_STEP`). Ignored by the complex step.

    Returns
    -------
    A : numpy.ndarray (N_STATE, N_STATE)
        ``df/dx`` (1/s and mixed units: row state per second per column state).
    B : numpy.ndarray (N_STATE, N_INPUT)
        ``df/du``.
    """
    if method not in METHODS:
        raise ConfigError(f"method = {method!r}: expected one of {', '.join(METHODS)}")
    if method == "complex-step" and p[P.TERRAIN_KIND] == P.TERRAIN_SOIL:
        raise ConfigError("method = 'complex-step': the soil model (SoilGround) is not complex-step "
                          "differentiable; use method = 'richardson'")
    x0 = np.asarray(x0, dtype=float)
    u0 = np.asarray(u0, dtype=float)
    if x0.shape != (S.N_STATE,) or u0.shape != (S.N_INPUT,):
        raise ConfigError(f"operating point: expected {S.N_STATE} states and {S.N_INPUT} inputs, "
                          f"got shapes {x0.shape} and {u0.shape}")
    n, m = S.N_STATE, S.N_INPUT
    A = np.zeros((n, n))
    B = np.zeros((n, m))
    if method == "complex-step":
        xc = x0.astype(complex)
        uc = u0.astype(complex)
        h = COMPLEX_STEP
        for j in range(n):
            xj = xc.copy()
            xj[j] += 1j * h
            A[:, j] = _f(p, xj, uc, mode).imag / h
        for j in range(m):
            uj = uc.copy()
            uj[j] += 1j * h
            B[:, j] = _f(p, xc, uj, mode).imag / h
        return A, B
    rel = RICHARDSON_STEP if step is None else v.real("step", step, gt=0, lt=1)

    def central(fun: Any, z0: np.ndarray, j: int, hj: float) -> np.ndarray:
        e = np.zeros_like(z0)
        e[j] = hj
        return (fun(z0 + e) - fun(z0 - e)) / (2.0 * hj)  # type: ignore[no-any-return]

    def rich(fun: Any, z0: np.ndarray, j: int) -> np.ndarray:
        hj = rel * max(1.0, abs(z0[j]))
        return (4.0 * central(fun, z0, j, hj / 2) - central(fun, z0, j, hj)) / 3.0

    for j in range(n):
        A[:, j] = rich(lambda xx: _f(p, xx, u0, mode), x0, j)
    for j in range(m):
        B[:, j] = rich(lambda uu: _f(p, x0, uu, mode), u0, j)
    return A, B


@dataclass(frozen=True, eq=False)
class OperatingPoint:
    """A state and an input to linearise about.

    Attributes
    ----------
    x : numpy.ndarray (N_STATE,)
        State (`atvsim.core.state.STATE_NAMES`), SI units.
    u : numpy.ndarray (N_INPUT,)
        Inputs (`INPUT_NAMES`): track forces (N), steer moment (N m), alpha acceleration (rad/s^2).
    mode : int
        Steering mode: `atvsim.core.state.MODE_MOMENT` (the steer moment is an
        input, alpha a free state) or `atvsim.core.state.MODE_PRESCRIBED` (the
        articulation acceleration is the input).
    kind : str
        ``"straight"`` or ``"turn"`` (which states are kept by default).
    """

    x: np.ndarray
    u: np.ndarray
    mode: int = S.MODE_MOMENT
    kind: str = "straight"

    @classmethod
    def straight(cls, vehicle: Vehicle, terrain: Terrain, speed: float, *, gravity: float = STANDARD_GRAVITY,
                 mode: int = S.MODE_MOMENT) -> OperatingPoint:
        """Straight running at forward speed ``speed`` (m/s), alpha = 0, no steer moment.

        Each unit's two tracks together push its own rolling resistance
        ``c_lon m_i g`` (so the joint carries no force).
        """
        speed = v.real("speed", speed, gt=0, le=100, unit="m/s")
        if terrain.core_kind is None:
            raise ConfigError("terrain: linearisation needs a built-in terrain (FirmGround or SoftGround)")
        if terrain.core_kind == P.TERRAIN_SOIL:
            raise ConfigError("terrain: linearisation about thrust inputs needs FirmGround or SoftGround; on SoilGround "
                              "the tracks are driven through their belts (use linearize_core with the belt speeds)")
        c_lon = terrain.coefficients[1]
        x = np.zeros(S.N_STATE)
        x[S.V1X] = speed
        u = np.zeros(S.N_INPUT)
        u[S.T1L] = u[S.T1R] = 0.5 * c_lon * vehicle.m1 * gravity
        u[S.T2L] = u[S.T2R] = 0.5 * c_lon * vehicle.m2 * gravity
        return cls(x=x, u=u, mode=mode, kind="straight")

    @classmethod
    def turn(cls, steady: Any, *, mode: int = S.MODE_MOMENT) -> OperatingPoint:
        """A steady turn (an `atvsim.steady.SteadyState`); the steer moment holds alpha."""
        if not getattr(steady, "converged", False):
            raise ConfigError(f"steady: not a converged steady turn (reason: {getattr(steady, 'reason', '?')!r})")
        x = steady.state_vector()
        u = np.zeros(S.N_INPUT)
        u[[S.T1L, S.T1R, S.T2L, S.T2R]] = steady.thrusts
        if mode == S.MODE_MOMENT:
            u[S.STEER_MOMENT] = steady.steer_moment
        return cls(x=x, u=u, mode=mode, kind="turn")


def _output_rows(names: Sequence[str], x0: np.ndarray, states: Sequence[str]) -> np.ndarray:
    C = np.zeros((len(names), len(states)))
    col = {s: k for k, s in enumerate(states)}
    for i, name in enumerate(names):
        if name == "side_slip":
            vx, vy = x0[S.V1X], x0[S.V1Y]
            s2 = vx * vx + vy * vy
            if s2 == 0:
                raise ConfigError("outputs: side_slip is undefined at zero speed")
            grads = {"v1x": -vy / s2, "v1y": vx / s2}
        else:
            grads = {{"yaw_rate": "w1", "alpha": "alpha", "alpha_rate": "alpha_rate", "y1": "y1"}[name]: 1.0}
        for s, g in grads.items():
            if s not in col:
                raise ConfigError(f"outputs: {name!r} needs the state {s!r}, which is not kept")
            C[i, col[s]] = g
    return C


def state_space(
    p: np.ndarray,
    point: OperatingPoint,
    *,
    states: Sequence[str] | None = None,
    inputs: Sequence[str] | None = None,
    outputs: Sequence[str] | None = None,
    method: str = "complex-step",
    equilibrium_tol: float = 1e-6,
    name: str = "atv",
) -> Any:
    """The linearised model at ``point`` as a named `control.StateSpace`.

    Parameters
    ----------
    p : numpy.ndarray
        Flat model parameters (`atvsim.dynamics.model_array`).
    point : OperatingPoint
    states : sequence of str, optional
        Kept states (`atvsim.core.state.STATE_NAMES`). Default: straight running
        ``y1, theta1, alpha, v1x, v1y, w1, alpha_rate``; a turn ``alpha, v1x, v1y, w1, alpha_rate``.
        The kept rows must not depend on the dropped states.
    inputs : sequence of str, optional
        Default: the four track forces and ``M`` (moment mode) or ``alpha_acc`` (prescribed mode).
    outputs : sequence of str, optional
        From `OUTPUT_NAMES`; default all that the kept states allow.
    method : str, optional
        See `linearize_core`.
    equilibrium_tol : float, optional
        Largest |dx/dt| of a kept state (SI units per s) accepted at the point.
    name : str, optional
        System name.

    Returns
    -------
    control.StateSpace
        ``d(dx)/dt = A dx + B du``, ``dy = C dx + D du`` (D = 0), deviation variables.
    """
    import control

    if states is None:
        states = _STATES_STRAIGHT if point.kind == "straight" else _STATES_TURN
    if inputs is None:
        inputs = ("F1L", "F1R", "F2L", "F2R", "M" if point.mode == S.MODE_MOMENT else "alpha_acc")
    for s in states:
        if s not in S.STATE_NAMES:
            raise ConfigError(f"states: unknown {s!r}; allowed are {', '.join(S.STATE_NAMES)}")
    for s in inputs:
        if s not in INPUT_NAMES:
            raise ConfigError(f"inputs: unknown {s!r}; allowed are {', '.join(INPUT_NAMES)}")
    if outputs is None:
        outputs = [o for o in OUTPUT_NAMES if o != "y1" or "y1" in states]
    for o in outputs:
        if o not in OUTPUT_NAMES:
            raise ConfigError(f"outputs: unknown {o!r}; allowed are {', '.join(OUTPUT_NAMES)}")
    A_full, B_full = linearize_core(p, point.x, point.u, point.mode, method=method)
    si = [S.STATE_NAMES.index(s) for s in states]
    ui = [INPUT_NAMES.index(s) for s in inputs]
    dropped = [k for k in range(S.N_STATE) if k not in si]
    for r in si:
        for k in dropped:
            if A_full[r, k] != 0.0:
                raise ConfigError(f"states: d{S.STATE_NAMES[r]}/dt depends on the dropped state "
                                  f"{S.STATE_NAMES[k]!r} at this point; keep it")
    f0 = _f(p, point.x, point.u, point.mode)
    for r in si:
        if abs(f0[r]) > equilibrium_tol:
            raise ConfigError(f"point: not an equilibrium of {S.STATE_NAMES[r]!r} (d/dt = {f0[r]:.3g}); "
                              "use a steady turn or straight running")
    A = A_full[np.ix_(si, si)]
    B = B_full[np.ix_(si, ui)]
    C = _output_rows(outputs, point.x, states)
    D = np.zeros((len(outputs), len(inputs)))
    return control.ss(A, B, C, D, states=list(states), inputs=list(inputs), outputs=list(outputs), name=name)


def linearize(
    vehicle: Vehicle,
    terrain: Terrain,
    point: OperatingPoint,
    *,
    gravity: float = STANDARD_GRAVITY,
    formulation: str = "consistent",
    **kwargs: Any,
) -> Any:
    """`state_space` for a vehicle on a terrain (keywords as `state_space`).

    Returns
    -------
    control.StateSpace
    """
    if terrain.core_kind is None:
        raise ConfigError("terrain: linearisation needs a built-in terrain (FirmGround or SoftGround)")
    if terrain.core_kind == P.TERRAIN_SOIL:
        raise ConfigError("terrain: linearisation about thrust inputs needs FirmGround or SoftGround; on SoilGround "
                          "the tracks are driven through their belts (use linearize_core with the belt speeds)")
    p = model_array(vehicle, terrain, gravity=gravity, formulation=formulation)
    if not math.isfinite(float(np.sum(point.x))):
        raise ConfigError("point: the state has non-finite values")
    return state_space(p, point, **kwargs)


def eigen_table(
    vehicle: Vehicle,
    terrain: Terrain,
    speeds: Sequence[float],
    *,
    alpha: float = 0.0,
    gravity: float = STANDARD_GRAVITY,
    method: str = "complex-step",
) -> Any:
    """Eigenvalues of the linearised model against speed: straight running (``alpha = 0``) or steady turns.

    Parameters
    ----------
    vehicle, terrain
    speeds : sequence of float
        Front forward speeds, m/s (> 0).
    alpha : float, optional
        Articulation angle of the steady turns, rad (0: straight running).
    gravity : float, optional
        m/s^2.
    method : str, optional
        See `linearize_core`.

    Returns
    -------
    pandas.DataFrame
        One row per eigenvalue: ``speed_m_s``, ``real_1_s``, ``imag_1_s``, ``damping`` (``-Re/|lambda|``;
        NaN for a zero eigenvalue, whose damping is undefined), ``frequency_rad_s`` (``|lambda|``),
        ``converged`` (False where no steady turn exists; then no eigenvalues), sorted by real part per speed.
    """
    import pandas as pd

    from .steady import steady_turn

    rows: list[dict[str, Any]] = []
    guess = None
    for sp in speeds:
        sp = v.real("speed", sp, gt=0, le=100, unit="m/s")
        if alpha == 0.0:
            point = OperatingPoint.straight(vehicle, terrain, sp, gravity=gravity)
        else:
            st = steady_turn(vehicle, terrain, alpha, sp, guess=guess, gravity=gravity)
            if not st.converged:
                rows.append({"speed_m_s": sp, "real_1_s": math.nan, "imag_1_s": math.nan, "damping": math.nan,
                             "frequency_rad_s": math.nan, "converged": False})
                continue
            guess = st
            point = OperatingPoint.turn(st)
        sys = linearize(vehicle, terrain, point, gravity=gravity, method=method)
        ev = np.linalg.eigvals(np.asarray(sys.A))
        for lam in sorted(ev, key=lambda z: (z.real, z.imag)):
            mag = abs(lam)
            rows.append({"speed_m_s": sp, "real_1_s": lam.real, "imag_1_s": lam.imag,
                         "damping": -lam.real / mag if mag > 1e-12 else math.nan, "frequency_rad_s": mag,
                         "converged": True})
    return pd.DataFrame(rows)


def plot_eigen_locus(table: Any, ax: Any = None, *, xlim: tuple[float, float] | None = None) -> Any:
    """Root locus against speed: the eigenvalues of `eigen_table` in the complex plane, coloured by speed.

    Parameters
    ----------
    table : pandas.DataFrame
        From `eigen_table`.
    ax : matplotlib.axes.Axes, optional
    xlim : (float, float), optional
        Real-axis range, 1/s (the fast friction modes lie near ``-c_lat g / eps``; zoom with this).

    Returns
    -------
    matplotlib.axes.Axes
    """
    from ..plot import _axes

    ax = _axes(ax)
    t = table[table["converged"]]
    sc = ax.scatter(t["real_1_s"], t["imag_1_s"], c=t["speed_m_s"], cmap="viridis", s=14)
    ax.figure.colorbar(sc, ax=ax, label="speed / (m/s)")
    ax.axvline(0.0, color="k", lw=0.6)
    ax.axhline(0.0, color="k", lw=0.3)
    ax.set_xlabel("Re lambda / (1/s)")
    ax.set_ylabel("Im lambda / (1/s)")
    if xlim is not None:
        ax.set_xlim(*xlim)
    ax.grid(True, lw=0.3)
    return ax
