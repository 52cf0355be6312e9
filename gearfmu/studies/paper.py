"""The paper's claims as data: Tables 1-3, Fig. 4, the panel points and its four sweeps.

Rows are ``(first value, last value, claim)`` with the claim as the paper prints it (``"period-2"``,
``"chaotic"``); the sweeps name the swept parameter, the paper's rows, our range and the fixed parameters.
"""

from __future__ import annotations

import numpy as np

__all__ = ["PANEL_POINTS", "PAPER_FIG4", "PAPER_TABLE1", "PAPER_TABLE2", "PAPER_TABLE3", "STARTS", "SWEEPS", "TABLES"]

#: Table 1: s = 0.6, the dT sweep.
PAPER_TABLE1 = [
    (0, 26, "period-2"), (26, 50, "period-4"), (50, 80, "period-2"), (80, 80, "chaotic"), (80, 200, "period-2")]
#: Table 2: dT = 50, the s sweep.
PAPER_TABLE2 = [
    (0.0, 0.386, "period-1"), (0.386, 0.4, "period-3"), (0.4, 0.464, "period-2"), (0.464, 0.47, "period-4"),
    (0.47, 0.5, "chaotic"), (0.5, 0.6, "period-2"), (0.6, 0.8, "chaotic")]
#: Table 3: dT = 50, the xi sweep.
PAPER_TABLE3 = [(0.0, 0.03, "chaotic"), (0.03, 0.148, "period-2"), (0.148, 0.2, "period-1")]
#: Fig. 4: s = 0.1 "keeps a single-fold periodic motion".
PAPER_FIG4 = [(20, 200, "period-1")]

#: The paper's panel points (Figs 5, 7-9, 11-15, 18-20): figure, parameters, the paper's claim.
PANEL_POINTS = [
    ("Fig 5", {"s": 0.1, "dT": 50.0}, "period-1"),
    ("Fig 7", {"s": 0.6, "dT": 20.0}, "period-2"),
    ("Fig 8", {"s": 0.6, "dT": 42.0}, "period-4"),
    ("Fig 9", {"s": 0.6, "dT": 120.0}, "period-2"),
    ("Fig 11", {"s": 0.2, "dT": 50.0}, "period-1"),
    ("Fig 12", {"s": 0.39, "dT": 50.0}, "period-3"),
    ("Fig 13", {"s": 0.45, "dT": 50.0}, "period-2"),
    ("Fig 14", {"s": 0.56, "dT": 50.0}, "period-2"),
    ("Fig 15", {"s": 0.75, "dT": 50.0}, "chaotic"),
    ("Fig 18", {"xi": 0.01, "dT": 50.0, "s": 0.6}, "chaotic"),
    ("Fig 19", {"xi": 0.08, "dT": 50.0, "s": 0.6}, "period-2"),
    ("Fig 20", {"xi": 0.18, "dT": 50.0, "s": 0.6}, "period-1"),
]

#: The paper's sweeps: name → (swept parameter, the paper's rows, our range, fixed parameters).
SWEEPS = {
    "Fig. 4": ("dT", PAPER_FIG4, (20.0, 200.0), {"s": 0.1}),
    "Table 1 (Fig. 6)": ("dT", PAPER_TABLE1, (20.0, 200.0), {"s": 0.6}),
    "Table 2 (Fig. 10)": ("s", PAPER_TABLE2, (0.0, 0.8), {"dT": 50.0}),
    "Table 3 (Fig. 17)": ("xi", PAPER_TABLE3, (0.005, 0.2), {"dT": 50.0, "s": 0.6}),
}
#: The three tables' sweeps.
TABLES = {name: SWEEPS[name] for name in ("Table 1 (Fig. 6)", "Table 2 (Fig. 10)", "Table 3 (Fig. 17)")}

#: The 20 starts of the choice scans: a 4 x 4 grid over [-1.5, 1.5]^2 and four off the grid.
STARTS = [(x, v) for x in np.linspace(-1.5, 1.5, 4) for v in np.linspace(-1.5, 1.5, 4)] + [
    (0.8, 0.0), (0.8, -0.5), (-0.8, 0.0), (-0.8, 0.5)]
