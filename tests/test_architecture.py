"""The package's layers, checked on its import graph: each layer imports only the layers below it.

files (atomic writes) < fmi (build, run, read FMUs; beside it the independent scipy reference, which reads only
the model layer) < engine (grids, executors, chunk store) < analysis (single runs, workers, sweeps, attractors,
orbits) < the rest (plots, co-simulation, gear design, CLI, benchmark). No module reaches into another's private
names.
"""

import ast
from pathlib import Path

import gearfmu

PACKAGE = Path(gearfmu.__file__).parent
LAYERS = {"files": 0, "fmi": 1, "reference": 1, "engine": 2, "analysis": 3}


def _module(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _imports(path: Path) -> list[tuple[str, list[str], int]]:
    """(absolute module, imported names, line) of every gearfmu import in one file, lazy ones included."""
    me = _module(path)
    package = me if path.name == "__init__.py" else me.rsplit(".", 1)[0]
    out = []
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                target = ".".join([*base, *([node.module] if node.module else [])])
            else:
                target = node.module or ""
            if target.startswith("gearfmu"):
                out.append((target, [a.name for a in node.names], node.lineno))
        elif isinstance(node, ast.Import):
            out += [(a.name, [], node.lineno) for a in node.names if a.name.startswith("gearfmu")]
    return out


def _layer(module: str) -> int:
    parts = module.split(".")
    return LAYERS.get(parts[1], 4) if len(parts) > 1 else 5  # "gearfmu" itself: the top


def test_each_layer_imports_only_the_layers_below_it():
    offenders = []
    for path in sorted(PACKAGE.rglob("*.py")):
        me = _module(path)
        for target, names, line in _imports(path):
            submodules = [f"{target}.{n}" for n in names]
            for t in (submodules if target == "gearfmu" else [target]):
                if t == "gearfmu.__version__":
                    continue
                if _layer(t) > _layer(me):
                    offenders.append(f"{me}:{line} imports {t}")
    assert not offenders, "\n".join(offenders)


def test_the_engine_imports_no_analysis():
    for path in sorted((PACKAGE / "engine").rglob("*.py")):
        assert not [t for t, _, _ in _imports(path) if t.startswith(("gearfmu.analysis", "gearfmu.plots"))], path


def test_no_module_imports_another_modules_private_names():
    offenders = [f"{_module(p)}:{line} imports {target}.{n}" for p in sorted(PACKAGE.rglob("*.py"))
                 for target, names, line in _imports(p) for n in names if n.startswith("_") and n != "__version__"]
    assert not offenders, "\n".join(offenders)


def test_the_public_api_stays_at_the_top():
    for name in ("sweep", "map2d", "classify", "simulate", "poincare", "basins", "census", "continuation",
                 "periodic_orbit", "SweepResult", "MapResult", "Basins", "Census", "GearFMU", "fmu_path",
                 "build_fmu", "gear_parameters", "boundary", "regimes", "grazing_scaling", "ContinuationOptions",
                 "Curve", "Regimes"):
        assert hasattr(gearfmu, name), name
