"""Recompute the quick numbers docs/reproduction.md quotes and check that the report still says them.

    python scenarios/report_numbers.py            # print each number: the report's and the recomputed one
    python scenarios/report_numbers.py --check    # exit 1 (and name them) where the report is stale

Quick (about 5 s on 2 cores): b' at 20, 50 and 200 K, and §1's convergence table (every panel point at the
default settings and with DOP853 at rtol 1e-11, a 4x longer transient and twice the record, as
`scenarios/convergence_check.py` computes it). A number the report quotes in a row of that table is compared at
the precision it is printed with; annotations in parentheses (e.g. "not settled") are the report's own words
and are not compared. The slow numbers (every sweep, census and scan) are listed in the report with the command
that gives them; they are not recomputed here.
"""

import argparse
import re
from pathlib import Path

from common import PANEL_POINTS, kind  # noqa: E402

import gearfmu  # noqa: E402

REPORT = Path(__file__).resolve().parent.parent / "docs" / "reproduction.md"
SHORT = {"period-": "P"}  # the report writes period-1 as P1


def _short(label: str) -> str:
    for long, short in SHORT.items():
        label = label.replace(long, short)
    return label


def b_eff_numbers() -> dict[str, str]:
    """Return the report's b' sentence: b' at 20, 50 and 200 K with the default gear, to 4 decimals."""
    values = [gearfmu.simulate({"dT": t}, t_end=1.0).b_eff for t in (20.0, 50.0, 200.0)]
    return {"b' sentence": "Our b' (`b_eff` output) is {:.4f} at 20 K, {:.4f} at 50 K, {:.4f} at 200 K".format(*values)}


def convergence_rows() -> dict[str, str]:
    """Return §1's table: per panel point 'label, exponent' at the default and the fine settings (5 decimals)."""
    rows = {}
    for name, params, _ in PANEL_POINTS:
        a = gearfmu.classify(params, transient=1000, record=256)
        b = gearfmu.classify(dict(params, method=1, rtol=1e-11, atol=1e-14), transient=4000, record=512)
        rows[name] = (f"{_short(kind(a.motion, a.period))}, {a.lambda_max:+.5f} | "
                      f"{_short(kind(b.motion, b.period))}, {b.lambda_max:+.5f}")
    return rows


#: The report's section that holds the convergence table (from its heading to the next one).
SECTION = re.compile(r"^### 1\. The labels are converged.*?(?=^### )", flags=re.M | re.S)


def _report_row(text: str, name: str) -> str | None:
    """Return the report's 'default | fine' cells of the convergence-table row of panel point ``name`` (§1 only)."""
    section = SECTION.search(text)
    number = name.split()[1]
    m = re.search(rf"^\| Fig {number}: [^|]*\| ([^|]*) \| ([^|]*) \|", section.group(0) if section else "",
                  flags=re.M)
    if m is None:
        return None
    cells = [re.sub(r"\s*\([^)]*\)", "", c).strip().replace("−", "-") for c in m.groups()]
    return " | ".join(cells)


def stale(text: str) -> list[str]:
    """Return every quoted number that no longer matches what its computation gives, as 'what: report -> now'."""
    out = []
    for what, sentence in b_eff_numbers().items():
        if sentence not in text:
            out.append(f"{what}: the report does not say {sentence!r}")
    for name, now in convergence_rows().items():
        said = _report_row(text, name)
        if said is None:
            out.append(f"convergence table, {name}: no row in the report (now {now})")
        elif said != now.replace("−", "-"):
            out.append(f"convergence table, {name}: report {said} -> now {now}")
    return out


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--check", action="store_true", help="exit 1 where the report is stale")
    args = p.parse_args(argv)
    text = REPORT.read_text()
    if not args.check:
        for what, sentence in b_eff_numbers().items():
            print(f"{what}: {sentence}")
        for name, now in convergence_rows().items():
            print(f"{name}: report {_report_row(text, name)} | now {now}")
        return 0
    problems = stale(text)
    for line in problems:
        print(line)
    print(f"{len(problems)} stale number(s) in {REPORT.name}" if problems
          else f"{REPORT.name}: every quick number holds")
    return 1 if problems else 0


if __name__ == "__main__":
    raise SystemExit(main())
