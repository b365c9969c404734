#!/usr/bin/env python3
"""Espresso's cover sizes for lrc's per-label minimisation problems.

Reads a problems fixture written by lrc (``{"problems": [{"label", "on",
"off"}]}``, window keys as integers), runs the real Espresso (PyPI ``pyeda``,
``pyeda.boolalg.espresso``) on each label with the on-set as the F cover and
the off-set as the R cover (intype F|R: every other window is a don't-care,
as in lrc), over the 48 key bits a rule may constrain (the centre's two are
always "module"), and writes the number of cubes of each cover.

    pip install pyeda
    python3 scripts/espresso_reference.py tests/fixtures/minimise/toy_problems.json \
        tests/fixtures/minimise/toy_espresso.json

The Rust test ``tests/minimise_espresso.rs`` reads both files and checks that
lrc's table has no more rules than Espresso's cover, label by label.
"""

import json
import sys

from pyeda.boolalg.espresso import FTYPE, RTYPE, espresso, set_config

CENTRE = 12
FREE = [b for b in range(50) if b not in (2 * CENTRE, 2 * CENTRE + 1)]


def cube_of(key):
    # Positional cube notation: 1 means the bit is 0, 2 means it is 1.
    return tuple(2 if (key >> b) & 1 else 1 for b in FREE)


def espresso_count(on, off):
    cover = {(cube_of(k), (1,)) for k in on}
    cover |= {(cube_of(k), (0,)) for k in off}
    result = espresso(len(FREE), 1, cover, intype=FTYPE | RTYPE)
    # Check the cover: every on window in some cube, no off window in any.
    def inside(c, key):
        return all(v == 3 or v == cube_of(key)[i] for i, v in enumerate(c))
    cubes = [c for c, _ in result]
    assert all(any(inside(c, k) for c in cubes) for k in on), "on-set not covered"
    assert not any(inside(c, k) for c in cubes for k in off), "off-set hit"
    return len(cubes), sum(sum(1 for v in c if v != 3) for c in cubes)


def main():
    src, dst = sys.argv[1], sys.argv[2]
    with open(src) as f:
        doc = json.load(f)
    set_config(
        single_expand=False,
        remove_essential=True,
        force_irredundant=True,
        unwrap_onset=True,
        recompute_onset=False,
        use_super_gasp=False,
    )
    counts = {}
    for p in doc["problems"]:
        cubes, literals = espresso_count(p["on"], p["off"])
        counts[p["label"]] = {"cubes": cubes, "literals": literals}
        print(p["label"], len(p["on"]), len(p["off"]), cubes, literals, file=sys.stderr)
    out = {
        "problems": src,
        "tool": "pyeda.boolalg.espresso (Espresso, intype F|R)",
        "labels": counts,
    }
    with open(dst, "w") as f:
        json.dump(out, f, indent=1, sort_keys=True)
        f.write("\n")


if __name__ == "__main__":
    main()
