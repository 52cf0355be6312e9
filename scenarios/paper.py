"""Reproduce every figure and table of the paper: runs all scenarios into one directory.

    python scenarios/paper.py --quick --out out      # minutes on 2 cores (the README's main job)
    python scenarios/paper.py --out out              # the paper's resolution

Options after the known ones (--quick, --out, --jobs and the scenario choices
such as --phi-h, --x0, --v0, --follow, --set) are passed to every scenario.
"""

import argparse
import importlib
import time
from pathlib import Path

from common import parser, run  # noqa: E402 - the scenarios' shared module, found through the path above
from tqdm.auto import tqdm

from gearfmu.cli import OneLineParser

SCENARIOS = [
    "fig04_temperature_s01",
    "fig05_panel_s01_dT50",
    "fig06_temperature_s06",
    "fig07_09_panels_s06",
    "fig10_stiffness_sweep",
    "fig11_15_panels",
    "fig16_lle_map",
    "fig17_damping_sweep",
    "fig18_20_panels",
    "routes",
    "branches",
    "joint_scan",
]


def _epilog() -> str:
    """Return the help epilog: the scenarios (first docstring line) and the options passed on to each."""
    lines = ["scenarios (run in this order; --only picks some):"]
    for name in SCENARIOS:
        doc = (importlib.import_module(name).__doc__ or "").strip().splitlines()
        lines.append(f"  {name:24s} {doc[0] if doc else ''}")
    lines.append("")
    lines.append("options passed on to every scenario (see `python scenarios/<name>.py --help`):")
    shared = parser("")
    for action in shared._actions:
        if action.option_strings and action.dest not in ("help", "out", "quick"):
            lines.append(f"  {', '.join(action.option_strings):16s} {action.help or ''}")
    return "\n".join(lines)


def main(argv=None):
    p = OneLineParser(description=__doc__.splitlines()[0], epilog=_epilog(),
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", required=True, help="output directory for every figure and data file")
    p.add_argument("--quick", action="store_true", help="reduced resolution (the README's main job)")
    p.add_argument("--only", action="append", metavar="SCENARIO", help="run only these scenarios (repeatable)")
    args, rest = p.parse_known_args(argv)
    unknown = [n for n in (args.only or []) if n not in SCENARIOS]
    if unknown:
        p.error(f"unknown scenario(s) {', '.join(unknown)}; choose from {', '.join(SCENARIOS)}")
    names = args.only or SCENARIOS
    extra = (["--quick"] if args.quick else []) + ["--out", args.out] + rest
    t0 = time.perf_counter()
    for name in tqdm(names, desc="paper", unit="scenario", disable=None):
        module = importlib.import_module(name)
        t = time.perf_counter()
        module.main(extra)
        print(f"  [{name}: {time.perf_counter() - t:.1f} s]")
    print(f"\nall scenarios in {time.perf_counter() - t0:.1f} s; figures and data in {Path(args.out).resolve()}")
    return 0


if __name__ == "__main__":
    raise SystemExit(run(main))
