"""armctl: adaptive output-feedback tracking control of robot manipulators with bounded torque.

Python bindings of the armctl C++ library. The workflow is the command line's:

    import armctl
    sc = armctl.load_scenario("scenarios/paper.yaml", overrides=["simulation.duration=5"])
    res = armctl.run(sc)              # NumPy arrays and metrics
    res.metrics["joints"][0]["max_abs_e_after"]
    report = armctl.check(sc)         # admissibility (16)-(19), as `armctl check`
    spec = armctl.load_scenario("scenarios/paper-tune.yaml")   # a scenario with a tuning section
    out = armctl.tune(spec, budget_s=60, seed=1)   # as `armctl tune`

    c = armctl.Controller(sc)         # the real-time controller, for your own loop
    c.reset(0.0, q0)
    tau = c.step(t, q)

Bad input raises armctl.InputError (a ValueError) whose message names the file and the key.
"""

from ._core import (  # noqa: F401
    Controller,
    InputError,
    NumericalFailure,
    Scenario,
    STATUS_HELD_ARGUMENT,
    STATUS_HELD_NONFINITE_INPUT,
    STATUS_HELD_NONFINITE_OUTPUT,
    STATUS_HELD_NOT_RESET,
    STATUS_HELD_TIME,
    STATUS_LATE_PERIOD,
    STATUS_SATURATED,
    __version__,
)
from . import _core

__all__ = [
    "Controller", "InputError", "NumericalFailure", "Result", "Scenario",
    "check", "load_log", "load_scenario", "run", "tune", "__version__",
]


def load_log(run_dir):
    """The log of a run directory written by `armctl run`, as a dict: column name -> 1-D float64
    NumPy array, in log order (t, q1.., qd1.., e1.., tau1.., tau_cmd1.., signals, qdot1.., qd_dot1..).

    Reads log.npy with its column names (log.columns.json) when the run wrote them
    (output.log_format npy or both), else log.csv; the two hold the same doubles bit for bit.
    Directly with NumPy: np.load(run_dir + "/log.npy") is the (rows, columns) array.
    """
    import json
    import os

    import numpy as np

    npy = os.path.join(str(run_dir), "log.npy")
    if os.path.isfile(npy):
        with open(os.path.join(str(run_dir), "log.columns.json")) as f:
            columns = json.load(f)["columns"]
        data = np.load(npy)
    else:
        path = os.path.join(str(run_dir), "log.csv")
        with open(path) as f:
            columns = f.readline().strip().split(",")
        data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    if data.shape[1] != len(columns):
        raise ValueError(f"{run_dir}: {data.shape[1]} columns of data but {len(columns)} names")
    return {c: data[:, k] for k, c in enumerate(columns)}


def load_scenario(path, overrides=()):
    """Read and validate a scenario file.

    path       the scenario (YAML), see docs/scenario.md
    overrides  "key.path=value" strings applied before validation, as `armctl run --set`,
               e.g. ["controller.Kp=[50,20]", "simulation.mode=sampled"]

    Returns an armctl.Scenario. Raises armctl.InputError naming the file and the key.
    """
    sc = _core.load_scenario(str(path), list(overrides))
    sc._source = (str(path), list(overrides))  # tune() reruns the CLI's workflow on the same input
    return sc


class Result:
    """The outcome of armctl.run: the log as NumPy arrays and the metrics.

    t (N,), q, qd, e, tau (applied), tau_cmd (commanded) as (N, n) arrays; signals: dict of the
    controller's logged blocks, e.g. signals["theta_hat"] (N, r), signals["vartheta"] (N, n);
    qdot, qd_dot: the true and the desired joint velocity (N, n), simulation ground truth the
    controller never sees; columns: the log.csv column names; metrics: dict as in summary.json; status: "ok" or
    "diverged" (message says why); wall_s: in-process run time in s.
    """

    def __init__(self, fields):
        self.t = fields["t"]
        self.q = fields["q"]
        self.qd = fields["qd"]
        self.e = fields["e"]
        self.tau = fields["tau"]
        self.tau_cmd = fields["tau_cmd"]
        self.signals = fields["signals"]
        self.qdot = fields["qdot"]
        self.qd_dot = fields["qd_dot"]
        self.columns = fields["columns"]
        self.metrics = fields["metrics"]
        self.status = fields["status"]
        self.message = fields["message"]
        self.wall_s = fields["wall_s"]

    def to_dict(self):
        """One 1-D array per log.csv column (t, q1.., qd1.., e1.., tau1.., tau_cmd1.., signals, qdot1.., qd_dot1..),
        shaped for pandas.DataFrame(result.to_dict())."""
        blocks = [self.t[:, None], self.q, self.qd, self.e, self.tau, self.tau_cmd]
        blocks += [self.signals[name] for name in self.signals]
        blocks += [self.qdot, self.qd_dot]
        out, k = {}, 0
        for b in blocks:
            for j in range(b.shape[1]):
                out[self.columns[k]] = b[:, j]
                k += 1
        return out

    def __repr__(self):
        return f"<armctl.Result {len(self.t)} rows, status {self.status}>"


def run(scenario):
    """Simulate a scenario (as `armctl run`, without writing files) and measure it.

    Releases the GIL while it computes. A diverged run is not an exception: the result has
    status "diverged" and the log up to then. Returns an armctl.Result. Ctrl-C stops the
    simulation at its next control sample or solver step and raises KeyboardInterrupt (no
    result is returned).
    """
    return Result(_core._run(scenario))


def check(scenario):
    """The admissibility report of a scenario, as `armctl check --json`: a dict with
    "constants", "trajectory", "derived", "conditions", plus "all_pass" (bool) and "table"
    (the terminal table). Releases the GIL while it computes; Ctrl-C stops it and raises
    KeyboardInterrupt."""
    return _core._check(scenario)


def tune(scenario, budget_s=None, evals=None, seed=None, robust=None, out=None, threads=0,
         resume=False):
    """Tune the scenario's free controller parameters (its `tuning` section), as `armctl tune`.

    budget_s  wall-clock budget in s (alone: evaluations unlimited)
    evals     number of trials (default tuning.optimizer.evals)
    seed      seed of the search; results do not depend on `threads`
    robust    score on the worst of N perturbed arms
    out       output directory for tuned.yaml and tune.json (default runs/<name>-tune)
    threads   worker threads, 0 = all cores
    resume    continue the search journaled in out/trials.jsonl (as `armctl tune --resume`): its
              trials are replayed, not rerun; the journal must come from the same scenario,
              overrides, seed and robust setting (else InputError naming the differing key)

    Returns a dict: feasible, verdict, summary, evaluations, wall_s, stop, out, json (tune.json).
    Releases the GIL; Ctrl-C stops the search cleanly (files of the best design so far are
    written) and then raises KeyboardInterrupt.
    """
    path, overrides = scenario._source
    return _core._tune(path, overrides, budget_s=budget_s, evals=evals, seed=seed, robust=robust,
                       out=None if out is None else str(out), threads=threads, resume=resume)
