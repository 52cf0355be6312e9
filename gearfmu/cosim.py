"""Fixed-step co-simulation of several FMUs, and SSP export for other engines.

A :class:`System` names its components (FMU + parameter values) and its
connections (output -> input). :func:`run` is a fixed-step master driving every
FMU with fmpy (Jacobi scheme: all inputs are set from the outputs of the last
communication point, then every FMU steps). :func:`write_ssp` writes the same
system as an SSP 1.0 package (``SystemStructure.ssd`` + ``resources/*.fmu``,
parameters as inline parameter sets), and :func:`run_libcosim` runs that
package in OSP's libcosim (``libcosimpy``), an independent engine.
"""

from __future__ import annotations

import shutil
import xml.etree.ElementTree as ET
import zipfile
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .fmu import GearFMU

__all__ = ["Component", "Connection", "System", "run", "run_libcosim", "write_ssp"]


@dataclass
class Component:
    """One FMU instance of a system."""

    name: str
    fmu: Path
    params: dict[str, float] = field(default_factory=dict)


@dataclass(frozen=True)
class Connection:
    """``src.out_var`` drives ``dst.in_var``."""

    src: str
    out_var: str
    dst: str
    in_var: str


@dataclass
class System:
    """Components and their connections."""

    components: list[Component]
    connections: list[Connection]

    def component(self, name: str) -> Component:
        """Return the component called ``name``."""
        for c in self.components:
            if c.name == name:
                return c
        raise KeyError(f"no component {name!r}; have {[c.name for c in self.components]}")


def run(system: System, t_end: float, step: float, record: Mapping[str, Sequence[str]]) -> dict[str, np.ndarray]:
    """Run ``system`` to ``t_end`` with communication step ``step``.

    Parameters
    ----------
    system : System
        The components and connections.
    t_end, step : float
        End time and communication step (s).
    record : mapping
        ``{component: [variables]}`` to record at every communication point.

    Returns
    -------
    dict
        ``"time"`` and ``"component.variable"`` arrays (n_steps + 1 samples).
    """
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

        def exchange() -> None:
            values = [fmus[c.src].get([c.out_var])[0] for c in system.connections]
            for c, v in zip(system.connections, values, strict=True):
                fmus[c.dst].set({c.in_var: v})

        exchange()
        sample(0)
        for k in range(1, n + 1):
            for f in fmus.values():
                f.advance_to(k * step)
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
}


def write_ssp(system: System, path: str | Path, name: str = "system", stop_time: float | None = None) -> Path:
    """Write ``system`` as an SSP 1.0 package (a zip with SystemStructure.ssd and resources/).

    Parameter values travel as an inline ``ssv:ParameterSet`` per component.
    """
    from fmpy import read_model_description

    for prefix, uri in _NS.items():
        ET.register_namespace(prefix, uri)
    ssd, ssc, ssv = (f"{{{_NS[k]}}}" for k in ("ssd", "ssc", "ssv"))
    root = ET.Element(f"{ssd}SystemStructureDescription", {"name": name, "version": "1.0"})
    sysel = ET.SubElement(root, f"{ssd}System", {"name": name})
    elements = ET.SubElement(sysel, f"{ssd}Elements")
    for comp in system.components:
        md = read_model_description(str(comp.fmu))
        el = ET.SubElement(elements, f"{ssd}Component", {"name": comp.name, "source": f"resources/{comp.fmu.name}",
                                                          "type": "application/x-fmu-sharedlibrary"})
        conns = ET.SubElement(el, f"{ssd}Connectors")
        for v in md.modelVariables:
            if v.causality in ("input", "output"):
                c = ET.SubElement(conns, f"{ssd}Connector", {"name": v.name, "kind": v.causality})
                ET.SubElement(c, f"{ssc}{'Real' if v.type == 'Real' else 'Integer'}")
        if comp.params:
            types = {v.name: v.type for v in md.modelVariables}
            binds = ET.SubElement(el, f"{ssd}ParameterBindings")
            bind = ET.SubElement(binds, f"{ssd}ParameterBinding")
            values = ET.SubElement(bind, f"{ssd}ParameterValues")
            pset = ET.SubElement(values, f"{ssv}ParameterSet", {"version": "1.0", "name": f"{comp.name}_values"})
            params = ET.SubElement(pset, f"{ssv}Parameters")
            for pname, pval in comp.params.items():
                p = ET.SubElement(params, f"{ssv}Parameter", {"name": pname})
                if types.get(pname) == "Integer":
                    ET.SubElement(p, f"{ssv}Integer", {"value": str(int(pval))})
                else:
                    ET.SubElement(p, f"{ssv}Real", {"value": repr(float(pval))})
    connections = ET.SubElement(sysel, f"{ssd}Connections")
    for c in system.connections:
        ET.SubElement(connections, f"{ssd}Connection", {"startElement": c.src, "startConnector": c.out_var,
                                                        "endElement": c.dst, "endConnector": c.in_var})
    attrs = {"startTime": "0"}
    if stop_time is not None:
        attrs["stopTime"] = repr(float(stop_time))
    ET.SubElement(root, f"{ssd}DefaultExperiment", attrs)
    ET.indent(root)
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    with zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as z:
        z.writestr("SystemStructure.ssd", ET.tostring(root, encoding="unicode", xml_declaration=True))
        for comp in system.components:
            z.write(comp.fmu, f"resources/{comp.fmu.name}")
    return out


def run_libcosim(ssp: str | Path, t_end: float, step: float,
                 record: Mapping[str, Sequence[str]]) -> dict[str, np.ndarray]:
    """Run an SSP package in OSP libcosim (libcosimpy) and record variables at every step.

    The package is unpacked into a temporary directory first (libcosim reads
    ``SystemStructure.ssd`` from a directory).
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
