"""Fixed-step co-simulation of several FMUs, and SSP export for other engines.

A :class:`System` names its components (FMU + parameter values) and its
connections (output -> input). :func:`run` is a fixed-step master driving every
FMU with fmpy. At each communication point it exchanges the values either in the
order the FMUs' declared ``<ModelStructure>`` dependencies give (``"gauss-seidel"``,
the default: an output that feeds an input through, e.g. DriveTorques' torque from
its speed, is read only after that input was set, so no value is a step old), or
all at once (``"jacobi"``: every output read, then every input set — what libcosim
and fmpy's SSP simulation do); ``"sequential"`` also steps the FMUs one after another, each one's fresh
outputs passed to those stepping after it (SpurGearMeshCoupling before its shafts), and a
:class:`Connection` may carry the output's time derivative to an FMU that extrapolates its inputs.
:func:`write_ssp` writes the same system as an SSP 1.0
package (``SystemStructure.ssd`` + ``resources/*.fmu``, parameters as inline
parameter sets or ``.ssv`` files, OMSimulator's fixed-step master annotation), :func:`run_libcosim`
runs it in OSP's libcosim (``libcosimpy``, the ``[cosim]`` extra) and
:func:`run_fmpy_ssp` in fmpy's own SSP simulation.
"""

from __future__ import annotations

import shutil
import xml.etree.ElementTree as ET
import zipfile
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .fmi.fmu import GearFMU, load_model

__all__ = ["PARAMETER_PLACES", "SCHEMES", "Component", "Connection", "System", "exchange_order", "run",
           "run_fmpy_ssp", "run_libcosim", "ssp_parameter_set", "write_ssp"]

#: The coupling schemes of :func:`run`.
SCHEMES = ("gauss-seidel", "jacobi", "sequential")


@dataclass
class Component:
    """One FMU instance of a system.

    Parameters
    ----------
    name : str
        The component's name in the system.
    fmu : Path
        Its FMU.
    params : dict
        Parameter values by name (the others keep their start values).
    """

    name: str
    fmu: Path
    params: dict[str, float] = field(default_factory=dict)


@dataclass(frozen=True)
class Connection:
    """``src.out_var`` drives ``dst.in_var``.

    ``derivative`` optionally names an output of ``src`` that is the time derivative of ``out_var`` (e.g. a
    shaft's acceleration for its speed): :func:`run` then also hands it to ``dst`` as the input's order-1
    derivative (``fmi2SetRealInputDerivatives``), for an FMU that extrapolates its inputs over a step
    (``canInterpolateInputs``). SSP has no such notion; :func:`write_ssp` writes the plain connection.

    Parameters
    ----------
    src : str
        The component whose output drives.
    out_var : str
        That output.
    dst : str
        The driven component.
    in_var : str
        Its input.
    derivative : str, optional
        An output of ``src`` that is the time derivative of ``out_var``.
    """

    src: str
    out_var: str
    dst: str
    in_var: str
    derivative: str | None = None


@dataclass
class System:
    """Components and their connections.

    Parameters
    ----------
    components : list of Component
        The FMU instances.
    connections : list of Connection
        Output → input connections.
    """

    components: list[Component]
    connections: list[Connection]

    def component(self, name: str) -> Component:
        """Return the component called ``name``.

        Parameters
        ----------
        name : str
            The component's name.

        Returns
        -------
        Component
            The component.

        Raises
        ------
        KeyError
            No component of that name.
        """
        for c in self.components:
            if c.name == name:
                return c
        raise KeyError(f"no component {name!r}; have {[c.name for c in self.components]}")


def _feedthrough(fmu: Path) -> dict[str, set[str]]:
    """Return the inputs each output of ``fmu`` reads directly (its declared <ModelStructure> dependencies)."""
    model = load_model(fmu)
    inputs = {v.name for v in model.variables.values() if v.causality == "input"}
    # no dependencies attribute: FMI 2.0 says the output may depend on every input
    return {name: inputs if deps is None else set(deps) for name, deps in model.output_dependencies.items()}


def exchange_order(system: System) -> list[Connection]:
    """Return the connections in an order in which every output is read after the inputs it feeds through.

    Parameters
    ----------
    system : System
        The system.

    Returns
    -------
    list of Connection
        Every connection, each after the connections its output depends on.

    Raises
    ------
    ValueError
        The feedthrough forms a loop (an algebraic loop: no order exists; use ``scheme="jacobi"``).
    """
    through = {c.name: _feedthrough(c.fmu) for c in system.components}
    feeds = {id(c): [d for d in system.connections if d.dst == c.src and d.in_var in through[c.src][c.out_var]]
             for c in system.connections}
    order: list[Connection] = []
    state: dict[int, int] = {}  # 1: being visited, 2: placed

    def visit(c: Connection, path: list[Connection]) -> None:
        if state.get(id(c)) == 2:
            return
        if state.get(id(c)) == 1:
            loop = " -> ".join(f"{d.src}.{d.out_var}" for d in [*path, c])
            raise ValueError(f"algebraic loop through direct feedthrough: {loop}; use scheme='jacobi'")
        state[id(c)] = 1
        for d in feeds[id(c)]:
            visit(d, [*path, c])
        state[id(c)] = 2
        order.append(c)

    for c in system.connections:
        visit(c, [])
    return order


def run(system: System, t_end: float, step: float, record: Mapping[str, Sequence[str]],
        scheme: str = "gauss-seidel", sequence: Sequence[str] | None = None) -> dict[str, np.ndarray]:
    """Run ``system`` to ``t_end`` with communication step ``step``.

    Parameters
    ----------
    system : System
        The components and connections.
    t_end, step : float
        End time and communication step (s).
    record : mapping
        ``{component: [variables]}`` to record at every communication point.
    scheme : {"gauss-seidel", "jacobi", "sequential"}
        How values are exchanged at a communication point: in dependency order (each output read after
        the inputs it depends on were set: direct feedthrough sees the same point's values), or all outputs
        read before any input is set (a feedthrough value is then one step old). ``"sequential"`` exchanges
        in dependency order and also steps the components one after another (in ``sequence``): right after
        a component's step its outputs go to the components that have not stepped yet, so they step with
        values from the end of the step. SpurGearMeshCoupling stepped before its shafts hands them the
        torque averaged over the very step they take. Before the first step the start values propagate: one
        exchange in dependency order, or for ``"jacobi"`` one all-at-once exchange per component (as libcosim
        initialises a system).
    sequence : sequence of str, optional
        The stepping order of ``"sequential"`` (default: the order of ``system.components``).

    Returns
    -------
    dict
        ``"time"`` and ``"component.variable"`` arrays (n_steps + 1 samples).

    Raises
    ------
    ValueError
        An unknown scheme or component in ``sequence``, or an algebraic loop with ``"gauss-seidel"`` or
        ``"sequential"``.
    """
    if scheme not in SCHEMES:
        raise ValueError(f"scheme must be one of {', '.join(SCHEMES)}, not {scheme!r}")
    names = [c.name for c in system.components]
    seq = list(sequence) if sequence is not None else names
    if sorted(seq) != sorted(names):
        raise ValueError(f"sequence must name every component once: {names}, not {seq}")
    order = exchange_order(system) if scheme != "jacobi" else list(system.connections)
    fmus = {c.name: GearFMU(c.fmu, instance_name=c.name) for c in system.components}
    try:
        for c in system.components:
            fmus[c.name].setup(c.params)
        n = int(round(t_end / step))
        out: dict[str, np.ndarray] = {"time": step * np.arange(n + 1)}
        for comp, names in record.items():
            for name in names:
                out[f"{comp}.{name}"] = np.empty(n + 1)

        def sample(k: int) -> None:
            for comp, names in record.items():
                values = fmus[comp].get(names)
                for name, value in zip(names, values, strict=True):
                    out[f"{comp}.{name}"][k] = value

        def advance(t: float) -> None:
            if scheme != "sequential":
                for f in fmus.values():
                    f.advance_to(t)
                return
            done: set[str] = set()
            for name in seq:  # each component's fresh outputs go to those that step after it
                fmus[name].advance_to(t)
                done.add(name)
                for c in order:
                    if c.src == name and c.dst not in done:
                        put(c, read(c))

        def read(c: Connection) -> tuple[float, float | None]:
            names = [c.out_var] if c.derivative is None else [c.out_var, c.derivative]
            values = fmus[c.src].get(names)
            return float(values[0]), None if c.derivative is None else float(values[1])

        def put(c: Connection, value: tuple[float, float | None]) -> None:
            fmus[c.dst].set({c.in_var: value[0]})
            if value[1] is not None:
                fmus[c.dst].set_derivatives({c.in_var: value[1]})

        def exchange() -> None:
            if scheme != "jacobi":  # in order: a feedthrough output is read after its inputs are set
                for c in order:
                    put(c, read(c))
                return
            values = [read(c) for c in order]
            for c, v in zip(order, values, strict=True):
                put(c, v)

        # start values propagate as libcosim initialises: one exchange in dependency order, or (jacobi) as many
        # all-at-once exchanges as there are components, so an input fed through a chain of direct feedthrough
        # starts from the connected values, not from outputs computed at its partners' start values
        for _ in range(len(system.components) if scheme == "jacobi" else 1):
            exchange()
        sample(0)
        for k in range(1, n + 1):
            advance(k * step)
            exchange()
            sample(k)
        return out
    finally:
        for f in fmus.values():
            f.close()


_NS = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
    "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
    "oms": "https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd",
}


def _oms_annotation(parent: ET.Element, info: dict[str, str], master: dict[str, str] | None = None) -> None:
    """Add OMSimulator's vendor annotation to ``parent``, as OMSimulator's SSP export writes it.

    ssd:Annotations / ssc:Annotation type="org.openmodelica" / oms:Annotations / oms:SimulationInformation
    (``info`` as its attributes) [/ oms:FixedStepMaster (``master``)].
    """
    ssd, ssc, oms = (f"{{{_NS[k]}}}" for k in ("ssd", "ssc", "oms"))
    annotations = ET.SubElement(parent, f"{ssd}Annotations")
    annotation = ET.SubElement(annotations, f"{ssc}Annotation", {"type": "org.openmodelica"})
    sim = ET.SubElement(ET.SubElement(annotation, f"{oms}Annotations"), f"{oms}SimulationInformation", info)
    if master is not None:
        ET.SubElement(sim, f"{oms}FixedStepMaster", master)


def _parameter_set(comp: Component, types: Mapping[str, str]) -> ET.Element:
    """Return ``comp``'s parameter values as an ``ssv:ParameterSet`` element."""
    ssv = f"{{{_NS['ssv']}}}"
    pset = ET.Element(f"{ssv}ParameterSet", {"version": "1.0", "name": f"{comp.name}_values"})
    params = ET.SubElement(pset, f"{ssv}Parameters")
    for pname, pval in comp.params.items():
        p = ET.SubElement(params, f"{ssv}Parameter", {"name": pname})
        if types.get(pname) == "Integer":
            ET.SubElement(p, f"{ssv}Integer", {"value": str(int(pval))})
        else:
            ET.SubElement(p, f"{ssv}Real", {"value": repr(float(pval))})
    return pset


def _component(elements: ET.Element, comp: Component, parameters: str) -> dict[str, str]:
    """Add ``comp`` as an ``ssd:Component``; return the ``.ssv`` files it references (path in the package: text)."""
    ssd, ssc = (f"{{{_NS[k]}}}" for k in ("ssd", "ssc"))
    variables = load_model(comp.fmu).variables
    el = ET.SubElement(elements, f"{ssd}Component", {"name": comp.name, "source": f"resources/{comp.fmu.name}",
                                                      "type": "application/x-fmu-sharedlibrary"})
    conns = ET.SubElement(el, f"{ssd}Connectors")
    for v in variables.values():
        if v.causality in ("input", "output"):
            c = ET.SubElement(conns, f"{ssd}Connector", {"name": v.name, "kind": v.causality})
            ET.SubElement(c, f"{ssc}{'Real' if v.type == 'Real' else 'Integer'}")
    if not comp.params:
        return {}
    pset = _parameter_set(comp, {v.name: v.type for v in variables.values()})
    binds = ET.SubElement(el, f"{ssd}ParameterBindings")
    if parameters == "inline":
        ET.SubElement(ET.SubElement(binds, f"{ssd}ParameterBinding"), f"{ssd}ParameterValues").append(pset)
        return {}
    source = f"resources/{comp.name}.ssv"
    ET.SubElement(binds, f"{ssd}ParameterBinding", {"source": source})
    ET.indent(pset)
    return {source: ET.tostring(pset, encoding="unicode", xml_declaration=True)}


#: Where :func:`write_ssp` puts the parameter values.
PARAMETER_PLACES = ("inline", "ssv")


def write_ssp(system: System, path: str | Path, name: str = "system", stop_time: float | None = None,
              step: float = 1e-3, tolerance: float = 1e-4, parameters: str = "inline") -> Path:
    """Write ``system`` as an SSP 1.0 package (a zip with SystemStructure.ssd and resources/).

    Parameter values travel per component either as an inline ``ssv:ParameterSet`` in its parameter binding
    (``parameters="inline"``) or in a parameter-values file ``resources/<component>.ssv`` that the binding
    references (``parameters="ssv"``; the file can be edited or swapped without touching the ``.ssd``). The system
    carries OMSimulator's fixed-step master annotation (``step``, ``tolerance``) and the default experiment its
    result-file annotation, so that OMSimulator knows the system type; other engines ignore both.

    Parameters
    ----------
    system : System
        The system.
    path : str or path-like
        The ``.ssp`` file to write.
    name : str
        The system's name in the package.
    stop_time : float, optional
        The default experiment's stop time.
    step : float
        The fixed step of OMSimulator's master annotation (s).
    tolerance : float
        The tolerance of that annotation.
    parameters : str
        ``"inline"`` or ``"ssv"``.

    Returns
    -------
    Path
        The package.

    Raises
    ------
    ValueError
        ``parameters`` is not one of :data:`PARAMETER_PLACES`.
    """
    if parameters not in PARAMETER_PLACES:
        raise ValueError(f"parameters must be one of {PARAMETER_PLACES}, not {parameters!r}")
    for prefix, uri in _NS.items():
        ET.register_namespace(prefix, uri)
    ssd, ssc = (f"{{{_NS[k]}}}" for k in ("ssd", "ssc"))
    root = ET.Element(f"{ssd}SystemStructureDescription", {"name": name, "version": "1.0"})
    sysel = ET.SubElement(root, f"{ssd}System", {"name": name})
    elements = ET.SubElement(sysel, f"{ssd}Elements")
    files: dict[str, str] = {}
    for comp in system.components:
        files.update(_component(elements, comp, parameters))
    connections = ET.SubElement(sysel, f"{ssd}Connections")
    for c in system.connections:
        ET.SubElement(connections, f"{ssd}Connection", {"startElement": c.src, "startConnector": c.out_var,
                                                        "endElement": c.dst, "endConnector": c.in_var})
    tol = repr(float(tolerance))
    _oms_annotation(sysel, {}, {"description": "oms-ma", "stepSize": repr(float(step)), "absoluteTolerance": tol,
                                "relativeTolerance": tol})
    attrs = {"startTime": "0"}
    if stop_time is not None:
        attrs["stopTime"] = repr(float(stop_time))
    experiment = ET.SubElement(root, f"{ssd}DefaultExperiment", attrs)
    _oms_annotation(experiment, {"resultFile": f"{name}_res.mat", "loggingInterval": "0", "bufferSize": "1"})
    ET.indent(root)
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    with zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as z:
        z.writestr("SystemStructure.ssd", ET.tostring(root, encoding="unicode", xml_declaration=True))
        for name, fmu in {f"resources/{c.fmu.name}": c.fmu for c in system.components}.items():
            z.write(fmu, name)  # an FMU shared by several components once
        for name, text in files.items():
            z.writestr(name, text)
    return out


def ssp_parameter_set(ssp: str | Path) -> Any:
    """Return the package's parameter bindings as the one ``parameter_set`` fmpy's SSP simulation applies.

    ``fmpy.ssp.simulation.simulate_ssp`` reads a package's ``.ssv`` and inline bindings but applies only a
    ``parameter_set`` argument (names prefixed by the component): without this, a package runs at the FMUs'
    start values. ``simulate_ssp(path, stop_time=..., step_size=..., parameter_set=ssp_parameter_set(path))``
    runs it with its values.

    Parameters
    ----------
    ssp : str or path-like
        The ``.ssp`` package.

    Returns
    -------
    object
        The parameter set of fmpy with the package's values (names prefixed by the component).
    """
    from fmpy.ssp.ssd import Parameter, ParameterSet, find_components, read_ssd

    combined = ParameterSet(name="bindings")
    for comp in find_components(read_ssd(str(ssp)).system):
        for binding in comp.parameterBindings:
            for pset in binding.parameterValues or []:
                for par in pset.parameters:
                    combined.parameters.append(Parameter(name=f"{comp.name}.{par.name}", type=par.type,
                                                         value=par.value))
    return combined


def run_fmpy_ssp(ssp: str | Path, t_end: float, step: float,
                 record: Mapping[str, Sequence[str]]) -> dict[str, np.ndarray]:
    """Run an SSP package in fmpy's own SSP simulation (``fmpy.ssp.simulation.simulate_ssp``).

    fmpy applies only a parameter set handed to it, with names prefixed by the component; the components'
    inline parameter bindings of the package are gathered into one here. fmpy exchanges values after every
    step (all at once, like ``scheme="jacobi"``), starting from inputs of 0.

    Parameters
    ----------
    ssp : str or path-like
        The ``.ssp`` package.
    t_end : float
        End time (s).
    step : float
        Communication step (s).
    record : mapping
        ``{component: [variables]}`` to record.

    Returns
    -------
    dict
        ``"time"`` (the communication points after each step, from ``step``) and ``"component.variable"``.
    """
    from fmpy.ssp.simulation import simulate_ssp

    res = simulate_ssp(str(ssp), stop_time=t_end, step_size=step, parameter_set=ssp_parameter_set(ssp))
    out: dict[str, np.ndarray] = {"time": np.asarray(res["time"]) + step}
    for comp, names in record.items():
        for name in names:
            out[f"{comp}.{name}"] = np.asarray(res[f"{comp}.{name}"], dtype=float)
    return out


def run_libcosim(ssp: str | Path, t_end: float, step: float,
                 record: Mapping[str, Sequence[str]]) -> dict[str, np.ndarray]:
    """Run an SSP package in OSP libcosim (libcosimpy) and record variables at every step.

    The package is unpacked into a temporary directory first (libcosim reads
    ``SystemStructure.ssd`` from a directory).

    Parameters
    ----------
    ssp : str or path-like
        The ``.ssp`` package.
    t_end : float
        End time (s).
    step : float
        Communication step (s).
    record : mapping
        ``{component: [variables]}`` to record.

    Returns
    -------
    dict
        ``"time"`` and ``"component.variable"`` arrays at every communication point.

    Raises
    ------
    ImportError
        libcosimpy is not installed (``pip install 'gearfmu[cosim]'``).
    """
    import tempfile

    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    log_output_level(CosimLogLevel.ERROR)
    tmp = Path(tempfile.mkdtemp(prefix="gearfmu-ssp-"))
    try:
        with zipfile.ZipFile(ssp) as z:
            z.extractall(tmp)
        nanos = int(round(step * 1e9))
        execution = CosimExecution.from_ssp_file(str(tmp), step_size=nanos)
        index = {info.name.decode(): info.index for info in execution.slave_infos()}
        series = CosimObserver.create_time_series(buffer_size=int(round(t_end / step)) + 10)
        execution.add_observer(series)
        refs: dict[tuple[str, str], tuple[int, CosimVariableType]] = {}
        for comp, names in record.items():
            variables = {v.name.decode(): (v.reference, CosimVariableType(v.type))
                         for v in execution.slave_variables(index[comp])}
            for name in names:
                refs[(comp, name)] = variables[name]
                series.start_time_series(index[comp], value_reference=variables[name][0],
                                         variable_type=variables[name][1])
        if not execution.simulate_until(int(round(t_end * 1e9))):
            raise RuntimeError("libcosim simulation failed")
        n = int(round(t_end / step)) + 1
        out: dict[str, np.ndarray] = {}
        for (comp, name), (ref, vtype) in refs.items():
            read = (series.time_series_integer_samples if vtype == CosimVariableType.INTEGER
                    else series.time_series_real_samples)
            times, _, values = read(index[comp], ref, from_step=0, sample_count=n)
            out["time"] = np.asarray(times, dtype=float) * 1e-9
            out[f"{comp}.{name}"] = np.asarray(values, dtype=float)
        return out
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
