"""Probabilities of regimes under uncertain inputs: rattle, double-flank impacts, chaos, not period 1.

:func:`probability` answers "what share of the gears built, at this operating point, rattle?" with the inputs
that are not known exactly given as distributions (:mod:`gearfmu.analysis.probability.uncertainty`). Two methods:

``"sample"``
    Each sample draws the uncertain inputs and a start state, and is one settled run (settled labels,
    :mod:`gearfmu.analysis.labels.settled`) on the grid engine (process pool, Dask, chunks on disk, resume). The start
    is drawn from the start region [-1.5, 1.5]² of (x0, v0) (``starts="region"``: coexisting attractors count
    by their basin share), or is the rest state (``"rest"``), or the event is the worst case over the rest
    state and a 4 × 4 grid of that region (``"worst"``, 17 runs per sample). Plain Monte Carlo
    (``sampler="random"``: the Wilson score interval) or scrambled Sobol' points (``"sobol"``, scipy.stats.qmc;
    ``replicates`` independent scramblings; the interval is the hull of the Student-t interval over their means,
    since the points of one scrambling are not independent: Owen 1997, L'Ecuyer et al. 2018, and the pooled
    Clopper–Pearson interval, so that replicates which all agree never give a zero-width interval). A run that
    has not settled by the cap is neither event nor not: it is left out of the estimate, and ``bounds`` counts it
    both ways. A sample the FMU refuses (jammed: the backlash closed) is excluded from the estimate and reported
    (``excluded``, and ``jammed``: the probability of the jammed region).
``"boundary"``
    One uncertain input (two: :mod:`gearfmu.analysis.probability.plane`), and an event the period-1 orbit
    decides (rattle: its minimum of x below b'; double flank: below −b'; not period 1: unstable): the orbit
    is continued across the input's support (:func:`gearfmu.continuation`), the event's region is bounded by
    the located bifurcations (grazings, period doublings), and the probability is the input's CDF over it,
    exact to their location (1e-10). It requires one stable period-1 orbit over the support (no fold): a
    small random subsample (``check``) is simulated from the start region and must agree, or ``"auto"`` falls
    back to sampling.
``"auto"``
    The boundary method where it applies, sampling otherwise; :attr:`Probability.method` and ``note`` say which
    and why.

Sensitivity: with the boundary method the change of the probability when the input's distribution is shifted
by one unit (Σ ±density at each boundary); from samples, first-order Sobol' indices by the given-data
(binning) estimator, Var(E[Y | X_i]) / Var(Y) (Plischke, Borgonovo & Smith 2013).
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Any

import numpy as np
from scipy import stats

from ...engine import Axis, Execution, Grid, run_grid
from ...engine.rundir import staged
from ...engine.trace import Trace, form_of, npz_path, plain
from ...files import atomic_write
from ...fmi.fmu import FMULike, fmu_file, instance, load_model
from ...fmi.model import Model
from ...fmi.validation import check_result_size, grid_bytes
from ..grids.workers import Classify
from ..labels.settled import next_transient
from ..orbits.kinds import toggles
from ..orbits.periodic import ContinuationOptions, OrbitError, continuation, periodic_orbit
from ..orbits.regimes import orbit_state, state_is_event
from ..settings import Settings, split_options
from .plane import NotDecided, boundary_probability_2d
from .uncertainty import Distribution, parse_uncertain

__all__ = ["EVENTS", "START_REGION", "NotApplicable", "Probability", "boundary_probability", "boundary_with_check",
           "clopper_pearson", "wilson",
           "check_request", "estimate_interval", "event_of", "labels_of", "periods_integrated", "probability",
           "plain", "sample_grid"]

#: The named events.
EVENTS = ("rattle", "double-flank", "chaotic", "not-period-1")
#: The start region of ``starts="region"``: (x0, v0) uniform on this square (the region the orbits visit).
START_REGION = (-1.5, 1.5)
_WORST_GRID = 4


class NotApplicable(ValueError):
    """The boundary method does not apply here; the message says why."""


@dataclass
class Probability:
    """The probability of an event under uncertain inputs (:func:`probability`).

    Attributes
    ----------
    event : str
    estimate : float
    interval : tuple of float
        The 95 % interval (for the boundary method: the estimate ± its location error).
    runs : int
        Runs that ran (sampling: those the FMU did not refuse; the check's runs for the boundary method).
    periods : float
        Forcing periods integrated (continuation included).
    method : str
        ``"sample (sobol)"``, ``"sample (random)"`` or ``"boundary"``.
    note : str
        Why this method (and anything that limits the estimate).
    unsettled : int
        Runs not settled by the cap (left out of the estimate).
    bounds : tuple of float
        The estimate with the unsettled runs counted as not-event and as event.
    names : tuple of str
        The uncertain inputs.
    samples : ndarray, shape (n, k)
        Their sampled values (sampling), or the check's samples.
    labels : ndarray of int8, shape (n,)
        Per sample: 1 the event, 0 not, −1 not settled, −2 excluded (see ``excluded``).
    boundaries : list of float
        The boundary method's boundary values of the input.
    sensitivity : dict
        Per input (see the module docstring).
    check : tuple of int
        (agreeing, simulated) samples of the boundary method's check.
    asked : int
        Samples asked for (sampling).
    excluded : dict
        Samples no run could take, by reason: ``"jammed"`` (the thermal expansion closed the backlash: the gear
        cannot turn, an answer of its own) and ``"refused"`` (any other refusal of the FMU). The estimate is over
        the others.
    jammed : float
        The probability that a gear drawn is jammed (the share of the samples, with the sampler's estimator).
    jammed_interval : tuple of float
        Its 95 % interval (valid at 0 and 1).
    """

    event: str
    estimate: float
    interval: tuple[float, float]
    runs: int
    periods: float
    method: str
    note: str = ""
    unsettled: int = 0
    bounds: tuple[float, float] = (math.nan, math.nan)
    names: tuple[str, ...] = ()
    samples: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    labels: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int8))
    boundaries: list[float] = field(default_factory=list)
    sensitivity: dict[str, float] = field(default_factory=dict)
    check: tuple[int, int] = (0, 0)
    asked: int = 0
    excluded: dict[str, int] = field(default_factory=dict)
    jammed: float = 0.0
    jammed_interval: tuple[float, float] = (0.0, 0.0)

    def summary(self) -> str:
        """Return the one-line answer: estimate, interval, method, runs, exclusions and P(jammed).

        Returns
        -------
        str
            E.g. ``P(rattle) = 0.4704, 95 % interval [0.45, 0.49] (sample (sobol); 12 of 16 samples run, 4
            excluded: jammed 4; P(jammed) = 0.2500 [0.07, 0.52]; ...)``.
        """
        head = (f"P({self.event}) = {self.estimate:.4f}, 95 % interval [{self.interval[0]:.4f}, "
                f"{self.interval[1]:.4f}]" if math.isfinite(self.estimate) else
                f"P({self.event}) undefined: no sample could run")
        runs = f"{self.runs} runs"
        if self.asked:
            gone = sum(self.excluded.values())
            runs = f"{self.asked - gone} of {self.asked} samples run"
            if self.runs != self.asked - gone:  # several runs per sample (starts "worst")
                runs += f" ({self.runs} runs)"
            if gone:
                why = ", ".join(f"{k} {v}" for k, v in self.excluded.items() if v)
                runs += f", {gone} excluded ({why})"
            runs += (f"; P(jammed) = {self.jammed:.4f} [{self.jammed_interval[0]:.4f}, "
                     f"{self.jammed_interval[1]:.4f}]")
        return f"{head} ({self.method}; {runs}, {self.periods:.3g} forcing periods; {self.note})"

    def as_dict(self) -> dict[str, Any]:
        """Return the result without the per-sample arrays, JSON-ready: one key per attribute.

        Returns
        -------
        dict
            JSON-ready values (lists, numbers, strings), one key per field.
        """
        return {f.name: plain(getattr(self, f.name)) for f in fields(self) if f.name not in ("samples", "labels")}

    def trace(self) -> Trace:
        """Return the result as its persisted form: one row per sample, the rest in its metadata.

        Returns
        -------
        Trace
            Columns ``samples`` and ``labels``; metadata :meth:`as_dict`.
        """
        return Trace({"samples": self.samples, "labels": self.labels}, self.as_dict())

    @classmethod
    def from_trace(cls, trace: Trace) -> Probability:
        """Rebuild the result from its persisted form (:meth:`trace`).

        Parameters
        ----------
        trace : Trace
            The form.

        Returns
        -------
        Probability
            The result.
        """
        return cls(**_fields_of(cls, trace.metadata), samples=trace.columns["samples"], labels=trace.columns["labels"])

    def save(self, out: str | Path) -> Path:
        """Write ``probability.npz`` (:meth:`trace`) and ``probability.json`` (:meth:`as_dict`) into ``out``.

        Parameters
        ----------
        out : str or path-like
            The directory (created if needed).

        Returns
        -------
        Path
            The directory.
        """
        d = Path(out)
        d.mkdir(parents=True, exist_ok=True)
        self.trace().save(d / "probability.npz", view="Probability")
        text = json.dumps(self.as_dict(), indent=1)
        atomic_write(d / "probability.json", lambda tmp: tmp.write_text(text))
        return d

    @classmethod
    def load(cls, out: str | Path) -> Probability:
        """Read a result that :meth:`save` wrote, or a gearfmu 0.1 ``probability.npz`` (the same content).

        Parameters
        ----------
        out : str or path-like
            The directory (or its ``probability.npz``).

        Returns
        -------
        Probability
            The result as it was saved.
        """
        f = npz_path(out, "probability")
        if form_of(f):
            return cls.from_trace(Trace.load(f))
        with np.load(f, allow_pickle=False) as z:  # gearfmu 0.1: the arrays and the summary
            return cls.from_trace(Trace({"samples": z["samples"], "labels": z["labels"]},
                                        json.loads(str(z["summary"]))))


def _fields_of(cls: type, record: Mapping[str, Any]) -> dict[str, Any]:
    """Return the dataclass fields of ``cls`` in a JSON record (lists back to tuples where the field is one)."""
    out = {}
    for f in fields(cls):
        if f.name in record:
            v = record[f.name]
            out[f.name] = tuple(v) if str(f.type).startswith("tuple") and isinstance(v, list) else v
    return out


def event_of(event: str | Callable[[Mapping[str, Any]], bool], row: Mapping[str, Any]) -> int:
    """Return 1 if a labelled run is the event, 0 if not, −1 if it cannot say (not settled, refused).

    ``row`` has the worker's fields: ``motion``, ``period``, ``flanks`` (and the run's values).

    Parameters
    ----------
    event : str or callable
        The event (as for :func:`probability`).
    row : mapping
        The worker's fields of one run.

    Returns
    -------
    int
        1, 0 or −1.
    """
    motion = str(row["motion"])
    if motion in ("transient", "invalid"):
        return -1
    if callable(event):
        return int(bool(event(row)))
    unbounded = motion == "unbounded" or row.get("flanks") == "unbounded"
    if event == "rattle":
        return int(unbounded or row["flanks"] != "single flank")
    if event == "double-flank":
        return int(unbounded or row["flanks"] in ("both flanks", "back flank"))
    if event == "chaotic":
        return int(motion == "chaotic")
    return int(not (motion == "periodic" and int(row["period"]) == 1))


# ------------------------------------------------------------------------------------------------- checks


def check_request(event: object, dists: Mapping[str, Distribution], model: Model, n: int | None) -> None:
    """Refuse an unknown event, no or unknown inputs, a support outside the FMU's ranges, n < 1.

    Parameters
    ----------
    event : str or callable
        The event (as for :func:`probability`).
    dists : dict
        Input name → :class:`~gearfmu.analysis.probability.uncertainty.Distribution`.
    model : Model
        The model.
    n : int, optional
        The samples asked for.

    Raises
    ------
    ValueError, KeyError
        What is refused, named.
    """
    if not callable(event) and event not in EVENTS:
        raise ValueError(f"unknown event {event!r}: use one of {', '.join(EVENTS)} or a function of a run")
    if not dists:
        raise ValueError("no uncertain input: give at least one (e.g. F_h=uniform:0.035:0.05)")
    if n is not None and n < 1:
        raise ValueError(f"n = {n} is invalid: at least one sample")
    for name, d in dists.items():
        var = model.variables.get(name)
        if var is None or not var.settable:
            raise KeyError(f"{name!r} is not a parameter or input of {model.name}")
        lo, hi = d.support()
        if lo < var.min or hi > var.max:
            raise ValueError(f"{name} ~ {d} reaches [{lo:g}, {hi:g}], outside {model.name}'s range [{var.min:g}, "
                             f"{var.max:g}] for {name}: truncate it (normal:MEAN:SD:LO:HI) or narrow it")


# ----------------------------------------------------------------------------------------------- sampling


def _unit(n: int, dims: int, sampler: str, seed: int, replicates: int) -> tuple[np.ndarray, np.ndarray]:
    """Return n points of the unit cube and the replicate (scrambling) of each."""
    if sampler == "random":
        return np.random.default_rng(seed).random((n, dims)), np.zeros(n, dtype=int)
    if sampler != "sobol":
        raise ValueError(f"unknown sampler {sampler!r}: use sobol or random")
    if replicates < 2 or n % replicates:
        raise ValueError(f"sobol sampling needs n divisible by replicates >= 2 (n = {n}, replicates = {replicates})")
    import warnings

    from scipy.stats import qmc

    m = n // replicates
    seeds = np.random.SeedSequence(seed).spawn(replicates)
    with warnings.catch_warnings():  # a scrambling of m points, m not a power of 2, is still an unbiased estimate
        warnings.simplefilter("ignore", UserWarning)
        pts = [qmc.Sobol(dims, scramble=True, seed=np.random.default_rng(s)).random(m) for s in seeds]
    return np.vstack(pts), np.repeat(np.arange(replicates), m)


def _starts_grid() -> np.ndarray:
    g = np.linspace(*START_REGION, _WORST_GRID)
    return np.array([(0.0, 0.0)] + [(x, v) for v in g for x in g])


def periods_integrated(transient: np.ndarray, st: Settings) -> np.ndarray:
    """Return the forcing periods of settled runs that settled after ``transient`` periods (with the flank window).

    Parameters
    ----------
    transient : ndarray
        The transient each run's label settled after.
    st : Settings
        The settings the runs used.

    Returns
    -------
    ndarray
        Forcing periods per run.
    """
    out = np.zeros(transient.shape)
    for idx in np.ndindex(transient.shape):
        t, total = int(st.transient), st.transient + st.record
        while st.settle and t < int(transient[idx]):
            t = next_transient(t, st)
            total += t + st.record
        out[idx] = total + st.record
    return out


def clopper_pearson(k: int, m: int, level: float = 0.95) -> tuple[float, float]:
    """Return the exact (Clopper–Pearson) interval of a binomial share k / m.

    Valid at 0 and m: 0 of 64 gives [0, 0.056], never a zero-width interval.

    Parameters
    ----------
    k : int
        Events.
    m : int
        Runs (m >= 1).
    level : float
        Two-sided confidence level.

    Returns
    -------
    (float, float)
        The interval's ends.
    """
    a = (1.0 - level) / 2
    lo = 0.0 if k == 0 else float(stats.beta.ppf(a, k, m - k + 1))
    hi = 1.0 if k == m else float(stats.beta.ppf(1 - a, k + 1, m - k))
    return lo, hi


def wilson(k: int, m: int) -> tuple[float, float]:
    """Return the 95 % Wilson score interval of a binomial share k / m (m >= 1).

    Parameters
    ----------
    k : int
        Events.
    m : int
        Runs.

    Returns
    -------
    (float, float)
        The interval's ends (0 of 64: [0, 0.057]).
    """
    p, z = k / m, 1.959963984540054
    centre = (p + z * z / (2 * m)) / (1 + z * z / m)
    half = z * math.sqrt(p * (1 - p) / m + z * z / (4 * m * m)) / (1 + z * z / m)
    return max(0.0, centre - half), min(1.0, centre + half)


def estimate_interval(labels: np.ndarray, groups: np.ndarray, sampler: str) -> tuple[float, tuple[float, float]]:
    """Return the estimate over the settled labels and its 95 % interval.

    Plain Monte Carlo (``"random"``): the Wilson score interval on the labelled runs. Scrambled Sobol' points
    (``"sobol"``): the hull of the Student-t interval over the replicates' means (the QMC spread) and the pooled
    Clopper–Pearson interval on all labelled runs, so that replicates which all agree (0 of 64, 256 of 256) never
    give a zero-width interval.

    Parameters
    ----------
    labels : ndarray
        1 (event), 0 (not), negative (no label: not settled, or excluded) per sample.
    groups : ndarray
        The replicate of each sample.
    sampler : str
        ``"sobol"`` or ``"random"``.

    Returns
    -------
    estimate : float
        The share of the event among the labelled samples (nan where none is labelled).
    interval : (float, float)
        Its 95 % interval ((0, 1) where none is labelled).
    """
    ok = labels >= 0
    if not ok.any():
        return math.nan, (0.0, 1.0)
    k, m = int((labels == 1).sum()), int(ok.sum())
    if sampler == "random":
        return k / m, wilson(k, m)
    means = np.array([np.mean(labels[(groups == r) & ok]) for r in np.unique(groups) if np.any((groups == r) & ok)])
    p = float(np.mean(means))
    lo, hi = clopper_pearson(k, m)
    if len(means) >= 2:
        half = float(stats.t.ppf(0.975, len(means) - 1) * np.std(means, ddof=1) / math.sqrt(len(means)))
        lo, hi = min(lo, p - half), max(hi, p + half)
    return p, (max(0.0, lo), min(1.0, hi))


def _sobol_indices(x: np.ndarray, y: np.ndarray, names: Sequence[str]) -> dict[str, float]:
    """First-order indices Var(E[Y | X_i]) / Var(Y) by equal-count bins of each X_i (given data)."""
    if len(y) < 16 or np.var(y) == 0:
        return {n: 0.0 for n in names}
    bins = max(2, min(16, len(y) // 8))
    out = {}
    for i, name in enumerate(names):
        order = np.argsort(x[:, i], kind="stable")
        parts = np.array_split(y[order], bins)
        means = np.array([p.mean() for p in parts])
        weights = np.array([len(p) for p in parts]) / len(y)
        out[name] = float(np.sum(weights * (means - y.mean()) ** 2) / np.var(y))
    return out


def sample_grid(dists: Mapping[str, Distribution], model: Model, n: int, sampler: str, seed: int, replicates: int,
                starts: str) -> tuple[list[Axis], np.ndarray, np.ndarray]:
    """Return the grid axes of n samples (and their start states), the input values and replicate ids.

    Parameters
    ----------
    dists : dict
        Input name → :class:`~gearfmu.analysis.probability.uncertainty.Distribution`.
    model : Model
        The model.
    n : int
        Samples.
    sampler : str
        ``"sobol"`` or ``"random"``.
    seed : int
        Seed.
    replicates : int
        Sobol' scramblings.
    starts : str
        ``"region"``, ``"rest"`` or ``"worst"``.

    Returns
    -------
    axes : list of Axis
        The grid's axes (inputs and start states per sample).
    values : ndarray
        The input values, one row per sample.
    groups : ndarray
        The replicate of each sample.
    """
    names = list(dists)
    state = list(model.roles.initial_state)
    dims = len(names) + (len(state) if starts == "region" else 0)
    u, groups = _unit(n, dims, sampler, seed, replicates)
    vals = np.column_stack([dists[k].ppf(u[:, i]) for i, k in enumerate(names)])
    if starts == "region":
        lo, hi = START_REGION
        vals = np.column_stack([vals, lo + (hi - lo) * u[:, len(names):]])
        return [Axis((*names, *state), vals)], vals[:, : len(names)], groups
    if starts == "rest":
        return [Axis(tuple(names), vals)], vals, groups
    if starts == "worst":
        return [Axis(tuple(names), vals), Axis(tuple(state), _starts_grid())], vals, groups
    raise ValueError(f"unknown starts {starts!r}: use region, rest or worst")


def labels_of(event: object, res: Any, starts: str) -> np.ndarray:
    """Return the event label of each sample from the grid result (the worst case over starts for ``worst``).

    Parameters
    ----------
    event : str or callable
        The event (as for :func:`probability`).
    res : GridResult
        The samples' runs.
    starts : str
        ``"region"``, ``"rest"`` or ``"worst"``.

    Returns
    -------
    ndarray of int
        1, 0 or −1 per sample.
    """
    f = res.fields
    flat = {k: v.reshape(-1) for k, v in f.items() if v.ndim == len(res.shape)}
    per = np.array([event_of(event, {k: v[i] for k, v in flat.items()}) for i in range(len(flat["motion"]))],
                   dtype=np.int8).reshape(res.shape)
    if starts != "worst":
        return per.reshape(-1)
    # worst case over the starts: the event if any start gives it; unknown only if none does and one is unknown
    any_event = (per == 1).any(axis=-1)
    unknown = (per == -1).any(axis=-1)
    return np.where(any_event, 1, np.where(unknown, -1, 0)).astype(np.int8)


def _sample(event: object, dists: dict[str, Distribution], params: dict[str, float], n: int, *, fmu: FMULike,
            st: Settings, ex: Execution, sampler: str, seed: int, replicates: int, starts: str) -> Probability:
    path = fmu_file(fmu)
    model = load_model(path)
    check_result_size(grid_bytes(n * (17 if starts == "worst" else 1), st.record, keep_points=False),
                      f"a probability from {n} samples", ex.allow_large)
    axes, vals, groups = sample_grid(dists, model, n, sampler, seed, replicates, starts)
    fixed = {k: v for k, v in params.items() if k not in dists}
    for name in model.roles.initial_state:  # the start is drawn (region, worst) or the rest state
        fixed.pop(name, None)
    if starts == "rest":
        fixed.update(dict.fromkeys(model.roles.initial_state, 0.0))
    meta = {"analysis": "probability", "event": event if isinstance(event, str) else "callable",
            "uncertain": {k: str(d) for k, d in dists.items()}, "sampler": sampler, "seed": seed,
            "replicates": replicates, "starts": starts, "parameters": fixed, "settings": st.as_dict()}
    res = run_grid(Grid(tuple(axes)), Classify(points=False, flanks=True), fixed, fmu=path, settings=st,
                   execution=ex, metadata=meta)
    labels = labels_of(event, res, starts)
    excluded, jam = _excluded(res, starts, labels)
    p, ci = estimate_interval(labels, groups, sampler)
    pj, cij = estimate_interval(jam.astype(np.int8), groups, sampler)
    trans = res.fields.get("transient", np.full(res.shape, st.transient))
    ran = np.asarray(res.fields["motion"]) != "invalid"
    periods = float(periods_integrated(np.asarray(trans), st)[ran].sum())
    unsettled = int((labels == -1).sum())
    k = int((labels == 1).sum())
    ok = labels >= 0
    runnable = max(1, int((labels >= -1).sum()))
    sens = _sobol_indices(vals[ok], labels[ok].astype(float), list(dists))
    note = "" if not excluded else ("the estimate is over the samples that ran; P(jammed) is the share of the gears "
                                    "drawn that cannot turn")
    return Probability(event if isinstance(event, str) else "callable", p, ci, int(ran.sum()), periods,
                       f"sample ({sampler})", note, unsettled, (k / runnable, (k + unsettled) / runnable),
                       tuple(dists), vals, labels, [], sens, asked=n, excluded=excluded, jammed=pj,
                       jammed_interval=cij)


def _excluded(res: Any, starts: str, labels: np.ndarray) -> tuple[dict[str, int], np.ndarray]:
    """Mark the samples no run could take (−2 in ``labels``, in place); return the counts by reason and jammed.

    A sample is excluded where the FMU refused its run (every start's, for ``worst``): ``"jammed"`` where the
    thermal expansion closed the backlash (the FMU's "thermal interference"), ``"refused"`` otherwise.
    """
    motion = np.asarray(res.fields["motion"]).reshape(len(labels), -1)
    message = np.asarray(res.message).astype(str).reshape(len(labels), -1)
    refused = (motion == "invalid").all(axis=1)
    jam = refused & (np.char.find(message[:, 0], "thermal interference") >= 0)
    labels[refused] = -2
    counts = {"jammed": int(jam.sum()), "refused": int((refused & ~jam).sum())}
    return {k: v for k, v in counts.items() if v}, jam


# ----------------------------------------------------------------------------------------------- boundary


def _toggles() -> dict[str, tuple[str, ...]]:
    """Return, per event the boundary method decides, the test functions that change it (the kinds' registry)."""
    return toggles(EVENTS)


def boundary_probability(event: object, dists: dict[str, Distribution], params: dict[str, float], fmu: FMULike
                         ) -> tuple[float, list[float], float, dict[str, float], Any, float]:
    """Return the exact probability and what backs it.

    That is: the boundary values, the periods integrated, the sensitivity, a predictor of samples' labels and the
    estimate's error (one input: the located boundaries'; two: the quadrature's, :mod:`.probability_2d`).

    Parameters
    ----------
    event : str or callable
        The event (as for :func:`probability`).
    dists : dict
        Input name → :class:`~gearfmu.analysis.probability.uncertainty.Distribution`.
    params : dict
        The other parameters.
    fmu : model name, FMU path or GearFMU
        The FMU.

    Returns
    -------
    probability : float
        The exact probability.
    boundaries : list of float
        The boundary values (one input).
    periods : float
        Forcing periods integrated.
    sensitivity : dict
        Input name → change of the probability per unit shift of its distribution.
    predictor : callable
        Predicts a sample's label (for the check).
    error : float
        The estimate's error.
    """
    if not isinstance(event, str) or event not in _toggles():
        raise NotApplicable(f"the boundary method decides {', '.join(_toggles())} from the period-1 orbit, not "
                            f"{event if isinstance(event, str) else 'a function of a run'}")
    if len(dists) == 2:
        return _two_inputs(event, dists, params, fmu)
    if len(dists) != 1:
        raise NotApplicable(f"the boundary method takes one or two uncertain inputs, got {len(dists)}")
    (name, d), = dists.items()
    lo, hi = d.support()
    with instance(fmu) as g:
        t0 = g.integrated
        br = _branch(event, name, lo, hi, params, g)
        first = periodic_orbit({**params, name: lo}, guess=br.points[0, 0], fmu=g)
        T = 2 * np.pi / float(g.model.resolve(params).get(g.model.roles.frequency, 1.0))
        periods = (g.integrated - t0) / T
    cuts = sorted(f.value for f in br.bifurcations if f.test in _toggles()[event] and lo <= f.value <= hi)
    edges = [lo, *cuts, hi]
    on = state_is_event(event, orbit_state(first))
    parts, p = [], 0.0
    for a, b in zip(edges[:-1], edges[1:], strict=True):
        parts.append((a, b, on))
        p += float(d.cdf(b) - d.cdf(a)) if on else 0.0
        on = not on
    # shifting the input's distribution by +1 moves the probability by +density where the event starts, − where
    # it ends (going up)
    slope = sum(float(d.pdf(v)) * (1.0 if parts[k + 1][2] else -1.0) for k, v in enumerate(cuts))
    return p, cuts, periods, {name: slope}, lambda x: _predict(parts, x[:, 0]), 1e-9 * sum(float(d.pdf(v))
                                                                                          for v in cuts)


def _two_inputs(event: str, dists: dict[str, Distribution], params: dict[str, float], fmu: FMULike) -> tuple:
    try:
        p, err, curves, periods, sens, predict = boundary_probability_2d(event, _toggles()[event], dists, params, fmu)
    except NotDecided as exc:
        raise NotApplicable(str(exc)) from None
    cuts = [float(v) for c in curves for v in (c.p1[0], c.p2[0])]
    return p, cuts, periods, sens, predict, err


def _branch(event: str, name: str, lo: float, hi: float, params: dict[str, float], g: Any) -> Any:
    """Return the period-1 branch over [lo, hi], or NotApplicable where it does not decide the event."""
    try:
        br = continuation(name, lo, hi, params, fmu=g, options=ContinuationOptions(tol=1e-11))
    except OrbitError as exc:
        raise NotApplicable(f"no period-1 orbit at {name} = {lo:g}: {exc}") from None
    if br.stopped != "end of range":
        raise NotApplicable(f"the period-1 orbit could not be followed over {name} in [{lo:g}, {hi:g}]: {br.stopped}")
    if np.any(np.diff(br.values) <= 0) or any(f.kind == "fold" for f in br.bifurcations):
        raise NotApplicable(f"the period-1 branch turns (a fold) in [{lo:g}, {hi:g}]: several period-1 orbits")
    if event != "not-period-1" and not np.all(br.stable):
        raise NotApplicable(f"the period-1 orbit is unstable over part of {name} in [{lo:g}, {hi:g}]: the motion "
                            "there is another attractor")
    return br


def _predict(parts: list[tuple[float, float, bool]], x: np.ndarray) -> np.ndarray:
    out = np.zeros(len(x), dtype=np.int8)
    for a, b, on in parts:
        out[(x >= a) & (x <= b)] = int(on)
    return out


# ------------------------------------------------------------------------------------------------- public


def probability(event: str | Callable[[Mapping[str, Any]], bool], uncertain: Mapping[str, object],
                params: Mapping[str, float] | None = None, *, method: str = "auto", n: int | None = None,
                seed: int = 0, sampler: str = "sobol", replicates: int = 8, starts: str = "region", check: int = 16,
                fmu: FMULike = None, settings: Settings | None = None, execution: Execution | None = None,
                **options: Any) -> Probability:
    """Return the probability of ``event`` with ``uncertain`` inputs drawn from their distributions.

    Parameters
    ----------
    event : str or callable
        ``"rattle"`` (contact lost somewhere in the settled record window), ``"double-flank"`` (a back-flank
        contact there), ``"chaotic"``, ``"not-period-1"``, or a function of a run's fields (``motion``,
        ``period``, ``flanks``, ``exponents``) returning True for the event.
    uncertain : mapping
        Input name → :class:`~gearfmu.analysis.probability.uncertainty.Distribution` or its text
        (``"uniform:0.035:0.05"``).
    params : mapping, optional
        The other parameters.
    method : str
        ``"auto"``, ``"sample"`` or ``"boundary"`` (module docstring).
    n : int, optional
        Samples (default 256; for the boundary method the check's size is ``check``).
    seed : int
        Seed of the sampler (the same seed, the same samples).
    sampler : str
        ``"sobol"`` (scrambled, ``replicates`` scramblings; n must be a multiple) or ``"random"``.
    replicates : int
        Independent Sobol' scramblings.
    starts : str
        ``"region"`` (each sample a start from the start region), ``"rest"`` or ``"worst"``.
    check : int
        Samples the boundary method simulates to check itself (0: none).
    fmu : GearFMU or path, optional
        Default: the built SpurGearMesh.
    settings, execution : Settings, Execution, optional
        As for :func:`gearfmu.sweep` (settled labels by default; jobs, scheduler, out, resume).
    **options
        Their fields as keywords (``transient=``, ``jobs=``, ``out=`` ...).

    Returns
    -------
    Probability
        The estimate, its interval, the method used and why (``note``), the samples and their labels, the
        sensitivities.

    Raises
    ------
    ValueError, KeyError
        An unknown event, distribution or parameter; an input whose support leaves the FMU's range; n < 1;
        ``method="boundary"`` where it does not apply (the message says why).
    """
    st, ex = split_options(settings, execution, options)
    dists = parse_uncertain(uncertain)
    path = fmu_file(fmu)
    model = load_model(path)
    check_request(event, dists, model, n)
    if method not in ("auto", "sample", "boundary"):
        raise ValueError(f"unknown method {method!r}: use auto, sample or boundary")
    base = dict(params or {})
    n = n or 256
    note = ""
    with staged(ex, "probability") as ex:
        if method in ("auto", "boundary"):
            try:
                exact = boundary_with_check(event, dists, base, path, st, check, seed, starts)
                if ex.out is not None:
                    exact.save(ex.out_path)  # type: ignore[arg-type]
                return exact
            except NotApplicable as exc:
                if method == "boundary":
                    raise
                note = f"sampled: {exc}"
        res = _sample(event, dists, base, n, fmu=path, st=st, ex=ex, sampler=sampler, seed=seed,
                      replicates=replicates, starts=starts)
        why = note or ("sampled as asked" if method == "sample" else "")
        res.note = "; ".join(x for x in (why, res.note) if x)
        if ex.out is not None:
            res.save(ex.out_path)  # type: ignore[arg-type]
    return res


def boundary_with_check(event: object, dists: dict[str, Distribution], base: dict[str, float], path: Path,
                        st: Settings, check: int, seed: int, starts: str) -> Probability:
    """Return the boundary method's probability, checked against ``check`` simulated samples.

    A share q of disagreeing samples goes unseen with probability (1 − q)^check (for q = 10 % and 16 samples,
    19 %).

    Parameters
    ----------
    event : str or callable
        The event (as for :func:`probability`).
    dists : dict
        Input name → :class:`~gearfmu.analysis.probability.uncertainty.Distribution`.
    base : dict
        The other parameters.
    path : Path
        The FMU.
    st : Settings
        The settings of the checking runs.
    check : int
        Simulated samples.
    seed : int
        Seed of the check's samples.
    starts : str
        Start states of the check's runs.

    Returns
    -------
    Probability
        The exact result with its check.

    Raises
    ------
    NotApplicable
        The method does not apply, or a simulated sample disagrees.
    """
    p, cuts, periods, sens, predict, err = boundary_probability(event, dists, base, path)
    names = tuple(dists)
    agree, total, vals, labels = 0, 0, np.zeros((0, 1)), np.zeros(0, dtype=np.int8)
    runs = 0
    if check:
        chk = _sample(event, dists, base, check, fmu=path, st=st, ex=Execution(jobs=1, progress=False),
                      sampler="random", seed=seed + 7919, replicates=1, starts=starts)
        vals, labels = chk.samples, chk.labels
        pred = predict(vals)
        ok = labels >= 0
        total, agree = int(ok.sum()), int((pred[ok] == labels[ok]).sum())
        periods += chk.periods
        runs = chk.runs
        if agree < total:
            raise NotApplicable(f"the boundary method's check disagrees with {total - agree} of {total} simulated "
                                "samples (another attractor, or the start region matters)")
    what = (f"exact: the CDF of {names[0]} over the region the period-1 orbit's bifurcations bound" if len(names) == 1
            else f"the densities of {names[0]} and {names[1]} integrated over the region the period-1 orbit's curves "
                 f"bound (quadrature error {err:.2g})")
    return Probability(str(event), p, (max(0.0, p - err), min(1.0, p + err)), runs, periods, "boundary", what,
                       int((labels < 0).sum()), (p, p), names, vals, labels, cuts, sens, (agree, total))
