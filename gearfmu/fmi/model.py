"""The model layer: what an FMU is, read once from its model description.

A :class:`Model` holds every variable (value reference, type, causality,
unit, start value, admissible range) and the *roles* that the C variable table
declares and the generator writes into ``modelDescription.xml`` as a gearfmu
vendor annotation: which outputs are the state, the Lyapunov sums and the
contact, which parameter is the forcing frequency, which parameters set the
initial state, and so on. Analysis code asks the model for these roles and
never spells a variable name; this module is the only place in the package
that does (:data:`MESH`, for the code that is about SpurGearMesh by nature).

System definition stays apart from analysis: a model and a parameter mapping
go in, plain arrays come out (:mod:`gearfmu.analysis.runs.record`).
"""

from __future__ import annotations

import difflib
import functools
import math
import os
import xml.etree.ElementTree as ET
import zipfile
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

__all__ = ["MESH", "Model", "Roles", "Variable", "read_model"]


@dataclass(frozen=True)
class Variable:
    """One scalar variable of a model description.

    Attributes
    ----------
    name : str
    value_reference : int
    type : str
        ``"Real"``, ``"Integer"`` or ``"Boolean"``.
    causality, variability : str
        As in FMI 2.0 (``"parameter"``, ``"input"``, ``"output"``, ...).
    start : float or None
        Start value (parameters and inputs).
    unit, display_unit : str or None
    min, max : float
        Admissible range (``-inf``/``inf`` where the model sets none).
    description : str
    """

    name: str
    value_reference: int
    type: str
    causality: str
    variability: str
    start: float | None = None
    unit: str | None = None
    display_unit: str | None = None
    min: float = -math.inf
    max: float = math.inf
    description: str = ""

    @property
    def settable(self) -> bool:
        """True for parameters and inputs."""
        return self.causality in ("parameter", "input")


@dataclass(frozen=True)
class Roles:
    """What the variables of a model mean to analysis (names; empty where a model has no such variable).

    Attributes
    ----------
    state : tuple of str
        Outputs holding the dynamic state, in order (SpurGearMesh: x, v).
    initial_state : tuple of str
        Parameters setting the initial state, in the same order.
    exponents : tuple of str
        Outputs accumulating the ln stretch of the tangent vectors (Lyapunov sums).
    contact, force, clearance : str or None
        Contact-region output (+1 drive, 0 free, -1 back), mesh-force output, effective half backlash output.
    frequency : str or None
        The forcing-frequency parameter w: the forcing period is 2π/w.
    temperature : str or None
        The temperature-rise input (or, for a thermal model, output).
    tolerance : str or None
        The parameter a master's tolerance sets.
    key : tuple of str
        Parameters and inputs named in figure titles.
    stm : tuple of str
        Outputs holding the state-transition matrix of the last doStep, row-major (SpurGearMesh: stm_xx,
        stm_xv, stm_vx, stm_vv).
    extremes : tuple of str
        Outputs holding the minimum and maximum of the first state component over the last doStep.
    tangents : str or None
        The parameter choosing what the FMU integrates beside the state (0: nothing, 1: the Lyapunov
        vectors, 2: also the state-transition matrix and the extremes).
    damping : str or None
        The damping-ratio parameter ζ: a transient decays as e^(-ζ t), so 1/ζ is the damping time that
        :meth:`gearfmu.Settings.for_decay` scales the default run lengths by.
    """

    state: tuple[str, ...] = ()
    initial_state: tuple[str, ...] = ()
    exponents: tuple[str, ...] = ()
    contact: str | None = None
    force: str | None = None
    clearance: str | None = None
    frequency: str | None = None
    temperature: str | None = None
    tolerance: str | None = None
    key: tuple[str, ...] = ()
    stm: tuple[str, ...] = ()
    extremes: tuple[str, ...] = ()
    tangents: str | None = None
    damping: str | None = None


_ROLE_ATTRS = {  # annotation attribute -> (Roles field, several names)
    "state": ("state", True), "initialState": ("initial_state", True), "exponents": ("exponents", True),
    "contact": ("contact", False), "force": ("force", False), "clearance": ("clearance", False),
    "frequency": ("frequency", False), "temperature": ("temperature", False), "tolerance": ("tolerance", False),
    "key": ("key", True), "stm": ("stm", True), "extremes": ("extremes", True), "tangents": ("tangents", False),
    "damping": ("damping", False),
}


@dataclass(frozen=True)
class Model:
    """A model read from its ``modelDescription.xml``.

    Attributes
    ----------
    name, identifier, guid : str
        Model name, co-simulation model identifier, GUID.
    variables : dict
        :class:`Variable` by name, in value-reference order.
    roles : Roles
    experiment : (float, float, float)
        The default experiment (start, stop, step).
    display_units : dict
        ``(factor, offset)`` of each display unit by name: a value in its unit shows as ``factor * value + offset``.
    version : str
        The model's version (``modelDescription.xml``'s ``version``).
    output_dependencies : dict
        For each output, the variables it depends on as ``<ModelStructure>`` declares them (names), or None
        where it declares none (FMI 2.0: then it may depend on every input and state).
    fmi_version : str
        ``"2.0"`` or ``"3.0"``.
    """

    name: str
    identifier: str
    guid: str
    variables: Mapping[str, Variable]
    roles: Roles = field(default_factory=Roles)
    experiment: tuple[float, float, float] = (0.0, 1.0, 0.01)
    display_units: Mapping[str, tuple[float, float]] = field(default_factory=dict)
    version: str = ""
    output_dependencies: Mapping[str, tuple[str, ...] | None] = field(default_factory=dict)
    fmi_version: str = "2.0"

    # -- reading -------------------------------------------------------------------

    @classmethod
    def from_xml(cls, text: str | bytes) -> Model:
        """Parse a model description (the text of ``modelDescription.xml``).

        Parameters
        ----------
        text : str or bytes
            The model description.

        Returns
        -------
        Model
            The model.
        """
        root = ET.fromstring(text)
        cs = root.find("CoSimulation")
        fmi3 = root.get("fmiVersion", "2.0").startswith("3")
        variables = {}
        listed = root.find("ModelVariables")
        elements = (list(listed) if listed is not None else []) if fmi3 else list(root.iter("ScalarVariable"))
        for sv in elements:
            var = _variable3(sv) if fmi3 else _variable(sv)
            variables[var.name] = var
        ex = root.find("DefaultExperiment")
        experiment = (0.0, 1.0, 0.01) if ex is None else (
            float(ex.get("startTime", 0.0)), float(ex.get("stopTime", 1.0)), float(ex.get("stepSize", 0.01)))
        shown = {d.get("name", ""): (float(d.get("factor", 1.0)), float(d.get("offset", 0.0)))
                 for d in root.iterfind("UnitDefinitions/Unit/DisplayUnit")}
        deps = _output_dependencies3(root, variables) if fmi3 else _output_dependencies(root, list(variables))
        return cls(root.get("modelName", ""), cs.get("modelIdentifier", "") if cs is not None else "",
                   root.get("instantiationToken" if fmi3 else "guid", ""), variables, _roles(root), experiment, shown,
                   root.get("version", ""), deps, root.get("fmiVersion", "2.0"))

    @classmethod
    def from_fmu(cls, path: str | os.PathLike[str]) -> Model:
        """Read the model description inside an ``.fmu`` archive.

        Parameters
        ----------
        path : str or path-like
            The ``.fmu`` archive.

        Returns
        -------
        Model
            The model.
        """
        with zipfile.ZipFile(path) as z:
            return cls.from_xml(z.read("modelDescription.xml"))

    # -- variables -------------------------------------------------------------------

    def variable(self, name: str) -> Variable:
        """Return the variable called ``name``.

        Parameters
        ----------
        name : str
            The variable's name.

        Returns
        -------
        Variable
            The variable.

        Raises
        ------
        KeyError
            With the closest names when ``name`` is unknown.
        """
        try:
            return self.variables[name]
        except KeyError:
            close = difflib.get_close_matches(name, self.variables, n=3)
            hint = f"; did you mean {', '.join(close)}?" if close else ""
            raise KeyError(f"{self.name} has no variable {name!r}{hint}") from None

    def start_values(self) -> dict[str, float]:
        """Return the start values of all parameters and inputs (a new dict each call).

        Returns
        -------
        dict
            Name → start value.
        """
        return dict(self._starts)

    @functools.cached_property
    def _starts(self) -> dict[str, float]:
        return {v.name: float(v.start) for v in self.variables.values() if v.settable and v.start is not None}

    def resolve(self, overrides: Mapping[str, float] | None = None) -> dict[str, float]:
        """Return every parameter and input value: the start values with ``overrides`` applied.

        Nothing is instantiated; unknown names raise KeyError with the closest names.

        Parameters
        ----------
        overrides : mapping, optional
            Values by name that replace start values.

        Returns
        -------
        dict
            Name → value, for every parameter and input.
        """
        full = self.start_values()
        for name, value in (overrides or {}).items():
            if name not in full:  # a typo (the closest names first) or an output
                try:
                    self.variable(name)
                    why = f"{name!r} is an output of {self.name}, not a parameter or input"
                except KeyError as exc:
                    why = str(exc.args[0])
                raise KeyError(f"{why}; valid names: {', '.join(sorted(full))}") from None
            full[name] = float(value)
        return full

    # -- roles -------------------------------------------------------------------------

    def displayed(self, name: str, value: float) -> tuple[float, str | None]:
        """Return ``value`` of variable ``name`` in its display unit, and that unit (e.g. ``(5.0, "mm")``).

        Variables without a display unit keep their unit (None when they have none).

        Parameters
        ----------
        name : str
            The variable.
        value : float
            Its value in its unit.

        Returns
        -------
        value : float
            The value in the display unit.
        unit : str or None
            The display unit (or the unit).
        """
        var = self.variables.get(name)
        if var is None:
            return float(value), None
        if var.display_unit and var.display_unit in self.display_units:
            factor, offset = self.display_units[var.display_unit]
            return factor * float(value) + offset, var.display_unit
        return float(value), var.unit

    def axis_label(self, name: str) -> str:
        """Return an axis label for a variable: its symbol and unit, e.g. ``"ΔT (K)"``, ``"ξ"``.

        Parameters
        ----------
        name : str
            The variable.

        Returns
        -------
        str
            The label.
        """
        symbol = SYMBOLS.get(name, name)
        var = self.variables.get(name)
        unit = var.unit if var is not None else None  # the values plotted are in the unit, not the display unit
        return f"{symbol} ({unit})" if unit else symbol

    def require(self, *roles: str) -> None:
        """Raise TypeError unless the model declares every role in ``roles`` (``Roles`` field names).

        Parameters
        ----------
        *roles : str
            Role names (fields of :class:`Roles`).

        Raises
        ------
        TypeError
            A role the model does not declare, named in the message.
        """
        missing = [r for r in roles if not getattr(self.roles, r)]
        if missing:
            raise TypeError(f"{self.name} declares no {', '.join(missing)} (see its modelDescription.xml "
                            "vendor annotation); this analysis needs a model that does, e.g. SpurGearMesh")

    def forcing_period(self, params: Mapping[str, float] | None = None) -> float:
        """Return the forcing period 2π/w for ``params`` (w: the frequency role; start value if not given).

        Parameters
        ----------
        params : mapping, optional
            Parameter and input values by name.

        Returns
        -------
        float
            2π/w.

        Raises
        ------
        ValueError
            w is not finite and positive (the period would be undefined).
        """
        self.require("frequency")
        name = self.roles.frequency
        assert name is not None
        w = (params or {}).get(name)
        w = float(self.variables[name].start if w is None else w)
        if not (math.isfinite(w) and w > 0):
            raise ValueError(f"{name} = {w:g} is invalid: the forcing period 2π/{name} needs a finite {name} > 0")
        return 2.0 * math.pi / w

    def with_state(self, params: Mapping[str, float] | None, state: Sequence[float] | None) -> dict[str, float]:
        """Return a copy of ``params`` with the initial state set to ``state`` (if given).

        Parameters
        ----------
        params : mapping or None
            Parameter and input values by name.
        state : sequence of float or None
            The initial state, one value per state variable (None: unchanged).

        Returns
        -------
        dict
            The new values.
        """
        p = dict(params or {})
        if state is not None:
            self.require("initial_state")
            if len(state) != len(self.roles.initial_state):
                raise ValueError(f"{self.name}: a state has {len(self.roles.initial_state)} components "
                                 f"({', '.join(self.roles.initial_state)}), got {len(state)}")
            p.update({name: float(x) for name, x in zip(self.roles.initial_state, state, strict=True)})
        return p

    def initial_state(self, params: Mapping[str, float]) -> tuple[float, ...]:
        """Return the initial state that ``params`` (resolved) sets.

        Parameters
        ----------
        params : mapping
            Parameter and input values by name.

        Returns
        -------
        tuple of float
            One value per state variable.
        """
        return tuple(float(params[name]) for name in self.roles.initial_state)



def _number(text: str | None) -> float | None:
    if text is None:
        return None
    if text in ("true", "false"):
        return 1.0 if text == "true" else 0.0
    return float(text)


def _variable(sv: ET.Element) -> Variable:
    typ = next(child for child in sv if child.tag in ("Real", "Integer", "Boolean", "String", "Enumeration"))
    lo, hi = _number(typ.get("min")), _number(typ.get("max"))
    return Variable(
        name=sv.get("name", ""), value_reference=int(sv.get("valueReference", "0")), type=typ.tag,
        causality=sv.get("causality", "local"), variability=sv.get("variability", "continuous"),
        start=_number(typ.get("start")), unit=typ.get("unit"), display_unit=typ.get("displayUnit"),
        min=-math.inf if lo is None else lo, max=math.inf if hi is None else hi,
        description=sv.get("description", ""))


#: FMI 3.0 variable elements and the FMI 2.0 type names gearfmu uses for them.
_FMI3_TYPES = {"Float64": "Real", "Float32": "Real", "Int32": "Integer", "Int64": "Integer", "UInt32": "Integer",
               "Int16": "Integer", "Int8": "Integer", "UInt16": "Integer", "UInt8": "Integer", "UInt64": "Integer",
               "Boolean": "Boolean", "String": "String", "Enumeration": "Enumeration"}


def _variable3(el: ET.Element) -> Variable:
    """Return an FMI 3.0 variable element (``<Float64 name=... start=...>``) as a :class:`Variable`."""
    lo, hi = _number(el.get("min")), _number(el.get("max"))
    return Variable(
        name=el.get("name", ""), value_reference=int(el.get("valueReference", "0")),
        type=_FMI3_TYPES.get(el.tag, el.tag), causality=el.get("causality", "local"),
        variability=el.get("variability", "continuous"), start=_number(el.get("start")), unit=el.get("unit"),
        display_unit=el.get("displayUnit"), min=-math.inf if lo is None else lo, max=math.inf if hi is None else hi,
        description=el.get("description", ""))


def _output_dependencies3(root: ET.Element, variables: Mapping[str, Variable]) -> dict[str, tuple[str, ...] | None]:
    """FMI 3.0 ``<ModelStructure><Output valueReference dependencies>``: each output's dependencies by name."""
    by_vr = {v.value_reference: name for name, v in variables.items()}
    out: dict[str, tuple[str, ...] | None] = {}
    for u in root.iterfind("ModelStructure/Output"):
        deps = u.get("dependencies")
        out[by_vr[int(u.get("valueReference", "0"))]] = (None if deps is None else
                                                        tuple(by_vr[int(i)] for i in deps.split()))
    return out


def _output_dependencies(root: ET.Element, names: list[str]) -> dict[str, tuple[str, ...] | None]:
    """``<ModelStructure><Outputs>``: each output's dependencies by name (indices are 1-based, document order)."""
    out: dict[str, tuple[str, ...] | None] = {}
    for u in root.iterfind("ModelStructure/Outputs/Unknown"):
        deps = u.get("dependencies")
        out[names[int(u.get("index", "0")) - 1]] = (None if deps is None else
                                                    tuple(names[int(i) - 1] for i in deps.split()))
    return out


def _roles(root: ET.Element) -> Roles:
    el = root.find("VendorAnnotations/Tool[@name='gearfmu']/Roles")
    if el is None:  # FMI 3.0
        el = root.find("Annotations/Annotation[@type='gearfmu']/Roles")
    if el is None:
        return Roles()
    values: dict[str, object] = {}
    for attr, (name, several) in _ROLE_ATTRS.items():
        text = el.get(attr)
        if text is not None:
            values[name] = tuple(text.split()) if several else text
    return Roles(**values)  # type: ignore[arg-type]


@lru_cache(maxsize=32)
def _cached(path: str, mtime: float) -> Model:
    return Model.from_fmu(path)


def read_model(fmu: str | os.PathLike[str]) -> Model:
    """Return the :class:`Model` of an ``.fmu`` archive (cached per file and its modification time).

    :func:`gearfmu.load_model` also takes a model name or nothing (the default model, built on first use).

    Parameters
    ----------
    fmu : str or path-like
        The ``.fmu`` archive.

    Returns
    -------
    Model
        Its variables, roles, default experiment and version.
    """
    path = Path(fmu)
    return _cached(str(path), path.stat().st_mtime)


@dataclass(frozen=True)
class _MeshNames:
    """SpurGearMesh's variable names, for the code that is about SpurGearMesh by nature.

    The eq. (26) groups of :func:`gearfmu.stiffness.mesh_groups`, the benchmark's job and the
    independent scipy reference (:mod:`gearfmu.reference`) use these; a test checks every one
    against the built FMU.
    """

    s: str = "s"
    s2: str = "s2"
    s3: str = "s3"
    xi: str = "xi"
    F_m: str = "F_m"  # noqa: N815 - the paper's symbol
    F_h: str = "F_h"  # noqa: N815
    omega_h: str = "omega_h"
    phi_h: str = "phi_h"
    b: str = "b"
    module: str = "module"
    z1: str = "z1"
    z2: str = "z2"
    alpha: str = "alpha"
    gamma: str = "gamma"
    b_c: str = "b_c"
    x0: str = "x0"
    v0: str = "v0"
    rtol: str = "rtol"
    method: str = "method"
    max_steps: str = "max_steps_per_call"
    x_max: str = "x_max"
    dT: str = "dT"  # noqa: N815


#: The variable names of SpurGearMesh (``MESH.s == "s"``).
MESH = _MeshNames()

#: Symbols of the paper for axis labels and titles (:meth:`Model.axis_label`), subscripts as matplotlib mathtext;
#: names not listed are shown as they are.
SYMBOLS = {"xi": "ξ", "omega_h": r"$\omega_h$", "phi_h": r"$\varphi_h$", "dT": "ΔT", "s": "s", "s2": "s₂",
           "s3": "s₃", "F_m": "$F_m$", "F_h": "$F_h$", "b": "b", "b_c": "$b_c$", "x0": "x₀", "v0": "v₀", "x": "x",
           "v": "v", "b_eff": "b'", "z1": "$z_1$", "z2": "$z_2$", "alpha": "α", "gamma": "γ", "module": "m"}


@dataclass(frozen=True)
class _PairNames:
    """SpurGearPair's variable names used by the benchmark's job and :func:`gearfmu.gear_parameters`.

    Checked against the FMU by a test.
    """

    I_1: str = "I_1"  # noqa: N815 - the FMU's names
    I_2: str = "I_2"  # noqa: N815
    module: str = "module"
    z1: str = "z1"
    z2: str = "z2"
    alpha: str = "alpha"
    k_m: str = "k_m"
    xi: str = "xi"
    backlash: str = "backlash"
    e_a: str = "e_a"
    psi_e: str = "psi_e"
    gamma: str = "gamma"
    w_1_0: str = "w_1_0"
    w_2_0: str = "w_2_0"
    tau_1: str = "tau_1"
    tau_2: str = "tau_2"
    phi_1: str = "phi_1"
    max_steps: str = "max_steps_per_call"
    harmonics: tuple[str, ...] = ("s_1", "s_2", "s_3", "s_4", "s_5")
    phases: tuple[str, ...] = ("psi_1", "psi_2", "psi_3", "psi_4", "psi_5")


#: The variable names of SpurGearPair the benchmark and gear_parameters use.
PAIR = _PairNames()
