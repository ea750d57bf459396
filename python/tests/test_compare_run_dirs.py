"""scripts/compare-run-dirs.py, which checks that two builds' run directories differ only where
intended, on logs of either format: a log.csv against a log.npy of the same run passes, one changed
bit of one logged double fails, and so does a changed summary. Needs the armctl binary and NumPy."""
import json
import shutil
import subprocess
import sys

import numpy as np


def run(binary, source, out, *extra):
    scenario = str(source / "scenarios" / "paper-zero-error.yaml")
    r = subprocess.run([binary, "run", scenario, "--out", str(out), "--quiet",
                        "--set", "simulation.duration=1", *extra], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr


def compare(source, old, new):
    script = str(source / "scripts" / "compare-run-dirs.py")
    return subprocess.run([sys.executable, script, str(old), str(new)], capture_output=True, text=True)


# Bug caught: a run written as log.npy counted as missing or as different from the same run written
# as log.csv (the format is not a result), including the summary's echo of output.log_format.
def test_csv_and_npy_of_one_run_compare_equal(binary, source, tmp_path):
    run(binary, source, tmp_path / "csv" / "z")
    run(binary, source, tmp_path / "npy" / "z", "--log-format", "npy")
    run(binary, source, tmp_path / "both" / "z", "--log-format", "both")
    for a, b in [("csv", "npy"), ("npy", "csv"), ("csv", "both"), ("npy", "both")]:
        r = compare(source, tmp_path / a, tmp_path / b)
        assert r.returncode == 0 and "z: ok" in r.stdout, (a, b, r.stdout, r.stderr)


# Bug caught: the npy comparison reading values with a tolerance, skipping rows, or comparing only
# the first column; a changed summary passing because the log passed.
def test_one_changed_bit_or_summary_fails(binary, source, tmp_path):
    run(binary, source, tmp_path / "csv" / "z")
    run(binary, source, tmp_path / "npy" / "z", "--log-format", "npy")
    shutil.copytree(tmp_path / "npy", tmp_path / "bit")
    a = np.load(tmp_path / "bit" / "z" / "log.npy")
    a[700, 4] = np.nextafter(a[700, 4], np.inf)
    np.save(tmp_path / "bit" / "z" / "log.npy", a)
    r = compare(source, tmp_path / "csv", tmp_path / "bit")
    assert r.returncode == 1 and "data row 701 (log.csv line 702)" in r.stdout, r.stdout
    shutil.copytree(tmp_path / "npy", tmp_path / "sum")
    path = tmp_path / "sum" / "z" / "summary.json"
    s = json.load(open(path))
    s["metrics"]["joints"][0] = {k: (v + 1 if isinstance(v, float) else v)
                                 for k, v in s["metrics"]["joints"][0].items()}
    json.dump(s, open(path, "w"))
    r = compare(source, tmp_path / "csv", tmp_path / "sum")
    assert r.returncode == 1 and "summary.json differs" in r.stdout, r.stdout
