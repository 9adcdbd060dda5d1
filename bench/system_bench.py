#!/usr/bin/python3
"""Env steps per second of the whole system (`clrvis run`: learner, embedder, labeler and N actor
processes over DDS) during PPO, with 1, 2 and 4 actors, next to single-process PPO
(`clrvis oracle`) on the same number of steps, interleaved, medians over --runs repetitions.

The system's rate is read off its curve (env steps in curve.csv, wall seconds in curve_wall.csv,
or in curve.csv for a build from before the two were split), between the 20th and the last
update of the training phase, so process start, discovery and the first feedback round are not
counted; the single process's from its own collect and update seconds. Each set-up's layout is
the config's (`actors: {count: N, envs: 1}`), all N actors local; `--build` may name a build of
an older commit (before the layout was the config's it came from `--actors`, passed as well). Both run the same PPO (Reacher,
rl-zoo settings); the system's reward is the learned model's (a 256x256 MLP per step), the
single process's the oracle's.

    bench/system_bench.py [--build build/release] [--runs 3] [--steps 204800]
"""
import argparse
import csv
import os
import shutil
import statistics
import subprocess
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def read_rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def curve_rows(run):
    """The run's curve rows, each with its wall seconds (curve_wall.csv joined by update)."""
    rows = read_rows(os.path.join(run, "curve.csv"))
    wall = os.path.join(run, "curve_wall.csv")
    if os.path.exists(wall):
        by_update = {r["update"]: r for r in read_rows(wall)}
        for r in rows:
            r.update(by_update[r["update"]])
    return rows


def steps_per_second(run):
    rows = curve_rows(run)
    first, last = rows[20], rows[-1]
    steps = float(last["env_steps"]) - float(first["env_steps"])
    return steps / (float(last["wall_s"]) - float(first["wall_s"]))


def shipped_sections(names):
    out, keep = [], False
    with open(os.path.join(ROOT, "deploy/configs/reacher.yaml")) as f:
        for line in f:
            if line.strip() and not line.startswith((" ", "#")):
                keep = line.split(":")[0] in names
            if keep:
                out.append(line)
    return "".join(out)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--build", default=os.path.join(ROOT, "build/release"))
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--steps", type=int, default=204800)
    args = parser.parse_args()
    clrvis = os.path.join(args.build, "deploy/clrvis")
    work = tempfile.mkdtemp(prefix="system_bench_")
    configs = {}
    for actors in (1, 2, 4):
        configs[actors] = os.path.join(work, f"config{actors}.yaml")
        with open(configs[actors], "w") as f:
            f.write(shipped_sections({"env", "ppo"}))
            f.write(f"learner: {{feedback_interval: {args.steps}, rounds: 1, "
                    "states_per_round: 300}\n"
                    f"actors: {{count: {actors}, envs: 1}}\n"
                    "reward_model: {initial_steps: 200}\n"
                    "embedder: {min_frames: 100, encoder: {steps: 10}}\n")
    rates = {"single process": []}
    for actors in (1, 2, 4):
        rates[f"{actors} actor(s)"] = []
    for run in range(args.runs):
        out = os.path.join(work, f"oracle{run}")
        # the process start-up is not PPO: time the oracle from its collect/update seconds
        subprocess.run([clrvis, "oracle", "--env", "reacher", "--steps", str(args.steps),
                        "--out", out, "--frames", "0", "--eval-episodes", "1"],
                       check=True, stdout=subprocess.DEVNULL)
        rows = curve_rows(out)[20:]
        seconds = sum(float(r["collect_s"]) + float(r["update_s"]) for r in rows)
        steps = float(rows[-1]["env_steps"]) - float(rows[0]["env_steps"]) + 512
        rates["single process"].append(steps / seconds)
        for actors in (1, 2, 4):
            out = os.path.join(work, f"run{run}_{actors}")
            subprocess.run([clrvis, "run", configs[actors], "--out", out, "--actors",
                            str(actors), "--status-every", "1000"],
                           check=True, stdout=subprocess.DEVNULL)
            rates[f"{actors} actor(s)"].append(steps_per_second(out))
        print(f"run {run}: " + ", ".join(f"{k} {v[-1] / 1000:.1f}k" for k, v in rates.items()),
              flush=True)
    base = statistics.median(rates["single process"])
    print(f"\nenv steps/s during PPO on Reacher, medians of {args.runs} runs of {args.steps} steps")
    print("| set-up | env steps/s | / single process |")
    print("|---|---|---|")
    for name, values in rates.items():
        m = statistics.median(values)
        print(f"| {name} | {m / 1000:.1f}k | {m / base:.2f} |")
    shutil.rmtree(work)


if __name__ == "__main__":
    main()
