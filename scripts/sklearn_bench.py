#!/usr/bin/env python3
"""scikit-learn's side of `cargo bench --bench learn`, on the same data.

  pip install scikit-learn
  python3 scripts/sklearn_bench.py            # all four timings
  python3 scripts/sklearn_bench.py fit        # the fits only
  python3 scripts/sklearn_bench.py episodes DIR [grid]
      # SVC(C=1000, gamma=0.05).fit on DIR/ep1000.libsvm, ep4000, ep16000
      # (best of 3; 16000 once), peak memory of the process; with `grid`
      # also the 10 x 10 GridSearchCV with KFold(5) on ep4000.  Make the
      # files with lrc itself, the sets of `cargo bench --bench learn`:
      #   lrc samples --episodes rules/eastward.lr --count 4000 -o DIR/ep4000.libsvm

Training alone: SVC(C=1000, gamma=0.05) and KernelRidge(alpha=1e-3 * n,
gamma=0.05) on the one-vs-all targets (median of 20 fits).  Full default
grid (10 x 10): GridSearchCV(SVC(), cv=LeaveOneOut()) over C geometric in
[1000, 60000] and gamma linear in [0.01, 0.2]; for RLS a LOO loop of
KernelRidge refits over lambda geometric in [1e-5, 0.1] and the same gammas.
n_jobs=1 by default (set SKLEARN_JOBS=2 for both cores).
"""

import os

# One BLAS thread: numpy's pool otherwise oversubscribes the cores for
# these small matrices (a KernelRidge fit took 200 ms instead of 1 ms).
for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(var, "1")

import statistics
import sys
import time

import numpy as np
from sklearn.datasets import load_svmlight_file
from sklearn.kernel_ridge import KernelRidge
from sklearn.model_selection import GridSearchCV, LeaveOneOut
from sklearn.svm import SVC

HERE = os.path.dirname(os.path.abspath(__file__))
TRAIN = os.path.join(HERE, "..", "tests", "fixtures", "learn", "train.libsvm")
JOBS = int(os.environ.get("SKLEARN_JOBS", "1"))

def episodes(folder, grid):
    import resource
    from sklearn.model_selection import KFold

    for n in (1000, 4000, 16000):
        path = os.path.join(folder, f"ep{n}.libsvm")
        xe, ye = load_svmlight_file(path, n_features=50, zero_based=False)
        xe = np.asarray(xe.todense())
        repeat = 1 if n > 4000 else 3
        best = min(timed(lambda: SVC(C=1000, gamma=0.05).fit(xe, ye)) for _ in range(repeat))
        peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
        print(f"fit svm {n:>6} samples {best:10.3f} s   peak {peak:7.0f} MB", flush=True)
        if grid and n == 4000:
            cs_ = np.geomspace(1000, 60000, 10)
            gs_ = np.linspace(0.01, 0.2, 10)
            t = time.perf_counter()
            GridSearchCV(SVC(), {"C": cs_, "gamma": gs_}, cv=KFold(5), n_jobs=JOBS).fit(xe, ye)
            print(f"5-fold grid 10x10 on 4000 {time.perf_counter() - t:10.1f} s", flush=True)


def timed(f):
    t = time.perf_counter()
    f()
    return time.perf_counter() - t


if sys.argv[1:2] == ["episodes"]:
    episodes(sys.argv[2], sys.argv[3:4] == ["grid"])
    sys.exit(0)

x, y = load_svmlight_file(TRAIN, n_features=50, zero_based=False)
x = np.asarray(x.todense())
y = y.astype(int)
n = len(y)
classes = np.array(sorted(set(y)))
targets = np.where(y[:, None] == classes[None, :], 1.0, -1.0)
cs = np.geomspace(1000, 60000, 10)
gammas = np.linspace(0.01, 0.2, 10)
lambdas = np.geomspace(1e-5, 0.1, 10)


def median_time(f, repeat=20):
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        f()
        times.append(time.perf_counter() - t)
    return statistics.median(times)


def report(name, seconds):
    print(f"{name:<28} {seconds * 1000:12.2f} ms", flush=True)


report("fit svm", median_time(lambda: SVC(C=1000, gamma=0.05).fit(x, y)))
report("fit rls", median_time(lambda: KernelRidge(alpha=1e-3 * n, kernel="rbf", gamma=0.05).fit(x, targets)))
if sys.argv[1:] == ["fit"]:
    sys.exit(0)
only = sys.argv[1:]

if not only or "svm" in only:
    t = time.perf_counter()
    GridSearchCV(SVC(), {"C": cs, "gamma": gammas}, cv=LeaveOneOut(), n_jobs=JOBS).fit(x, y)
    report("loocv grid 10x10 svm", time.perf_counter() - t)

t = time.perf_counter()
for g in gammas:
    for lam in lambdas:
        errors = 0
        for i in range(n):
            keep = np.arange(n) != i
            m = KernelRidge(alpha=lam * n, kernel="rbf", gamma=g).fit(x[keep], targets[keep])
            errors += int(classes[np.argmax(m.predict(x[i : i + 1]))] != y[i])
report("loocv grid 10x10 rls", time.perf_counter() - t)
