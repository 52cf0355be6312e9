"""A thin, fast runner over fmpy's ``FMU2Slave`` and ``FMU3Slave`` for the gearfmu FMUs (FMI 2.0 and 3.0).

The FMU is extracted once and instantiated once per :class:`GearFMU`;
:meth:`GearFMU.setup` resets it between runs. The hot path (``doStep`` and
reading outputs) calls the FMI functions through ctypes prototypes bound once,
with preallocated value-reference and value arrays, so a sweep pays the FMI
call and nothing else.
"""

from __future__ import annotations

import contextlib
import ctypes
import functools
import os
import shutil
import threading
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from pathlib import Path
from types import TracebackType

import numpy as np
from fmpy import extract
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)
from fmpy.fmi3 import FMU3Slave

from .build import DEFAULT_MODEL, MODELS, BuildError, fmu_path, strobe_library
from .model import Model, Variable, read_model

__all__ = ["FMULike", "FMUError", "GearFMU", "Sampler", "UnboundedMotion", "WorkLimitReached", "fmu_file", "instance",
           "load_model"]

_STATUS = ("OK", "Warning", "Discard", "Error", "Fatal", "Pending")
_OK, _WARNING, _DISCARD = 0, 1, 2


class FMUError(RuntimeError):
    """An FMI call failed: the one error type for everything an FMU reports.

    Attributes
    ----------
    function : str
        The FMI function that failed.
    status : int
        Its fmi2Status.
    messages : list of str
        What the FMU logged during the call.
    """

    def __init__(self, function: str, status: int, messages: list[str]):
        self.function = function
        self.status = status
        self.messages = messages
        label = _STATUS[status] if 0 <= status < len(_STATUS) else str(status)
        text = "; ".join(messages) if messages else "no message"
        prefix = "fmi3" if function.startswith("fmi3") else "fmi2"
        super().__init__(f"{function} returned {prefix}{label}: {text}")

    def __reduce__(self) -> tuple[type, tuple[str, int, list[str]]]:
        # picklable, so that worker processes hand it back to the master intact
        return (type(self), (self.function, self.status, self.messages))


class UnboundedMotion(FMUError):
    """``doStep`` returned fmi2Discard: the motion left the bound ``x_max``.

    Attributes
    ----------
    function : str
        The FMI function (``fmi2DoStep`` or ``fmi3DoStep``).
    status : int
        Its status.
    messages : list of str
        What the FMU logged during the call.
    """


class WorkLimitReached(FMUError):
    """``doStep`` returned fmi2Discard at its work limit ``max_steps_per_call``.

    The FMU stopped at a valid state at :meth:`GearFMU.fmu_time` (fmi2LastSuccessfulTime) without asking to
    terminate; another ``advance`` continues from there.

    Attributes
    ----------
    function : str
        The FMI function (``fmi2DoStep`` or ``fmi3DoStep``).
    status : int
        Its status.
    messages : list of str
        What the FMU logged during the call.
    """


#: fmpy's FMU2Slave changes the process's working directory while it loads a binary and changes it back;
#: two threads doing that at once can leave the process inside another instance's unzip folder, which that
#: instance deletes when it closes. Loading is serialised and the working directory restored.
_LOAD_LOCK = threading.Lock()


def _libc_alloc() -> tuple[object, object]:
    from fmpy import calloc, free

    return fmi2CallbackAllocateMemoryTYPE(calloc), fmi2CallbackFreeMemoryTYPE(free)


class GearFMU:
    """One instance of a gearfmu FMU, reusable across many runs.

    Parameters
    ----------
    path : path-like, optional
        The ``.fmu`` archive; by default :func:`gearfmu.fmu_path` of ``model``.
    model : str
        Model name used when ``path`` is not given.
    instance_name : str
        FMI instance name (appears in log messages).
    logging : bool
        Instantiate with logging on: the FMU's informational messages (``logCalls``) reach ``messages`` too.

    Attributes
    ----------
    model : Model
        The model description (variables, roles), read once.

    Examples
    --------
    >>> with GearFMU() as fmu:                      # doctest: +SKIP
    ...     fmu.setup(fmu.model.with_state(None, (0.1, 0.0)))    # start values, initial state (0.1, 0)
    ...     fmu.advance(fmu.model.forcing_period())
    ...     x, v = fmu.get(fmu.model.roles.state)
    """

    def __init__(
        self,
        path: str | Path | None = None,
        model: str = DEFAULT_MODEL,
        instance_name: str = "gearfmu",
        logging: bool = False,
    ) -> None:
        self.path = Path(path) if path is not None else fmu_path(model)
        self._pid = os.getpid()  # a forked child must not free or delete its parent's instance
        self._unzipdir = extract(str(self.path))
        self.model = Model.from_xml((Path(self._unzipdir) / "modelDescription.xml").read_bytes())
        self.messages: list[str] = []
        self._call_messages: list[str] = []

        # Each instance gets its own logger callback. fmpy's logger proxy (which formats
        # printf-style varargs) keeps one global target per process, so messages of
        # several instances would all reach the last one; gearfmu FMUs never pass
        # varargs and never put '%' in a message, so the proxy is not needed.
        self._callbacks = fmi2CallbackFunctions()
        self._logger = fmi2CallbackLoggerTYPE(self._log)
        self._callbacks.logger = self._logger
        self._callbacks.allocateMemory, self._callbacks.freeMemory = _libc_alloc()

        #: The FMI version of the FMU (2 or 3): the same calls, each through its own standard's functions.
        self.fmi = 3 if self.model.fmi_version.startswith("3") else 2
        self._fn = f"fmi{self.fmi}"
        with _LOAD_LOCK:  # fmpy chdirs the whole process into the binary's folder while it loads it
            cwd = os.getcwd()
            try:
                self._slave = (FMU3Slave if self.fmi == 3 else FMU2Slave)(
                    guid=self.model.guid,
                    unzipDirectory=self._unzipdir,
                    modelIdentifier=self.model.identifier,
                    instanceName=instance_name,
                )
            finally:
                os.chdir(cwd)
        self._last_time, self._stopped = 0.0, False  # FMI 3.0: what the last fmi3DoStep reported
        if self.fmi == 3:
            # early return: the work limit ends a step with fmi3OK, earlyReturn and lastSuccessfulTime, so that the
            # instance stays in Step Mode and the next step continues from where it stopped
            self._slave.instantiate(loggingOn=logging, earlyReturnAllowed=True, logMessage=self._log3)
            self._bind3()
        else:
            self._slave.instantiate(loggingOn=logging, callbacks=self._callbacks)
            self._bind()
        self._single: dict[str, Callable[[], np.ndarray]] = {}  # get()'s one-variable readers, bound once
        self._readers: dict[tuple[str, ...], tuple[Callable[[], np.ndarray], np.ndarray]] = {}
        self._samplers: dict[tuple[tuple[str, ...], tuple[str, ...]], Sampler] = {}
        self.time = 0.0
        self.integrated = 0.0  # total time of every doStep asked of this instance (the work it was given)
        self._initialized = False
        self._used = False

    # -- low level -------------------------------------------------------------

    def _log(self, env: object, name: bytes, status: int, category: bytes, message: bytes) -> None:
        text = message.decode("utf-8", "replace")
        self._call_messages.append(text)
        self.messages.append(text)
        del self.messages[:-100]

    def _log3(self, env: object, status: int, category: bytes, message: bytes) -> None:
        self._log(env, b"", status, category, message)

    def _bind3(self) -> None:
        """Bind the FMI 3.0 functions behind the same prototypes as :meth:`_bind` (nValues = nValueReferences)."""
        dll = self._slave.dll
        c_uint_p, c_double_p, c_bool_p = (ctypes.POINTER(t) for t in (ctypes.c_uint, ctypes.c_double, ctypes.c_bool))
        arrays = {"Float64": c_double_p, "Int32": ctypes.POINTER(ctypes.c_int), "Boolean": c_bool_p}

        def values_call(name: str) -> Callable[..., int]:
            f = dll[name]
            f.argtypes = [ctypes.c_void_p, c_uint_p, ctypes.c_size_t, arrays[name[7:]], ctypes.c_size_t]
            f.restype = ctypes.c_int
            return lambda comp, vrs, n, buf: f(comp, vrs, n, buf, n)

        self._getReal, self._getInteger, self._getBoolean = (values_call(f"fmi3Get{t}") for t in arrays)
        self._setReal = values_call("fmi3SetFloat64")
        step = dll.fmi3DoStep
        step.argtypes = [ctypes.c_void_p, ctypes.c_double, ctypes.c_double, ctypes.c_bool, c_bool_p, c_bool_p,
                         c_bool_p, c_double_p]
        step.restype = ctypes.c_int
        flags = [ctypes.c_bool() for _ in range(3)]
        last = ctypes.c_double()

        def do_step(comp: int, t: float, h: float, no_set: int) -> int:
            status = step(comp, t, h, bool(no_set), *(ctypes.byref(f) for f in flags), ctypes.byref(last))
            self._last_time, self._stopped = float(last.value), bool(flags[1].value)
            if status <= _WARNING and (flags[1].value or flags[2].value):  # terminate or early return: a discard
                status = _DISCARD
            return int(status)

        self._doStep = do_step
        self._reset, self._exitInit = dll.fmi3Reset, dll.fmi3ExitInitializationMode
        for f in (self._reset, self._exitInit):
            f.argtypes, f.restype = [ctypes.c_void_p], ctypes.c_int
        enter = dll.fmi3EnterInitializationMode
        enter.argtypes = [ctypes.c_void_p, ctypes.c_bool, ctypes.c_double, ctypes.c_double, ctypes.c_bool,
                          ctypes.c_double]
        enter.restype = ctypes.c_int
        self._enterInit3 = enter
        self._component = self._slave.component
        self._bind_states("fmi3GetFMUState", "fmi3SetFMUState")

    def _bind_states(self, get: str, set_: str) -> None:
        """Bind the FMU-state calls behind :meth:`_recover`: one state slot of this instance, reused."""
        dll = self._slave.dll
        self._getState, self._setState = dll[get], dll[set_]
        self._getState.argtypes = [ctypes.c_void_p, ctypes.POINTER(ctypes.c_void_p)]
        self._setState.argtypes = [ctypes.c_void_p, ctypes.c_void_p]
        self._getState.restype = self._setState.restype = ctypes.c_int
        self._slot = ctypes.c_void_p()  # freed with the instance

    def _checkpoint(self) -> None:
        """Keep the instance's state in the slot (before a call that may be refused in step mode)."""
        if self._getState(self._component, ctypes.byref(self._slot)) > _WARNING:
            raise FMUError(f"{self._fn}GetFMUstate", 3, list(self._call_messages))

    def _recover(self) -> None:
        """Restore the slot, back to step mode.

        After a refused call (the error state) or a discarded step (FMI 2.0 stepFailed), restoring an FMU state
        returns the instance to step mode, as both standards allow.
        """
        if self._setState(self._component, self._slot) > _WARNING:
            raise FMUError(f"{self._fn}SetFMUstate", 3, list(self._call_messages))

    def _bind(self) -> None:
        dll = self._slave.dll
        c_uint_p = ctypes.POINTER(ctypes.c_uint)
        c_double_p = ctypes.POINTER(ctypes.c_double)
        self._doStep = dll.fmi2DoStep
        self._doStep.argtypes = [ctypes.c_void_p, ctypes.c_double, ctypes.c_double, ctypes.c_int]
        self._doStep.restype = ctypes.c_int
        self._getReal = dll.fmi2GetReal
        self._getReal.argtypes = [ctypes.c_void_p, c_uint_p, ctypes.c_size_t, c_double_p]
        self._getReal.restype = ctypes.c_int
        c_int_p = ctypes.POINTER(ctypes.c_int)
        self._getInteger = dll.fmi2GetInteger
        self._getInteger.argtypes = [ctypes.c_void_p, c_uint_p, ctypes.c_size_t, c_int_p]
        self._getInteger.restype = ctypes.c_int
        self._getBoolean = dll.fmi2GetBoolean
        self._getBoolean.argtypes = [ctypes.c_void_p, c_uint_p, ctypes.c_size_t, c_int_p]
        self._getBoolean.restype = ctypes.c_int
        self._setReal = dll.fmi2SetReal
        self._setReal.argtypes = [ctypes.c_void_p, c_uint_p, ctypes.c_size_t, c_double_p]
        self._setReal.restype = ctypes.c_int
        self._getRealStatus = dll.fmi2GetRealStatus
        self._getRealStatus.argtypes = [ctypes.c_void_p, ctypes.c_int, c_double_p]
        self._getRealStatus.restype = ctypes.c_int
        self._getBooleanStatus = dll.fmi2GetBooleanStatus
        self._getBooleanStatus.argtypes = [ctypes.c_void_p, ctypes.c_int, ctypes.POINTER(ctypes.c_int)]
        self._getBooleanStatus.restype = ctypes.c_int
        self._reset, self._enterInit, self._exitInit = (dll[f] for f in (
            "fmi2Reset", "fmi2EnterInitializationMode", "fmi2ExitInitializationMode"))
        for f in (self._reset, self._enterInit, self._exitInit):
            f.argtypes, f.restype = [ctypes.c_void_p], ctypes.c_int
        self._setupExperiment = dll["fmi2SetupExperiment"]
        self._setupExperiment.argtypes = [ctypes.c_void_p, ctypes.c_int, ctypes.c_double, ctypes.c_double,
                                          ctypes.c_int, ctypes.c_double]
        self._setupExperiment.restype = ctypes.c_int
        self._component = self._slave.component
        self._bind_states("fmi2GetFMUstate", "fmi2SetFMUstate")

    def _check(self, function: str, status: int) -> int:
        if status > _DISCARD:
            raise FMUError(function, status, list(self._call_messages))
        if status == _DISCARD:
            raise UnboundedMotion(function, status, list(self._call_messages))
        return status

    def _raw_call(self, function: str, status: int) -> None:
        """Check the status of a call through a bound prototype (messages cleared by the caller's setup)."""
        if status > _WARNING:
            raise FMUError(function, status, list(self._call_messages))
        self._call_messages.clear()

    def _call(self, function: str, *args: object) -> object:
        """Call fmpy's wrapper of ``function``; its failure becomes an FMUError with the FMU's messages."""
        self._call_messages.clear()
        try:
            return getattr(self._slave, function)(*args)
        except Exception as exc:
            status = getattr(exc, "status", 3)
            name = function if self.fmi == 2 else f"fmi3{function[0].upper()}{function[1:]}"
            raise FMUError(name, status, list(self._call_messages)) from None

    def variable(self, name: str) -> Variable:
        """Return the model's :class:`~gearfmu.fmi.model.Variable` called ``name`` (KeyError with close matches).

        Parameters
        ----------
        name : str
            The variable's name.

        Returns
        -------
        Variable
            Its value reference, type, causality, unit, start value and range.
        """
        return self.model.variable(name)

    # -- set up ----------------------------------------------------------------

    def start_values(self) -> dict[str, float]:
        """Return the start values of all parameters and inputs.

        Returns
        -------
        dict
            Name → start value, for every parameter and input.
        """
        return self.model.start_values()

    def set(self, values: Mapping[str, float]) -> None:
        """Set parameters (before initialization) or inputs (any time).

        Parameters
        ----------
        values : mapping
            Name → value.

        Raises
        ------
        KeyError
            Unknown name.
        FMUError
            The FMU rejected a value (its message names variable and value).
        """
        if not self._initialized:
            self._set(values)
            return
        self._checkpoint()  # a refused value leaves the instance in the error state: restore it, lose nothing
        try:
            self._set(values)
        except FMUError:
            self._recover()
            raise

    def _set(self, values: Mapping[str, float]) -> None:
        reals: list[tuple[int, float]] = []
        for name, value in values.items():
            v = self.variable(name)
            if v.type == "Real":
                reals.append((v.value_reference, float(value)))
            elif v.type == "Integer":
                if float(value) != int(value):
                    raise ValueError(f"{name} is an Integer variable; {value!r} is not an integer")
                self._call("setInt32" if self.fmi == 3 else "setInteger", [v.value_reference], [int(value)])
            elif v.type == "Boolean":
                self._call("setBoolean", [v.value_reference], [bool(value)])
            else:  # pragma: no cover - no String variables in gearfmu models
                raise TypeError(f"cannot set {v.type} variable {name}")
        if reals:  # one fmi2SetReal for all of them, through the prototype bound once
            n = len(reals)
            vrs = (ctypes.c_uint * n)(*[vr for vr, _ in reals])
            vals = (ctypes.c_double * n)(*[x for _, x in reals])
            self._call_messages.clear()
            status = self._setReal(self._component, vrs, n, vals)
            if status > _WARNING:
                raise FMUError(f"{self._fn}Set{'Float64' if self.fmi == 3 else 'Real'}", status,
                               list(self._call_messages))

    def set_derivatives(self, values: Mapping[str, float], order: int = 1) -> None:
        """Set time derivatives of Real inputs for the next step (``fmi2SetRealInputDerivatives``).

        Only an FMU that declares ``canInterpolateInputs`` uses them (SpurGearMeshCoupling, order 1).

        Parameters
        ----------
        values : mapping
            Input name → derivative.
        order : int
            The derivative's order.

        Raises
        ------
        KeyError
            Unknown name.
        FMUError
            The FMU refused (not an input, an order it does not interpolate, no input interpolation).
        """
        vrs = [self.variable(name).value_reference for name in values]
        if self.fmi == 3:
            raise FMUError("fmi3SetRealInputDerivatives", 3, ["FMI 3.0 Co-Simulation has no input derivatives"])
        if self._initialized:
            self._checkpoint()  # a refusal leaves the instance in the error state: restore it, lose nothing
        try:
            self._call("setRealInputDerivatives", vrs, [order] * len(vrs), [float(x) for x in values.values()])
        except FMUError:
            if self._initialized:
                self._recover()
            raise

    def setup(self, params: Mapping[str, float] | None = None, start_time: float = 0.0) -> None:
        """Reset the instance, apply ``params`` and initialize at ``start_time``.

        Parameters
        ----------
        params : mapping, optional
            Parameter and input values by name; the others keep their start values.
        start_time : float
            Dimensionless start time.
        """
        comp = self._component
        self._call_messages.clear()
        fn = self._fn
        # always from a reset: also recovers an instance a refused call left in the error state
        self._raw_call(f"{fn}Reset", self._reset(comp))
        self._used = True
        self._initialized = False
        if self.fmi == 2:
            self._raw_call("fmi2SetupExperiment", self._setupExperiment(comp, 0, 0.0, float(start_time), 0, 0.0))
        # after instantiation or reset every variable holds its start value: set only the others
        start = self.model._starts
        self.set({k: v for k, v in (params or {}).items() if start.get(k) != v})
        if self.fmi == 3:
            self._raw_call("fmi3EnterInitializationMode", self._enterInit3(comp, False, 0.0, float(start_time), False,
                                                                           0.0))
        else:
            self._raw_call("fmi2EnterInitializationMode", self._enterInit(comp))
        self._raw_call(f"{fn}ExitInitializationMode", self._exitInit(comp))
        self._last_time, self._stopped = float(start_time), False
        self._initialized = True
        self.time = float(start_time)

    # -- hot path --------------------------------------------------------------

    def reader(self, names: Iterable[str]) -> tuple[Callable[[], np.ndarray], np.ndarray]:
        """Prepare a fast reader of variables of one type (all Real, all Integer or all Boolean).

        The FMI function is bound once, the value references and the buffer are
        preallocated: ``read()`` makes one C call and no Python allocation. Readers are made once per
        tuple of names and reused (so ``values`` is shared: copy what must be kept).

        Parameters
        ----------
        names : iterable of str
            The variables, all of one type.

        Returns
        -------
        read : callable
            ``read()`` refreshes and returns ``values``.
        values : ndarray
            The array that ``read`` fills (a view on the ctypes buffer: float64 for Real,
            int32 for Integer and Boolean).

        Raises
        ------
        KeyError
            Unknown name.
        TypeError
            Names of different types.
        """
        key = tuple(names)
        made = self._readers.get(key)
        if made is not None:
            return made
        variables = [self.variable(n) for n in key]
        types = {v.type for v in variables}
        if len(types) > 1:
            raise TypeError(f"reader: one type per reader, got {sorted(types)}")
        kind = types.pop() if types else "Real"
        n = len(variables)
        vrs = (ctypes.c_uint * n)(*[v.value_reference for v in variables])
        ctype, dtype = (ctypes.c_double, np.float64) if kind == "Real" else (ctypes.c_int, np.int32)
        if kind == "Boolean" and self.fmi == 3:
            ctype, dtype = ctypes.c_bool, np.bool_
        buf = (ctype * n)()
        values = np.frombuffer(buf, dtype=dtype)
        get = {"Real": self._getReal, "Integer": self._getInteger, "Boolean": self._getBoolean}[kind]
        fmi3_names = {"Real": "Float64", "Integer": "Int32", "Boolean": "Boolean"}
        comp, name = self._component, f"{self._fn}Get{fmi3_names[kind] if self.fmi == 3 else kind}"

        def read() -> np.ndarray:
            status = get(comp, vrs, n, buf)
            if status > _WARNING:
                self._check(name, status)
            return values

        self._readers[key] = (read, values)
        return read, values

    def sampler(self, real: Sequence[str], integer: Sequence[str] = ()) -> Sampler:
        """Return the :class:`Sampler` of these variables (made once per set of names, then reused).

        Parameters
        ----------
        real : sequence of str
            Real variables to record.
        integer : sequence of str
            Integer variables to record.

        Returns
        -------
        Sampler
            The recording loop in C over these variables.
        """
        key = (tuple(real), tuple(integer))
        found = self._samplers.get(key)
        if found is None:
            found = self._samplers[key] = Sampler(self, *key)
        return found

    def get(self, names: Iterable[str]) -> np.ndarray:
        """Return the current values of Real, Integer or Boolean variables as floats.

        Parameters
        ----------
        names : iterable of str
            The variables.

        Returns
        -------
        ndarray of float
            Their values, in the order given.

        Raises
        ------
        KeyError
            Unknown name.
        FMUError
            The FMU refused (its messages are in the error).
        """
        names = list(names)
        out = np.empty(len(names))
        for i, name in enumerate(names):
            read = self._single.get(name)
            if read is None:
                read = self._single[name] = self.reader([name])[0]
            self._call_messages.clear()
            out[i] = read()[0]
        return out

    def advance(self, h: float) -> None:
        """Advance the FMU by one communication step of size ``h`` (one doStep).

        Parameters
        ----------
        h : float
            The step, > 0.

        Raises
        ------
        UnboundedMotion
            The motion left ``|x| <= x_max`` (fmi2Discard).
        WorkLimitReached
            The step needed more than ``max_steps_per_call`` integrator steps (fmi2Discard); ``self.time`` is
            where it stopped.
        FMUError
            Any other failure.
        """
        self._call_messages.clear()
        t_end = self.time + h
        self.integrated += h  # every doStep's length, for work accounting (``integrated``)
        status = self._doStep(self._component, self.time, h, 1)
        if status != _OK:
            fn = f"{self._fn}DoStep"
            if status == _DISCARD:  # the FMU stopped at its last successful time
                messages = list(self._call_messages)
                self.time = self.fmu_time()
                if not self.terminated():
                    if self.fmi == 2:  # stepFailed: the state at the time reached, restored, is step mode again
                        self._checkpoint()
                        self._recover()
                    raise WorkLimitReached(fn, status, messages)
            self._check(fn, status)
        self.time = t_end

    def fmu_time(self) -> float:
        """Return the FMU's own time: fmi2GetRealStatus(fmi2LastSuccessfulTime), or FMI 3.0's lastSuccessfulTime.

        Under FMI 3.0 it is what the last fmi3DoStep reported (the standard has no time query).

        Returns
        -------
        float
            The time the FMU reached.
        """
        if self.fmi == 3:
            return self._last_time
        value = ctypes.c_double()
        self._check("fmi2GetRealStatus", self._getRealStatus(self._component, 2, ctypes.byref(value)))
        return float(value.value)

    def terminated(self) -> bool:
        """Return whether the FMU ended the run (unbounded motion).

        fmi2GetBooleanStatus(fmi2Terminated); under FMI 3.0 the last fmi3DoStep's terminateSimulation.

        Returns
        -------
        bool
            True once the FMU has terminated the run.
        """
        if self.fmi == 3:
            return self._stopped
        value = ctypes.c_int()
        self._check("fmi2GetBooleanStatus", self._getBooleanStatus(self._component, 3, ctypes.byref(value)))
        return bool(value.value)

    def advance_to(self, t_end: float) -> None:
        """Advance to ``t_end`` in one doStep (the FMU integrates internally).

        Parameters
        ----------
        t_end : float
            The time to reach, after the FMU's time.

        Raises
        ------
        UnboundedMotion, WorkLimitReached, FMUError
            As for :meth:`advance`.
        """
        self.advance(t_end - self.time)

    # -- FMU state ---------------------------------------------------------------

    def save_state(self) -> bytes:
        """Return the serialized FMU state (portable bytes).

        Returns
        -------
        bytes
            The blob (format: the FMI behaviour page of the documentation).

        Raises
        ------
        FMUError
            The FMU refused (its messages are in the error).
        """
        case = "FMUState" if self.fmi == 3 else "FMUstate"
        state = self._call(f"get{case}")
        try:
            return bytes(self._call(f"serialize{case}", state))  # type: ignore[arg-type]
        finally:
            self._call(f"free{case}", state)

    def restore_state(self, blob: bytes) -> None:
        """Restore a state written by :meth:`save_state` (of this model).

        Parameters
        ----------
        blob : bytes
            A state of this model, from :meth:`save_state` or ``fmi2SerializeFMUstate``.

        Raises
        ------
        FMUError
            A blob of another model, a corrupted one, or a refused state (with the FMU's messages).
        """
        case = "FMUState" if self.fmi == 3 else "FMUstate"
        self._checkpoint()  # a refused blob leaves the instance in the error state: restore what it had
        try:
            state = self._call("deserializeFMUState" if self.fmi == 3 else "deSerializeFMUstate", blob)
            try:
                self._call(f"set{case}", state)
            finally:
                self._call(f"free{case}", state)
        except FMUError:
            self._recover()
            raise
        if self.fmi == 3:  # FMI 3.0 has no time query: the blob's header holds it (fmu_src/fmi/fmu_state.h)
            self._last_time, self._stopped = _blob_time(blob), False
        self.time = self.fmu_time()
        self._initialized = self._used = True

    # -- lifetime ----------------------------------------------------------------

    def close(self) -> None:
        """Free the instance and delete the extracted files."""
        if getattr(self, "_pid", None) != os.getpid():
            return
        slave = getattr(self, "_slave", None)
        if slave is not None:
            try:
                slave.terminate()
            except Exception:
                pass
            slave.freeInstance()
            self._slave = None  # type: ignore[assignment]
        shutil.rmtree(self._unzipdir, ignore_errors=True)

    def __enter__(self) -> GearFMU:
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        self.close()

    def __del__(self) -> None:  # pragma: no cover - best effort
        try:
            self.close()
        except Exception:
            pass


def _blob_time(blob: bytes) -> float:
    """Return the time recorded in a gearfmu FMU state (the layout of fmu_src/fmi/fmu_state.h: a double at byte 76)."""
    import struct

    return float(struct.unpack_from("<d", blob, 76)[0])


#: What an analysis accepts as its FMU: a model name (``"SpurGearMesh"``), the path of an ``.fmu``, an open
#: :class:`GearFMU` (reused, left open), or None (SpurGearMesh, built on first use).
FMULike = GearFMU | str | os.PathLike[str] | None


def fmu_file(fmu: FMULike = None) -> Path:
    """Return the ``.fmu`` archive that ``fmu`` names (the one place where an analysis's ``fmu=`` is resolved).

    Parameters
    ----------
    fmu : model name, path or GearFMU, optional
        A model name (built on first use), the path of an ``.fmu``, an open :class:`GearFMU` (its archive), or
        None (SpurGearMesh).

    Returns
    -------
    Path
        The archive.

    Raises
    ------
    ValueError
        A name that is neither one of :data:`gearfmu.fmi.sources.MODELS` nor an existing file.
    """
    if isinstance(fmu, GearFMU):
        return fmu.path
    if fmu is None:
        return fmu_path(DEFAULT_MODEL)
    text = os.fspath(fmu)
    if text in MODELS:
        return fmu_path(text)
    path = Path(text)
    if not path.is_file():
        raise ValueError(f"fmu = {text!r} is neither a model ({', '.join(MODELS)}) nor an FMU file")
    return path


def load_model(fmu: FMULike = None) -> Model:
    """Return the :class:`~gearfmu.fmi.model.Model` of an FMU: a model name, an ``.fmu`` path, a GearFMU or None.

    Models are cached per file (and its modification time).

    Parameters
    ----------
    fmu : model name, path or GearFMU, optional
        As for :func:`fmu_file` (default: SpurGearMesh, built on first use).

    Returns
    -------
    Model
        Its variables, roles, default experiment and version.
    """
    return read_model(fmu_file(fmu))


@contextlib.contextmanager
def instance(fmu: FMULike = None, instance_name: str = "gearfmu") -> Iterator[GearFMU]:
    """Yield an instance for ``fmu``: the :class:`GearFMU` given (left open), or a new one, closed afterwards.

    Parameters
    ----------
    fmu : model name, FMU path or GearFMU, optional
        As for :func:`fmu_file`, or an open instance.
    instance_name : str
        The name of a new instance.

    Yields
    ------
    GearFMU
        The instance.
    """
    if isinstance(fmu, GearFMU):
        yield fmu
        return
    g = GearFMU(fmu_file(fmu), instance_name=instance_name)
    try:
        yield g
    finally:
        g.close()


class Sampler:
    """The recording hot loop: ``count`` doSteps of one size, reading fixed variables after each.

    At a few hundred thousand forcing periods per second the FMU's work per period is about a
    microsecond, as much as one Python ctypes call. So by default the loop runs in C
    (``fmu_src/tools/strobe.c``, built on first use by :func:`gearfmu.fmi.build.strobe_library`): one ctypes
    call per recording window, which calls the FMU's own ``fmi2DoStep``/``fmi2GetReal``/``fmi2GetInteger``
    (FMI 3.0: ``fmi3DoStep``/``fmi3GetFloat64``/``fmi3GetInt32``; their addresses taken from the FMU binary
    fmpy loaded), writing straight into preallocated NumPy arrays. Where no C compiler is at hand (a prebuilt
    FMU on a bare machine) the same loop runs in Python through ctypes (``native=False`` forces it). Both
    make exactly the same FMI calls with the same arguments. Made by :meth:`GearFMU.sampler`.

    Parameters
    ----------
    fmu : GearFMU
        The instance (initialized before the sampler is called).
    real, integer : sequence of str
        The Real and the Integer variables read after every step.
    native : bool, optional
        Use the C loop (default: when it can be built).
    """

    def __init__(self, fmu: GearFMU, real: Sequence[str], integer: Sequence[str] = (),
                 native: bool | None = None) -> None:
        for name, kind in [*((n, "Real") for n in real), *((n, "Integer") for n in integer)]:
            if fmu.variable(name).type != kind:
                raise TypeError(f"sampler: {name} is not a {kind} variable")
        dll = fmu._slave.dll
        self._fmu = fmu
        self._n_real, self._n_int = len(real), len(integer)
        names = (("fmi3DoStep", "fmi3GetFloat64", "fmi3GetInt32") if fmu.fmi == 3 else
                 ("fmi2DoStep", "fmi2GetReal", "fmi2GetInteger"))
        self._names = (names[0], f"{names[1]}/{names[2]}")
        # dll[name] gives a new function object: no argtypes of fmpy's or ours apply to it
        functions = [dll[f] for f in names]
        for f in functions:
            f.restype = ctypes.c_int
        self._vr_real = (ctypes.c_uint * max(1, len(real)))(*[fmu.variable(n).value_reference for n in real])
        self._vr_int = (ctypes.c_uint * max(1, len(integer)))(*[fmu.variable(n).value_reference for n in integer])
        self._strobe = _strobe_function(fmu.fmi) if native is None or native else None
        if native and self._strobe is None:
            raise RuntimeError("sampler: the C recording loop is not available (no C compiler?)")
        self.native = self._strobe is not None
        self._addresses = [ctypes.cast(f, ctypes.c_void_p).value for f in functions]

    def __call__(self, step: float, count: int) -> tuple[np.ndarray, np.ndarray, int]:
        """Advance ``count`` steps of size ``step`` from the FMU's time; read the variables after each.

        Returns
        -------
        real : ndarray, shape (count, n_real)
        integer : ndarray of int32, shape (count, n_integer)
        done : int
            Steps completed (== count).

        Raises
        ------
        UnboundedMotion
            A doStep returned fmi2Discard; ``exc.done``, ``exc.real`` and ``exc.integer`` hold what was recorded.
        FMUError
            Any other failure.
        """
        fmu = self._fmu
        real = np.empty((count, self._n_real))
        integer = np.zeros((count, self._n_int), dtype=np.int32)
        fmu._call_messages.clear()
        t0 = fmu.time
        loop = self._native_loop if self._strobe is not None else self._python_loop
        done, status, failed = loop(t0, step, count, real, integer)
        fmu.time = t0 + done * step
        if status == _DISCARD and failed == self._names[0]:
            fmu.time = fmu.fmu_time()
            exc = UnboundedMotion(failed, status, list(fmu._call_messages))
            exc.done, exc.real, exc.integer = done, real, integer  # type: ignore[attr-defined]
            raise exc
        if status > _WARNING:
            raise FMUError(failed, status, list(fmu._call_messages))
        if done and self._fmu.fmi == 3:
            fmu._last_time = fmu.time
        return real, integer, done

    def _native_loop(self, t0: float, step: float, count: int, real: np.ndarray,
                     integer: np.ndarray) -> tuple[int, int, str]:
        status, which = ctypes.c_int(), ctypes.c_int()
        args = [*self._addresses, self._fmu._component, t0, step, count, self._vr_real, self._n_real,
                real.ctypes.data, self._vr_int, self._n_int, integer.ctypes.data, ctypes.byref(status),
                ctypes.byref(which)]
        last = ctypes.c_double(t0)
        if self._fmu.fmi == 3:
            args.append(ctypes.byref(last))
        done = self._strobe(*args)  # type: ignore[misc]
        if self._fmu.fmi == 3 and done < count:
            self._fmu._last_time = float(last.value)
            self._fmu._stopped = True if status.value == _DISCARD else self._fmu._stopped
        return done, status.value, self._names[which.value]

    def _python_loop(self, t0: float, step: float, count: int, real: np.ndarray,
                     integer: np.ndarray) -> tuple[int, int, str]:
        fmu = self._fmu
        get_real, get_int = fmu._getReal, fmu._getInteger
        comp = fmu._component
        n_real, n_int = self._n_real, self._n_int
        p_real, p_int = ctypes.POINTER(ctypes.c_double), ctypes.POINTER(ctypes.c_int)
        for k in range(count):
            status = fmu._doStep(comp, t0 + k * step, step, 1)
            if status > _WARNING:
                return k, status, self._names[0]
            status = get_real(comp, self._vr_real, n_real, real[k].ctypes.data_as(p_real))
            if n_int and status <= _WARNING:
                status = get_int(comp, self._vr_int, n_int, integer[k].ctypes.data_as(p_int))
            if status > _WARNING:
                return k, status, self._names[1]
        return count, _OK, ""


@functools.lru_cache(maxsize=2)
def _strobe_function(fmi: int = 2) -> Callable[..., int] | None:
    """Return the C recording loop of :class:`Sampler` for FMI ``fmi``, or None where it cannot be built."""
    try:
        lib = ctypes.CDLL(str(strobe_library()))
    except (BuildError, OSError):
        return None
    f = lib.gf_strobe3 if fmi == 3 else lib.gf_strobe
    vp, d, sz, ip = ctypes.c_void_p, ctypes.c_double, ctypes.c_size_t, ctypes.POINTER(ctypes.c_int)
    f.argtypes = [vp, vp, vp, vp, d, d, ctypes.c_int, vp, sz, vp, vp, sz, vp, ip, ip,
                  *([ctypes.POINTER(ctypes.c_double)] if fmi == 3 else [])]
    f.restype = ctypes.c_int
    return f
