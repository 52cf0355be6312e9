"""The FMUs as an exporting tool's entry in the FMI cross-check (github modelica/fmi-cross-check).

:func:`write_vendor_tree` writes ``fmus/2.0/{cs,me}/<platform>/gearfmu/<version>/<Model>/`` for every model: the
FMU, ``<Model>_ref.csv`` (the reference result, :mod:`gearfmu.fmi.cross_check`), ``<Model>_in.csv`` (the inputs,
for models that have any), ``<Model>_ref.opt`` (start, stop, step, tolerance) and ``ReadMe.txt``, laid out as that
repository's rules say, so that FMPy's ``fmpy.cross_check.validate_vendor_repo`` and its importer
(``python -m fmpy.cross_check --simulate``) run on it. Above the build: it builds the FMUs it packs.
"""

from __future__ import annotations

import shutil
from collections.abc import Sequence
from pathlib import Path

from ..version import __version__
from .build import MODELS, BuildError, build_fmu, fmu_path, host_platform, platform_compiler
from .cross_check import TOOL, CrossCheckCase, case_of, csv_text, input_table, opt_text, reference_csv

__all__ = ["write_vendor_tree"]


def _readme(model: str, case: CrossCheckCase, source: str) -> str:
    drive = ", ".join(case.inputs) or "none"
    return (f"{model}, exported by gearfmu (https://doi.org/10.1007/s11071-022-07659-1 for the model of "
            f"SpurGearMesh).\n\nExperiment: 0 to {case.stop:g} with communication step {case.step:g}; inputs "
            f"driven by {model}_in.csv: {drive}.\nReference ({model}_ref.csv): {source}.\nOutputs compared: "
            f"{', '.join(case.outputs)}.\n\nWritten by `gearfmu build --cross-check DIR` "
            f"(gearfmu.fmi.vendor.write_vendor_tree).\n")


def write_vendor_tree(out: str | Path, models: Sequence[str] | None = None,
                      platforms: Sequence[str] | None = None) -> list[Path]:
    """Write the fmi-cross-check vendor tree of the FMI 2.0 FMUs (Co-Simulation and, where a model has it, ME).

    Parameters
    ----------
    out : path
        The vendor repository's root (``fmus/`` is written below it; an existing ``fmus/2.0/*/*/gearfmu`` is
        replaced).
    models : sequence of str, optional
        Default: every model.
    platforms : sequence of str, optional
        Default: linux64, and win64 where the MinGW-w64 compiler is at hand.

    Returns
    -------
    list of Path
        The model folders written.
    """
    root = Path(out)
    if platforms is None:
        platforms = ["linux64"]
        try:
            platform_compiler("win64")
            platforms.append("win64")
        except BuildError:  # no MinGW-w64 here: linux64 only
            pass
    written = []
    work = root / ".gearfmu-cross-check-build"
    host_only = list(platforms) == [host_platform()]

    def build(model: str, interface: str) -> Path:  # the cached build where it carries this machine's binary only
        if host_only:
            return fmu_path(model, fmi=2, interface=interface)
        return build_fmu(model, work / interface, fmi=2, platforms=list(platforms), interface=interface).path

    for model in models or MODELS:
        case = case_of(model)
        cs = build(model, "cs")
        ref = reference_csv(model, fmu_path(model, fmi=2))  # this machine's CS build's: the FMI 3.0 FMU's file
        source = ("the independent scipy reference of the model, DOP853 with rtol = atol = 1e-12 between located "
                  "contact switchings" if model == "SpurGearMesh" else
                  "the Co-Simulation FMU with a ten times finer communication step" +
                  (", rtol = 1e-12" if case.fine else ""))
        inputs = input_table(case)
        interfaces = {"cs": cs}
        try:
            interfaces["me"] = build(model, "me")
        except BuildError as exc:  # a model without a Model Exchange interface
            if "no Model Exchange interface" not in str(exc):
                raise
        for interface, fmu in interfaces.items():
            for platform in platforms:
                d = root / "fmus" / "2.0" / interface / platform / TOOL / __version__ / model
                shutil.rmtree(d, ignore_errors=True)
                d.mkdir(parents=True)
                shutil.copy2(fmu, d / f"{model}.fmu")
                (d / f"{model}_ref.csv").write_text(ref)
                if inputs is not None:
                    (d / f"{model}_in.csv").write_text(csv_text(inputs))
                (d / f"{model}_ref.opt").write_text(opt_text(case))
                (d / "ReadMe.txt").write_text(_readme(model, case, source))
                written.append(d)
    shutil.rmtree(work, ignore_errors=True)
    return written
