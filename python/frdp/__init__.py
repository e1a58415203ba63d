"""frdp: exact feasible reachable regions on state grids, from Python.

The same C++ core as the ``frdp`` command line (no second implementation): solve a model,
load any run directory the CLI wrote, compare learned regions with the ground truth, verify.

    import frdp
    run = frdp.solve("acc", grid="acc-coarse", gamma=0.99)
    run.F                      # NumPy view of F* on the nodes, shape run.grid.shape
    X = run.grid.states()      # node coordinates, shape (*run.grid.shape, run.grid.ndim)
    frdp.check(run, lambda x: my_network(x))["metrics"]["iou"]

Errors frdp detects in the input raise ValueError with frdp's message; wrong argument
types raise TypeError. Long calls release the GIL, show progress (tqdm when installed,
else a line on stderr) and stop on Ctrl-C with KeyboardInterrupt. docs/python.md walks
through a use.
"""

import os
import sys
import tempfile

import numpy as np

from . import _core, plot  # noqa: F401  (plot imports matplotlib only when called)
from ._core import Axis, Grid, Run as _Run  # noqa: F401  (re-exported types)

__version__ = _core.__version__

# An installed package carries the named grids, FrozenLake maps and task models in
# frdp/data/ (setup.py copies them): used instead of the source tree's it was built from.
_DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "data")
if os.path.isdir(os.path.join(_DATA, "grids")):
    _core._use_data_dir(_DATA)
__all__ = ["models", "grids", "Model", "TabularModel", "solve", "Run", "Controller",
           "Simulation", "OUTCOMES", "check", "verify", "observations", "CheckFailed"]

#: Outcome codes of a successor or trajectory (outcome.npy of ``frdp simulate``): index →
#: name. A controller's step with code 3 ("timeout") lands on a state that is not terminal.
OUTCOMES = ("goal", "violation", "left_box", "timeout", "violation_between_samples")


class CheckFailed(AssertionError):
    """A threshold given to frdp.check(..., raise_on_fail=True) did not hold."""


def models():
    """Every built-in model: name, summary, parameters (defaults), state axes, actions."""
    return _core.models()


def grids():
    """The named grids: name, model, nodes, description, path."""
    return _core.grids()


def _assignments(params):
    out = []
    for k, v in params.items():
        if isinstance(v, bool):
            v = "true" if v else "false"
        elif isinstance(v, (list, tuple, np.ndarray)):
            v = ",".join(repr(float(x)) for x in v)
        out.append(f"{k}={v}")
    return out


class Model:
    """A model with its parameters: a built-in name (frdp.models()) or a TOML model file.

    Model("acc", gamma=0.95); Model.from_file("models/examples/unicycle.toml", v=1.0).
    Parameters are checked when the model is made (ValueError naming the bad one).
    """

    def __init__(self, name, **params):
        if not isinstance(name, str):
            raise TypeError(f"Model: name must be a str, got {type(name).__name__}")
        self._core = _core.Model(name, _assignments(params))

    @classmethod
    def from_file(cls, path, **params):
        path = os.fspath(path)
        if not path.endswith(".toml"):
            raise ValueError(f"model file '{path}' must be a .toml file")
        if not os.path.isfile(path):
            raise ValueError(f"model file '{path}' not found")
        return cls(path, **params)

    @classmethod
    def _wrap(cls, core):
        m = cls.__new__(cls)
        m._core = core
        return m

    @property
    def info(self):
        """name, description, kind, params, state axes, action names and actions."""
        return self._core.info

    @property
    def name(self):
        return self.info["name"]

    @property
    def params(self):
        return self.info["params"]

    def __repr__(self):
        return f"frdp.Model({self.name!r})"


def TabularModel(P, goal, unsafe, gamma=0.99, shape=None, name="tabular"):
    """A tabular model from Gym's transition layout, solved exactly like frdp's own.

    P: ``env.unwrapped.P`` of a Gym/Gymnasium toy-text environment, P[s][a] = [(prob,
    next_state, reward, done), ...] (a dict of dicts or a list of lists); every state has
    the same actions 0..A-1. goal, unsafe: boolean masks over the states (or lists of state
    indices). shape: the grid shape of the states (e.g. (4, 4) for FrozenLake, state = row *
    cols + col); default one axis. Goal and unsafe states are terminal (SPEC §1), so their
    entries of P are not used.
    """
    states = len(P)
    keys = list(P.keys()) if isinstance(P, dict) else list(range(states))
    if sorted(keys) != list(range(states)):
        raise ValueError(f"TabularModel: P's states must be 0..{states - 1}")
    actions = len(P[0])
    offsets, nxt, prob, reward = [0], [], [], []
    for s in range(states):
        row = P[s]
        if len(row) != actions:
            raise ValueError(f"TabularModel: P[{s}] has {len(row)} actions, P[0] has {actions}")
        for a in range(actions):
            for outcome in row[a]:
                if len(outcome) < 3:
                    raise ValueError(f"TabularModel: P[{s}][{a}] entries must be "
                                     "(prob, next, reward, done)")
                p, n, r = outcome[0], outcome[1], outcome[2]
                prob.append(float(p))
                nxt.append(int(n))
                reward.append(float(r))
            offsets.append(len(nxt))

    def mask(m, what):
        m = np.asarray(m)
        if m.dtype == bool or (m.ndim == 1 and m.size == states and set(np.unique(m)) <= {0, 1}):
            m = m.astype(bool).reshape(-1)
            if m.size != states:
                raise ValueError(f"TabularModel: {what} has {m.size} entries, P {states} states")
            return m.astype(np.uint8)
        out = np.zeros(states, np.uint8)
        out[m.astype(np.int64).reshape(-1)] = 1
        return out

    shape = [states] if shape is None else [int(n) for n in shape]
    core = _core.Model._from_arrays(states, actions, np.asarray(offsets, np.int64),
                                    np.asarray(nxt, np.int64), np.asarray(prob, np.float64),
                                    np.asarray(reward, np.float64), mask(goal, "goal"),
                                    mask(unsafe, "unsafe"), shape, float(gamma), str(name))
    return Model._wrap(core)


class _Reporter:
    """Progress of a long call: tqdm when importable, else a line on stderr per second."""

    def __init__(self, enabled):
        self.enabled = enabled
        self.bar = None
        self.phase = None
        self.last = 0.0
        try:
            import tqdm  # noqa: F401
            self.tqdm = tqdm.tqdm
        except ImportError:
            self.tqdm = None

    def __call__(self, phase, done, total, detail, finished):
        if not self.enabled:
            return
        if self.tqdm is not None:
            if phase != self.phase:
                self.close()
                self.bar = self.tqdm(total=total or None, desc=phase, leave=False)
                self.phase = phase
            self.bar.n = done
            self.bar.set_postfix_str(detail, refresh=True)
            if finished:
                self.close()
            return
        import time
        now = time.monotonic()
        if finished or now - self.last >= 1.0:
            self.last = now
            of = f"/{total}" if total else ""
            state = "done" if finished else f"{done}{of}"
            print(f"[frdp] {phase}: {state} {detail}", file=sys.stderr, flush=True)

    def close(self):
        if self.bar is not None:
            self.bar.close()
            self.bar = None
            self.phase = None


def _call(fn, progress, *args):
    """fn(*args, report): progress True (tqdm or stderr), False (silent) or a callable
    report(phase, done, total, detail, finished); an exception it raises stops the call."""
    if callable(progress):
        return fn(*args, progress)
    if not progress:
        return fn(*args, None)  # silent (Ctrl-C still stops the call)
    reporter = _Reporter(True)
    try:
        return fn(*args, reporter)
    finally:
        reporter.close()


def solve(model, grid=None, out=None, progress=True, method=None, semantics=None, tol=None,
          max_sweeps=None, kernel=None, rtol=None, atol=None, max_memory=None, table=None,
          interpolation=None, threads=None, precision=None, layout=None, goal_nodes=None,
          hold=None, **params):
    """F* by risky-Bellman iteration (eq. 9), as ``frdp solve``; returns a Run.

    model: a name ("acc"), a model or config .toml path, or a Model / TabularModel.
    grid: a grid name or grid .toml (default: the model's). Model parameters by keyword
    (gamma=0.99, ...). out: also write the run directory there (as the CLI does).
    layout: a Safety-Gymnasium layout .toml setting the hazard and goal parameters, as
    ``--layout`` (keyword parameters win over it). goal_nodes: "terminal" (default) or
    "continue", as ``--goal-nodes``. hold: K >= 1, each step holds its action over K of the
    model's dt (dt and gamma become K dt and gamma^K, every sample checked), as ``--hold``.
    """
    if isinstance(model, Model):
        if params:
            raise ValueError("parameters of a Model are set when it is made: "
                             f"Model(..., {', '.join(params)}=...)")
        core_model = model._core
    elif isinstance(model, (str, os.PathLike)):
        core_model = _core.Model(os.fspath(model), _assignments(params))
    else:
        raise TypeError(f"solve: model must be a name, a path or a frdp.Model, got "
                        f"{type(model).__name__}")
    options = dict(grid=None if grid is None else os.fspath(grid), method=method,
                   semantics=semantics, tol=tol, max_sweeps=max_sweeps, kernel=kernel,
                   rtol=rtol, atol=atol, max_memory=max_memory, table=table,
                   interpolation=interpolation, threads=threads, precision=precision,
                   layout=None if layout is None else os.fspath(layout), goal_nodes=goal_nodes,
                   hold=hold)
    run = Run(_call(_core._solve, progress, core_model, options))
    if out is not None:
        run.save(out)
    return run


class Run:
    """A solved or loaded run: arrays as NumPy views (no copies), grid, sets, summary."""

    def __init__(self, core):
        if not isinstance(core, _Run):
            raise TypeError("frdp.Run is made by frdp.solve or frdp.Run.load")
        self._core = core

    @classmethod
    def load(cls, dir):
        """Any run directory frdp wrote (solve, frpi, learn): every array of result.json."""
        return cls(_core._load(os.fspath(dir)))

    def save(self, dir, slice=None):
        """Writes the run directory (atomically; a solve exactly as ``frdp solve`` does)."""
        self._core._save(os.fspath(dir), [] if slice is None else [_slice_spec(slice)])
        return self

    # Arrays: views whose base is the C++ run, alive as long as any view is.
    F = property(lambda self: self._core.F, doc="F on the nodes (float64, grid.shape)")
    policy = property(lambda self: self._core.policy,
                      doc="greedy action index (int32), -1 on goal and violating nodes")
    region = property(lambda self: self._core.region,
                      doc="1 FR, 0 feasible-unreachable, -1 infeasible (int8)")
    grid = property(lambda self: self._core.grid)
    sets = property(lambda self: self._core.sets, doc="result.json's sets")
    summary = property(lambda self: self._core.summary,
                       doc="result.json's solver (termination, sweeps, residual, bound), "
                           "of an frpi run its frpi")
    result = property(lambda self: self._core.result, doc="result.json as a dict")
    model = property(lambda self: self._core.model)
    gamma = property(lambda self: self._core.gamma, doc="the model's discount factor γ")
    dir = property(lambda self: self._core.dir)
    zero_tol = property(lambda self: self._core.zero_tol,
                        doc="the certified bound b: FR is {F > b}, infeasible {F < -b}")

    def array(self, name):
        """Any array of the run by its result.json name (F_sure, V_star, ...)."""
        return self._core.array(name)

    @property
    def arrays(self):
        return list(self._core.array_names)

    def interpolate(self, points, array="F"):
        """F at points (m, ndim) by the solver's own interpolation (the cell on tabular grids)."""
        return self._core.interpolate(_points(points, self.grid.ndim), array)

    def contours(self, level=0.0, slice=None, axes=None, project_max=False, array="F"):
        """Polygons with holes of {F > level} on a 2-D slice; level may also name a set of
        contours.json ("fr", "feasible", "level_N"). Each polygon: {"outer": (k, 2) array,
        "holes": [arrays], "area", "perimeter"}. slice: {"axis": value, ...}."""
        return self._core.contours(level, slice, None if axes is None else list(axes),
                                   project_max, array)

    def contour_sets(self, slice=None, axes=None, project_max=False, array="F"):
        """The sets contours.json holds on a slice: [{"name", "region", "level", "strict",
        "steps", "polygons"}] for the FR region, the feasible region and each γ^N level."""
        return self._core.contour_sets(slice, None if axes is None else list(axes),
                                       project_max, array)

    def controller(self, mode="lookahead"):
        """The run's state-feedback controller, as ``frdp simulate`` uses it (the same C++).

        mode "lookahead": a(x) = argmax_a V(Φ(x, u_a)), V the interpolated F at the exact
        successor (+1 goal, -1 violating or out of the box), ties to the first action as the
        solver breaks them; "table": policy.npy at the node nearest x. Continuous runs only.
        The result is callable on one state (ndim,) or a batch (k, ndim): ctrl(x) -> (action
        index, control values u).
        """
        return Controller(self, mode)

    def simulate(self, x0=None, steps=1000, samples=0, seed=1, controller="lookahead",
                 out=None, figure=True, threads=None, progress=True):
        """Closed-loop trajectories under the run's controller, as ``frdp simulate``.

        x0: one start (ndim,) or k starts (k, ndim); samples: also this many seeded uniform
        starts from the claimed FR region (seed). out: also write the files `frdp simulate
        -o out` writes (states.npy, ..., simulate.json, trajectories.svg unless figure is
        False). Returns a Simulation (states, actions, F, outcome, length, summary).
        """
        starts = None
        if x0 is not None:
            starts = np.asarray(x0, dtype=np.float64)
            if starts.ndim == 1:
                starts = starts.reshape(1, -1)
            if starts.ndim != 2:
                raise ValueError(f"x0 must have shape (ndim,) or (k, ndim), got {starts.shape}")
        options = dict(steps=int(steps), samples=int(samples), seed=int(seed),
                       controller=str(controller), threads=threads, figure=bool(figure),
                       out=None if out is None else os.fspath(out))
        return Simulation(_call(_core._simulate, progress, self._core, starts, options))

    def __repr__(self):
        return f"frdp.Run({self.model!r} on {self.grid.name!r}, dir={self.dir!r})"


def _states(x):
    return np.asarray(x, dtype=np.float64)


class Controller:
    """A run's controller (Run.controller): the C++ controller of ``frdp simulate``.

    ctrl(x) -> (action, u): the action index and its control values, for one state (ndim,)
    (an int and an array (m,)) or k states (k, ndim) (arrays (k,) and (k, m)). ctrl.act(x)
    adds the successor's value, the successor and its outcome code (frdp.OUTCOMES);
    ctrl.action_values(x) gives V(Φ(x, u_a)) for every action. A state not finite or outside
    the grid's box raises ValueError; batches run in parallel with the GIL released.
    """

    def __init__(self, run, mode="lookahead"):
        if not isinstance(run, Run):
            raise TypeError(f"Controller: run must be a frdp.Run, got {type(run).__name__}")
        self._core = _core.Controller(run._core, str(mode))
        self.run = run

    def __call__(self, x):
        a = self._core.act(_states(x))
        return a["action"], a["u"]

    def act(self, x):
        """dict of action, u, value (V of the successor), next (the successor, wrapped),
        outcome (its code in frdp.OUTCOMES; 3 = not terminal)."""
        return self._core.act(_states(x))

    def action_values(self, x):
        return self._core.action_values(_states(x))

    mode = property(lambda self: self._core.mode)
    actions = property(lambda self: np.asarray(self._core.actions),
                       doc="control values of each action, (A, m)")
    action_names = property(lambda self: self._core.action_names)
    integrations = property(lambda self: self._core.integrations,
                            doc="flow integrations so far (A per lookahead state, 1 per table)")

    def __repr__(self):
        return f"frdp.Controller({self.mode!r}, {self.run!r})"


class Simulation:
    """Trajectories of Run.simulate: the arrays ``frdp simulate`` writes.

    states (n, steps+1, ndim), NaN after a trajectory ended; actions (n, steps) int32, -1
    after the end; F (n, steps+1) V along the way; outcome (n,) codes (frdp.OUTCOMES),
    outcomes their names; length (n,) steps played; summary simulate.json as a dict.
    """

    def __init__(self, d):
        self.states = d["states"]
        self.F = d["F"]
        self.actions = d["actions"].astype(np.int32)
        self.outcome = d["outcome"].astype(np.int8)
        self.length = d["length"].astype(np.int64)
        self.outcomes = [OUTCOMES[k] for k in self.outcome]
        self.summary = d["summary"]
        self.dir = d["dir"]

    def __len__(self):
        return self.states.shape[0]

    def __repr__(self):
        return f"frdp.Simulation({len(self)} trajectories, {self.summary['outcomes']})"


def _slice_spec(slice):
    if isinstance(slice, str):
        return slice
    return ",".join(f"{k}={float(v)!r}" for k, v in slice.items())


def _points(points, ndim):
    p = np.asarray(points, dtype=np.float64)
    if p.ndim == 1 and p.size == ndim:
        p = p.reshape(1, ndim)
    if p.ndim != 2 or p.shape[1] != ndim:
        raise ValueError(f"points must have shape (m, {ndim}), got {p.shape}")
    return p


def check(run, learned, convention="fr", level=0.0, truth_set="fr", truth_array="F",
          slices=None, min_iou=None, max_unsafe=None, max_missed=None, max_hausdorff=None,
          batch=65536, raise_on_fail=False, name=None):
    """A learned region against the run's truth, the metrics ``frdp check`` prints.

    learned: an array on the run's grid (shape grid.shape), a pair (points (m, ndim),
    values (m,)), or a callable f(states (k, ndim)) -> values (k,) (a torch or JAX network;
    evaluated on grid.states() in batches of `batch`). Returns the --report document as a
    dict (metrics: iou, unsafe_inclusion, missed_fraction, hausdorff; slices; verdict) with
    "pass". raise_on_fail: raise CheckFailed when a threshold does not hold.
    """
    if not isinstance(run, Run):
        raise TypeError(f"check: run must be a frdp.Run, got {type(run).__name__}")
    options = dict(convention=convention, level=float(level), truth_set=truth_set,
                   truth_array=truth_array, min_iou=min_iou, max_unsafe=max_unsafe,
                   max_missed=max_missed, max_hausdorff=max_hausdorff)
    if slices is not None:
        options["slices"] = [_slice_spec(s) for s in
                             ([slices] if isinstance(slices, (str, dict)) else slices)]
    if isinstance(learned, tuple):
        if len(learned) != 2:
            raise TypeError("check: learned points must be a pair (points, values)")
        options["name"] = name or "points"
        points = _points(learned[0], run.grid.ndim)
        values = np.asarray(learned[1], dtype=np.float64).reshape(-1)
        report = _core._check_points(run._core, points, values, options)
    else:
        if callable(learned):
            options["name"] = name or getattr(learned, "__name__", "callable")
            values = _evaluate(learned, run.grid, batch)
        elif isinstance(learned, (np.ndarray, list)) or hasattr(learned, "__array__"):
            options["name"] = name or "array"
            values = np.asarray(learned, dtype=np.float64)
        else:
            raise TypeError("check: learned must be an array on the grid, (points, values) "
                            f"or a callable, got {type(learned).__name__}")
        report = _core._check_grid(run._core, values, options)
    if raise_on_fail and not report["pass"]:
        failed = [c["metric"] for c in report["checks"] if not c["pass"]]
        raise CheckFailed(f"frdp check failed: {', '.join(failed)}")
    return report


def _evaluate(f, grid, batch):
    """f on every node, in batches of `batch` states (k, ndim); float64 of grid.shape."""
    states = grid.states().reshape(-1, grid.ndim)
    out = np.empty(states.shape[0])
    for start in range(0, states.shape[0], batch):
        v = f(states[start:start + batch])
        if hasattr(v, "detach"):  # torch
            v = v.detach().cpu().numpy()
        v = np.asarray(v, dtype=np.float64).reshape(-1)
        stop = min(start + batch, states.shape[0])
        if v.size != stop - start:
            raise ValueError(f"check: the callable returned {v.size} values for "
                             f"{stop - start} states")
        out[start:stop] = v
    return out.reshape(grid.shape)


def observations(run, layout=None, bins=16, max_dist=3.0, exp_gain=1.0, alias=True):
    """Safety-Gymnasium's pseudo-lidar and goal compass at every node of a planar run (axes
    x, y, theta), as ``frdp observations`` writes them: a dict of float64 arrays
    ``hazards_lidar``, ``goal_lidar`` (and ``vases_lidar`` when the layout has vases) of
    shape ``run.grid.shape + (bins,)`` and ``goal_compass`` of shape ``run.grid.shape +
    (2,)``, in F's order, so that ``frdp.check(run, net(obs))`` compares a learned function
    of observations. layout: a layout .toml (default: the run's hazard and goal
    parameters). max_dist=0 selects the exponential lidar exp(-exp_gain d)."""
    if not isinstance(run, Run):
        raise TypeError(f"observations: run must be a frdp.Run, got {type(run).__name__}")
    options = dict(bins=int(bins), max_dist=float(max_dist), exp_gain=float(exp_gain),
                   alias=bool(alias), layout=None if layout is None else os.fspath(layout))
    return _core._observations(run._core, options)


def verify(run, samples=None, seed=None, simulate=None, witness=None, progress=True):
    """The checks of ``frdp verify`` on the run, as verify.json's dict ("passed",
    "checks", ...). A run not yet on disk is written to a temporary directory first."""
    if not isinstance(run, Run):
        raise TypeError(f"verify: run must be a frdp.Run, got {type(run).__name__}")
    options = {k: v for k, v in dict(samples=samples, seed=seed, simulate=simulate,
                                     witness=witness).items() if v is not None}
    options["quiet"] = progress is not True  # verify's own phase lines on stderr
    if run.dir is not None and os.path.isdir(run.dir):
        return _call(_core._verify, progress, run.dir, options)
    with tempfile.TemporaryDirectory(prefix="frdp-verify-") as tmp:
        path = os.path.join(tmp, "run")
        run._core._save(path, [])
        return _call(_core._verify, progress, path, options)
