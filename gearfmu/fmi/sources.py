"""Where the models' sources are: the C source tree, each model's folder, its cases and its about page.

Below the build (:mod:`gearfmu.fmi.build` compiles what is found here) and below what goes into an FMU besides its
binary (:mod:`gearfmu.fmi.documentation`, :mod:`gearfmu.fmi.cross_check`): each reads a model's folder here, none
of them builds. In the repository the shared C sources live in :data:`SHARED` folders of ``fmu_src/`` and each
model in a folder of its own, ``fmu_src/models/<Model>/`` (:func:`model_dirs`); models are also found in the
folders named by ``$GEARFMU_MODEL_PATH``.
"""

from __future__ import annotations

import os
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Any

__all__ = ["CASE_KEYS", "DEFAULT_MODEL", "MODELS", "MODEL_PATH", "SHARED", "BuildError", "license_file", "model_cases",
           "model_dir", "model_dirs", "source_dir"]

#: The model every analysis uses when no FMU is given.
DEFAULT_MODEL = "SpurGearMesh"

#: The environment variable naming further folders of models (``os.pathsep``-separated; each holds model folders
#: laid out as ``fmu_src/models/<Model>/``): a model of your own builds and is tested like the package's.
MODEL_PATH = "GEARFMU_MODEL_PATH"

#: The folders of ``fmu_src/`` with the C sources every model shares: the status codes and messages at the bottom,
#: the FMI layers and the instance core, the integrators, the gear physics. The models have their own folders
#: (:func:`model_dirs`); ``tools/`` holds build-time and benchmark programs.
SHARED: tuple[str, ...] = ("common", "fmi", "integrators", "physics")


class BuildError(RuntimeError):
    """Compiling or packing an FMU failed."""


def source_dir() -> Path:
    """Return the directory with the C sources.

    In an installed package the sources ship inside it (``gearfmu/fmu_src``);
    in a source checkout they are the repository's ``fmu_src/``.

    Returns
    -------
    Path
        The directory.
    """
    package = Path(__file__).resolve().parent.parent  # gearfmu/
    for candidate in (package / "fmu_src", package.parent / "fmu_src"):
        if (candidate / "fmi" / "instance.h").is_file():
            return candidate
    raise BuildError(f"C sources not found in or next to {package}")


def license_file() -> Path:
    """Return the project's ``LICENSE`` (in an installed package ``gearfmu/LICENSE``, else the repository's).

    Returns
    -------
    Path
        The file.
    """
    package = Path(__file__).resolve().parent.parent  # gearfmu/
    for candidate in (package / "LICENSE", package.parent / "LICENSE"):
        if candidate.is_file():
            return candidate
    raise BuildError(f"LICENSE not found in or next to {package}")


def model_dirs() -> dict[str, Path]:
    """Return every model's folder by name: ``fmu_src/models/<Model>/``, then those under ``$GEARFMU_MODEL_PATH``.

    A model folder holds ``buildDescription.xml`` (its ``modelIdentifier`` is the folder's name), the model's C
    files and headers, ``about.md`` (what the FMU's documentation and the site say of it) and ``cases.json`` (its
    experiments and what the tests expect of it).

    Returns
    -------
    dict
        Model name → folder, the default model first, the others in name order.

    Raises
    ------
    BuildError
        Two folders of the same name, or a folder whose build description names another model.
    """
    roots = [source_dir() / "models"]
    roots += [Path(p) for p in os.environ.get(MODEL_PATH, "").split(os.pathsep) if p]
    found: dict[str, Path] = {}
    for root in roots:
        if not root.is_dir():
            raise BuildError(f"{root} (from ${MODEL_PATH}) is not a folder of models")
        for d in sorted(root.iterdir()):
            bd = d / "buildDescription.xml"
            if not bd.is_file():
                continue
            if d.name in found:
                raise BuildError(f"model {d.name} is in two folders: {found[d.name]} and {d}")
            ids = {e.get("modelIdentifier") for e in ET.parse(bd).getroot().iter("BuildConfiguration")}
            if ids != {d.name}:
                raise BuildError(f"{bd} builds {', '.join(sorted(map(str, ids)))}, not the folder's {d.name}")
            found[d.name] = d
    return dict(sorted(found.items(), key=lambda kv: (kv[0] != DEFAULT_MODEL, kv[0])))


def model_dir(model: str) -> Path:
    """Return the folder of ``model`` (:func:`model_dirs`).

    Parameters
    ----------
    model : str
        A model name.

    Returns
    -------
    Path
        Its folder.

    Raises
    ------
    BuildError
        An unknown model (the message lists the known ones).
    """
    dirs = model_dirs()
    if model not in dirs:
        raise BuildError(f"unknown model {model!r}; known: {', '.join(dirs)}")
    return dirs[model]


#: The entries of a model's ``cases.json`` and their types (``docs/guide/fmu.md``, "Adding a model").
CASE_KEYS: dict[str, type | tuple[type, ...]] = {
    "run": dict, "structure_probes": list, "step_can_fail": bool, "model_exchange": (dict, bool),
    "cross_check": dict,
}


def model_cases(model: str) -> dict[str, Any]:
    """Return ``cases.json`` of a model: its experiments and what the tests expect of it.

    ``run``: start values and outputs of a run the tests compare across FMI versions and platforms;
    ``structure_probes``: start-value sets at which the declared dependencies are probed; ``step_can_fail``:
    whether a step can fail at the model's work limit; ``model_exchange``: false for a model without a Model
    Exchange interface, else its optional checks (``against_co_simulation``, ``derivatives``); ``cross_check``:
    the cross-check experiment (:class:`gearfmu.fmi.cross_check.CrossCheckCase`).

    Parameters
    ----------
    model : str
        A model name.

    Returns
    -------
    dict
        The file's content.

    Raises
    ------
    BuildError
        A missing file, invalid JSON, or a missing or mistyped entry (the message names the file and entry).
    """
    import json

    path = model_dir(model) / "cases.json"
    try:
        cases = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:
        raise BuildError(f"{path}: {exc}") from None
    for key, kind in CASE_KEYS.items():
        if not isinstance(cases.get(key), kind):
            want = " or ".join(k.__name__ for k in (kind if isinstance(kind, tuple) else (kind,)))
            raise BuildError(f"{path}: entry {key!r} must be a JSON {want}, not {cases.get(key)!r}")
    return cases


#: The models found when the package was imported (:func:`model_dirs`), the default model first.
MODELS: tuple[str, ...] = tuple(model_dirs())
