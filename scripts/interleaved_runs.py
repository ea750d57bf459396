"""Whole-process timing of `armctl run`, shared by scripts/time-panda-run.sh and
scripts/time-run-warning.sh: interleaved runs of one or two armctl binaries (so load changes hit
both alike), wall time and CPU time (user + sys of the child, from wait4), medians."""
import os
import statistics
import subprocess
import time


def timed(cmd, env=None):
    """Runs cmd, returns (wall s, CPU s of the child)."""
    t0 = time.monotonic()
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
    _, _, ru = os.wait4(p.pid, 0)
    return time.monotonic() - t0, ru.ru_utime + ru.ru_stime


def binaries(ref):
    """("this", ./build/armctl), plus ("ref", REF) when a second binary is given."""
    return [("this", "./build/armctl")] + ([("ref", ref)] if ref else [])


def interleaved(scen, bins, n, out, cache=None, warm_up=True, extra=()):
    """n rounds of `armctl run scen [extra...]`, each binary once per round, into out/<name>;
    with cache(name) the ARMCTL_CACHE_DIR of that binary. A warm-up run of each first (the
    admissibility cache and the page cache). Returns {name: (walls, cpus)}."""
    env = lambda k: dict(os.environ, ARMCTL_CACHE_DIR=cache(k)) if cache else None
    cmd = lambda k, b: [b, "run", scen, "--quiet", "--out", f"{out}/{k}", *extra]
    if warm_up:
        for k, b in bins:
            timed(cmd(k, b), env(k))
    res = {k: ([], []) for k, _ in bins}
    for _ in range(n):
        for k, b in bins:
            w, c = timed(cmd(k, b), env(k))
            res[k][0].append(w)
            res[k][1].append(c)
    return res


def medians(res):
    """'  this wall W s, CPU C s; ...' for each binary."""
    return "".join(f"  {k} wall {statistics.median(w):.3f} s, CPU {statistics.median(c):.3f} s;"
                   for k, (w, c) in res.items())
