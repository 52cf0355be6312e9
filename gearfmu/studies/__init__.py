"""Studies: the logic of the scenario scripts that is tested or reused, on the package's analyses.

:mod:`gearfmu.studies.paper` (the paper's tables, panels and sweeps as data), :mod:`gearfmu.studies.routes` (the
route-aware comparison of regimes along a sweep), :mod:`gearfmu.studies.scan` (the joint scan of the choices the
paper leaves open), :mod:`gearfmu.studies.drivetrain` (the example drivetrain) and
:mod:`gearfmu.studies.operating` (the two example gears of the operating maps). ``scenarios/`` holds the scripts
that run them and draw.
"""
