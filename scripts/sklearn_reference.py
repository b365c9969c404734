#!/usr/bin/env python3
"""Reference fixture for lrc's learners, computed with scikit-learn.

For maintainers, not for the tests: the Rust test `tests/learn_reference.rs`
reads the JSON this writes and needs no Python.

Inputs (both LIBSVM, 50 features, bit i of a window key = feature i + 1):
  tests/fixtures/learn/train.libsvm  the training set (`lrc samples demos/ --format libsvm`)
  tests/fixtures/learn/probe.libsvm  other windows (written by the Rust test
                                     with LRC_UPDATE_FIXTURES=1: windows of the
                                     demo worlds after one more legal move)
Output: tests/fixtures/learn/sklearn_reference.json

  pip install scikit-learn
  python3 scripts/sklearn_reference.py

SVM: SVC(kernel="rbf", C, gamma) with a tight tolerance (LIBSVM's default
1e-3 stops short of the optimum), one-vs-one as lrc.  RLS: KernelRidge(alpha =
lambda * n, kernel="rbf") on the +/-1 one-vs-all targets, argmax, ties to the
lower label; its LOOCV refits keep alpha = lambda * n of the full set.
"""

import json
import os
import sys

import numpy as np
from sklearn.datasets import load_svmlight_file
from sklearn.kernel_ridge import KernelRidge
from sklearn.svm import SVC

HERE = os.path.dirname(os.path.abspath(__file__))
FIX = os.path.join(HERE, "..", "tests", "fixtures", "learn")

SVM_POINTS = [(1000.0, 0.01), (1000.0, 0.2), (7745.966692414834, 0.05), (60000.0, 0.1)]
RLS_POINTS = [(1e-5, 0.01), (1e-3, 0.1), (1e-1, 0.2)]
TOL = 1e-10


def load(name):
    x, y = load_svmlight_file(os.path.join(FIX, name), n_features=50, zero_based=False)
    return np.asarray(x.todense()), y.astype(int)


def keys(x):
    weights = (1 << np.arange(50, dtype=np.uint64)).astype(np.uint64)
    return [int(k) for k in (x.astype(np.uint64) * weights).sum(axis=1)]


def svc(c, gamma):
    return SVC(kernel="rbf", C=c, gamma=gamma, tol=TOL, shrinking=False)


def svm_entry(x, y, xp, c, gamma):
    model = svc(c, gamma).fit(x, y)
    sv_keys = keys(x[model.support_])
    sv_labels = y[model.support_]
    per_class = {}
    for k, l in zip(sv_keys, sv_labels):
        per_class.setdefault(str(int(l)), set()).add(k)
    errors = 0
    for i in range(len(y)):
        keep = np.arange(len(y)) != i
        if len(set(y[keep])) < 2:
            errors += 1
            continue
        m = svc(c, gamma).fit(x[keep], y[keep])
        errors += int(m.predict(x[i : i + 1])[0] != y[i])
    return {
        "c": c,
        "gamma": gamma,
        "train_predictions": [int(v) for v in model.predict(x)],
        "probe_predictions": [int(v) for v in model.predict(xp)],
        "support_vectors": {k: sorted(v) for k, v in sorted(per_class.items())},
        "loocv_errors": errors,
    }


def rls_predict(xtr, ytr, classes, xte, alpha, gamma):
    targets = np.where(ytr[:, None] == classes[None, :], 1.0, -1.0)
    model = KernelRidge(alpha=alpha, kernel="rbf", gamma=gamma).fit(xtr, targets)
    scores = model.predict(xte)
    return classes[np.argmax(scores, axis=1)]  # argmax: ties to the first (lower) class


def rls_entry(x, y, xp, lam, gamma):
    classes = np.array(sorted(set(y)))
    alpha = lam * len(y)
    errors = 0
    for i in range(len(y)):
        keep = np.arange(len(y)) != i
        p = rls_predict(x[keep], y[keep], classes, x[i : i + 1], alpha, gamma)
        errors += int(p[0] != y[i])
    return {
        "lambda": lam,
        "gamma": gamma,
        "train_predictions": [int(v) for v in rls_predict(x, y, classes, x, alpha, gamma)],
        "probe_predictions": [int(v) for v in rls_predict(x, y, classes, xp, alpha, gamma)],
        "loocv_errors": errors,
    }


def main():
    x, y = load("train.libsvm")
    xp, _ = load("probe.libsvm")
    out = {
        "generator": "scripts/sklearn_reference.py",
        "sklearn": __import__("sklearn").__version__,
        "n_train": len(y),
        "n_probe": len(xp),
        "svm": [svm_entry(x, y, xp, c, g) for c, g in SVM_POINTS],
        "rls": [rls_entry(x, y, xp, l, g) for l, g in RLS_POINTS],
    }
    path = os.path.join(FIX, "sklearn_reference.json")
    with open(path, "w") as f:
        json.dump(out, f, indent=1, sort_keys=True)
        f.write("\n")
    print(f"wrote {path}", file=sys.stderr)


if __name__ == "__main__":
    main()
