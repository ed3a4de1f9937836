#!/usr/bin/python3
"""The style map's t-SNE against scikit-learn's Barnes-Hut TSNE on the same style codes, one run.

Runs `motionstyle map DIR... --codes-out` (our codes, our map, our timings), then scikit-learn's
TSNE on exactly the exported codes with the same settings (perplexity 30, theta/angle 0.5, PCA
initialisation, learning rate "auto", 1000 iterations, early exaggeration 12 for 250), and scores
both maps with scikit-learn's trustworthiness. Needs Debian's python3-sklearn
(`apt-get install python3-sklearn`) and Debian's /usr/bin/python3, not a pyenv one.

usage: tests/bench/tsne_peer.py --motionstyle build/dev/bin/motionstyle DIR... [--out DIR]
       [--threads N] [--k 12]
       tests/bench/tsne_peer.py --motionstyle ... --codes CODES.csv   (our t-SNE on exported codes)
       tests/bench/tsne_peer.py --codes CODES.csv --map MAP.csv      (score an earlier run only)
"""

import argparse
import csv
import json
import os
import subprocess
import sys
import time

import numpy as np


def read_rows(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dirs", nargs="*", help="folders of clips")
    ap.add_argument("--motionstyle", help="the motionstyle program")
    ap.add_argument("--out", default="tsne-peer-out", help="folder for map.csv, codes.csv, map.png")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--k", type=int, default=12, help="trustworthiness neighbours")
    ap.add_argument("--codes", help="codes CSV of an earlier run (--codes-out): no clips are encoded")
    ap.add_argument("--map", help="map CSV of that run")
    a = ap.parse_args()

    from sklearn import __version__ as sk_version
    from sklearn.manifold import TSNE, trustworthiness

    load0 = os.getloadavg()
    ours = {}
    if a.codes and a.map:  # score an earlier run only
        codes_csv, map_csv = a.codes, a.map
    else:
        if not a.motionstyle or not (a.dirs or a.codes):
            ap.error("needs --motionstyle and folders or --codes (or --codes and --map)")
        os.makedirs(a.out, exist_ok=True)
        map_csv = os.path.join(a.out, "map.csv")
        if a.codes:  # our t-SNE on codes exported earlier
            codes_csv = a.codes
            inputs = ["--codes", codes_csv]
        else:
            codes_csv = os.path.join(a.out, "codes.csv")
            inputs = [*a.dirs, "--codes-out", codes_csv]
        cmd = [a.motionstyle, "map", *inputs, "-o", map_csv, "--png", os.path.join(a.out, "map.png"),
               "--threads", str(a.threads), "--force", "--json"]
        print("$", " ".join(cmd), file=sys.stderr)
        run = subprocess.run(cmd, capture_output=True, text=True)
        sys.stderr.write("".join(l + "\n" for l in run.stderr.splitlines() if not l.startswith("map: style codes of")))
        if run.returncode != 0:
            sys.exit("motionstyle map failed")
        ours = json.loads(run.stdout)

    header, rows = read_rows(codes_csv)
    x = np.array([[float(v) for v in r[3:]] for r in rows], dtype=np.float32)
    _, map_rows = read_rows(map_csv)
    if [r[0] for r in map_rows] != [r[0] for r in rows]:
        sys.exit("the map and the codes list different clips")
    y_ours = np.array([[float(r[3]), float(r[4])] for r in map_rows])

    t, cpu = time.perf_counter(), time.process_time()
    tsne = TSNE(n_components=2, perplexity=30.0, early_exaggeration=12.0, learning_rate="auto", n_iter=1000,
                init="pca", method="barnes_hut", angle=0.5, random_state=0)
    y_sk = tsne.fit_transform(x)
    sk_seconds, sk_cpu = time.perf_counter() - t, time.process_time() - cpu

    t_ours = trustworthiness(x, y_ours, n_neighbors=a.k)
    t_sk = trustworthiness(x, y_sk, n_neighbors=a.k)
    n, d = x.shape
    load = os.getloadavg()
    print(f"load average at the start {load0[0]:.2f} {load0[1]:.2f} {load0[2]:.2f}")
    print(f"codes: N = {n}, D = {d}; load average at the end {load[0]:.2f} {load[1]:.2f} {load[2]:.2f}")
    print(f"| t-SNE | seconds (wall) | CPU seconds | KL divergence | trustworthiness (k = {a.k}) |")
    print("|---|---:|---:|---:|---:|")
    if ours:
        print(f"| ours (motionstyle map, {a.threads} threads) | {ours['tsne_seconds']:.2f} "
              f"(neighbours {ours['affinity_seconds']:.2f} + optimisation {ours['optimise_seconds']:.2f}) "
              f"| {ours['tsne_cpu_seconds']:.2f} | {ours['kl']:.4f} | {t_ours:.4f} |")
    else:
        print(f"| ours (earlier run) | - | - | - | {t_ours:.4f} |")
    print(f"| scikit-learn {sk_version} TSNE barnes_hut | {sk_seconds:.2f} | {sk_cpu:.2f} | {tsne.kl_divergence_:.4f} "
          f"| {t_sk:.4f} |")
    if ours:
        how = "reading them from --codes" if a.codes else "encoding the clips"
        print(f"scikit-learn / ours time: {sk_seconds / ours['tsne_seconds']:.2f}x; style codes took "
              f"{ours['code_seconds']:.1f} s ({how}; not part of either t-SNE time)")


if __name__ == "__main__":
    main()
