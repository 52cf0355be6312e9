"""The FMU access and model layer: building the FMUs from C, running them, reading their model descriptions.

:mod:`~gearfmu.fmi.build` compiles the C sources into FMI 2.0 and 3.0 FMUs (cached by a hash of their sources);
:mod:`~gearfmu.fmi.fmu` runs one instance fast (:class:`~gearfmu.fmi.fmu.GearFMU`, either FMI version);
:mod:`~gearfmu.fmi.model` reads what a model description declares (variables, units, the roles analysis
reads); :mod:`~gearfmu.fmi.validation` refuses bad values before anything runs. Nothing here knows a grid or an
analysis.
"""
