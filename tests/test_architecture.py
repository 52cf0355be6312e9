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
LAYERS = {"version": 0, "files": 0, "fmi": 1, "reference": 1, "engine": 2, "analysis": 3}


def _module(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _imports(path: Path) -> list[tuple[str, list[str], int]]:
    """(absolute module, imported names, line) of every gearfmu import in one file, lazy ones included."""
    return _imports_of(ast.parse(path.read_text()), _module(path), path)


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


def _circles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan), each sorted."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    out: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        for w in graph[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in graph:
        if v not in index:
            visit(v)
    return out


def _import_nodes(tree: ast.Module, lazy: bool) -> list[ast.stmt]:
    """The import statements of a module: at its top level, or anywhere (lazy); never ``if TYPE_CHECKING:`` ones."""
    guarded = [node for node in ast.walk(tree)
               if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test)]
    skip = {id(n) for node in guarded for n in ast.walk(node)}
    nodes = tree.body if not lazy else list(ast.walk(tree))
    return [n for n in nodes if isinstance(n, (ast.Import, ast.ImportFrom)) and id(n) not in skip]


def _graph(lazy: bool) -> dict[str, set[str]]:
    """Module → the package modules it imports: at import time only, or also from inside functions (lazy)."""
    modules = {_module(p): p for p in sorted(PACKAGE.rglob("*.py"))}
    graph = {}
    for me, path in modules.items():
        targets = set()
        for node in _import_nodes(ast.parse(path.read_text()), lazy):
            for target, names, _ in _imports_of(ast.Module(body=[node], type_ignores=[]), me, path):
                targets |= {t for t in [target, *(f"{target}.{n}" for n in names)] if t in modules and t != me}
        graph[me] = targets
    return graph


def _imports_of(tree: ast.AST, me: str, path: Path) -> list[tuple[str, list[str], int]]:
    """(absolute module, imported names, line) of every gearfmu import under ``tree`` of module ``me``."""
    package = me if path.name == "__init__.py" else me.rsplit(".", 1)[0]
    out = []
    for node in ast.walk(tree):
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


def test_no_import_circle():
    """No circle among the package's imports: neither those that run when a module is imported nor the lazy ones."""
    assert not _circles(_graph(lazy=False)), _circles(_graph(lazy=False))
    assert not _circles(_graph(lazy=True)), _circles(_graph(lazy=True))


def test_the_package_imports_itself_at_the_top_of_its_modules_except_the_cli():
    """Lazy imports of the package's own modules (inside functions) only in the CLI, which keeps --help fast."""
    lazy = []
    for path in sorted(PACKAGE.rglob("*.py")):
        me = _module(path)
        if me == "gearfmu.cli":
            continue
        tree = ast.parse(path.read_text())
        top = {id(n) for n in _import_nodes(tree, lazy=False)}
        for node in _import_nodes(tree, lazy=True):
            if id(node) not in top and _imports_of(ast.Module(body=[node], type_ignores=[]), me, path):
                lazy.append(f"{me}:{node.lineno}")
    assert not lazy, lazy


#: The topics of gearfmu.analysis, each importing only those before it (gearfmu/analysis/__init__.py lists them).
TOPICS = ["runs", "settings", "labels", "grids", "attractors", "continuation", "orbits", "probability"]


def test_each_analysis_topic_imports_only_the_topics_before_it():
    def topic(module: str) -> str | None:
        parts = module.split(".")
        return parts[2] if len(parts) > 2 and parts[1] == "analysis" else None

    graph = _graph(lazy=True)
    found = {topic(m) for m in graph} - {None}
    assert found == set(TOPICS), found
    wrong = [f"{m} imports {x}" for m, targets in sorted(graph.items()) for x in sorted(targets)
             if topic(m) and topic(x) and TOPICS.index(topic(x)) > TOPICS.index(topic(m))]  # type: ignore[arg-type]
    assert not wrong, wrong


def test_no_sys_path_manipulation_in_the_package_tests_or_scenarios():
    root = PACKAGE.parent
    files = [p for d in ("gearfmu", "tests", "scenarios") for p in sorted((root / d).rglob("*.py"))]
    offenders = [str(p.relative_to(root)) for p in files
                 if "sys.path." in p.read_text() and p.name != Path(__file__).name]
    assert not offenders, offenders
