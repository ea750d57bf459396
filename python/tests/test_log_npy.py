"""The NumPy log of `armctl run` (output.log_format npy | both): NumPy loads log.npy as written, with
the same doubles as log.csv bit for bit; armctl.load_log reads either format; a bad format is an
exit-2 error naming the key; a run stopped by Ctrl-C or refused leaves no log.npy or temporary.
Needs the armctl binary and NumPy."""
import json
import os
import signal
import subprocess
import time

import numpy as np

from armctl import load_log


def run(binary, source, out, *extra):
    scenario = str(source / "scenarios" / "paper-zero-error.yaml")
    return subprocess.run([binary, "run", scenario, "--out", str(out), "--quiet",
                           "--set", "simulation.duration=2", *extra],
                          capture_output=True, text=True)


# Bug caught: a header NumPy refuses or misreads (shape, dtype, order), rows shifted by a header
# whose length changed, or a value that differs from log.csv's in any bit (both formats come from
# the same rows, and log.csv holds the shortest decimal that reads back to each double).
def test_npy_equals_csv_bit_for_bit(binary, source, tmp_path):
    r = run(binary, source, tmp_path / "both", "--log-format", "both",
            "--set", "simulation.mode=sampled")
    assert r.returncode == 0, r.stderr
    a = np.load(tmp_path / "both" / "log.npy")
    with open(tmp_path / "both" / "log.csv") as f:
        header = f.readline().strip().split(",")
    c = np.loadtxt(tmp_path / "both" / "log.csv", delimiter=",", skiprows=1)  # exact: Python float
    assert a.dtype == np.dtype("<f8") and a.flags["C_CONTIGUOUS"]
    assert a.shape == c.shape and a.shape[0] > 1000
    assert np.array_equal(a.view(np.uint64), c.view(np.uint64))
    assert json.load(open(tmp_path / "both" / "log.columns.json"))["columns"] == header
    manifest = json.load(open(tmp_path / "both" / "manifest.json"))["files"]
    assert set(manifest) == {"log.csv", "log.npy", "log.columns.json", "summary.json"}
    assert manifest["log.npy"]["bytes"] == os.path.getsize(tmp_path / "both" / "log.npy")


# Bug caught: load_log reading the columns under the wrong names, or the npy and csv paths giving
# different arrays; a run directory switched from csv to npy keeping the old log.csv (it would be
# read in place of the new log, or fail the manifest check).
def test_load_log_reads_either_format(binary, source, tmp_path):
    assert run(binary, source, tmp_path / "csv").returncode == 0
    assert run(binary, source, tmp_path / "npy", "--log-format", "npy").returncode == 0
    assert not (tmp_path / "npy" / "log.csv").exists()
    a, b = load_log(tmp_path / "csv"), load_log(tmp_path / "npy")
    assert list(a) == list(b) and list(a)[:3] == ["t", "q1", "q2"]
    for k in a:
        assert np.array_equal(a[k], b[k]), k
    assert run(binary, source, tmp_path / "csv", "--log-format", "npy").returncode == 0
    assert sorted(os.listdir(tmp_path / "csv")) == sorted(os.listdir(tmp_path / "npy"))
    # plot reads the npy-only directory (the manifest lists log.npy and its columns)
    r = subprocess.run([binary, "plot", str(tmp_path / "csv"), "--out", str(tmp_path / "fig"),
                        "--scripts-only"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr


# Bug caught: a misspelt format silently writing log.csv only, or an error that does not say which
# key and which values are allowed.
def test_bad_log_format_is_exit_2_naming_the_key(binary, source, tmp_path):
    for extra in (["--log-format", "parquet"], ["--set", "output.log_format=NPY"]):
        r = run(binary, source, tmp_path / "bad", *extra)
        assert r.returncode == 2, r.stderr
        assert "output.log_format" in r.stderr and "csv, npy, both" in r.stderr, r.stderr
    assert not (tmp_path / "bad").exists() or not any(
        f.startswith("log") or f.startswith(".tmp") for f in os.listdir(tmp_path / "bad"))


# Bug caught: Ctrl-C during a run leaving a half-written log.npy, its columns file or a temporary
# behind (the run is long enough to be interrupted while it writes).
def test_ctrl_c_leaves_no_npy(binary, source, tmp_path):
    out = tmp_path / "cut"
    scenario = str(source / "scenarios" / "paper-zero-error.yaml")
    p = subprocess.Popen([binary, "run", scenario, "--out", str(out), "--log-format", "both",
                          "--set", "simulation.mode=sampled", "--set", "simulation.duration=600"],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline and not (
            out.exists() and any(f.startswith(".tmp") for f in os.listdir(out))):
        time.sleep(0.01)
    assert out.exists() and any(f.startswith(".tmp") for f in os.listdir(out)), "never streamed"
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=60)
    assert p.returncode == 1, err
    assert [f for f in os.listdir(out) if f != ".armctl.lock"] == [], os.listdir(out)


# Bug caught: a run that stops early keeping the announced row count in log.npy's header (NumPy
# would refuse the file: too short for its shape), or a manifest hash of the header before the
# true count was written (armctl plot would refuse the directory as mixed).
def test_diverged_run_has_its_true_row_count(binary, source, tmp_path):
    out = tmp_path / "div"
    r = subprocess.run([binary, "run", str(source / "scenarios" / "paper.yaml"), "--out", str(out),
                        "--quiet", "--log-format", "both", "--set", "simulation.max_qdot=0.01"],
                       capture_output=True, text=True)
    assert r.returncode == 3, r.stderr  # diverged
    summary = json.load(open(out / "summary.json"))
    assert summary["status"] == "diverged"
    a = np.load(out / "log.npy")
    c = np.loadtxt(out / "log.csv", delimiter=",", skiprows=1, ndmin=2)
    assert a.shape == c.shape and a.shape[0] == summary["stats"]["rows"]
    assert np.array_equal(a.view(np.uint64), c.view(np.uint64))
    r = subprocess.run([binary, "plot", str(out), "--out", str(tmp_path / "fig"), "--scripts-only"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
