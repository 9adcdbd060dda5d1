#!/usr/bin/python3
"""Soak: a full `clrvis run` (Reacher, simulated human, 8 actors) for --minutes, every node's
resident memory sampled every --every seconds; after a warm-up (--warmup minutes) each node's
RSS must stay flat: the median of its last minute within 5% of the median of its first minute
after the warm-up. Then the run is stopped (Ctrl-C, as a user would) and the nodes' counters
(their status files) say whether any reliable sample was lost: every round's feedback taken,
no rollout asked again after a stall (`republished`), no sample slot handed on
(`reasked_states`), no actor restarted, nothing malformed; chunks the actors sent against those
the learner took (the difference is what was in flight at the stop). Not a test: it takes the
machine for --minutes; its result goes into bench/RESULTS.md.

    bench/soak_bench.py [--build build/release] [--minutes 10] [--actors 8] [--every 10]
"""
import argparse
import json
import os
import signal
import statistics
import subprocess
import sys
import tempfile
import time

from system_bench import shipped_sections  # the shipped config's sections, as text

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def node_processes(run_dir):
    """{node name: pid} of the run's processes (the launcher's argv names the folder too)."""
    nodes = {}
    for pid in os.listdir("/proc"):
        if not pid.isdigit():
            continue
        try:
            with open(f"/proc/{pid}/cmdline", "rb") as f:
                argv = f.read().split(b"\0")
        except OSError:
            continue
        argv = [a.decode(errors="replace") for a in argv if a]
        if not any(run_dir in a for a in argv) or len(argv) < 2:
            continue
        if argv[1] == "run":
            nodes["launcher"] = int(pid)
        elif argv[1] == "actor" and "--id" in argv:
            nodes[argv[argv.index("--id") + 1]] = int(pid)
        elif argv[1] in ("learner", "embedder", "labeler"):
            nodes[argv[1]] = int(pid)
    return nodes


def rss_kib(pid):
    try:
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1])
    except OSError:
        return None
    return None


def status(run_dir, node):
    try:
        with open(os.path.join(run_dir, "logs", node + ".status.json")) as f:
            return json.load(f)
    except OSError:
        return {}


def counter(report, name):
    return report.get("counters", {}).get(name)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--build", default=os.path.join(ROOT, "build/release"))
    parser.add_argument("--minutes", type=float, default=10)
    parser.add_argument("--warmup", type=float, default=2)
    parser.add_argument("--actors", type=int, default=8)
    parser.add_argument("--every", type=float, default=10)
    parser.add_argument("--keep", help="keep the run folder here instead of a temporary one")
    args = parser.parse_args()
    clrvis = os.path.join(args.build, "deploy/clrvis")
    work = args.keep or tempfile.mkdtemp(prefix="soak_bench_")
    os.makedirs(work, exist_ok=True)
    config = os.path.join(work, "soak.yaml")
    run_dir = os.path.join(work, "run")
    with open(config, "w") as f:
        f.write(shipped_sections({"env", "ppo"}))
        # rounds every 51200 steps: every topic (frames, maps, rankings, reward models) keeps
        # flowing; more rounds than the soak lasts
        f.write("learner: {feedback_interval: 51200, rounds: 1000, states_per_round: 300}\n"
                f"actors: {{count: {args.actors}, envs: 1}}\n"
                "reward_model: {initial_steps: 200}\n"
                "embedder: {min_frames: 100, encoder: {steps: 10}}\n"
                "labeler: {kind: simulated}\n")
    log = open(os.path.join(work, "launcher.log"), "w")
    run = subprocess.Popen([clrvis, "run", config, "--out", run_dir, "--status-every", "30"],
                           stdout=log, stderr=subprocess.STDOUT)
    start = time.time()
    samples = {}  # node -> [(seconds, KiB)]
    pids = {}
    print(f"soak: {args.actors} actors for {args.minutes:g} min, run folder {run_dir}", flush=True)
    while time.time() - start < args.minutes * 60:
        if run.poll() is not None:
            sys.exit(f"soak: the run ended early (exit {run.returncode}); see {work}/launcher.log")
        now = time.time() - start
        for node, pid in node_processes(run_dir).items():
            if pids.setdefault(node, pid) != pid:
                pids[node] = pid
                samples.setdefault(node, []).append((now, None))  # restarted: a new process
            kib = rss_kib(pid)
            if kib is not None:
                samples.setdefault(node, []).append((now, kib))
        time.sleep(args.every)
    run.send_signal(signal.SIGINT)
    run.wait(timeout=120)
    elapsed = time.time() - start

    print(f"\nRSS per node after {args.warmup:g} min of warm-up (MiB: first minute after it, last "
          "minute, change)")
    flat = True
    warm = args.warmup * 60
    for node in sorted(samples):
        rows = samples[node]
        if any(kib is None for _, kib in rows):
            print(f"  {node:10s} restarted during the soak")
            flat = False
            continue
        first = [kib for t, kib in rows if warm <= t < warm + 60]
        last = [kib for t, kib in rows if t >= elapsed - 60 - args.every]
        if not first or not last:
            print(f"  {node:10s} too few samples")
            flat = False
            continue
        a, b = statistics.median(first), statistics.median(last)
        change = (b - a) / a
        ok = abs(change) <= 0.05
        flat = flat and ok
        print(f"  {node:10s} {a / 1024:8.1f} {b / 1024:8.1f} {change * 100:+6.1f}%"
              f"{'' if ok else '  NOT FLAT'}")

    learner = status(run_dir, "learner")
    launcher = status(run_dir, "launcher")
    actors = [status(run_dir, f"actor-{k}") for k in range(args.actors)]
    sent = sum(counter(a, "chunks") or 0 for a in actors)
    took = sum(counter(learner, k) or 0 for k in ("chunks", "stale_chunks", "malformed_chunks"))
    print(f"\nthe learner after {elapsed / 60:.1f} min: round {learner.get('round')}, "
          f"{counter(learner, 'env_steps')} env steps, {counter(learner, 'rankings')} rankings, "
          f"{counter(learner, 'reward_fits')} reward fits")
    lost = {k: counter(learner, k) for k in ("republished", "reasked_states", "lost_actors",
                                              "malformed_chunks", "malformed_frames",
                                              "malformed_feedback")}
    restarts = {k: v for k, v in launcher.get("counters", {}).items()
                if k.startswith("restarts.") and v}
    print(f"  lost or repaired: {lost}; restarts: {restarts or 'none'}")
    print(f"  chunks: the actors sent {sent}, the learner took {took} "
          f"({sent - took} in flight at the stop); "
          f"stale (of older parameters) {counter(learner, 'stale_chunks')}")
    rounds_ok = (learner.get("round") or 0) == (counter(learner, "rankings") or 0) - 1 or \
        (learner.get("round") or 0) == (counter(learner, "rankings") or 0)
    clean = all(v == 0 for v in lost.values()) and not restarts and rounds_ok
    print(f"\nsoak: RSS {'flat' if flat else 'NOT flat'}; reliable samples "
          f"{'none lost' if clean else 'LOST OR REPAIRED (see above)'}")
    sys.exit(0 if flat and clean else 1)


if __name__ == "__main__":
    main()
