#!/usr/bin/env python3
"""Adversarial round 3 (issue 26): hostile inputs on every face of wobble, classified.

Faces: the CLI (every subcommand of `wobble --help`, the controller keys, TOML files with
a [controller] table, output folders, signals, streams), the explorer's HTTP API
(`wobble explore --port N`, raw HTTP over a socket) and the Python package (each call in
its own interpreter). Every run has a timeout and a memory cap (`prlimit --as`); each
outcome is put in one class:

  clean       exit 0 with finite results, or exit 2 (Python: a ValueError/ParamError,
              HTTP: 4xx/503 with {"error": "…"}) with one clear line
  panic       exit 101, "panicked", a PanicException, HTTP 500 or a dead server
  hang        the timeout was reached (or the process outlived its signal by > 5 s)
  blowup      the memory cap was hit (allocation failure, SIGKILL/SIGABRT, MemoryError)
  leftover    a `.NAME.tmp-*` temporary remained after SIGINT/SIGTERM
  nan         NaN/inf printed as a result
  confusing   an error that is not one line, names nothing, is empty, or is too long;
              an HTTP error body that is not the documented JSON; OverflowError/TypeError
              without the argument's name
  accepted    an input that must be refused (NaN, garbage, a negative count) ran with exit 0

Usage:
  scripts/adversarial/round3.py --wobble target/debug/wobble [--python venv/bin/python]
                                [--faces cli,http,py] [--json results.json] [--timeout 20]

It prints the counts per face and class, then each case that was not clean. Deterministic:
the value draws come from a seeded generator, so a rerun tries the same inputs.
"""

import argparse
import collections
import glob
import json
import os
import random
import re
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time

MEM_CAP = 3 << 30  # bytes of address space per run
CLASSES = ["clean", "panic", "hang", "blowup", "leftover", "nan", "confusing", "accepted"]

# values a parser must refuse (odd=True) or may take (odd=False)
NUMBERS = [
    ("", True), ("nan", True), ("NaN", True), ("inf", True), ("-inf", True),
    ("1e309", True), ("-1e309", True), ("1,5", True), ("0x1A", True), ("٣", True),
    ("1e", True), ("++1", True), ("2.5.1", True), ("9" * 400, True), ("null", True),
    ("true", True), ("1/0", True), ("pi/0", True), ("-0", False), ("0", False),
    ("-1", False), ("1e-320", False), ("1e300", False), ("-1e300", False), (" 2", False),
    ("1e-12", False), ("1e9", False), ("1.0000001e9", False), ("3\u00a0", False),
    ("1e2\n3", True),
]
COUNTS = [
    ("", True), ("-1", True), ("1.5", True), ("18446744073709551616", True),
    ("99999999999999999999999", True), ("nan", True), ("0x10", True), ("1e3", True),
    ("0", False), ("1", False), ("4294967297", False), ("3", False), ("٣", True),
]
CHOICES = [("", True), ("Gamma", False), ("x" * 300, True), ("h\u00e4le", True), ("1", True),
           ("hale ", True)]
AXES = [
    ("P:0:90:0", True), ("P:0:90:1", False), ("P:90:0:3", False), ("P:nan:1:3", True),
    ("P:0:inf:3", True), ("P:0:1:18446744073709551616", True), ("P:0:1", True),
    ("P:0:1:3:4", True), ("Q:0:1:3", True), (":0:1:3", True), ("P:1:1:3", True),
    ("P:-1e300:1e300:3", False), ("P:0:1:100000000", False), ("P::1:3", True),
    ("tau:0:0.3:3", False), ("kernel_order:1:5:3", False), ("M_max:1:50:3", False),
    ("phi_0:0:0.1:3", False), ("tau_P:0.1:0.3:3", False), ("window:0.01:0.2:3", False),
    ("P:0:1:-3", True), ("initial.sigma:0:1:3", False), ("kernel:0:1:3", True),
]
PARAM_KEYS = [
    "h", "m", "g", "l", "kappa_deg", "a", "s_t", "c_t", "V", "P", "D", "tau", "tau_P",
    "tau_D", "kernel_order", "window", "M_max", "phi_0", "initial.sigma", "initial.phi",
    "initial.psi", "initial.X", "initial.Y", "rho", "beta", "τ", "κ", "σ", "φ",
]
CHOICE_KEYS = [("kernel", ["gamma", "window", "fixed", "GAMMA", "", "gamma;rm", "ﬁxed"]),
               ("saturation", ["hard", "smooth", "soft", "", "Hard"]),
               ("spring", ["linear", "sinh", "cubic", "", "SINH"])]

# cheap bases of every command (each a few seconds at most in the dev profile)
BASES = {
    "params": [],
    "stability": ["--case", "E.1"],
    "equilibria": ["--case", "A.1"],
    "simulate": ["--case", "E.1", "--t-end", "2"],
    "chart": ["--x", "P:0:90:5", "--y", "D:-10:35:5", "--quiet"],
    "basin": ["--case", "E.1", "--x", "V:1:3:2", "--y", "tau:0.1:0.3:2", "--horizon", "2",
              "--quiet"],
    "amplitude": ["--case", "E.4", "--vary", "P", "--from", "40", "--to", "60", "--points",
                  "3", "--min-time", "4", "--max-time", "8", "--window", "2", "--quiet"],
    "orbits": ["--case", "E.4", "--continue", "P", "--from", "40", "--to", "70",
               "--max-points", "4", "--scan", "9"],
    "hopf": ["--case", "E.4", "--param", "P", "--from", "40", "--to", "70", "--scan", "9"],
    "design": ["--speeds", "1:3:3", "--grid", "9", "--area-grid", "10"],
    "portrait": ["fig2.6", "--resolution", "20"],
    "bifurcation": ["--case", "A.1", "--vary", "V", "--from", "0.5", "--to", "5"],
    "ensemble": ["--noise", "0.1", "--runs", "10", "--t-end", "2"],
    "capabilities": [],
}
# the options of each command, with the kind of their value
OPTIONS = {
    "simulate": {"--t-end": "n", "--rtol": "n", "--atol": "n", "--method": "c",
                 "--solution": "c", "--max-steps": "k", "--settle-threshold": "n",
                 "--settle-window": "n", "--history": "c", "--samples": "k", "--format": "c"},
    "chart": {"--resolution": "k", "--format": "c", "--max-memory": "m", "--x": "a",
              "--y": "a"},
    "basin": {"--perturb": "c", "--horizon": "n", "--max-push": "n", "--coarse": "k",
              "--refine": "k", "--rtol": "n", "--atol": "n", "--method": "c",
              "--capture": "n", "--solution": "c", "--threads": "k", "--max-points": "k",
              "--max-steps": "k", "--format": "c", "--x": "a", "--y": "a"},
    "amplitude": {"--vary": "c", "--from": "n", "--to": "n", "--points": "k",
                  "--window": "n", "--min-time": "n", "--max-time": "n",
                  "--rel-change": "n", "--decay-level": "n", "--kick": "n", "--rtol": "n",
                  "--atol": "n", "--method": "c", "--solution": "c"},
    "orbits": {"--continue": "c", "--from": "n", "--to": "n", "--nodes": "k",
               "--intervals": "k", "--degree": "k", "--scan": "k", "--max-points": "k",
               "--max-step": "n", "--max-flops": "n", "--max-memory": "m"},
    "hopf": {"--param": "c", "--from": "n", "--to": "n", "--scan": "k", "--rows": "k",
             "--rows-of": "c", "--row-from": "n", "--row-to": "n"},
    "design": {"--speeds": "s", "--margin": "n", "--static-margin": "n", "--grid": "k",
               "--area-grid": "k", "--threads": "k", "--format": "c", "--x": "a",
               "--y": "a"},
    "portrait": {"--resolution": "k"},
    "bifurcation": {"--vary": "c", "--from": "n", "--to": "n"},
    "ensemble": {"--noise": "n", "--noise-tau": "n", "--runs": "k", "--t-end": "n",
                 "--seed": "k", "--dt": "n", "--scheme": "c", "--max-steps": "k",
                 "--threads": "k", "--max-memory": "m", "--x": "a", "--y": "a"},
}
SIZES = [("", True), ("0", True), ("-1G", True), ("1.5G", False), ("1K", False),
         ("16E", True), ("1e30", True), ("4GiB", False), ("nanG", True), ("infM", True),
         ("1 G", False), ("G", True)]
SPEEDS = [("1:3:3", False), ("3:1:3", False), ("-1:3:3", False), ("1:3:0", True),
          ("1:3:1", False), ("nan:3:3", True), ("1:3:18446744073709551616", True),
          ("0:0:3", True), ("1:3", True), ("1:1e300:3", False)]


def pick(rng, pool, k):
    return rng.sample(pool, min(k, len(pool)))


class Runner:
    def __init__(self, wobble, python, timeout, work):
        self.wobble = wobble
        self.python = python
        self.timeout = timeout
        self.work = work
        self.results = []

    def record(self, face, name, cls, detail=""):
        self.results.append({"face": face, "case": name, "class": cls, "detail": detail[:300]})

    # ------------------------------------------------------------------ CLI
    def run_cli(self, name, args, odd=False, stdin=None, stdout=None, stderr=None, env=None,
                cwd=None, quiet_err=False):
        cmd = ["prlimit", f"--as={MEM_CAP}", "--", self.wobble] + args
        try:
            p = subprocess.run(cmd, stdin=subprocess.DEVNULL if stdin is None else stdin,
                               stdout=stdout or subprocess.PIPE,
                               stderr=stderr or subprocess.PIPE, timeout=self.timeout,
                               cwd=cwd or self.work, env=env)
        except subprocess.TimeoutExpired:
            self.record("cli", name, "hang", f"over {self.timeout} s")
            return
        out = p.stdout.decode("utf-8", "replace") if isinstance(p.stdout, bytes) else ""
        err = p.stderr.decode("utf-8", "replace") if isinstance(p.stderr, bytes) else ""
        if quiet_err and p.returncode == 2 and not err:
            # stderr could not be written (/dev/full): exit 2 is all there is to say
            self.record("cli", name, "clean", "exit 2, stderr full")
            return
        self.record("cli", name, *classify_exit(p.returncode, out, err, odd))

    def cli_cases(self, rng):
        # 1. every parameter key × hostile values, spread over the cheap commands
        cheap = ["params", "stability", "equilibria", "simulate"]
        for i, key in enumerate(PARAM_KEYS):
            for j, (v, odd) in enumerate(pick(rng, NUMBERS, 9)):
                c = cheap[(i + j) % len(cheap)]
                base = BASES[c] if c != "equilibria" else ["--model", "rigid"]
                self.run_cli(f"{c} --set {key}={v!r}", [c] + base + ["--set", f"{key}={v}"],
                             odd)
        for key, vals in CHOICE_KEYS:
            for v in vals:
                for c in ["params", "stability"]:
                    odd = v not in ("gamma", "window", "fixed", "hard", "smooth", "linear",
                                    "sinh")
                    self.run_cli(f"{c} --set {key}={v!r}", [c, "--case", "E.1", "--set",
                                                          f"{key}={v}"], odd)
        # controller keys in combinations (the delayed skater, other models, damping)
        combos = [
            ["kernel=gamma", "kernel_order=3"], ["kernel=gamma", "kernel_order=2.5"],
            ["kernel=gamma", "kernel_order=101"], ["kernel=window", "window=0.1"],
            ["kernel=window", "window=1"], ["kernel=window"], ["window=0.1"],
            ["kernel_order=3"], ["M_max=40", "saturation=smooth"], ["saturation=smooth"],
            ["M_max=0"], ["M_max=1e-300"], ["phi_0=1.6"], ["phi_0=1.5707963"],
            ["tau_P=0.1", "tau_D=0.3"], ["tau_P=0", "tau_D=0.3"], ["tau=0", "tau_P=0.2"],
            ["tau_P=0.2", "kernel=gamma"], ["c_t=1", "M_max=40"], ["c_t=1", "kernel=gamma"],
            ["kernel=gamma", "kernel_order=100", "tau=2"], ["M_max=40", "phi_0=0.01"],
            ["kernel=window", "window=0.588", "tau=0.294"], ["kernel=fixed", "window=0.1"],
            ["tau_P=1e-12", "tau_D=1e9"], ["kernel=gamma", "kernel_order=1"],
        ]
        for k, combo in enumerate(combos):
            sets = sum((["--set", s] for s in combo), [])
            for c in ["stability", "simulate", "chart", "ensemble", "basin", "hopf",
                      "orbits", "design", "amplitude"]:
                if (k + len(c)) % 3:  # a third of the grid: each combo on three commands
                    continue
                base = BASES[c] + (["--out", self.fresh(c)] if c in ("chart", "basin")
                                   else [])
                self.run_cli(f"{c} {' '.join(combo)}", [c] + base + sets)
            self.run_cli(f"stability --model pd {' '.join(combo)}",
                         ["stability", "--model", "pd"] + sets)
        # 2. every option of every command × hostile values
        for c, opts in OPTIONS.items():
            for opt, kind in opts.items():
                pool = {"n": NUMBERS, "k": COUNTS, "c": CHOICES, "m": SIZES, "a": AXES,
                        "s": SPEEDS}[kind]
                for v, odd in pick(rng, pool, 6 if kind in "nk" else 5):
                    base = [a for a in drop_opt(BASES[c], opt)]
                    if c in ("chart", "basin", "design") and opt in ("--x", "--y"):
                        other = {"--x": "--y", "--y": "--x"}[opt]
                        base = drop_opt(base, other) + [other, "D:-10:35:3" if c == "chart"
                                                        else ("tau:0.1:0.3:2" if c == "basin"
                                                              else "s_t:40:400:3")]
                    if c == "ensemble" and opt in ("--x", "--y"):
                        other = {"--x": "--y", "--y": "--x"}[opt]
                        base = base + [other, "tau:0.1:0.3:2", "--runs", "4"]
                    if c == "design" and opt in ("--x", "--y") and not v.startswith("P"):
                        pass
                    if c == "chart" or c == "basin":
                        base = base + ["--out", self.fresh(c)]
                    self.run_cli(f"{c} {opt} {v!r}", [c] + base + [opt, v], odd)
        # 3. random combinations (the property: exit 0 finite or exit 2 one line)
        for i in range(60):
            c = rng.choice(list(OPTIONS))
            opts = OPTIONS[c]
            args = list(BASES[c])
            for opt in rng.sample(list(opts), min(3, len(opts))):
                kind = opts[opt]
                pool = {"n": NUMBERS, "k": COUNTS, "c": CHOICES, "m": SIZES, "a": AXES,
                        "s": SPEEDS}[kind]
                v, _ = rng.choice([x for x in pool if not x[1]] or pool)
                args = drop_opt(args, opt) + [opt, v]
            if c in ("chart", "basin"):
                args += ["--out", self.fresh(c)]
            self.run_cli(f"random {c} {' '.join(args)}", [c] + args)
        # 4. files: --params
        toml_cases = {
            "controller table": 'tau = 0.3\n[controller]\nkernel = "gamma"\nkernel_order = 3\n',
            "controller wrong type": 'controller = 3\n',
            "controller key outside": 'kernel = "gamma"\nkernel_order = 3\n',
            "kernel_order float": '[controller]\nkernel = "gamma"\nkernel_order = 2.5\n',
            "kernel_order string": '[controller]\nkernel = "gamma"\nkernel_order = "3"\n',
            "kernel number": '[controller]\nkernel = 3\n',
            "saturation alone": '[controller]\nsaturation = "smooth"\n',
            "controller twice": '[controller]\nM_max = 40\n[controller]\nM_max = 30\n',
            "controller nested": '[controller.inner]\nM_max = 40\n',
            "controller array": 'controller = [1, 2]\n',
            "controller unknown": '[controller]\nM_maxx = 40\n',
            "controller initial key": '[controller]\nsigma = 0.3\n',
            "initial in controller": '[initial]\nM_max = 40\n',
            "huge int": 'P = 100000000000000000000000000000\n',
            "inf": 'P = inf\n',
            "nan": 'P = nan\n',
            "date": 'P = 1979-05-27\n',
            "bool": 'P = true\n',
            "dotted controller": 'controller.M_max = 40\n',
            "phi_0 big": '[controller]\nphi_0 = 2.0\n',
            "window no kernel": '[controller]\nwindow = 0.1\n',
            "empty": '',
            "bom": '\ufeffP = 40\n',
            "nul": 'P = 40\x00\n',
            "deep": '[' + 'a.' * 200 + 'b]\nx = 1\n',
            "long key": 'k' * 5000 + ' = 1\n',
            "unicode key": 'τ = 0.3\ntau = 0.3\n',
            "tau_P only": 'tau_P = 0.1\n',
            "case key": 'case = "E.1"\n',
        }
        for name, text in toml_cases.items():
            path = os.path.join(self.work, f"p-{abs(hash(name)) % 10**8}.toml")
            with open(path, "w", encoding="utf-8") as f:
                f.write(text)
            # a string reads as --set's expressions (psi = "pi/3"); a dotted key is a table
            odd = name not in ("controller table", "empty", "bom", "tau_P only",
                               "kernel_order string", "dotted controller")
            for c in ["stability", "simulate"]:
                base = ["--t-end", "1"] if c == "simulate" else []
                self.run_cli(f"{c} --params [{name}]", [c, "--params", path] + base, odd)
        bad = os.path.join(self.work, "nonutf8.toml")
        with open(bad, "wb") as f:
            f.write(b"P = 40 # \xff\xfe\n")
        self.run_cli("params --params non-UTF-8", ["params", "--params", bad], True)
        for p in ["/proc/self/status", "/dev/stdin", self.work, "/nonexistent/x.toml",
                  "/etc/shadow-not-there", "-"]:
            self.run_cli(f"params --params {p}", ["params", "--params", p], True)
        # 5. output folders and streams
        outs = {
            "a file": self.file_at("plainfile"),
            "/dev/null": "/dev/null",
            "/proc/self": "/proc/self",
            "newline": os.path.join(self.work, "a\nb"),
            "long": os.path.join(self.work, "x" * 300),
            "deep long": os.path.join(self.work, *(["y" * 200] * 25)),
            "under a file": os.path.join(self.file_at("plain2"), "sub"),
            "foreign files": self.foreign_dir(),
            "dot": ".",
            "empty": "",
            "root": "/",
            "trailing slash": self.fresh("ts") + "/",
        }
        for name, d in outs.items():
            for c in ["chart", "simulate", "ensemble", "bifurcation", "hopf"]:
                if (len(name) + len(c)) % 2:
                    continue
                self.run_cli(f"{c} --out [{name}]", [c] + BASES[c] + ["--out", d],
                             name in ("empty",))
        # streams: stdout full, stderr full, closed stdout
        with open("/dev/full", "wb") as full:
            for c in ["capabilities", "params", "equilibria", "hopf", "bifurcation",
                      "orbits", "design"]:
                extra = ["--json"] if c not in ("params",) else ["--json"]
                self.run_cli(f"{c} --json >/dev/full", [c] + BASES[c] + extra, stdout=full)
                self.run_cli(f"{c} bad 2>/dev/full", [c, "--set", "V=zz"], stderr=full,
                             quiet_err=True)
        for c in ["capabilities", "stability", "simulate"]:
            r, w = os.pipe()
            os.close(r)
            with os.fdopen(w, "wb") as closed:
                p = subprocess.run([self.wobble, c, "--json"] + BASES[c],
                                   stdout=closed, stderr=subprocess.PIPE, timeout=self.timeout)
            err = p.stderr.decode("utf-8", "replace")
            if p.returncode == 101 or "panicked" in err:
                self.record("cli", f"{c} >closed pipe", "panic", err)
            else:
                self.record("cli", f"{c} >closed pipe", "clean")
        # 6. explore's own options
        for opt, pool in [("--port", COUNTS + [("65536", True), ("70000", True)]),
                          ("--host", [("::1", False), ("localhost", False), ("256.1.1.1", True),
                                      ("", True), ("example.invalid", True), ("0", False)]),
                          ("--workers", COUNTS)]:
            for v, odd in pool:
                args = ["explore", "--port", "0"] if opt != "--port" else ["explore"]
                self.run_explore(f"explore {opt} {v!r}", args + [opt, v], odd)
        for a in [["--markdown", "--json"], ["--json"], ["--markdown"], ["--jsonx"]]:
            self.run_cli(f"capabilities {a}", ["capabilities"] + a)
        # 7. signals during work into --out: leftovers
        long_runs = {
            "chart": ["chart", "--x", "P:0:90:400", "--y", "D:-10:35:400", "--abscissa",
                      "--quiet"],
            "basin": ["basin", "--case", "E.1", "--x", "V:1:3:40", "--y", "tau:0.1:0.3:40",
                      "--quiet"],
            "ensemble": ["ensemble", "--noise", "0.1", "--runs", "20000", "--t-end", "60"],
            "amplitude": ["amplitude", "--case", "E.4", "--vary", "P", "--from", "40",
                          "--to", "60", "--points", "200", "--quiet"],
            "design": ["design", "--x", "a:-0.2:0.2:30", "--y", "s_t:40:400:30"],
            "orbits": ["orbits", "--case", "E.4", "--continue", "P", "--from", "40",
                       "--to", "70"],
            "reproduce": ["reproduce"],
            "portrait": ["portrait", "fig2.7", "--resolution", "2000"],
            "simulate": ["simulate", "--case", "E.1", "--t-end", "100000", "--max-steps",
                         "100000000"],
        }
        for name, args in long_runs.items():
            for sig in (signal.SIGINT, signal.SIGTERM):
                self.signal_run(f"{name} --out D, {sig.name}", args, sig)

    def fresh(self, tag):
        return tempfile.mkdtemp(prefix=f"out-{tag}-", dir=self.work) + "/d"

    def file_at(self, name):
        p = os.path.join(self.work, name)
        with open(p, "w") as f:
            f.write("mine\n")
        return p

    def foreign_dir(self):
        d = tempfile.mkdtemp(prefix="foreign-", dir=self.work)
        with open(os.path.join(d, "thesis.docx"), "w") as f:
            f.write("not wobble's\n")
        return d

    def run_explore(self, name, args, odd):
        p = subprocess.Popen(["prlimit", f"--as={MEM_CAP}", "--", self.wobble] + args,
                             stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, cwd=self.work)
        try:
            out, err = p.communicate(timeout=3)
            self.record("cli", name, *classify_exit(p.returncode, out.decode("utf-8", "replace"),
                                                    err.decode("utf-8", "replace"), odd))
            return
        except subprocess.TimeoutExpired:
            pass
        # still serving: it must stop on SIGINT within the documented bound
        p.send_signal(signal.SIGINT)
        try:
            out, err = p.communicate(timeout=5)
        except subprocess.TimeoutExpired:
            p.kill()
            p.communicate()
            self.record("cli", name, "hang", "explore outlived SIGINT by 5 s")
            return
        self.record("cli", name, "accepted" if odd else "clean",
                    "served" + (" an odd value" if odd else ""))

    def signal_run(self, name, args, sig):
        parent = tempfile.mkdtemp(prefix="sig-", dir=self.work)
        out = os.path.join(parent, "D")
        p = subprocess.Popen(["prlimit", f"--as={MEM_CAP}", "--", self.wobble] + args +
                             ["--out", out], stdin=subprocess.DEVNULL,
                             stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, cwd=self.work)
        # wait for the temporary to appear (the work has begun), at most 15 s
        t0 = time.monotonic()
        while time.monotonic() - t0 < 15 and p.poll() is None:
            if glob.glob(os.path.join(parent, ".D.tmp-*")):
                break
            time.sleep(0.05)
        time.sleep(0.3)
        if p.poll() is not None:
            self.record("cli", name, "clean", f"finished before the signal (rc {p.returncode})")
            return
        p.send_signal(sig)
        try:
            _, err = p.communicate(timeout=5)
        except subprocess.TimeoutExpired:
            p.kill()
            p.communicate()
            self.record("cli", name, "hang", "outlived the signal by 5 s")
            return
        err = err.decode("utf-8", "replace")
        left = glob.glob(os.path.join(parent, ".D.tmp-*"))
        if "panicked" in err:
            self.record("cli", name, "panic", err)
        elif left:
            self.record("cli", name, "leftover", ", ".join(os.path.basename(x) for x in left))
        else:
            self.record("cli", name, "clean", f"rc {p.returncode}")

    # ----------------------------------------------------------------- HTTP
    def http_cases(self, rng):
        port = free_port()
        srv = subprocess.Popen(["prlimit", f"--as={MEM_CAP}", "--", self.wobble, "explore",
                                "--port", str(port), "--workers", "2"],
                               stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                               stderr=subprocess.PIPE, cwd=self.work)
        for _ in range(200):
            try:
                socket.create_connection(("127.0.0.1", port), timeout=0.2).close()
                break
            except OSError:
                time.sleep(0.05)
        host = f"127.0.0.1:{port}"

        def get(name, target, odd=False, method="GET", headers=None, body=b"", raw=None):
            if srv.poll() is not None:
                self.record("http", name, "panic", "server is gone")
                return
            req = raw if raw is not None else (
                f"{method} {target} HTTP/1.1\r\nHost: {host}\r\nConnection: close\r\n"
                + "".join(f"{k}: {v}\r\n" for k, v in (headers or {}).items())
                + (f"Content-Length: {len(body)}\r\n" if body else "") + "\r\n"
            ).encode("utf-8", "surrogateescape") + body
            try:
                status, text = http_raw(port, req, self.timeout)
            except socket.timeout:
                self.record("http", name, "hang", f"no answer in {self.timeout} s")
                return
            except OSError as e:
                alive = srv.poll() is None
                self.record("http", name, "clean" if alive else "panic", f"{e}")
                return
            self.record("http", name, *classify_http(status, text, odd, method))

        q = "case=E.1"
        for ep in ["/api/stability", "/api/simulate", "/api/chart", "/api/params.toml"]:
            for key in PARAM_KEYS[:20] + ["kernel", "saturation", "spring", "model", "case"]:
                for v, odd in pick(rng, NUMBERS if key not in ("kernel", "saturation",
                                                               "spring", "model", "case")
                                   else CHOICES, 2):
                    extra = "&x=P:0:90:5&y=D:-10:35:5" if ep == "/api/chart" else ""
                    extra += "&t_end=2" if ep == "/api/simulate" else ""
                    get(f"{ep} {key}={v!r}", f"{ep}?{q}&{pct(key)}={pct(v)}{extra}", odd)
        for v, odd in AXES:
            get(f"/api/chart x={v}", f"/api/chart?x={pct(v)}&y=D:-10:35:5", odd)
        for k in ["t_end", "samples", "rtol", "atol", "method", "max_steps", "solution",
                  "history"]:
            pool = NUMBERS if k in ("t_end", "rtol", "atol") else (
                COUNTS if k in ("samples", "max_steps") else CHOICES)
            for v, odd in pick(rng, pool, 4):
                get(f"/api/simulate {k}={v!r}", f"/api/simulate?case=E.1&{k}={pct(v)}", odd)
        odd_targets = [
            ("dup tau", "/api/stability?tau=0.3&tau=0.4", True),
            ("dup M_max alias", "/api/stability?M_max=30&controller.M_max=40", True),
            ("bad pct", "/api/stability?V=%ZZ", True),
            ("bad utf8", "/api/stability?V=%FF", True),
            ("empty key", "/api/stability?=3", True),
            ("no value", "/api/stability?V", True),
            ("many &", "/api/stability?" + "&" * 5000, False),
            ("1000 keys", "/api/stability?" + "&".join(f"k{i}=1" for i in range(1000)), True),
            ("traversal", "/../../etc/passwd", False),
            ("enc traversal", "/%2e%2e/%2e%2e/etc/passwd", False),
            ("assets traversal", "/assets/..%2f..%2fCargo.toml", False),
            ("unknown api", "/api/nope", False),
            ("meta with query", "/api/meta?x=1", False),
            ("chart huge", "/api/chart?x=P:0:90:100000&y=D:-10:35:100000", False),
            ("chart 4e6", "/api/chart?x=P:0:90:2000&y=D:-10:35:2000", False),
            ("simulate long", "/api/simulate?case=E.1&t_end=1e9", False),
            ("simulate kernel", "/api/simulate?case=E.1&kernel=gamma&kernel_order=100", False),
            ("chart window", "/api/chart?kernel=window&window=0.1&x=P:0:90:5&y=D:-10:35:5",
             False),
            ("chart M_max", "/api/chart?M_max=40&x=P:0:90:5&y=D:-10:35:5", False),
            ("chart x=y", "/api/chart?x=P:0:90:5&y=P:0:90:5", True),
            ("abscissa odd", "/api/chart?x=P:0:90:5&y=D:-10:35:5&abscissa=maybe", True),
            ("fragment", "/api/stability?V=3#frag", False),
            ("space", "/api/stability?V=3%20", False),
            ("plus", "/api/stability?V=+3", False),
            ("params controller", "/api/params.toml?kernel=gamma&kernel_order=4&M_max=20", False),
            ("tau_P=0", "/api/stability?tau_P=0&tau_D=0.3", False),
            ("double slash", "//api/meta", False),
            ("case garbage", "/api/stability?case=../../etc", True),
        ]
        for name, t, odd in odd_targets:
            get(name, t, odd)
        for m in ["POST", "PUT", "DELETE", "PATCH", "OPTIONS", "TRACE", "CONNECT", "FOO",
                  "HEAD"]:
            get(f"method {m}", "/api/stability?case=E.1", method=m)
        get("body 100k", "/api/stability", method="POST", body=b"x" * 100_000)
        get("host evil", "/api/meta", headers={}, raw=(
            "GET /api/meta HTTP/1.1\r\nHost: evil.example\r\nConnection: close\r\n\r\n"
        ).encode())
        get("no host", "/api/meta", raw=b"GET /api/meta HTTP/1.1\r\nConnection: close\r\n\r\n")
        get("http/1.0", "/api/meta", raw=b"GET /api/meta HTTP/1.0\r\n\r\n")
        get("absolute evil", "/", raw=(f"GET http://evil.example/api/meta HTTP/1.1\r\nHost: "
                                       f"{host}\r\nConnection: close\r\n\r\n").encode())
        get("garbage request line", "/", raw=b"\x00\x01\x02 garbage\r\n\r\n")
        get("huge header", "/", raw=(f"GET /api/meta HTTP/1.1\r\nHost: {host}\r\nX: "
                                     + "a" * 200_000 + "\r\n\r\n").encode())
        get("200 headers", "/", raw=(f"GET /api/meta HTTP/1.1\r\nHost: {host}\r\n"
                                     + "".join(f"X-{i}: 1\r\n" for i in range(200))
                                     + "Connection: close\r\n\r\n").encode())
        get("chunked junk", "/", raw=(f"POST /api/meta HTTP/1.1\r\nHost: {host}\r\n"
                                      "Transfer-Encoding: chunked\r\n\r\nZZZ\r\n").encode())
        get("long query", "/api/stability?V=" + "1" * 100_000)
        # slow clients, then Ctrl-C: must stop within a second or two
        slow = []
        for _ in range(30):
            try:
                s = socket.create_connection(("127.0.0.1", port), timeout=1)
                s.sendall(b"GET / HTTP/1.1\r\n")
                slow.append(s)
            except OSError:
                break
        get("meta with 30 slow clients", "/api/meta")
        srv.send_signal(signal.SIGINT)
        t0 = time.monotonic()
        try:
            _, err = srv.communicate(timeout=5)
            dt = time.monotonic() - t0
            err = err.decode("utf-8", "replace")
            if "panicked" in err:
                self.record("http", "SIGINT with slow clients", "panic", err)
            else:
                self.record("http", "SIGINT with slow clients", "clean", f"stopped in {dt:.2f} s")
        except subprocess.TimeoutExpired:
            srv.kill()
            srv.communicate()
            self.record("http", "SIGINT with slow clients", "hang", "outlived SIGINT by 5 s")
        for s in slow:
            s.close()

    # --------------------------------------------------------------- Python
    def py_cases(self, rng):
        calls = []
        P = "p = wobble.Params(case='E.1')\n"
        for key in ["V", "P", "D", "tau", "tau_P", "tau_D", "kernel_order", "window", "M_max",
                    "phi_0", "s_t", "c_t", "sigma"]:
            for v in ["float('nan')", "float('inf')", "'x'", "None", "[1]", "10**400",
                      "-1e300", "True", "1e-320", "complex(1, 1)", "np.float64('nan')",
                      "np.int64(3)"]:
                odd = v not in ("-1e300", "1e-320", "np.int64(3)")
                calls.append((f"Params({key}={v})", f"wobble.Params(case='E.1', {key}={v})", odd))
                if rng.random() < 0.25:
                    calls.append((f"p.{key} = {v}", P + f"p.{key} = {v}", odd))
        for key, vals in CHOICE_KEYS:
            for v in vals + [3, None]:
                odd = v not in ("gamma", "window", "fixed", "hard", "smooth", "linear", "sinh")
                calls.append((f"Params({key}={v!r})", f"wobble.Params(case='E.1', {key}={v!r})",
                              odd))
        ints = ["-1", "2**64", "2**63", "1.5", "'3'", "True", "None", "np.uint64(2**63)",
                "np.int8(-1)", "float('nan')", "0"]
        kw = {
            "simulate(p, {k}={v})": ["max_steps", "samples", "t_end", "rtol", "method",
                                     "solution", "max_memory"],
            "sweep(p, x=('P', 0, 90, 5), y=('D', -10, 35, 5), {k}={v})": [
                "resolution", "abscissa", "threads", "max_memory"],
            "basin(p, x=('V', 1, 3, 2), y=('tau', 0.1, 0.3, 2), horizon=2, {k}={v})": [
                "threads", "max_points", "coarse", "refine", "max_steps", "capture",
                "max_memory"],
            "ensemble(p, 0.1, runs=10, t_end=2, {k}={v})": [
                "threads", "seed", "max_steps", "dt", "max_memory", "scheme"],
            "fall_map(p, 0.1, x=('V', 1, 3, 2), y=('tau', 0.1, 0.3, 2), runs=4, t_end=2, {k}={v})":
                ["threads", "max_memory", "max_steps"],
            "amplitude(wobble.Params(case='E.4'), 'P', 40, 60, {k}={v}, min_time=4, max_time=8, window=2)":
                ["points", "rtol", "kick"],
            "orbits(wobble.Params(case='E.4'), 'P', 40, 70, max_points=4, scan=9, {k}={v})":
                ["nodes", "intervals", "degree", "max_flops", "max_memory", "max_step"],
            "hopf(wobble.Params(case='E.4'), 'P', 40, 70, {k}={v})": ["scan"],
            "design(p, speeds=(1, 3, 3), grid=9, area_grid=10, {k}={v})": [
                "threads", "margin"],
        }
        for tmpl, keys in kw.items():
            for k in keys:
                for v in pick(rng, ints, 5):
                    # 2**63 fits a u64 limit; 1.5 and True are numbers where a real is
                    # asked (t_end, rtol) and True is a flag's value (abscissa)
                    reals = ("t_end", "rtol", "capture", "dt", "max_flops", "max_step",
                             "margin", "kick")
                    odd = v in ("-1", "2**64", "'3'", "None", "np.int8(-1)", "float('nan')") \
                        or (v == "1.5" and k not in reals) \
                        or (v == "True" and k != "abscissa")
                    if k == "max_flops" and v == "2**64":
                        odd = False
                    calls.append((tmpl.format(k=k, v=v), P + "wobble." + tmpl.format(k=k, v=v),
                                  odd))
        for a in ["('P', 0, 90, np.uint64(2**63))", "('P', 0, 90, -1)", "('P', 0, 90)",
                  "'P:0:90:0'", "('P', float('nan'), 90, 5)", "('Q', 0, 1, 3)",
                  "('P', 0, 90, 2.0)", "None", "('kernel', 0, 1, 3)",
                  "('M_max', 1, 50, 3)"]:
            calls.append((f"sweep(x={a})", P + f"wobble.sweep(p, x={a}, y=('D', -10, 35, 5))",
                          "M_max" not in a))
        files = {"/dev/zero": True, "/nonexistent.toml": True, self.work: True,
                 "/proc/self/status": True}
        for f, odd in files.items():
            calls.append((f"from_toml({f})", f"wobble.Params.from_toml({f!r})", odd))
        fifo = os.path.join(self.work, "fifo.toml")
        if not os.path.exists(fifo):
            os.mkfifo(fifo)
        calls.append(("from_toml(FIFO)", f"wobble.Params.from_toml({fifo!r})", True))
        for text in ['"[controller]\\nkernel = 3\\n"', '"controller = 3"', '"kernel = \\"gamma\\""',
                     '"[controller]\\nkernel = \\"gamma\\"\\nkernel_order = 3\\n"']:
            path = os.path.join(self.work, f"py-{abs(hash(text)) % 10**8}.toml")
            with open(path, "w") as fh:
                fh.write(eval(text))
            calls.append((f"from_toml({text})", f"wobble.Params.from_toml({path!r})",
                          "kernel_order = 3" not in text))
        for name, code, odd in calls:
            self.run_py(name, code, odd)
        # Ctrl-C inside a progress callback: KeyboardInterrupt, promptly, nothing left
        for call in ["wobble.sweep(p, x=('P', 0, 90, 300), y=('D', -10, 35, 300), progress=cb)",
                     "wobble.basin(p, x=('V', 1, 3, 20), y=('tau', 0.1, 0.3, 20), progress=cb)",
                     "wobble.ensemble(p, 0.1, runs=20000, progress=cb)"]:
            code = (P + "import _thread\nn = [0]\n"
                    "def cb(done, total):\n    n[0] += 1\n    if n[0] == 3:\n"
                    "        _thread.interrupt_main()\n"
                    f"try:\n    {call}\n    print('NOT INTERRUPTED')\n"
                    "except KeyboardInterrupt:\n    print('interrupted')\n")
            self.run_py(f"interrupt {call[:40]}", code, False,
                        expect_out="interrupted")

    def run_py(self, name, code, odd, expect_out=None):
        prog = ("import sys, numpy as np, wobble\n"
                "try:\n" + "".join("    " + ln + "\n" for ln in code.splitlines())
                + "except (wobble.ParamError, ValueError) as e:\n"
                "    m = str(e)\n"
                "    print('REFUSED', type(e).__name__, m)\n"
                "    sys.exit(2 if ('\\n' not in m and m) else 3)\n"
                "except BaseException as e:\n"
                "    print('RAISED', type(e).__module__, type(e).__name__, str(e)[:300])\n"
                "    sys.exit(4)\n")
        cmd = ["prlimit", f"--as={MEM_CAP}", "--", self.python, "-c", prog]
        try:
            p = subprocess.run(cmd, stdin=subprocess.DEVNULL, capture_output=True,
                               timeout=self.timeout, cwd=self.work)
        except subprocess.TimeoutExpired:
            self.record("py", name, "hang", f"over {self.timeout} s")
            return
        out = p.stdout.decode("utf-8", "replace")
        err = p.stderr.decode("utf-8", "replace")
        if "panicked" in out + err or "PanicException" in out + err:
            cls = "panic"
        elif "MemoryError" in out or p.returncode in (-9, -6, 134, 137):
            cls = "blowup"
        elif expect_out is not None:
            cls = "clean" if expect_out in out and p.returncode == 0 else "hang"
        elif p.returncode == 0:
            cls = "accepted" if odd else "clean"
        elif p.returncode == 2:
            cls = "clean" if len(out) < 400 else "confusing"
        elif p.returncode == 4 and re.search(r"RAISED \S+ (TypeError|AttributeError|KeyError) ",
                                             out) and named(name, out):
            cls = "clean"  # a TypeError naming the argument is Python's own refusal
        else:
            cls = "confusing"
        self.record("py", name, cls, (out + err).strip())


def named(name, out):
    """Whether a Python refusal names the keyword or the attribute it refuses."""
    m = re.search(r"(\w+)\s*=", name)
    return bool(m and m.group(1) in out)


def drop_opt(args, opt):
    out, skip = [], False
    for a in args:
        if skip:
            skip = False
            continue
        if a == opt:
            skip = True
            continue
        out.append(a)
    return out


NAN_RE = re.compile(r"(?<![A-Za-z_])(NaN|nan|-?inf|Infinity)(?![A-Za-z_])")


def classify_exit(rc, out, err, odd):
    if rc == 101 or "panicked" in err:
        return "panic", err.strip()
    if rc in (-9, -6, 134, 137) or "memory allocation" in err:
        return "blowup", err.strip()
    if rc == 0:
        if NAN_RE.search(out) and not out.lstrip().startswith("P,"):
            m = NAN_RE.search(out)
            return "nan", out[max(0, m.start() - 80):m.end() + 40]
        return ("accepted", out[:200]) if odd else ("clean", "")
    if rc == 2:
        lines = [ln for ln in err.splitlines() if ln.strip()]
        if len(lines) != 1 or len(lines[0]) > 400 or not lines[0].startswith("error"):
            return "confusing", err.strip()
        if re.search(r"(?<!\d)\d{25,}(?![\d…])", lines[0]) or re.search(r"(Some\(|Err\(|Ok\(|\{ \w+: )", lines[0]):
            return "confusing", lines[0]
        return "clean", lines[0]
    return "confusing", f"rc {rc}: {err.strip()}"


def classify_http(status, text, odd, method):
    if status is None:
        return "confusing", "no HTTP status"
    body = text.split("\r\n\r\n", 1)[1] if "\r\n\r\n" in text else ""
    if status >= 500 and status != 503:
        return "panic", f"{status} {body[:200]}"
    if method == "HEAD":
        return "clean", str(status)
    if status == 200:
        bare = []
        try:  # bare NaN/Infinity tokens (not the word inside a string)
            json.loads(body, parse_constant=bare.append)
        except ValueError:
            pass
        if bare:
            return "nan", f"{bare[:3]} in {body[:160]}"

        return ("accepted", body[:120]) if odd else ("clean", "")
    try:
        doc = json.loads(body)
        ok = isinstance(doc, dict) and isinstance(doc.get("error"), str) and doc["error"] \
            and "\n" not in doc["error"] and len(doc["error"]) < 600
    except ValueError:
        ok = False
    return ("clean", f"{status} {body[:160]}") if ok else ("confusing", f"{status} {body[:200]}")


def http_raw(port, req, timeout):
    s = socket.create_connection(("127.0.0.1", port), timeout=timeout)
    try:
        # no half-close: hyper drops a request whose client shut its writing side
        s.sendall(req)
        chunks = []
        while True:
            b = s.recv(65536)
            if not b:
                break
            chunks.append(b)
    finally:
        s.close()
    text = b"".join(chunks).decode("utf-8", "replace")
    m = re.match(r"HTTP/1\.[01] (\d{3})", text)
    return (int(m.group(1)) if m else None), text


def pct(s):
    from urllib.parse import quote
    return quote(s, safe="")


def free_port():
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--wobble", required=True)
    ap.add_argument("--python", default=None)
    ap.add_argument("--faces", default="cli,http,py")
    ap.add_argument("--timeout", type=float, default=20)
    ap.add_argument("--json", default=None, help="write every result here")
    ap.add_argument("--seed", type=int, default=26)
    a = ap.parse_args()
    if shutil.which("prlimit") is None:
        sys.exit("round3: needs prlimit (util-linux)")
    work = tempfile.mkdtemp(prefix="wobble-round3-")
    r = Runner(os.path.abspath(a.wobble), a.python, a.timeout, work)
    faces = a.faces.split(",")
    try:
        if "cli" in faces:
            r.cli_cases(random.Random(a.seed))
        if "http" in faces:
            r.http_cases(random.Random(a.seed + 1))
        if "py" in faces and a.python:
            r.py_cases(random.Random(a.seed + 2))
    finally:
        shutil.rmtree(work, ignore_errors=True)
    counts = collections.defaultdict(collections.Counter)
    for x in r.results:
        counts[x["face"]][x["class"]] += 1
    print(f"{'face':6} {'inputs':>6} " + " ".join(f"{c:>9}" for c in CLASSES))
    for face in ["cli", "http", "py"]:
        if face in counts:
            c = counts[face]
            print(f"{face:6} {sum(c.values()):6} " + " ".join(f"{c[k]:9}" for k in CLASSES))
    tot = collections.Counter()
    for c in counts.values():
        tot.update(c)
    print(f"{'all':6} {sum(tot.values()):6} " + " ".join(f"{tot[k]:9}" for k in CLASSES))
    print()
    for x in r.results:
        if x["class"] != "clean":
            print(f"[{x['face']}:{x['class']}] {x['case']}\n    {x['detail'][:240]!r}")
    if a.json:
        with open(a.json, "w") as f:
            json.dump(r.results, f, indent=1)


if __name__ == "__main__":
    main()
