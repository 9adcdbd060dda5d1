#!/usr/bin/python3
"""deploy/run.sh's two jobs timed against each other: the CLRVis run (`clrvis run CONFIG`, every
node its own process over DDS) and oracle PPO of the same env steps in one process (`clrvis
oracle`, as deploy/run.sh runs it), alternated run, oracle, run, oracle, ... so that the
machine's drift falls on both alike. Prints each pair's wall seconds, the medians and the
ratio of the medians (the feedback issue's goal: at most 2.2), and each CLRVis run's last
metrics.csv row (the same bytes every time: the seed fixes the run).

  bench/run_vs_oracle.py [--runs 3] [--config deploy/configs/reacher.yaml] [--build DIR]
"""
import argparse, os, re, statistics, subprocess, sys, tempfile, time

here = os.path.dirname(os.path.abspath(__file__))


def steps_of(config):
    """The run's env steps: learner.rounds x learner.feedback_interval."""
    with open(config) as f:
        text = f.read()
    learner = re.search(r"^learner:\n((?:  .*\n|\s*\n)*)", text, flags=re.M)
    fields = dict(re.findall(r"^  (\w+): *([0-9]+)", learner.group(1), flags=re.M)) if learner else {}
    if "rounds" not in fields or "feedback_interval" not in fields:
        sys.exit("run_vs_oracle: %s: learner.rounds and learner.feedback_interval are needed" % config)
    return int(fields["rounds"]) * int(fields["feedback_interval"])


def env_of(config):
    with open(config) as f:
        m = re.search(r"^env:\n(?:  .*\n)*?  name: *(\w+)", f.read(), flags=re.M)
    return m.group(1) if m else "reacher"


def timed(command):
    start = time.monotonic()
    subprocess.run(command, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.monotonic() - start


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--config", default=os.path.join(here, "..", "deploy", "configs", "reacher.yaml"))
    ap.add_argument("--build", default=os.path.join(here, "..", "build", "release"))
    args = ap.parse_args()
    clrvis = os.path.join(args.build, "deploy", "clrvis")
    steps, env = steps_of(args.config), env_of(args.config)
    print("%s: CLRVis run of %s against oracle PPO of %d steps, %d of each, alternated"
          % (env, args.config, steps, args.runs))
    runs, oracles = [], []
    with tempfile.TemporaryDirectory() as tmp:
        for k in range(args.runs):
            out = os.path.join(tmp, "run-%d" % k)
            runs.append(timed([clrvis, "run", args.config, "--out", out]))
            oracles.append(timed([clrvis, "oracle", "--env", env, "--steps", str(steps), "--seed", "0",
                                  "--out", os.path.join(tmp, "oracle-%d" % k), "--frames", "0"]))
            with open(os.path.join(out, "metrics.csv")) as f:
                last = f.read().strip().split("\n")[-1]
            print("pair %d: run %.1f s, oracle %.1f s (%.2fx); metrics.csv last row: %s"
                  % (k, runs[-1], oracles[-1], runs[-1] / oracles[-1], last), flush=True)
    run_s, oracle_s = statistics.median(runs), statistics.median(oracles)
    print("median: run %.1f s, oracle %.1f s: %.2fx" % (run_s, oracle_s, run_s / oracle_s))
    return 0


if __name__ == "__main__":
    sys.exit(main())
