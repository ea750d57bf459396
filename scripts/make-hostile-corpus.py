#!/usr/bin/env python3
"""Writes the hostile-input corpus tests/hostile/ (scripts/hostile.py runs it): scenario files
under scenarios/ and run directories under rundirs/, each an input a careless or malicious
colleague could hand over. Every input must end in exit 1, 2 or 3 (never 0 unless its name starts
with ok-, never 4, never a crash), within the time and memory limits, with the file named in the
message and nothing written outside the output directory. Re-run after changing it; the output is
committed so the corpus is reviewable and fixed."""
import json
import os
import shutil
import sys

root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "hostile")
sc_dir = os.path.join(root, "scenarios")
rd_dir = os.path.join(root, "rundirs")
te_dir = os.path.join(root, "tune-each")

# A quick base scenario (0.05 s simulated) with a tiny tuning section, so that every command
# (run, check, compare, tune --evals 2) finishes in well under a second when the input is good.
BASE = """name: hostile-base
robot: {type: two_link_planar, m: [10, 5], l: [1, 1], lc: [0.5, 0.5], I: [0.8333333333333334, 0.4166666666666667], g: 9.81}
trajectory: {type: cosine, offset_deg: [-90, -90], amplitude_deg: [52.5, 52.5], omega: [1.26, 1.26]}
controller:
  type: bounded_adaptive_ofb
  Kp: [240, 240]
  Kv: [10, 10]
  A: [10, 10]
  B: [10, 10]
  Gamma: [1.2, 3.36, 7.44, 19.33, 2.42]
  sigma: 6620
  xi: 0.04
limits: {tau_max: [150, 35]}
initial: {q_deg: [-90, -90]}
simulation: {mode: continuous, duration: 0.05, log_dt: 0.01, rtol: 1.0e-6, atol: 1.0e-8, settle_after: 0.01, settle_band: 0.001, max_steps: 200000}
tuning:
  free:
    Kp: {shared: true, min: 1, max: 1000}
  optimizer: {evals: 2, samples: 2, starts: 1, local_evals: 1}
"""


def sub(old, new, text=BASE):
    assert old in text, old
    return text.replace(old, new, 1)


cases = {}
# --- silent misreadings: duplicates, documents, keys ---
cases["dup-key"] = sub("  sigma: 6620\n", "  sigma: 6620\n  sigma: 1\n")
cases["dup-section"] = BASE + "controller: {type: pd_gravity}\n"
cases["dup-top-name"] = BASE + "name: other\n"
cases["two-documents"] = BASE + "---\nname: second\n"
cases["empty-second-document"] = BASE + "---\n"
cases["list-key"] = BASE + "? [a, b]\n: 1\n"
cases["map-key"] = BASE + "? {a: 1}\n: 1\n"
cases["unknown-key"] = BASE + "simulaton: {duration: 1}\n"
cases["unknown-nested-key"] = sub("  xi: 0.04\n", "  xi: 0.04\n  sigmaa: 3\n")
# --- names that would become paths or gnuplot commands ---
for tag, name in [("traversal", "../../escaped"), ("absolute", "/tmp/armctl-hostile-escape"),
                  ("dot", "."), ("dotdot", ".."), ("hidden", ".hidden"), ("slash", "a/b"),
                  ("backslash", "'a\\\\b'"), ("newline", '"a\\nb"'), ("nul", '"a\\0b"'),
                  ("gnuplot", "\"x'\\nsystem \\\"touch PWNED\\\"\\n#\""), ("quote", "\"it's\""),
                  ("dash", "-rf"), ("empty", "''"), ("long", "a" * 300), ("list", "[1, 2]"),
                  ("map", "{a: 1}"), ("space", "'a b'"), ("backquote", "'`touch PWNED`'")]:
    cases["name-" + tag] = sub("name: hostile-base", "name: " + name)
# --- integers that do not fit ---
for tag, key, val in [("delay-u32", "sensor", "{delay_samples: 4294967295}"),
                      ("delay-neg", "sensor", "{delay_samples: -1}"),
                      ("seed-neg", "sensor", "{seed: -5}"),
                      ("seed-huge", "sensor", "{seed: 99999999999999999999999}")]:
    cases["int-" + tag] = BASE + key + ": " + val + "\n"
sim = "simulation: {mode: continuous, duration: 0.05, log_dt: 0.01, rtol: 1.0e-6, atol: 1.0e-8, settle_after: 0.01, settle_band: 0.001, max_steps: 200000}"
def simset(extra, mode="sampled"):
    if "max_steps" not in extra:
        extra = ("max_steps: 200000, " + extra).rstrip(", ")
    return sub(sim, "simulation: {mode: %s, duration: 0.05, log_dt: 0.01, settle_after: 0.01, settle_band: 0.001, %s}" % (mode, extra))
cases["int-substeps-2p32"] = simset("substeps: 4294967296")
cases["int-substeps-zero"] = simset("substeps: 0")
cases["int-substeps-float"] = simset("substeps: 1.5")
cases["int-substeps-text"] = simset("substeps: many")
cases["int-max-steps-huge"] = simset("max_steps: 1e30", "continuous")
cases["int-max-steps-zero"] = simset("max_steps: 0", "continuous")
cases["int-tune-samples-2p32"] = sub("{evals: 2, samples: 2,", "{evals: 2, samples: 4294967296,")
cases["int-tune-evals-huge"] = sub("{evals: 2,", "{evals: 1099511627776,")
cases["int-tune-starts-zero"] = sub("starts: 1,", "starts: 0,")
cases["int-robust-1e8"] = BASE + "  robust: {variations: 100000000}\n"
cases["int-robust-neg"] = BASE + "  robust: {variations: -1}\n"
# --- sizes: crash, hang, memory ---
cases["tiny-duration-and-log-dt"] = simset("", "continuous").replace("duration: 0.05, log_dt: 0.01", "duration: 1.0e-300, log_dt: 1.0e-300")
cases["duration-1e9"] = simset("", "continuous").replace("duration: 0.05", "duration: 1.0e9")
cases["log-dt-1e-12"] = simset("", "continuous").replace("log_dt: 0.01", "log_dt: 1.0e-12")
cases["rate-1e9"] = simset("rate_hz: 1.0e9")
cases["rate-1e300"] = simset("rate_hz: 1.0e300")
cases["rate-tiny"] = simset("rate_hz: 1.0e-300")
cases["rate-2e6-substeps"] = simset("rate_hz: 2.0e6, substeps: 1000")
cases["max-steps-tiny"] = simset("max_steps: 3", "continuous")
cases["sigma-1e308"] = sub("sigma: 6620", "sigma: 1.0e308")
cases["kp-1e308"] = sub("Kp: [240, 240]", "Kp: [1.0e308, 1.0e308]")
cases["kv-1e308"] = sub("Kv: [10, 10]", "Kv: [1.0e308, 1.0e308]")
cases["gamma-1e308"] = sub("Gamma: [1.2, 3.36, 7.44, 19.33, 2.42]", "Gamma: [1e308, 1e308, 1e308, 1e308, 1e308]")
cases["xi-1e308"] = sub("xi: 0.04", "xi: 1.0e308")
cases["tau-max-1e308"] = sub("tau_max: [150, 35]", "tau_max: [1.0e308, 1.0e308]")
cases["tau-max-below-gravity"] = sub("tau_max: [150, 35]", "tau_max: [1, 1]")
cases["q0-1e308"] = sub("q_deg: [-90, -90]", "q: [1.0e308, -1.0e308]")
cases["qdot0-1e308"] = sub("q_deg: [-90, -90]", "q_deg: [-90, -90], qdot: [1.0e308, 1.0e308]")
cases["mass-zero"] = sub("m: [10, 5]", "m: [0, 0]")
cases["mass-negative"] = sub("m: [10, 5]", "m: [-10, 5]")
cases["length-1e308"] = sub("l: [1, 1]", "l: [1.0e308, 1]")
cases["inertia-negative"] = sub("I: [0.8333333333333334, 0.4166666666666667]", "I: [-1, -1]")
cases["gravity-1e308"] = sub("g: 9.81", "g: 1.0e308")
cases["omega-1e308"] = sub("omega: [1.26, 1.26]", "omega: [1.0e308, 1.0e308]")
cases["amplitude-1e308"] = sub("amplitude_deg: [52.5, 52.5]", "amplitude_deg: [1.0e308, 1.0e308]")
cases["rtol-1e-300"] = sub("rtol: 1.0e-6", "rtol: 1.0e-300")
cases["atol-1e308"] = sub("atol: 1.0e-8", "atol: 1.0e308")
cases["max-qdot-tiny"] = simset("max_qdot: 1.0e-300", "continuous")
cases["noise-1e308"] = simset("") + "sensor: {noise_std: 1.0e308}\n"
cases["counts-tiny"] = simset("") + "sensor: {counts_per_rev: 1.0e-300}\n"
cases["settle-after-1e308"] = sub("settle_after: 0.01", "settle_after: 1.0e308")
cases["sensor-in-continuous"] = BASE + "sensor: {noise_std: 0.1}\n"
# --- non-finite and malformed numbers ---
for tag, v in [("nan", ".nan"), ("inf", ".inf"), ("neg-inf", "-.inf"), ("neg", "-1"), ("zero", "0"),
               ("text", "fast"), ("bool", "true"), ("hex", "0x10"), ("null", "~"), ("1e400", "1e400")]:
    cases["duration-" + tag] = sub("duration: 0.05", "duration: " + v)
cases["kp-text"] = sub("Kp: [240, 240]", "Kp: [a, b]")
cases["kp-map"] = sub("Kp: [240, 240]", "Kp: {a: 1}")
cases["kp-scalar"] = sub("Kp: [240, 240]", "Kp: 240")
cases["kp-three"] = sub("Kp: [240, 240]", "Kp: [240, 240, 240]")
cases["kp-empty"] = sub("Kp: [240, 240]", "Kp: []")
cases["kp-nested"] = sub("Kp: [240, 240]", "Kp: [[240], [240]]")
cases["kp-deg-and-rad"] = sub("q_deg: [-90, -90]", "q_deg: [-90, -90], q: [0, 0]")
# --- wrong shapes ---
cases["robot-list"] = sub("robot: {type: two_link_planar,", "robot: [type, two_link_planar,").replace("g: 9.81}", "g, 9.81]")
cases["robot-scalar"] = "name: x\nrobot: two_link_planar\n" + BASE.split("\n", 2)[2]
cases["robot-unknown-type"] = sub("type: two_link_planar", "type: seven_link")
cases["controller-unknown-type"] = sub("type: bounded_adaptive_ofb", "type: magic")
cases["trajectory-unknown-type"] = sub("type: cosine", "type: spline")
cases["integrator-unknown"] = simset("integrator: euler", "continuous")
cases["mode-unknown"] = simset("", "turbo")
cases["missing-robot"] = "\n".join(l for l in BASE.split("\n") if not l.startswith("robot:")) + "\n"
cases["missing-limits"] = "\n".join(l for l in BASE.split("\n") if not l.startswith("limits:")) + "\n"
cases["sections-null"] = "robot: ~\ntrajectory: ~\ncontroller: ~\nlimits: ~\ninitial: ~\n"
cases["top-level-list"] = "- robot\n- controller\n"
cases["top-level-scalar"] = "just a string\n"
cases["empty"] = ""
cases["only-comments"] = "# nothing here\n# at all\n"
cases["tabs"] = "robot:\n\ttype: two_link_planar\n"
cases["unterminated-quote"] = "name: \"never closed\nrobot: {}\n"
# Text yaml-cpp 0.7 loops on (found by the fuzzer): a document starting with ",", and one the
# reader refuses only because its parse in a CPU-limited child does not finish.
cases["leading-comma"] = ", 2]\n"
cases["yaml-parser-loop"] = b'""""""""""""""""""""""""\x01\xd1""""""... [1\n? [a, b]\n...\n!\xf310]\n  A6 [10, .g1%]\n \n B,:..e l: [!\xf3\n1 b]\n...\n!\xf3 [1\n ]\n  A6 [10, .g1%]\n \n """"""[1 [ [1\n? [a, b]\n...\n!\xf3 [1\n  A6 [1 [\xa01'
cases["unclosed-bracket"] = sub("Kp: [240, 240]", "Kp: [240, 240")
cases["bad-indent"] = sub("  Kv: [10, 10]", "     Kv: [10, 10]")
cases["merge-key"] = BASE + "extra: &e {a: 1}\nother:\n  <<: *e\n"
cases["anchor-self"] = "a: &a [*a]\n"
cases["undefined-alias"] = sub("sigma: 6620", "sigma: *nowhere")
cases["tag-binary"] = sub("sigma: 6620", "sigma: !!binary aGVsbG8=")
cases["tag-custom"] = sub("sigma: 6620", "sigma: !python/object 6620")
cases["tuning-free-unknown"] = sub("Kp: {shared: true, min: 1, max: 1000}", "Nope: {min: 1, max: 2}")
cases["tuning-min-above-max"] = sub("min: 1, max: 1000", "min: 1000, max: 1")
cases["tuning-free-list"] = sub("    Kp: {shared: true, min: 1, max: 1000}", "    - Kp")
# --- bombs ---
bomb = "a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n"
for i in range(1, 15):
    bomb += "a%d: &a%d [%s]\n" % (i, i, ", ".join(["*a%d" % (i - 1)] * 10))
cases["alias-bomb"] = BASE + bomb
cases["deep-lists"] = "robot: " + "[" * 5000 + "]" * 5000 + "\n"
cases["deep-maps"] = "robot:\n" + "".join("  " * (i + 1) + "k%d:\n" % i for i in range(200)) + "  " * 201 + "v\n"
cases["deep-flow-maps"] = "robot: " + "{a: " * 3000 + "1" + "}" * 3000 + "\n"
cases["long-list"] = sub("Kp: [240, 240]", "Kp: [" + ", ".join(["1"] * 30000) + "]")
cases["many-keys"] = BASE + "many:\n" + "".join("  k%d: %d\n" % (i, i) for i in range(20000))
cases["long-scalar"] = sub("name: hostile-base", "name: " + "x" * 100000)
cases["long-key"] = BASE + "k" * 100000 + ": 1\n"
cases["binary-garbage"] = bytes(range(256)) * 8
cases["invalid-utf8"] = b"name: \xff\xfe\xfd\n" + BASE.encode()[len("name: hostile-base\n"):]
cases["nul-bytes"] = b"name: x\x00y\n" + BASE.encode()
cases["utf16"] = BASE.encode("utf-16")
cases["bom-dup"] = b"\xef\xbb\xbf" + cases["dup-key"].encode()
cases["crlf-dup"] = cases["dup-section"].replace("\n", "\r\n")

# --- run directories for plot ---
def log_text(cols, rows):
    return ",".join(cols) + "\n" + "".join(",".join(r) + "\n" for r in rows)
COLS = ["t", "q1", "q2", "qd1", "qd2", "e1", "e2", "tau1", "tau2", "tau_cmd1", "tau_cmd2", "vartheta1", "vartheta2"]
ROW = ["0"] * len(COLS)
ROWS = [[str(0.01 * k)] + ROW[1:] for k in range(5)]
def summary(name="run", **extra):
    s = {"status": "ok", "metrics": {"theta_names": ["a", "b"]}, "theta_true": [1, 2],
         "settle_after": 0.01, "settle_band": 0.001,
         "scenario": {"name": name, "limits": {"tau_max": [150, 35]}}}
    s.update(extra)
    return json.dumps(s)
runs = {}
runs["header-traversal"] = {"log.csv": log_text(COLS[:-2] + ["../../escape1", "../../escape2"], ROWS)}
runs["header-quote"] = {"log.csv": log_text(COLS[:-2] + ["a'system(\"touch PWNED\")'1", "x2"], ROWS)}
runs["header-backquote"] = {"log.csv": log_text(COLS[:-2] + ["`touch PWNED`1", "x2"], ROWS)}
runs["header-space"] = {"log.csv": log_text(COLS[:-2] + ["theta hat1", "x2"], ROWS)}
runs["header-empty-name"] = {"log.csv": log_text(COLS[:-1] + [""], ROWS)}
runs["header-missing-t"] = {"log.csv": log_text(COLS[1:], [r[1:] for r in ROWS])}
runs["header-missing-q"] = {"log.csv": log_text(["t"], [["0"]])}
runs["header-out-of-order"] = {"log.csv": log_text(["t", "q1", "q2", "e1", "e2", "qd1", "qd2", "tau1", "tau2", "tau_cmd1", "tau_cmd2"], [["0"] * 11])}
runs["header-20000-columns"] = {"log.csv": log_text(COLS + ["c%d" % i for i in range(20000)], [])}
runs["header-only"] = {"log.csv": log_text(COLS, [])}
runs["empty-log"] = {"log.csv": ""}
runs["ragged-row"] = {"log.csv": log_text(COLS, ROWS + [["1", "2"]])}
runs["text-cell"] = {"log.csv": log_text(COLS, ROWS + [["x"] * len(COLS)])}
runs["cell-1e400"] = {"log.csv": log_text(COLS, ROWS + [["1e400"] + ROW[1:]])}
runs["cell-trailing"] = {"log.csv": log_text(COLS, ROWS + [["1.0abc"] + ROW[1:]])}
runs["cell-hex"] = {"log.csv": log_text(COLS, ROWS + [["0x1p3"] + ROW[1:]])}
runs["binary-log"] = {"log.csv": bytes(range(256)) * 16}
runs["truncated-log"] = {"log.csv": log_text(COLS, ROWS)[:-9]}
runs["no-log"] = {"summary.json": summary()}
runs["summary-invalid-json"] = {"log.csv": log_text(COLS, ROWS), "summary.json": "{\"status\": "}
runs["summary-tau-max-length"] = {"log.csv": log_text(COLS, ROWS), "summary.json": summary(scenario={"name": "r", "limits": {"tau_max": [1, 2, 3]}})}
runs["summary-tau-max-strings"] = {"log.csv": log_text(COLS, ROWS), "summary.json": summary(scenario={"name": "r", "limits": {"tau_max": ["a", "b"]}})}
runs["summary-theta-true-strings"] = {"log.csv": log_text(COLS, ROWS), "summary.json": summary(theta_true=["x"])}
runs["summary-deep"] = {"log.csv": log_text(COLS, ROWS), "summary.json": "[" * 100000 + "]" * 100000}
runs["manifest-incomplete"] = {"log.csv": log_text(COLS, ROWS), "summary.json": summary(),
                               "manifest.json": json.dumps({"complete": False})}
runs["manifest-mismatch"] = {"log.csv": log_text(COLS, ROWS), "summary.json": summary(),
                             "manifest.json": json.dumps({"complete": True, "version": 2, "files": {
                                 "log.csv": {"bytes": 1, "xxh64": "0"}, "summary.json": {"bytes": 1, "xxh64": "0"}}})}
runs["manifest-garbage"] = {"log.csv": log_text(COLS, ROWS), "summary.json": summary(), "manifest.json": "\x00\x01"}
runs["log-is-directory"] = {"log.csv/keep": "x"}

# `compare --tune-each SPEC` specs (scripts/hostile.py also runs every scenario above through a
# generated spec). Scenario paths are relative to tune-each/.
TE_FREE = "    free: {Kp: {shared: true, min: 1, max: 1000}}\n"
TE_OPT = "tuning: {optimizer: {evals: 2, samples: 2, starts: 1, local_evals: 1}}\n"
TE_BASE = "  - scenario: ../base.yaml\n" + TE_FREE
specs = {}
specs["ok-two"] = TE_OPT + "controllers:\n" + TE_BASE + TE_BASE
specs["controllers-map"] = TE_OPT + "controllers: {a: 1}\n"
specs["controllers-many"] = TE_OPT + "controllers:\n" + TE_BASE * 2000
specs["scenario-device"] = TE_OPT + "controllers:\n" + TE_BASE + "  - scenario: /dev/zero\n" + TE_FREE
specs["scenario-directory"] = TE_OPT + "controllers:\n" + TE_BASE + "  - scenario: ..\n" + TE_FREE
specs["scenario-missing"] = TE_OPT + "controllers:\n" + TE_BASE + "  - scenario: ../nope.yaml\n" + TE_FREE
specs["scenario-list"] = TE_OPT + "controllers:\n" + TE_BASE + "  - scenario: [a, b]\n" + TE_FREE
specs["scenario-self"] = TE_OPT + "controllers:\n" + TE_BASE + "  - scenario: scenario-self.yaml\n" + TE_FREE
specs["free-list"] = TE_OPT + "controllers:\n" + TE_BASE + "  - scenario: ../base.yaml\n    free: [1, 2]\n"
specs["free-in-shared"] = "tuning: {free: {Kp: {min: 1, max: 2}}}\ncontrollers:\n" + TE_BASE + TE_BASE
specs["budget-s"] = "tuning: {optimizer: {budget_s: 1e300}}\ncontrollers:\n" + TE_BASE + TE_BASE
specs["evals-huge"] = "tuning: {optimizer: {evals: 1099511627776}}\ncontrollers:\n" + TE_BASE + TE_BASE
specs["set-not-list"] = TE_OPT + "set: {a: 1}\ncontrollers:\n" + TE_BASE + TE_BASE
specs["set-bad-key"] = TE_OPT + "set: [robot.nope=1]\ncontrollers:\n" + TE_BASE + TE_BASE
specs["tuning-scalar"] = "tuning: 3\ncontrollers:\n" + TE_BASE + TE_BASE
specs["top-list"] = "[1, 2]\n"
specs["binary"] = bytes(range(256)) * 8

# Inputs that are hostile for some commands only, or legal but extreme (the promise there: no crash,
# hang, exit 4 or sanitizer report): exit 0 is allowed for the commands listed.
ALL = ["run", "check", "compare", "tune", "tune-each", "run-default-out"]
may_succeed = {}
for name in cases:
    if name.startswith(("tuning-", "int-tune-", "int-robust-")):
        # the tuning section only matters to tune (tune-each replaces it with its spec's)
        may_succeed[name] = ["run", "check", "compare", "tune-each"]
for name in ["atol-1e308", "counts-tiny", "gamma-1e308", "kp-1e308", "kv-1e308", "rtol-1e-300",
             "settle-after-1e308", "sigma-1e308", "tau-max-1e308", "xi-1e308", "utf16",
             "tag-custom"]:  # legal YAML and legal numbers; utf16 is valid YAML, tags are ignored
    may_succeed[name] = ALL
may_succeed["ok-two"] = ["tune-each-spec"]  # a good spec: the corpus's control case

links = {  # symbolic links: a device where a file belongs (read forever if followed blindly)
    os.path.join("scenarios", "device-zero.yaml"): "/dev/zero",
    os.path.join("scenarios", "dangling.yaml"): "does-not-exist.yaml",
    os.path.join("rundirs", "log-device", "log.csv"): "/dev/zero",
    os.path.join("rundirs", "summary-device", "summary.json"): "/dev/zero",
    os.path.join("rundirs", "manifest-device", "manifest.json"): "/dev/zero",
}


def main():
    shutil.rmtree(root, ignore_errors=True)
    os.makedirs(sc_dir)
    os.makedirs(rd_dir)
    os.makedirs(te_dir)
    for name, text in specs.items():
        with open(os.path.join(te_dir, name + ".yaml"), "wb") as f:
            f.write(text if isinstance(text, bytes) else text.encode())
    with open(os.path.join(root, "base.yaml"), "w") as f:
        f.write(BASE)
    for name, text in cases.items():
        with open(os.path.join(sc_dir, name + ".yaml"), "wb") as f:
            f.write(text if isinstance(text, bytes) else text.encode())
    with open(os.path.join(root, "may-succeed.txt"), "w") as f:
        f.write("# input  commands that may exit 0 on it (scripts/make-hostile-corpus.py says why)\n")
        for name, cmds in sorted(may_succeed.items()):
            f.write("%s.yaml %s\n" % (name, " ".join(cmds)))
    for name, files in runs.items():
        for rel, text in files.items():
            p = os.path.join(rd_dir, name, rel)
            os.makedirs(os.path.dirname(p), exist_ok=True)
            with open(p, "wb") as f:
                f.write(text if isinstance(text, bytes) else text.encode())
    for rel, target in links.items():
        p = os.path.join(root, rel)
        os.makedirs(os.path.dirname(p), exist_ok=True)
        if "summary-device" in rel or "manifest-device" in rel:
            with open(os.path.join(os.path.dirname(p), "log.csv"), "w") as f:
                f.write(log_text(COLS, ROWS))
        os.symlink(target, p)
    print("wrote %d scenarios, %d tune-each specs, %d run directories, %d links" % (
        len(cases), len(specs), len(runs), len(links)))


if __name__ == "__main__":
    sys.exit(main())
