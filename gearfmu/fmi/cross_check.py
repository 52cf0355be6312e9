"""The cross-check experiments and their reference results, for the FMI cross-check and FMI-LS-REF.

Each model's ``cases.json`` names its cross-check experiment (:func:`case_of`); :func:`reference_result` computes
its reference. :func:`gearfmu.fmi.vendor.write_vendor_tree` writes them with the FMUs into the vendor tree of the
FMI cross-check (``<Model>_ref.csv``, ``<Model>_in.csv``, ``<Model>_ref.opt``), so that FMPy's
``fmpy.cross_check.validate_vendor_repo`` and its importer run on it. This module builds nothing: it runs an FMU
it is given.

Every FMI 3.0 FMU carries the same experiment and reference under ``extra/org.fmi-standard.fmi-ls-ref/``
(FMI-LS-REF, github modelica/fmi-ls-ref: :func:`ls_ref_files`).

The references: SpurGearMesh's from the independent scipy reference (:mod:`gearfmu.reference`, rtol = atol =
1e-12); the other models' from a run of the Co-Simulation FMU with communication steps ten times finer (and, where
the model integrates with tolerances, rtol = 1e-12), sampled at the reference's times. Each case drives the
model's inputs so that it moves (several models' own defaults stand still): the cross-check sets inputs only.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..files import atomic_write
from ..reference import reference_orbit
from .model import read_model
from .sources import model_cases

__all__ = ["LS_REF_DIR", "LS_REF_VERSION", "CrossCheckCase", "case_of", "ls_ref_files", "ls_ref_manifest",
           "csv_text", "input_table", "opt_text", "reference_csv", "reference_result", "simulate_case"]

TOOL = "gearfmu"


@dataclass(frozen=True)
class CrossCheckCase:
    """One model's cross-check experiment.

    Attributes
    ----------
    outputs : tuple of str
        The outputs the reference holds (continuous ones; counters such as n_steps depend on the step).
    stop : float
        Stop time (s, or dimensionless time for SpurGearMesh); the start is 0.
    step : float
        Communication step.
    inputs : dict
        Input name → (value at 0, value at ``stop``): constant or linear in time, so that the importer's linear
        interpolation of ``_in.csv`` gives them exactly at every communication point.
    fine : dict
        Parameter values of the reference run (a tighter tolerance where the model has one).
    averaged : tuple of str
        Outputs that are averages over the last communication step (their reference is the mean of the fine run's
        averages over the same step).
    tolerance : float
        The strict bound of ``tests/test_cross_check.py`` on the largest difference from the reference over the
        largest magnitude of the reference (at least 1):
        1e-9 where the model integrates exactly, ten times its rtol where it integrates with one.
    reference : {"fine", "scipy"}
        Where the reference comes from: a run of the Co-Simulation FMU with steps ten times finer (and ``fine``'s
        tolerances), or the independent scipy reference (:mod:`gearfmu.reference`, SpurGearMesh's equations).
    """

    outputs: tuple[str, ...]
    stop: float
    step: float
    inputs: dict[str, tuple[float, float]] = field(default_factory=dict)
    fine: dict[str, float] = field(default_factory=dict)
    averaged: tuple[str, ...] = ()
    tolerance: float = 1e-9
    reference: str = "fine"


def case_of(model: str) -> CrossCheckCase:
    """Return a model's cross-check experiment: ``cross_check`` of its ``cases.json``.

    Parameters
    ----------
    model : str
        The model.

    Returns
    -------
    CrossCheckCase
        Its experiment.

    Raises
    ------
    ValueError
        An entry the experiment does not have, or a reference other than "fine" and "scipy".
    """
    spec = dict(model_cases(model)["cross_check"])
    for key in ("outputs", "averaged"):
        if key in spec:
            spec[key] = tuple(spec[key])
    spec["inputs"] = {k: (float(a), float(b)) for k, (a, b) in spec.get("inputs", {}).items()}
    try:
        case = CrossCheckCase(**spec)
    except TypeError as exc:
        raise ValueError(f"{model}'s cases.json: cross_check: {exc}") from None
    if case.reference not in ("fine", "scipy"):
        raise ValueError(f"{model}'s cases.json: cross_check: reference = {case.reference!r}: fine or scipy")
    return case


def _times(case: CrossCheckCase, step: float) -> np.ndarray:
    n = int(round(case.stop / step))
    return np.linspace(0.0, n * step, n + 1)


def input_table(case: CrossCheckCase) -> np.ndarray | None:
    """Return the case's inputs as the cross-check's ``_in.csv`` table: each input linear from 0 to the stop time.

    Parameters
    ----------
    case : CrossCheckCase
        The experiment.

    Returns
    -------
    ndarray or None
        Structured (time and each input; two rows), or None for a case without inputs.
    """
    if not case.inputs:
        return None
    names = ("time", *case.inputs)
    table = np.zeros(2, dtype=[(n, "f8") for n in names])
    table["time"] = (0.0, case.stop)
    for name, ends in case.inputs.items():
        table[name] = ends
    return table


def simulate_case(fmu: str | Path, model: str, step: float | None = None,
                  start_values: dict[str, float] | None = None) -> np.ndarray:
    """Run the case's experiment with fmpy, as the cross-check's importer does.

    Parameters
    ----------
    fmu : path
        The FMU (Co-Simulation or Model Exchange).
    model : str
        The model (its experiment: :func:`case_of`).
    step : float, optional
        The communication (output) step; default the case's.
    start_values : dict, optional
        Parameter values to set.

    Returns
    -------
    ndarray
        Structured: time and the case's outputs.
    """
    import fmpy

    case = case_of(model)
    h = case.step if step is None else step
    return fmpy.simulate_fmu(str(fmu), validate=False, step_size=h, output_interval=h, stop_time=case.stop,
                             input=input_table(case), output=list(case.outputs),
                             start_values=dict(start_values or {}))


def reference_result(model: str, cs_fmu: str | Path) -> np.ndarray:
    """Return the reference result of a model's case at the case's times.

    Parameters
    ----------
    model : str
        The model.
    cs_fmu : path
        Its Co-Simulation FMU (for the models whose reference is a finer run).

    Returns
    -------
    ndarray
        Structured: time and the case's outputs.
    """
    case = case_of(model)
    times = _times(case, case.step)
    out = np.zeros(len(times), dtype=[(n, "f8") for n in ("time", *case.outputs)])
    out["time"] = times
    if case.reference == "scipy":
        model_of = read_model(cs_fmu)
        p = model_of.resolve({k: ends[0] for k, ends in case.inputs.items()})
        xv = reference_orbit(p, times)
        for k, name in enumerate(model_of.roles.state):  # the state, in the reference's order
            out[name] = xv[:, k]
        return out
    fine = simulate_case(cs_fmu, model, case.step / 10, case.fine)
    if len(fine) != 10 * (len(times) - 1) + 1:
        raise RuntimeError(f"{model}: the fine run has {len(fine)} rows, not {10 * (len(times) - 1) + 1}")
    for name in case.outputs:
        y = fine[name]
        out[name] = y[::10]
        if name in case.averaged:  # the mean of the ten finer steps' averages is the average over the step
            out[name][1:] = y[1:].reshape(-1, 10).mean(axis=1)
    return out


# ------------------------------------------------------------------------------------------ FMI-LS-REF

#: Where FMI-LS-REF (github modelica/fmi-ls-ref) puts its files in an FMI 3.0 archive.
LS_REF_DIR = "extra/org.fmi-standard.fmi-ls-ref"
LS_REF_VERSION = "1.0.0-alpha.1"
_LS_NAMESPACE = "http://fmi-standard.org/fmi-ls-manifest"


def csv_text(table: np.ndarray) -> str:
    """Return a structured table as CSV text: a header of its field names, every number in full (``repr``).

    Parameters
    ----------
    table : ndarray
        A structured array.

    Returns
    -------
    str
        The CSV text.
    """
    names = table.dtype.names
    assert names is not None
    return "".join([",".join(names) + "\n", *(",".join(repr(float(v)) for v in row) + "\n" for row in table)])


def reference_csv(model: str, cs_fmu: str | Path) -> str:
    """Return :func:`reference_result` as CSV text, computed once per build of the model's FMI 2.0 CS FMU.

    The vendor tree and the FMI 3.0 archives carry the same file; it is cached beside that FMU.

    Parameters
    ----------
    model : str
        The model.
    cs_fmu : str or path-like
        Its FMI 2.0 Co-Simulation FMU (the cached build of this machine).

    Returns
    -------
    str
        The CSV text: time and the case's outputs.
    """
    import hashlib

    cs = Path(cs_fmu)
    key = hashlib.sha256(cs.read_bytes() + repr(case_of(model)).encode()).hexdigest()[:16]
    cached = cs.with_name(f"{model}-ls-ref-{key}.csv")
    if not cached.is_file():
        text = csv_text(reference_result(model, cs))
        atomic_write(cached, lambda tmp: tmp.write_text(text))
    return cached.read_text()


def opt_text(case: CrossCheckCase) -> str:
    """Return the experiment in the cross-check's ``_ref.opt`` form (start, stop, step, tolerance).

    Parameters
    ----------
    case : CrossCheckCase
        The experiment.

    Returns
    -------
    str
        The file's text.
    """
    return f"StartTime, 0.0\nStopTime, {case.stop!r}\nStepSize, {case.step!r}\nRelTol, 1e-06\n"


def ls_ref_manifest(model: str) -> str:
    """Return the FMI-LS-REF manifest of a model's FMI 3.0 FMU: its experiment, inputs and reference result.

    Parameters
    ----------
    model : str
        The model.

    Returns
    -------
    str
        ``fmi-ls-manifest.xml``.
    """
    import xml.etree.ElementTree as ET

    case = case_of(model)
    ET.register_namespace("fmi-ls", _LS_NAMESPACE)
    q = f"{{{_LS_NAMESPACE}}}"
    root = ET.Element("fmiReferences", {
        f"{q}fmi-ls-name": "org.fmi-standard.fmi-ls-ref", f"{q}fmi-ls-version": LS_REF_VERSION,
        f"{q}fmi-ls-description": "Layered Standard providing information on related files included in an FMU."})
    related = [(f"{model}_ref.opt", "text/plain", "experiment/validation",
                f"The experiment in the FMI cross-check's ref.opt form: 0 to {case.stop:g}, communication step "
                f"{case.step:g}")]
    if case.inputs:
        related.append((f"{model}_in.csv", "text/csv", "experiment/validation",
                        f"The experiment's inputs ({', '.join(case.inputs)}), linear in time between the rows"))
    related.append((f"{model}_ref.csv", "text/csv", "result",
                    f"The reference result of {', '.join(case.outputs)} at the communication points"))
    for source, mime, role, text in related:
        ET.SubElement(root, "Related", {"type": mime, "source": source, "role": role, "description": text})
    ET.indent(root)
    return ET.tostring(root, encoding="unicode", xml_declaration=True) + "\n"


def ls_ref_files(model: str, cs_fmu: str | Path) -> dict[str, str]:
    """Return the FMI-LS-REF files of a model's FMI 3.0 FMU, by their path in the archive.

    The reference is that of the cross-check (:func:`reference_result`, from the model's FMI 2.0 Co-Simulation FMU
    or the scipy reference), computed once per build of that FMU and cached beside it.

    Parameters
    ----------
    model : str
        The model.
    cs_fmu : str or path-like
        Its FMI 2.0 Co-Simulation FMU (:func:`reference_csv`).

    Returns
    -------
    dict
        Path in the archive → text: the manifest, ``<Model>_ref.opt``, ``<Model>_in.csv`` (where the model has
        inputs) and ``<Model>_ref.csv``.
    """
    case = case_of(model)
    files = {f"{LS_REF_DIR}/fmi-ls-manifest.xml": ls_ref_manifest(model),
             f"{LS_REF_DIR}/{model}_ref.opt": opt_text(case)}
    inputs = input_table(case)
    if inputs is not None:
        files[f"{LS_REF_DIR}/{model}_in.csv"] = csv_text(inputs)
    files[f"{LS_REF_DIR}/{model}_ref.csv"] = reference_csv(model, cs_fmu)
    return files
