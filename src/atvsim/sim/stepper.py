"""Stepping a model through time with inputs held constant over each step (co-simulation).

`Stepper` advances the state of an assembled `Model` from ``t`` to
``t + h`` by one call of the compiled integrator (`atvsim.core.integrate`),
reusing the step size the previous call ended with. Between steps its inputs
can be set: the model's input profiles are replaced by constants whose value
slots in a copy of the control array the stepper writes (zero-order hold).
The FMU export (`atvsim.interop.fmu`) and the linearisation
(`atvsim.analysis.linearize`) use the same inputs.

The settable inputs of a model are its drive's and its steering's (the
``inputs`` each mode class declares in the mode registry,
`atvsim.model.registry`): the four track forces of a `ThrustDrive`, the
reference speed of a `SpeedHold`, the power of a `PowerDrive`, the steer
moment of a `SteerMoment`, the reference angle of a `SteerServo`, ...; a mode
that declares none keeps its profiles as given.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from .. import _validate as v
from ..core import controls as C
from ..core import events as ce
from ..core import integrate as ci
from ..core import outputs as co
from ..core import state as S
from ..core._jit import as_readonly, as_writable
from ..errors import ConfigError, SimulationError
from ..model.assembly import Model, named_state
from ..model.profiles import Constant
from ..model.registry import InputSpec
from .compiled import event_records, failure_message, step_settings
from .options import METHODS, SolverOptions
from .results import EventRecord
from .simulation import compiled_options

__all__ = ["model_inputs", "constant_inputs", "Stepper", "OUTPUT_LABELS"]


#: Names of the values `Stepper.outputs` returns after the states, in order: the plant inputs as
#: applied (``F1L``..``F2R``, ``M``), then the derived outputs of `atvsim.core.outputs.OUTPUT_NAMES`.
OUTPUT_LABELS = (*co.INPUT_NAMES, *co.OUTPUT_NAMES)


def model_inputs(model: Model) -> tuple[InputSpec, ...]:
    """The settable inputs of ``model``: its drive's, then its steering's (each mode's ``inputs``)."""
    return (*type(model.drive).inputs, *type(model.steer).inputs)


def constant_inputs(model: Model, values: Mapping[str, float] | None = None, *, t: float = 0.0
                    ) -> tuple[Model, dict[str, float]]:
    """``model`` with its input profiles replaced by constants, and their values.

    Parameters
    ----------
    model : Model
    values : mapping of str to float, optional
        Input values by name (`model_inputs`); default: each profile's value at ``t``.
    t : float, optional
        Time at which the profiles are read, s.

    Returns
    -------
    (Model, dict)
        The model with constant input profiles, and the value of every input.
    """
    specs = model_inputs(model)
    names = [s.name for s in specs]
    given = dict(values or {})
    for name in given:
        if name not in names:
            raise ConfigError(f"inputs: unknown {name!r}; this model's inputs are {', '.join(names) or 'none'}")
    out: dict[str, float] = {}
    changes: dict[str, dict[str, Any]] = {"drive": {}, "steer": {}}
    for s in specs:
        part = getattr(model, s.part)
        val = given.get(s.name)
        level = float(getattr(part, s.field).value(t)) if val is None else _check_input(s, val)
        out[s.name] = level
        changes[s.part][s.field] = Constant(level=level)
    new = model
    if specs:
        new = model.replace(drive=dataclasses.replace(model.drive, **changes["drive"]),
                            steer=dataclasses.replace(model.steer, **changes["steer"]))
    return new, out


def _check_input(spec: InputSpec, value: Any) -> float:
    return v.real(f"input {spec.name}", value, ge=spec.ge, unit=spec.unit)


def _value_slot(c: np.ndarray, spec: InputSpec) -> int:
    """Index in ``c`` of the value of the constant profile of ``spec``."""
    o = int(c[spec.slot])
    n = int(c[o + C.PWL_N])
    if int(c[o + C.PROFILE_KIND]) != C.PROFILE_PWL or n != 1:  # pragma: no cover - constant_inputs packs constants
        raise ConfigError(f"input {spec.name}: its profile is not a constant")
    return o + C.PWL_KNOTS + n  # kind, n = 1, the one knot's time, its value


class Stepper:
    """Advance a model's state step by step with inputs held constant over each step.

    Parameters
    ----------
    model : Model
        The assembled model (a built-in terrain). Its input profiles
        (`model_inputs`) are replaced by constants at their value at ``t0``;
        other profiles (a prescribed alpha) run as given.
    x0 : mapping or sequence, optional
        Initial state as for `atvsim.simulate` (default `Model.initial_state`).
    t0 : float, optional
        Start time, s.
    options : SolverOptions, optional
        A compiled method (default ``ros4``) and its tolerances; ``dt`` and
        ``times`` are not used (the caller chooses the steps).
    **solver
        Single `SolverOptions` fields (``method="ros4"``, ``rtol=1e-10``, ...).

    Attributes
    ----------
    model : Model
        The model with constant input profiles.
    inputs : tuple of InputSpec
    t : float
        Current time, s.
    events : list of EventRecord
        Events that occurred so far.
    stopped : bool
        True after a terminal event (the state is at the event; `advance` refuses to go on).
    nsteps, nfev : int
        Integrator steps and right-hand-side evaluations so far.
    """

    def __init__(self, model: Model, *, x0: Mapping[str, float] | Sequence[float] | None = None, t0: float = 0.0,
                 options: SolverOptions | None = None, **solver: Any) -> None:
        opts = compiled_options(model, options, solver, "the stepper")
        self.t = v.real("t0", t0)
        x = model.initial_state(x0)
        self.model, values = constant_inputs(model, t=self.t)
        self.inputs = model_inputs(self.model)
        self.options = opts
        self._p = as_readonly(self.model.params)
        self._c = np.array(self.model.controls)  # a writable copy: the model's arrays are read-only
        self._slots = {s.name: _value_slot(self._c, s) for s in self.inputs}
        self._specs = {s.name: s for s in self.inputs}
        self._breaks = np.asarray(self.model.breakpoints, dtype=float)
        self._method = METHODS[opts.method].code
        self._h0, self._max_step, self._max_steps, self._fixed = step_settings(opts)
        self._adaptive = opts.info.adaptive and not self._fixed
        self._x = x.copy()
        self._h = self._h0
        n = self.model.n_state
        self._y = np.zeros((1, n))
        self._xf = np.zeros(n)
        self._ev = np.zeros((max(4, opts.max_events), 3))
        self._info = np.zeros(ci.INFO_SIZE)
        self._g_left: np.ndarray | None = None
        self.events: list[EventRecord] = []
        self.stopped = False
        self.nsteps = 0
        self.nfev = 0
        self._out_cache: tuple[Any, dict[str, float]] | None = None
        for name, val in values.items():
            self._c[self._slots[name]] = val

    # ------------------------------------------------------------------ inputs and state
    @property
    def input_names(self) -> tuple[str, ...]:
        """Names of the settable inputs."""
        return tuple(s.name for s in self.inputs)

    @property
    def input_values(self) -> dict[str, float]:
        """The current input values by name."""
        return {name: float(self._c[k]) for name, k in self._slots.items()}

    def set_input(self, name: str, value: float) -> None:
        """Set one input (held from now until it is set again)."""
        spec = self._specs.get(name)
        if spec is None:
            raise ConfigError(f"input {name!r}: unknown; this model's inputs are {', '.join(self._slots) or 'none'}")
        val = _check_input(spec, value)
        if self._c[self._slots[name]] != val:
            self._c[self._slots[name]] = val
            self._out_cache = None

    def set_inputs(self, values: Mapping[str, float]) -> None:
        """Set several inputs by name."""
        for name, val in values.items():
            self.set_input(name, val)

    @property
    def state_names(self) -> tuple[str, ...]:
        """Names of the entries of `state` (the core state)."""
        return self.model.core_state_names

    @property
    def state(self) -> np.ndarray:
        """A copy of the current core state."""
        return self._x.copy()

    def set_state(self, x: Mapping[str, float] | Sequence[float], t: float | None = None) -> None:
        """Replace the state (by name: the others kept; or a full vector) and optionally the time (s).

        The next step starts afresh (its step size chosen again).
        """
        if isinstance(x, Mapping):
            names = self.state_names
            new = self._x.copy()
            for name, val in x.items():
                if name not in names:
                    raise ConfigError(f"state {name!r}: unknown; allowed are {', '.join(names)}")
                new[names.index(name)] = v.real(f"state {name}", val)
        else:
            new = self.model.initial_state(x)
        self._x = new
        if t is not None:
            self.t = v.real("t", t)
        self._h = self._h0
        self._g_left = None
        self.stopped = False
        self._out_cache = None

    # ------------------------------------------------------------------ stepping
    def step(self, h: float) -> str:
        """`advance` by ``h`` seconds."""
        return self.advance(self.t + v.real("step", h, gt=0, unit="s"))

    def advance(self, t_next: float) -> str:
        """Integrate from `t` to ``t_next`` (s) with the current inputs.

        Returns
        -------
        str
            ``"completed"``, or ``"event"`` if a terminal event stopped the
            step (then `t` is the event time and `stopped` is True).

        Raises
        ------
        SimulationError
            If the integration fails, or after a terminal event.
        """
        t_next = v.real("t_next", t_next)
        if self.stopped:
            raise SimulationError(f"stepper: stopped at t = {self.t:.6g} s by {self.events[-1].message}")
        if t_next < self.t:
            raise ConfigError(f"t_next = {t_next:g} s: must not be before the current time {self.t:g} s")
        if t_next == self.t:
            return "completed"
        t0 = self.t
        info = self._info
        ci.integrate(self._p, self._c, self._x, t0, t_next, np.array([t_next]), self._breaks, self._method,
                     self.options.rtol, self.options.atol, self._h, self._max_step, self._max_steps, self._fixed,
                     self._y, self._xf, self._ev, info)
        status = int(info[ci.INFO_STATUS])
        self.nsteps += int(info[ci.INFO_NSTEPS])
        self.nfev += int(info[ci.INFO_NFEV])
        if status == ci.STATUS_FAILED:
            raise SimulationError(f"{failure_message(self.options.method, info)} (state {named_state(self._xf)})")
        rows = self._ev[: int(info[ci.INFO_N_EVENTS])]
        if rows.shape[0] and self._g_left is not None:
            rows = self._drop_repeats(rows, t0)
        self.events.extend(event_records(self.model, rows))
        self._x = self._xf.copy()
        self.t = float(info[ci.INFO_T]) if status == ci.STATUS_EVENT else t_next
        if self._adaptive:
            self._h = float(info[ci.INFO_H])
        self._out_cache = None
        if status == ci.STATUS_EVENT:
            self.stopped = True
            return "event"
        if self.model.events:
            self._g_left = self._event_values()
        return "completed"

    def _event_values(self) -> np.ndarray:
        xe, u, z, _ = self._solve()
        g = np.full(C.N_EVENTS, math.nan)
        ce.event_values(self._p, self._c, self.t, xe, u, z, g)
        return g

    def _drop_repeats(self, rows: np.ndarray, t0: float) -> np.ndarray:
        """Events the integrator reports at the start of a call whose value was already on the event side
        at the end of the previous call (the rule of `atvsim.model.events`: only a crossing is an event)."""
        keep = []
        g_right = None
        for r in rows:
            if r[ce.REC_TIME] == t0:
                if g_right is None:
                    g_right = self._event_values()
                k = int(r[ce.REC_EVENT])
                assert self._g_left is not None
                if not ce.crossed(self._g_left[k], g_right[k], ce.event_direction(self._c, k)):
                    continue
            keep.append(r)
        return np.array(keep).reshape(-1, 3)

    # ------------------------------------------------------------------ outputs
    def _solve(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        n = self._x.shape[0]
        xe, u, z, dx = np.empty(n), np.empty(S.N_INPUT), np.zeros(S.N_UNKNOWN), np.zeros(n)
        if not C.eval_rhs(self._p, as_readonly(self._c), float(self.t), as_writable(self._x), xe, u, z, dx):
            raise SimulationError(f"singular dynamics matrix at t = {self.t:.6g} s (state {named_state(xe)})")
        return xe, u, z, dx

    @property
    def output_names(self) -> tuple[str, ...]:
        """Names of the values of `outputs`: the reported states (`Model.state_names`), `OUTPUT_LABELS`
        and the drive's and steering's own outputs (the columns of a `TimeResponse` without units)."""
        return (*self.model.state_names, *OUTPUT_LABELS, *self.model.extra_outputs)

    def outputs(self) -> dict[str, float]:
        """The state, the plant inputs as applied and every derived output at the current time and inputs.

        The state is the effective one (in prescribed mode alpha and its rate
        come from the profile), as a `TimeResponse` reports it.

        Units as in a `TimeResponse` (``atvsim.sim.results.UNITS``). Outputs that
        depend on the inputs directly (a servo's steer moment, accelerations)
        take the inputs as set now.
        """
        key = (self.t, self._x.tobytes(), self._c.tobytes())
        if self._out_cache is not None and self._out_cache[0] == key:
            return dict(self._out_cache[1])
        n = self._x.shape[0]
        T = np.array([self.t])
        Y = self._x.reshape(1, n).copy()
        XE, U = np.empty((1, n)), np.empty((1, co.N_PLANT_INPUT))
        Z = np.empty((1, S.N_UNKNOWN))
        O = np.empty((1, co.N_OUTPUT + len(self.model.extra_outputs)))
        OK = np.empty(1, dtype=np.bool_)
        co.output_table(self._p, as_readonly(self._c), T, Y, False, np.zeros((1, 18)), XE, U, Z, O, OK)
        if not OK[0]:
            raise SimulationError(f"singular dynamics matrix at t = {self.t:.6g} s (state {named_state(self._x)})")
        vals = dict(zip(self.output_names, (*XE[0, list(self.model.state_index)], *U[0], *O[0])))
        out = {k: float(val) for k, val in vals.items()}
        self._out_cache = (key, out)
        return dict(out)
