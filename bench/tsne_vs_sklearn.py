#!/usr/bin/python3
"""t-SNE of the embedder against scikit-learn's TSNE on the same inputs, same perplexity.

Data (2000 x 50 each): Gaussian blobs, a smooth manifold (swiss roll mapped into 50-D by a
random rotation, plus noise), and real frames (PCA-50 of the pixels of 2000 rendered Reacher
frames of a random policy). For each: median wall time of `clrvis tsne` over --runs, one
sklearn Barnes-Hut run (and, with --exact, one exact run), the exact KL(P||Q) of every
embedding under the same P (computed by `clrvis tsne --kl-of`), and trustworthiness (k=10,
sklearn's implementation). Run on one core: taskset -c 1 bench/tsne_vs_sklearn.py

With --sizes N,N,...: blobs and the manifold at each size instead (the map of a round with
more states), to see how both scale; --with-exact adds clrvis with the exact O(N^2)
repulsion at every size (the grid takes over from tsne.grid_min_points, 5000).
"""
import argparse, os, subprocess, sys, tempfile, time
import numpy as np
from sklearn.decomposition import PCA
from sklearn.manifold import TSNE, trustworthiness

here = os.path.dirname(os.path.abspath(__file__))
clrvis = os.path.join(here, "..", "build", "release", "deploy", "clrvis")


def datasets(tmp):
    rng = np.random.default_rng(0)
    centres = rng.normal(0, 8, (10, 50))
    blobs = np.vstack([c + rng.normal(0, 1, (200, 50)) for c in centres])
    t = 1.5 * np.pi * (1 + 2 * rng.random(2000))
    roll = np.stack([t * np.cos(t), 20 * rng.random(2000), t * np.sin(t)], 1)
    q, _ = np.linalg.qr(rng.normal(size=(50, 50)))
    manifold = np.hstack([roll, np.zeros((2000, 47))]) @ q.T + rng.normal(0, 0.1, (2000, 50))
    frames_dir = os.path.join(tmp, "frames")
    pixels = os.path.join(tmp, "pixels.npy")
    subprocess.run([clrvis, "render", "--env", "reacher", "--steps", "2000", "--seed", "3",
                    "--out", frames_dir, "--pixels-npy", pixels], check=True,
                   stdout=subprocess.DEVNULL)
    frames = PCA(50, random_state=0).fit_transform(np.load(pixels).astype(np.float64))
    return {"blobs": blobs, "manifold": manifold, "frames": frames}


def sized_datasets(n):
    rng = np.random.default_rng(n)
    centres = rng.normal(0, 8, (10, 50))
    blobs = centres[np.arange(n) % 10] + rng.normal(0, 1, (n, 50))
    t = 1.5 * np.pi * (1 + 2 * rng.random(n))
    roll = np.stack([t * np.cos(t), 20 * rng.random(n), t * np.sin(t)], 1)
    q, _ = np.linalg.qr(rng.normal(size=(50, 50)))
    manifold = np.hstack([roll, np.zeros((n, 47))]) @ q.T + rng.normal(0, 0.1, (n, 50))
    return {"blobs-%d" % n: blobs, "manifold-%d" % n: manifold}


def kl_of(x_path, y):
    y_path = x_path.replace(".npy", "_y.npy")
    np.save(y_path, y.astype(np.float64))
    out = subprocess.run([clrvis, "tsne", x_path, "--kl-of", y_path], check=True,
                         capture_output=True, text=True).stdout
    return float(out.strip())


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--exact", action="store_true", help="also run sklearn's exact method")
    ap.add_argument("--clrvis-args", default="", help="extra options for clrvis tsne")
    ap.add_argument("--no-sklearn", action="store_true", help="only run clrvis")
    ap.add_argument("--with-exact", action="store_true",
                    help="also run clrvis with the exact repulsion at every size "
                         "(--grid-min-points above the size)")
    ap.add_argument("--sizes", default="", help="comma-separated sizes: blobs and manifold each")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        rows = []
        if args.sizes:
            data = {}
            for n in args.sizes.split(","):
                data.update(sized_datasets(int(n)))
        else:
            data = datasets(tmp)
        for name, x in data.items():
            x_path = os.path.join(tmp, name + ".npy")
            np.save(x_path, x.astype(np.float32))
            x = np.load(x_path).astype(np.float64)  # both tools see the same float32 values
            methods = []
            clrvis_variants = [("clrvis", args.clrvis_args.split())]
            if args.with_exact:
                clrvis_variants.append(("clrvis-exact", ["--grid-min-points", str(len(x) + 1)]))
            for label, extra in clrvis_variants:
                times, walls = [], []
                for r in range(args.runs):
                    out_path = os.path.join(tmp, name + "_ours.npy")
                    t0 = time.perf_counter()
                    out = subprocess.run([clrvis, "tsne", x_path, out_path, "--quiet"] + extra,
                                         check=True, capture_output=True, text=True).stdout
                    walls.append(time.perf_counter() - t0)
                    # the t-SNE's own time (affinities, optimisation, final KL), without
                    # process start
                    times.append(float(out.split(" in ")[1].split(" s")[0]))
                ours = np.load(out_path).astype(np.float64)
                print("%-9s %s process wall time (median) %.3f s" % (name, label, np.median(walls)))
                methods.append((label, float(np.median(times)), ours))
            variants = [] if args.no_sklearn else ["barnes_hut"] + (["exact"] if args.exact else [])
            for method in variants:
                t0 = time.perf_counter()
                y = TSNE(2, perplexity=30, init="pca", learning_rate="auto", n_iter=1000,
                         method=method, random_state=0).fit_transform(x)
                methods.append(("sklearn-" + method, time.perf_counter() - t0, y))
            for label, seconds, y in methods:
                rows.append((name, label, seconds, kl_of(x_path, y),
                             trustworthiness(x, y, n_neighbors=10)))
                print("%-9s %-19s %8.3f s  KL %.4f  trust %.4f" % rows[-1], flush=True)
        print("\n| data | method | seconds | KL(P‖Q) | trustworthiness (k=10) |")
        print("|---|---|---|---|---|")
        for r in rows:
            print("| %s | %s | %.3f | %.4f | %.4f |" % r)


if __name__ == "__main__":
    sys.exit(main())
