"""Command-line interface: ``gearfmu <command> --help``.

The CLI only parses arguments and calls the Python API.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from pathlib import Path

__all__ = ["main", "parse_assignments"]


def parse_assignments(items: Sequence[str] | None) -> dict[str, float]:
    """Parse ``NAME=VALUE`` strings into a dict of floats.

    Raises
    ------
    argparse.ArgumentTypeError
        On a malformed item.
    """
    out: dict[str, float] = {}
    for item in items or []:
        name, sep, value = item.partition("=")
        if not sep or not name.strip():
            raise argparse.ArgumentTypeError(f"--set expects NAME=VALUE, got {item!r}")
        try:
            out[name.strip()] = float(value)
        except ValueError:
            raise argparse.ArgumentTypeError(f"--set {name}: {value!r} is not a number") from None
    return out


def _cmd_build(args: argparse.Namespace) -> int:
    from .build import MODELS, build_fmu

    models = MODELS if args.model == "all" else (args.model,)
    for model in models:
        result = build_fmu(model, args.output)
        if result.warnings:
            print(result.warnings, file=sys.stderr)
        print(result.path.resolve())
    return 0


def _cmd_simulate(args: argparse.Namespace) -> int:
    from .plots import time_history_figure
    from .simulation import forcing_period, simulate

    params = parse_assignments(args.set)
    period = forcing_period(params)
    res = simulate(params, t_end=(args.transient + args.periods) * period, t_start=args.transient * period,
                   dt=period / args.samples)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    data = out / "time_history.csv"
    header = "t,x,v,mesh_force,contact"
    import numpy as np

    np.savetxt(data, np.column_stack([res.t, res.x, res.v, res.mesh_force, res.contact]), delimiter=",",
               header=header, comments="")
    fig = time_history_figure(res)
    fig.savefig(out / "time_history.png", dpi=120)
    (out / "params.json").write_text(json.dumps(res.params, indent=1, sort_keys=True))
    print(out / "time_history.png")
    return 0


def build_parser() -> argparse.ArgumentParser:
    """Return the argument parser of the ``gearfmu`` command."""
    from . import __version__

    p = argparse.ArgumentParser(prog="gearfmu", description=__doc__.splitlines()[0] if __doc__ else None)
    p.add_argument("--version", action="version", version=f"gearfmu {__version__}")
    sub = p.add_subparsers(dest="command", required=True)

    b = sub.add_parser("build", help="compile the FMUs from C sources and write the .fmu archives",
                       description="Compile FMUs from fmu_src/ and write MODEL.fmu into the output directory; "
                                   "prints each path.")
    b.add_argument("model", nargs="?", default="SpurGearMesh", help="model name or 'all' (default SpurGearMesh)")
    b.add_argument("-o", "--output", default=".", help="output directory (default: current directory)")
    b.set_defaults(func=_cmd_build)

    s = sub.add_parser("simulate", help="simulate one run and plot its time history",
                       description="Simulate SpurGearMesh and write time_history.png/.csv and params.json.")
    s.add_argument("--set", action="append", metavar="NAME=VALUE", help="parameter value (repeatable)")
    s.add_argument("--transient", type=int, default=200, help="forcing periods skipped (default 200)")
    s.add_argument("--periods", type=int, default=20, help="forcing periods recorded (default 20)")
    s.add_argument("--samples", type=int, default=64, help="samples per forcing period (default 64)")
    s.add_argument("--out", default="out", help="output directory (default out)")
    s.set_defaults(func=_cmd_simulate)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``gearfmu`` command line."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except argparse.ArgumentTypeError as exc:
        parser.error(str(exc))
    except (KeyError, ValueError) as exc:
        print(f"gearfmu: error: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
