#!/usr/bin/python3
"""A whole `clrvis run` (deploy/run.sh's CLRVis Reacher run by default), its wall time and each
feedback round broken down, with the embedder and the learner on N threads.

Each node's log line is time-stamped when it appears (the logs are polled every 20 ms), and a
round is cut where its nodes say so:
  sampling   learner "round R: asked"      -> the embedder has every frame (its map line less
             the encoder, embedding and t-SNE seconds it reports: rollouts of the sample
             episodes, rendering, PNG, LabelFrames over DDS; PCA and the map's checkpoint count
             here too)
  encoder    the embedder's training + embedding seconds; t-SNE its t-SNE seconds
  labeling   map line -> labeler "round R ranked" (StateMap over DDS, Ward, the simulated human)
  fit        labeler line -> learner "reward model fitted" (ranking over DDS, the fit)
  ppo        fit -> learner "round R done" (250k env steps)
With it, the CPU seconds the embedder and the labeler used during PPO (from /proc): what the
feedback nodes take from the actors while they should idle.

  bench/feedback_round.py [--threads 0] [--config deploy/configs/reacher.yaml] [--build DIR]
"""
import argparse, os, re, subprocess, sys, tempfile, time

here = os.path.dirname(os.path.abspath(__file__))


def cpu_seconds(pattern):
    """utime + stime of every process whose command line contains `pattern`."""
    total = 0.0
    tick = os.sysconf("SC_CLK_TCK")
    for pid in os.listdir("/proc"):
        if not pid.isdigit():
            continue
        try:
            with open("/proc/%s/cmdline" % pid, "rb") as f:
                cmd = f.read().replace(b"\0", b" ").decode(errors="replace")
            if pattern not in cmd:
                continue
            with open("/proc/%s/stat" % pid) as f:
                fields = f.read().rsplit(")", 1)[1].split()
            total += (int(fields[11]) + int(fields[12])) / tick
        except OSError:
            pass
    return total


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--threads", type=int, default=0, help="embedder.threads and learner.threads")
    ap.add_argument("--config", default=os.path.join(here, "..", "deploy", "configs", "reacher.yaml"))
    ap.add_argument("--build", default=os.path.join(here, "..", "build", "release"))
    args = ap.parse_args()
    clrvis = os.path.join(args.build, "deploy", "clrvis")
    with tempfile.TemporaryDirectory() as tmp:
        config = os.path.join(tmp, "config.yaml")
        with open(args.config) as f:
            text = f.read()
        text = re.sub(r"^learner:\n", "learner:\n  threads: %d\n" % args.threads, text, flags=re.M)
        if re.search(r"^embedder:\n", text, flags=re.M):
            text = re.sub(r"^embedder:\n", "embedder:\n  threads: %d\n" % args.threads, text, flags=re.M)
        else:
            text += "embedder:\n  threads: %d\n" % args.threads
        with open(config, "w") as f:
            f.write(text)
        run = os.path.join(tmp, "run")
        start = time.monotonic()
        proc = subprocess.Popen([clrvis, "run", config, "--out", run], stdout=subprocess.DEVNULL)
        seen = {}  # log -> lines seen
        events = []  # (t, node, line)
        ppo_cpu = {}  # round -> [cpu at fit, cpu at done]
        while True:
            done = proc.poll() is not None
            for node in ("learner", "embedder", "labeler"):
                path = os.path.join(run, "logs", node + ".log")
                try:
                    with open(path) as f:
                        lines = f.read().split("\n")[:-1]
                except OSError:
                    continue
                t = time.monotonic() - start
                for line in lines[seen.get(node, 0):]:
                    events.append((t, node, line))
                    m = re.match(r"learner: round (\d+): reward model fitted", line)
                    if m:
                        ppo_cpu[int(m.group(1))] = [cpu_seconds(" embedder ") + cpu_seconds(" labeler ")]
                    m = re.match(r"learner: round (\d+) done", line)
                    if m and int(m.group(1)) in ppo_cpu:
                        ppo_cpu[int(m.group(1))].append(cpu_seconds(" embedder ") + cpu_seconds(" labeler "))
                seen[node] = len(lines)
            if done:
                break
            time.sleep(0.02)
        wall = time.monotonic() - start
        if proc.returncode != 0:
            print("clrvis run failed (exit %d)" % proc.returncode)
            return 1

        def when(node, regex):
            for t, n, line in events:
                m = re.search(regex, line) if n == node else None
                if m:
                    return t, m
            return None, None

        print("threads %d: the whole run %.1f s" % (args.threads, wall))
        print("| round | sampling | encoder | t-SNE | labeling | fit | feedback | PPO | embedder+labeler CPU s in PPO |")
        print("|---|---|---|---|---|---|---|---|---|")
        totals = [0.0] * 7
        r = 0
        while True:
            t_ask, _ = when("learner", r"round %d: asked" % r)
            t_map, m = when("embedder", r"round %d map of \d+ states published \(train ([\d.]+) s, embed ([\d.]+) s, t-SNE ([\d.]+) s" % r)
            t_lab, _ = when("labeler", r"round %d ranked" % r)
            t_fit, _ = when("learner", r"round %d: reward model fitted" % r)
            t_done, _ = when("learner", r"round %d done" % r)
            if None in (t_ask, t_map, t_lab, t_fit, t_done):
                break
            train, embed, tsne = (float(m.group(k)) for k in (1, 2, 3))
            sampling = t_map - t_ask - train - embed - tsne
            row = [sampling, train + embed, tsne, t_lab - t_map, t_fit - t_lab, t_fit - t_ask, t_done - t_fit]
            cpu = ppo_cpu.get(r, [])
            cpu_ppo = cpu[1] - cpu[0] if len(cpu) == 2 else float("nan")
            print("| %d | %s | %.2f |" % (r, " | ".join("%.2f" % v for v in row), cpu_ppo))
            totals = [a + b for a, b in zip(totals, row)]
            r += 1
        print("| all | %s | |" % " | ".join("%.1f" % v for v in totals))
        with open(os.path.join(run, "metrics.csv")) as f:
            last = f.read().strip().split("\n")[-1]
        print("metrics.csv last row: " + last)
    return 0


if __name__ == "__main__":
    sys.exit(main())
