#!/usr/bin/env python3
"""Runs every Rust test of the workspace (release) in one schedule on a machine of few cores.

`cargo test` runs the test binaries one after another, each with its own threads. On two cores
that leaves cores idle: the CLI's binary spends much of its time waiting on real-time walks of
`gaitmix launch` (the kill tests) and then on one long test (JVRC-1 from its published URDF,
which starts late, its name sorting after the others), while the patterns binary's sweeps,
which could use those cores, wait for their turn.

Here the same binaries run in two lanes:
- the front lane, at normal priority: the CLI's binary in two processes, the long tests of
  LONG in one and every other test in the other, so that the long ones start at once;
- the back lane, at the lowest CPU priority (nice 19), beside it: every other test binary, one
  after another, then the doc tests. It takes the cycles the front lane leaves, so the real-time
  walks keep their deadlines as when they ran alone.

Each process writes to target/test-logs/NAME.log; a line per process says how it ended, and the
output of any that failed is printed whole. The exit status is 1 if any failed.

And beside both, each `--beside NAME AFTER COMMAND` (`bash -c COMMAND`, nice 19) as soon as
the processes it names in AFTER (comma-separated labels, `-` for none) have passed: the Python
wheel at once, the Python tests once the wheel and the test whose outputs they read are done.
A process whose AFTER failed is not run, and counts as failed.

Usage: python3 scripts/run_tests.py [--test-threads N] [--beside NAME AFTER COMMAND]...
(from the repository's root)
"""

import argparse
import json
import os
import re
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
LOGS = ROOT / "target" / "test-logs"
CARGO = ["cargo", "test", "--workspace", "--release", "--locked"]

# The front lane's binary (package, test target) and its tests that take longest, by name
# filter; each filter both selects its tests in one process and is skipped in the other, so a
# renamed test still runs (in the other process).
FRONT = ("gaitmix", "it")
LONG = ["published::jvrc1_from_its_published_urdf_builds_verifies_and_walks_in_rapier"]
# The back lane's binaries that take longest, first (the others after them in build order).
BACK_FIRST = [("gaitmix-patterns", "it"), ("gaitmix-sim", "it")]


def test_binaries():
    """Builds every test target and returns (package, target, executable, package folder)."""
    out = subprocess.run(
        CARGO + ["--no-run", "--message-format=json-render-diagnostics"],
        cwd=ROOT,
        stdout=subprocess.PIPE,
        check=False,
    )
    if out.returncode != 0:
        sys.exit(out.returncode)
    found = []
    for line in out.stdout.decode().splitlines():
        try:
            m = json.loads(line)
        except json.JSONDecodeError:
            continue
        if m.get("reason") != "compiler-artifact" or not m.get("executable"):
            continue
        if not m["profile"]["test"]:
            continue
        pkg = m["package_id"]
        # "path+file:///...#name@version" or "registry...#name@version"
        name = pkg.rsplit("#", 1)[-1].split("@")[0]
        found.append((name, m["target"]["name"], m["executable"], str(Path(m["manifest_path"]).parent)))
    return found


class Job:
    """One test process: its command, folder, log and, once started, its process."""

    def __init__(self, label, cmd, cwd, nice):
        self.label, self.cmd, self.cwd, self.nice = label, cmd, cwd, nice
        self.log = LOGS / f"{label}.log"
        self.proc = None
        self.t0 = None
        self.seconds = None
        self.cpu = None
        self.after = []
        self.why_not = None
        # A process that must run at least one test (a filter that matches nothing passes).
        self.min_passed = 0

    def start(self):
        env = dict(os.environ, CARGO_MANIFEST_DIR=self.cwd)
        self.t0 = time.monotonic()
        self.fh = open(self.log, "wb")
        # A session of its own: Ctrl-C stops the whole process group (a shell's children too).
        self.proc = subprocess.Popen(
            self.cmd,
            cwd=self.cwd,
            env=env,
            stdout=self.fh,
            stderr=subprocess.STDOUT,
            preexec_fn=(lambda: os.nice(self.nice)) if self.nice else None,
            start_new_session=True,
        )

    def poll(self):
        if self.proc is None or self.seconds is not None:
            return self.seconds is not None
        # wait4 rather than poll: the process's CPU time (its children's included) with its status
        pid, status, usage = os.wait4(self.proc.pid, os.WNOHANG)
        if pid == 0:
            return False
        self.proc.returncode = os.waitstatus_to_exitcode(status)
        self.seconds = time.monotonic() - self.t0
        self.cpu = usage.ru_utime + usage.ru_stime
        self.fh.close()
        return True

    def ok(self):
        if self.proc is None or self.proc.returncode != 0:
            return False
        return self.min_passed == 0 or self.passed() >= self.min_passed

    def passed(self):
        return self.totals().get("passed", 0) if self.log.exists() else 0

    def summary(self):
        if self.proc is None:
            return f"{self.label}: NOT RUN ({self.why_not})"
        totals = self.totals()
        status = "ok" if self.ok() else f"FAILED (exit status {self.proc.returncode})"
        if self.proc.returncode == 0 and not self.ok():
            status = f"FAILED ({totals.get('passed', 0)} passed, at least {self.min_passed} expected)"
        counts = ", ".join(f"{totals.get(k, 0)} {k}" for k in ("passed", "failed", "ignored"))
        return f"{self.label}: {status}, {counts} ({self.seconds:.0f} s, {self.cpu:.0f} s of CPU)"

    def totals(self):
        # "test result: ok. 5 passed; 0 failed; ..." once per binary (the doc tests: per crate);
        # pytest's last line, "67 passed, 1 skipped in 69.34s"
        text = self.log.read_text(errors="replace")
        totals = {}
        for line in text.splitlines():
            if line.startswith("test result:"):
                for part in line.split(";"):
                    words = part.split()
                    if len(words) >= 2 and words[-2].isdigit():
                        totals[words[-1]] = totals.get(words[-1], 0) + int(words[-2])
            elif re.match(r"^=*\s*\d+ (passed|failed)", line) and " in " in line:
                for n, what in re.findall(r"(\d+) (passed|failed|skipped)", line):
                    key = "ignored" if what == "skipped" else what
                    totals[key] = totals.get(key, 0) + int(n)
        return totals


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--test-threads", type=int, default=4, help="threads of each test process (4)")
    ap.add_argument(
        "--beside",
        nargs=3,
        action="append",
        default=[],
        metavar=("NAME", "AFTER", "COMMAND"),
        help="a shell command beside the lanes, once the processes AFTER names have passed",
    )
    args = ap.parse_args()
    LOGS.mkdir(parents=True, exist_ok=True)
    for old in LOGS.glob("*.log"):
        old.unlink()
    t0 = time.monotonic()
    print("==> building the tests", flush=True)
    bins = test_binaries()
    print(f"    {len(bins)} test binaries built in {time.monotonic() - t0:.0f} s", flush=True)
    threads = f"--test-threads={args.test_threads}"

    front, back = [], []
    for name, target, exe, cwd in bins:
        label = f"{name}-{target}"
        if (name, target) == FRONT:
            skips = [a for f in LONG for a in ("--skip", f)]
            for i, f in enumerate(LONG):
                # --exact, and one test must run: a renamed test fails here instead of passing
                # with none (it would then run in the other process, beside what waits for it).
                j = Job(f"{label}-long{i}", [exe, f, "--exact", "--test-threads=1"], cwd, 0)
                j.min_passed = 1
                front.append(j)
            front.append(Job(label, [exe, *skips, f"--test-threads={max(args.test_threads - len(LONG), 1)}"], cwd, 0))
        else:
            back.append(Job(label, [exe, threads], cwd, 19))
    back.sort(key=lambda j: next((i for i, b in enumerate(BACK_FIRST) if j.label == "-".join(b)), len(BACK_FIRST)))
    # The doc tests last in the back lane (they compile each example first). The whole
    # workspace, the Python bindings' crate too (it has none): without it the features of the
    # build resolve otherwise (numpy asks matrixmultiply for complex matrices) and a fresh
    # clone builds nalgebra, parry and rapier a second time (213 s of CPU measured, against the
    # ~20 s its rlib, pyo3 and numpy cost here).
    back.append(Job("doc-tests", CARGO + ["--doc", "--", threads], str(ROOT), 19))
    side = []
    for name, after, command in args.beside:
        j = Job(name, ["bash", "-c", command], str(ROOT), 19)
        j.after = [a for a in after.split(",") if a and a != "-"]
        side.append(j)
    # A side job waits only on the lanes' processes and the side jobs named before it: no cycle.
    labels = {j.label for j in front + back}
    for j in side:
        if j.label in labels:
            sys.exit(f"--beside {j.label}: a test process or another --beside has that name")
        unknown = [a for a in j.after if a not in labels]
        if unknown:
            sys.exit(f"--beside {j.label}: no test process or earlier --beside named {', '.join(unknown)}")
        labels.add(j.label)

    t_run = time.monotonic()
    print(
        f"==> running: {len(front)} processes in front, {len(back)} behind at nice 19, {len(side)} beside",
        flush=True,
    )
    for j in front:
        j.start()
    queue = list(back)
    waiting = list(side)
    running = []
    current = None
    done = []
    try:
        while True:
            for j in front + running:
                if j not in done and j.poll():
                    done.append(j)
                    print("    " + j.summary(), flush=True)
            running = [j for j in running if j not in done]
            if current is not None and current.poll():
                done.append(current)
                print("    " + current.summary(), flush=True)
                current = None
            if current is None and queue:
                current = queue.pop(0)
                current.start()
            by_label = {j.label: j for j in done}
            for j in list(waiting):
                failed_before = [a for a in j.after if a in by_label and not by_label[a].ok()]
                if failed_before:
                    j.why_not = f"{', '.join(failed_before)} failed"
                    waiting.remove(j)
                    done.append(j)
                    print("    " + j.summary(), flush=True)
                elif all(a in by_label for a in j.after):
                    waiting.remove(j)
                    j.start()
                    running.append(j)
            if current is None and not queue and not waiting and not running and all(j.poll() for j in front):
                break
            time.sleep(0.2)
    except KeyboardInterrupt:
        for j in front + back + side:
            if j.proc is not None and j.seconds is None:
                try:
                    os.killpg(j.proc.pid, 15)
                except ProcessLookupError:
                    pass
        raise
    failed = [j for j in done if not j.ok()]
    for j in failed:
        if j.proc is None:
            continue
        print(f"\n==> {j.label} failed; its output ({j.log.relative_to(ROOT)}):\n", flush=True)
        sys.stdout.write(j.log.read_text(errors="replace"))
    cpu = sum(j.cpu for j in done if j.cpu is not None)
    print(
        f"==> {len(done) - len(failed)} of {len(done)} test processes passed in {time.monotonic() - t0:.0f} s"
        f" ({time.monotonic() - t_run:.0f} s running them, {cpu:.0f} s of CPU)"
    )
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
