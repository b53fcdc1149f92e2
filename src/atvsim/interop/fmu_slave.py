"""The FMI 2.0 co-simulation slave of an exported model (pythonfmu's `Fmi2Slave`).

The FMU's entry module subclasses `AtvsimSlave`; the host instantiates it
with the FMU's resources folder, from which it loads the model
(`atvsim.interop.fmu.load_resources`). Parameters are applied when the host
leaves initialisation mode; each ``doStep`` is one `Stepper.advance` with the
inputs as last set. Outputs are computed when read, at the current time,
state and inputs (a servo's steer moment follows a new reference at once).
"""

from __future__ import annotations

import ctypes
import os
import struct
import sys
from pathlib import Path
from typing import Any
from xml.etree.ElementTree import Element, SubElement

from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Real
from pythonfmu.enums import Fmi2Status
from pythonfmu.default_experiment import DefaultExperiment

from ..errors import ConfigError, SimulationError
from .fmu import FMI_UNITS, fmu_variables, load_resources, stepper_from

__all__ = ["AtvsimSlave", "RealWithUnit", "anchor_loader_state", "hold_module_dict"]

_HELD: list[dict[str, Any]] = []


#: The loader's interpreter-state holder in pythonfmu 0.7's Linux binary: a ``std::shared_ptr<PyState>`` in
#: an anonymous namespace (a local symbol of the library's symbol table).
_STATE_SYMBOL = "_ZN12_GLOBAL__N_17pyStateE"
_ENTRY_SYMBOL = "fmi2Instantiate"
#: Load addresses of the FMU libraries whose state holder has its extra reference (one per loaded copy).
_ANCHORED: set[int] = set()


def _elf_symbols(path: Path, names: set[str]) -> dict[str, tuple[int, int]]:
    """(value, size) of the named symbols in the ``.symtab`` of a 64-bit little-endian ELF file."""
    data = path.read_bytes()
    if data[:6] != b"\x7fELF\x02\x01":
        return {}
    shoff, = struct.unpack_from("<Q", data, 0x28)
    shentsize, shnum = struct.unpack_from("<HH", data, 0x3A)
    sections = [struct.unpack_from("<IIQQQQIIQQ", data, shoff + i * shentsize) for i in range(shnum)]
    found: dict[str, tuple[int, int]] = {}
    for sh in sections:
        if sh[1] != 2:  # SHT_SYMTAB
            continue
        strtab = sections[sh[6]]
        for off in range(sh[4], sh[4] + sh[5] - 23, 24):
            st_name, _, _, _, value, size = struct.unpack_from("<IBBHQQ", data, off)
            start = strtab[4] + st_name
            name = data[start:data.index(b"\0", start)].decode("ascii", "replace")
            if name in names and value:
                found[name] = (value, size)
    return found


def anchor_loader_state(library: str | Path) -> bool:
    """Give pythonfmu 0.7's interpreter-state holder in a loaded FMU library one reference that is never
    released, so that the process exits without corrupting its heap. Returns whether it was added now.

    The library keeps its ``PyState`` in a global ``std::shared_ptr`` whose only owner is that global (its
    instances do not hold a copy). glibc keeps the library loaded until exit (it has unique C++ symbols),
    and at exit the global is released twice: by its C++ destructor, and then by the library's
    ``__attribute__((destructor))``, which assigns ``nullptr`` to the destroyed pointer. The second release
    decrements a counter inside the freed control block, which is then a free chunk: the decrement lands
    on a link of glibc's free lists, and a later allocation aborts with "corrupted double-linked list"
    (exit status 134). With one more reference, the destructor only drops it to one and the assignment
    releases the last one, on a live block. Nothing is done unless the library is loaded in this process,
    has that symbol, and its holder is in the state described (a use and a weak count of one, the
    object placed right after its control block).
    """
    path = Path(library)
    if not sys.platform.startswith("linux") or not path.is_file():
        return False
    try:
        lib = ctypes.CDLL(str(path), mode=os.RTLD_NOLOAD | os.RTLD_NOW)  # only a library already loaded
        entry = ctypes.cast(getattr(lib, _ENTRY_SYMBOL), ctypes.c_void_p).value
        symbols = _elf_symbols(path, {_STATE_SYMBOL, _ENTRY_SYMBOL})
    except (OSError, AttributeError, ValueError, struct.error):
        return False
    if entry is None or _STATE_SYMBOL not in symbols or _ENTRY_SYMBOL not in symbols or symbols[_STATE_SYMBOL][1] != 16:
        return False
    base = entry - symbols[_ENTRY_SYMBOL][0]
    if base in _ANCHORED:
        return False
    holder = base + symbols[_STATE_SYMBOL][0]
    obj = ctypes.c_void_p.from_address(holder).value
    block = ctypes.c_void_p.from_address(holder + 8).value
    if not obj or not block or obj != block + 16:
        return False
    use, weak = ctypes.c_int32.from_address(block + 8), ctypes.c_int32.from_address(block + 12)
    if use.value != 1 or weak.value != 1:
        return False
    use.value = 2  # the library writes its holder only while it is empty and at exit
    _ANCHORED.add(base)
    return True


def hold_module_dict(namespace: dict[str, Any]) -> None:
    """Keep one more reference to an FMU entry module's namespace for the life of the process.

    pythonfmu 0.7's loader releases a reference to the entry module's
    ``__dict__`` that it does not own (a borrowed one) each time it
    instantiates the slave (measured: the count falls by one per instance); the
    namespace would be freed while the module still uses it. The entry module
    holds one reference when it is imported and every instance adds one, which
    balances the release (in a host that does not release it, a small dict
    stays alive).
    """
    _HELD.append(namespace)


class RealWithUnit(Real):
    """A pythonfmu `Real` with a ``unit`` attribute (an FMI unit name of ``UnitDefinitions``)."""

    def __init__(self, name: str, unit: str | None = None, **kwargs: Any) -> None:
        super().__init__(name, **kwargs)
        self.unit = unit

    def to_xml(self) -> Element:
        node = super().to_xml()
        if self.unit:
            node.find("Real").set("unit", self.unit)  # type: ignore[union-attr]
        return node


class AtvsimSlave(Fmi2Slave):
    """An atvsim model as an FMI 2.0 co-simulation slave (variables: `atvsim.interop.fmu.fmu_variables`)."""

    author = "atvsim"

    def __init__(self, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        entry = sys.modules.get(type(self).__module__)
        if entry is not None and type(self).__module__.startswith("atvsim_fmu_"):
            hold_module_dict(vars(entry))
        if self.resources:  # the FMU's own copy of the loader, if this instance runs in it (see anchor_loader_state)
            anchor_loader_state(Path(self.resources).parent / "binaries" / "linux64" / f"{type(self).__name__}.so")
        self._model, x0, self._options, meta = load_resources(self.resources)
        self.description = meta.get("description") or f"atvsim model {meta.get('name') or ''}".strip()
        self.version = meta["atvsim_version"]
        if meta.get("t_end") is not None or meta.get("dt") is not None:
            self.default_experiment = DefaultExperiment(start_time=0.0, stop_time=meta.get("t_end"),
                                                        step_size=meta.get("dt"))
        self._values: dict[str, float] = {}
        self._starts: dict[str, float] = {}
        self._outputs: list[str] = []
        self._stepper: Any = None
        self._built_from: dict[str, float] | None = None
        self._t0 = 0.0
        self._initialized = False
        self._units: set[str] = set()
        for var in fmu_variables(self._model, x0, self._options):
            unit = FMI_UNITS[var.unit][0] if var.unit in FMI_UNITS else None
            if unit:
                self._units.add(var.unit)
            if var.causality == "output":
                self._outputs.append(var.name)
                self.register_variable(RealWithUnit(
                    var.name, unit=unit, causality=Fmi2Causality.output, variability=Fmi2Variability.continuous,
                    description=var.description, getter=(lambda n=var.name: self._output(n))))
                continue
            assert var.start is not None
            self._values[var.name] = var.start
            self._starts[var.name] = var.start
            if var.causality == "parameter":
                kw = dict(causality=Fmi2Causality.parameter, variability=Fmi2Variability.fixed)
                setter = (lambda val, n=var.name: self._set_parameter(n, val))
            else:
                kw = dict(causality=Fmi2Causality.input, variability=Fmi2Variability.continuous)
                setter = (lambda val, n=var.name: self._set_input(n, val))
            self.register_variable(RealWithUnit(var.name, unit=unit, description=var.description,
                                                getter=(lambda n=var.name: self._values[n]), setter=setter, **kw))

    # ------------------------------------------------------------------ model description
    def to_xml(self, model_options: dict[str, str] = dict()) -> Element:  # noqa: B006 - pythonfmu's signature
        """pythonfmu's description plus ``UnitDefinitions`` and ``ModelStructure/InitialUnknowns``."""
        root = super().to_xml(model_options)
        units = Element("UnitDefinitions")
        for key in sorted(self._units, key=lambda k: FMI_UNITS[k][0]):
            name, base = FMI_UNITS[key]
            SubElement(SubElement(units, "Unit", {"name": name}), "BaseUnit", {k: str(e) for k, e in base.items()})
        root.insert(list(root).index(root.find("CoSimulation")) + 1, units)  # type: ignore[arg-type]
        initial = SubElement(root.find("ModelStructure"), "InitialUnknowns")  # type: ignore[arg-type]
        for i, var in enumerate(self.vars.values()):
            if var.causality == Fmi2Causality.output:
                SubElement(initial, "Unknown", {"index": str(i + 1)})
        return root

    # ------------------------------------------------------------------ values
    def _set_parameter(self, name: str, value: float) -> None:
        self._values[name] = float(value)

    def _set_input(self, name: str, value: float) -> None:
        self._values[name] = float(value)
        if self._stepper is not None:
            self._stepper.set_input(name, float(value))

    def _ensure_stepper(self) -> Any:
        params = {k: val for k, val in self._values.items() if k in self._starts}
        if self._stepper is None or (not self._initialized and self._built_from != params):
            t = self._t0 if self._stepper is None else self._stepper.t
            self._stepper = stepper_from(self._model, self._options, self._values, self._starts, t0=t)
            self._built_from = params
        return self._stepper

    def _output(self, name: str) -> float:
        st = self._ensure_stepper()
        return float(st.outputs()[name])

    # ------------------------------------------------------------------ FMI calls
    def setup_experiment(self, start_time: float, stop_time: float | None, tolerance: float | None) -> None:
        self._t0 = float(start_time or 0.0)

    def exit_initialization_mode(self) -> None:
        self._stepper = None
        try:
            self._ensure_stepper()
        except (ConfigError, SimulationError) as exc:
            self.log(str(exc), Fmi2Status.error)
            raise
        self._initialized = True

    def do_step(self, current_time: float, step_size: float) -> bool:
        st = self._ensure_stepper()
        if abs(st.t - current_time) > 1e-9 * max(1.0, abs(current_time)):
            self.log(f"doStep at t = {current_time:g} s, but the model is at t = {st.t:g} s (no rollback)",
                     Fmi2Status.error)
            return False
        try:
            status = st.advance(current_time + step_size)
        except (ConfigError, SimulationError) as exc:
            self.log(str(exc), Fmi2Status.error)
            return False
        if status == "event":
            self.log(f"stopped at t = {st.t:.6g} s: {st.events[-1].message}", Fmi2Status.error)
            return False
        return True
