#!/usr/bin/env python3
"""Runs the hostile-input corpus tests/hostile/ (scripts/make-hostile-corpus.py) against armctl:
every scenario through run, check, compare and tune --evals 2, every run directory through plot,
each in a fresh working directory with a time limit (and, outside sanitizer builds, a memory
limit). For each it asserts: exit code 1, 2 or 3 (4 is an internal error, a signal is a crash,
the time limit a hang); for exit 2 the message names the input; no sanitizer report; nothing
written outside the output directory; no injected command ran (no file PWNED anywhere).
Usage: scripts/hostile.py [ARMCTL]  (default build/armctl, or $ARMCTL). Exit 1 on any failure."""
import concurrent.futures
import json
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time

here = os.path.dirname(os.path.abspath(__file__))
corpus = os.path.normpath(os.path.join(here, "..", "tests", "hostile"))
armctl = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.environ.get("ARMCTL", os.path.join(here, "..", "build", "armctl")))
TIME_LIMIT_S = float(os.environ.get("HOSTILE_TIME_LIMIT_S", "60"))
MEMORY_LIMIT = 2 * 1024 ** 3  # bytes of address space; not with ASan (it maps terabytes of shadow)
sanitized = subprocess.run(["sh", "-c", "nm -C '%s' 2>/dev/null | grep -q __asan_init || ldd '%s' | grep -q libasan" % (armctl, armctl)]).returncode == 0
SANITIZER_MARKS = ("AddressSanitizer", "LeakSanitizer", "runtime error:", "UndefinedBehaviorSanitizer")


def limit_memory():
    if not sanitized:
        resource.setrlimit(resource.RLIMIT_AS, (MEMORY_LIMIT, MEMORY_LIMIT))


def may_succeed():
    out = {}
    with open(os.path.join(corpus, "may-succeed.txt")) as f:
        for line in f:
            if line.strip() and not line.startswith("#"):
                name, *cmds = line.split()
                out[name] = set(cmds)
    return out


ALLOWED_ZERO = may_succeed()


def jobs():
    base = os.path.join(corpus, "base.yaml")
    out = []
    for f in sorted(os.listdir(os.path.join(corpus, "scenarios"))):
        s = os.path.join(corpus, "scenarios", f)
        out.append((f, "run", ["run", s, "--out", "OUT", "--quiet"], [s]))
        out.append((f, "check", ["check", s, "--quiet"], [s]))
        out.append((f, "compare", ["compare", s, base, "--out", "OUT", "--quiet"], [s, base]))
        out.append((f, "tune", ["tune", s, "--evals", "2", "--threads", "1", "--quiet", "--out", "OUT"], [s]))
        out.append((f, "tune-each", ["compare", "--tune-each", "SPEC", "--threads", "1", "--quiet", "--out", "OUT"], [s, base]))
        if f.startswith("name-"):  # the default output directory comes from the name
            out.append((f, "run-default-out", ["run", s, "--quiet"], [s]))
    for f in sorted(os.listdir(os.path.join(corpus, "tune-each"))):
        s = os.path.join(corpus, "tune-each", f)
        out.append((f, "tune-each-spec", ["compare", "--tune-each", s, "--threads", "1", "--quiet", "--out", "OUT"], [s]))
    for d in sorted(os.listdir(os.path.join(corpus, "rundirs"))):
        r = os.path.join(corpus, "rundirs", d)
        out.append((d, "plot", ["plot", r, "--out", "OUT"], [r]))
        out.append((d, "plot-compare", ["plot", "--compare", r, r, "--out", "OUT", "--scripts-only"], [r]))
    return out


def one(job):
    name, cmd, args, inputs = job
    work = tempfile.mkdtemp(prefix="armctl-hostile-")
    cwd = os.path.join(work, "a", "b")  # names with ../ would land in work/a or work
    os.makedirs(cwd)
    out = os.path.join(cwd, "out")
    spec_dir = None
    if "SPEC" in args:  # a tune-each spec comparing the scenario with the base, outside `work`
        spec_dir = tempfile.mkdtemp(prefix="armctl-hostile-spec-")
        spec = os.path.join(spec_dir, "spec.yaml")
        with open(spec, "w") as f:
            f.write("tuning: {optimizer: {evals: 2, samples: 2, starts: 1, local_evals: 1}}\n"
                    "controllers:\n")
            for s in inputs:
                f.write("  - scenario: %s\n    free: {Kp: {shared: true, min: 1, max: 1000}}\n" % json.dumps(s))
        args = [spec if a == "SPEC" else a for a in args]
        inputs = inputs + [spec]
    argv = [armctl] + [out if a == "OUT" else a for a in args]
    env = dict(os.environ, ARMCTL_CACHE_DIR="off", HOME=os.path.join(cwd, "home"))
    env["ASAN_OPTIONS"] = "halt_on_error=1:detect_leaks=1:hard_rss_limit_mb=2048:exitcode=86"
    env["UBSAN_OPTIONS"] = "halt_on_error=1:print_stacktrace=1:exitcode=86"
    problems = []
    start = time.monotonic()
    try:
        p = subprocess.run(argv, cwd=cwd, env=env, stdin=subprocess.DEVNULL, capture_output=True,
                           timeout=TIME_LIMIT_S, preexec_fn=limit_memory)
        code, err = p.returncode, (p.stdout + p.stderr).decode(errors="replace")
    except subprocess.TimeoutExpired as e:
        code, err = None, ((e.stdout or b"") + (e.stderr or b"")).decode(errors="replace")
        problems.append("hang: over the %g s time limit" % TIME_LIMIT_S)
    wall = time.monotonic() - start
    if code is not None:
        if code < 0:
            problems.append("crash: signal %d" % -code)
        elif code == 86 or any(m in err for m in SANITIZER_MARKS):
            problems.append("sanitizer report")
        elif code not in (1, 2, 3) and not (code == 0 and cmd in ALLOWED_ZERO.get(name, ())):
            problems.append("exit %d (expected 1, 2 or 3)" % code)
        if code == 2 and not any(i in err or os.path.basename(i) in err for i in inputs):
            problems.append("the message does not name the input")
    for dirpath, dirnames, filenames in os.walk(work):
        for f in filenames + [d for d in dirnames if os.path.islink(os.path.join(dirpath, d))]:
            p = os.path.join(dirpath, f)
            if "PWNED" in f:
                problems.append("an injected command ran: " + p)
            elif not (p.startswith(out + os.sep) or p.startswith(os.path.join(cwd, "runs") + os.sep)):
                problems.append("wrote outside the output directory: " + os.path.relpath(p, work))
    if os.path.exists(os.path.join(corpus, "PWNED")) or os.path.exists("/tmp/armctl-hostile-escape"):
        problems.append("wrote into the corpus or /tmp")
    shutil.rmtree(work, ignore_errors=True)
    if spec_dir:
        shutil.rmtree(spec_dir, ignore_errors=True)
    return name, cmd, code, wall, problems, err


def main():
    if not os.access(armctl, os.X_OK):
        print("hostile: no armctl at " + armctl, file=sys.stderr)
        return 1
    todo = jobs()
    start = time.monotonic()
    failed = 0
    slowest = []
    with concurrent.futures.ThreadPoolExecutor(max_workers=os.cpu_count() or 2) as pool:
        for name, cmd, code, wall, problems, err in pool.map(one, todo):
            slowest.append((wall, name, cmd))
            if problems:
                failed += 1
                tail = "\n      ".join(err.strip().splitlines()[-6:])
                print("FAIL %s %s (exit %s, %.1f s): %s\n      %s" % (cmd, name, code, wall, "; ".join(problems), tail))
    slowest.sort(reverse=True)
    print("hostile: %d runs over %d inputs in %.1f s (%s), %d failed; slowest: %s" % (
        len(todo), len({j[0] for j in todo}), time.monotonic() - start,
        "sanitized armctl" if sanitized else "memory limit 2 GB", failed,
        ", ".join("%s %s %.1f s" % (c, n, w) for w, n, c in slowest[:3])))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
