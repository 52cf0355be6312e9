"""Every CSV a command writes holds plain numbers in its numeric columns (never numpy reprs like np.float64(0.5))."""

import csv

import pytest

from gearfmu import cli

QUICK = ["--transient", "20", "--record", "8", "--no-settle", "--jobs", "1"]
TEXT = {"kind", "detail", "motion", "impacts", "p1_name", "p2_name", "test", "point"}

RUNS = {
    "bifurcations.csv": ["continue", "s", "0", "0.4", "--set", "b=0", "--set", "dT=0", "--set", "F_m=0", "--set",
                         "F_h=0", "--set", "omega_h=2", "--guess", "0,0"],
    "intervals.csv": ["sweep", "s", "0", "0.3", "--num", "3", *QUICK],
    "attractors.csv": ["basins", "--num", "2", *QUICK, "--set", "s=0.1"],
    "curves.csv": ["boundary", "period-doubling", "omega_h", "0.9", "1.1", "F_h", "0.1", "0.2", "--set", "s=0.1",
                   "--set", "dT=50", "--start", "1,0.13", "--period", "1", "--max-points", "5"],
}


@pytest.mark.parametrize("name", list(RUNS))
def test_every_numeric_column_reads_as_numbers(tmp_path, name, capsys):
    out = tmp_path / "run"
    assert cli.main([*RUNS[name], "--out", str(out)]) == 0
    capsys.readouterr()
    with open(out / name, newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert rows, f"{name} has no rows"
    for row in rows:
        for column, field in row.items():
            if column in TEXT or field == "":
                continue
            assert "np." not in field, (column, field)
            float(field)  # raises on anything but a number ("nan" and "inf" included)
    if name == "bifurcations.csv":
        assert any(r["kind"] == "period-doubling" for r in rows)
