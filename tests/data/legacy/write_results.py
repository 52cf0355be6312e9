"""Write one small result of every analysis into DIR, with the gearfmu that is imported.

The files in ``0.1.0/`` were written by gearfmu 0.1.0 as released before the persisted forms (commit bae1b27):
``git worktree add /tmp/old bae1b27 && PYTHONPATH=/tmp/old python tests/data/legacy/write_results.py /tmp/out``,
then the ``.npz`` and ``.csv`` files of each folder copied (not ``chunks/`` or ``run.json``).
``tests/test_result_files.py`` loads them and compares them with the same runs today.
"""

import sys
from pathlib import Path

from gearfmu.analysis.boundaries import boundary
from gearfmu.analysis.probability_map import probability_map
from gearfmu.analysis.regimes import regimes

import gearfmu
from gearfmu.analysis.probability import probability

RUN = {"transient": 40, "record": 6, "jobs": 1, "progress": False}
PROB = {"transient": 100, "record": 32, "progress": False}
GRAZE = {"s": 0.1, "dT": 50.0}
U = {"F_h": "uniform:0.02:0.06"}


def write(out: Path) -> None:
    """Write every result into ``out/<analysis>``."""
    gearfmu.basins({"s": 0.3, "dT": 20.0}, x=(-1.0, 1.0), v=(-1.0, 1.0), num=(3, 2), out=out / "basins", **RUN)
    gearfmu.census("s", [0.1, 0.3], {"dT": 20.0}, starts=3, out=out / "census", **RUN)
    br = gearfmu.continuation("F_h", 0.02, 0.06, {**GRAZE, "omega_h": 1.3}, out=out / "branch")
    f = next(f for f in br.bifurcations if f.test == "grazing free")
    boundary("grazing", "omega_h", "F_h", f, GRAZE, bounds=((1.2, 1.4), (0.02, 0.06)), out=out / "curves")
    regimes("omega_h", (1.2, 1.4), "F_h", (0.02, 0.06), GRAZE, seeds=0, resolution=3, out=out / "regimes")
    probability("rattle", U, {**GRAZE, "omega_h": 1.3}, method="sample", n=16, jobs=1, out=out / "probability",
                **PROB)
    probability_map("rattle", U, "omega_h", [1.2, 1.4], "dT", [50.0, 100.0], {"s": 0.1}, method="sample", n=8,
                    jobs=1, out=out / "probability_map", **PROB)


if __name__ == "__main__":
    write(Path(sys.argv[1]))
