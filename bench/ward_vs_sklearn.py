#!/usr/bin/python3
"""Ward clustering of 2000 2-D points (a real t-SNE map of Reacher frames' pixels) into 30
clusters: the labeler's WardLinkage (bench/ward_bench) next to scikit-learn's
AgglomerativeClustering(linkage="ward") on the same points, medians over 11 runs each, and
whether the two partitions agree. Run on one core: taskset -c 1 bench/ward_vs_sklearn.py
With --sizes N,N,...: map-like points at each size instead (30 Gaussian blobs in 2-D, the
shape of a t-SNE map), medians over --runs.
"""
import argparse, os, subprocess, sys, tempfile, time
import numpy as np
from sklearn.cluster import AgglomerativeClustering
from sklearn.metrics import adjusted_rand_score

here = os.path.dirname(os.path.abspath(__file__))
build = os.path.join(here, "..", "build", "release")
clrvis = os.path.join(build, "deploy", "clrvis")
ap = argparse.ArgumentParser()
ap.add_argument("--sizes", default="")
ap.add_argument("--runs", type=int, default=11)
args = ap.parse_args()
if args.sizes:
    print("| points | labeler/ward.h | sklearn ward | adjusted Rand index of the two cuts |")
    print("|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        for n in (int(v) for v in args.sizes.split(",")):
            rng = np.random.default_rng(n)
            centres = rng.normal(0, 25, (30, 2))
            points = centres[rng.integers(0, 30, n)] + rng.normal(0, 2.5, (n, 2))
            path = os.path.join(tmp, "map_%d.csv" % n)
            np.savetxt(path, points, delimiter=",")
            out = subprocess.run([os.path.join(build, "bench", "ward_bench"), path, "--runs",
                                  str(args.runs), "--labels", path + ".labels"], check=True,
                                 capture_output=True, text=True).stdout
            ours = float(out.split("median of")[1].split("runs")[1].split("s")[0])
            times = []
            for _ in range(args.runs):
                t0 = time.perf_counter()
                theirs = AgglomerativeClustering(n_clusters=30, linkage="ward").fit_predict(points)
                times.append(time.perf_counter() - t0)
            labels = np.loadtxt(path + ".labels", dtype=int)
            print("| %d | %.4f s | %.4f s | %.4f |" % (n, ours, np.median(times),
                                                      adjusted_rand_score(labels, theirs)),
                  flush=True)
    sys.exit(0)
with tempfile.TemporaryDirectory() as tmp:
    pixels = os.path.join(tmp, "pixels.npy")
    subprocess.run([clrvis, "render", "--env", "reacher", "--steps", "2000", "--seed", "4",
                    "--out", os.path.join(tmp, "f"), "--pixels-npy", pixels], check=True,
                   stdout=subprocess.DEVNULL)
    from sklearn.decomposition import PCA
    x = PCA(50, random_state=0).fit_transform(np.load(pixels).astype(np.float64))
    np.save(os.path.join(tmp, "x.npy"), x.astype(np.float32))
    subprocess.run([clrvis, "tsne", os.path.join(tmp, "x.npy"), os.path.join(tmp, "map.csv"),
                    "--quiet"], check=True, stdout=subprocess.DEVNULL)
    points = np.loadtxt(os.path.join(tmp, "map.csv"), delimiter=",")
    print(subprocess.run([os.path.join(build, "bench", "ward_bench"),
                          os.path.join(tmp, "map.csv")], check=True, capture_output=True,
                         text=True).stdout.strip())
    times = []
    for _ in range(11):
        t0 = time.perf_counter()
        AgglomerativeClustering(n_clusters=30, linkage="ward").fit_predict(points)
        times.append(time.perf_counter() - t0)
    print("sklearn AgglomerativeClustering(ward): median of 11 runs %.4f s" % np.median(times))
