#!/usr/bin/env python3
"""Exit 0 when two checkpoints (or snapshots) hold bitwise-identical state.

  scripts/compare_checkpoints.py A.hdf5 B.hdf5 [--group Checkpoint] [--skip NAME ...]

Compares every dataset of PartType0 and, if present, of the Checkpoint group,
byte for byte (NaN payloads included); names the first difference.
"""
import argparse
import sys

import h5py
import numpy as np

# How the run was launched (its --out, --max-steps), not its state: it differs
# between an uninterrupted run and a restarted one by design.
NOT_STATE = {"config"}


def datasets(f, group):
    out = {}
    if group not in f:
        return out
    for name, obj in f[group].items():
        if isinstance(obj, h5py.Dataset):
            out[name] = obj[()]
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--skip", nargs="*", default=[])
    args = ap.parse_args()
    skip = NOT_STATE | set(args.skip)
    with h5py.File(args.a, "r") as fa, h5py.File(args.b, "r") as fb:
        for group in ("PartType0", "Checkpoint"):
            da, db = datasets(fa, group), datasets(fb, group)
            names = sorted((set(da) | set(db)) - skip)
            for name in names:
                if name not in da or name not in db:
                    print(f"{group}/{name}: only in {'b' if name not in da else 'a'}")
                    return 1
                x, y = np.asarray(da[name]), np.asarray(db[name])
                if x.shape != y.shape or x.dtype != y.dtype or x.tobytes() != y.tobytes():
                    if x.shape == y.shape and x.dtype.kind == "f":
                        diff = np.flatnonzero(x.reshape(-1) != y.reshape(-1))
                        first = int(diff[0]) if diff.size else -1
                        print(f"{group}/{name}: differs at {diff.size} values, first at flat index {first}: "
                              f"{x.reshape(-1)[first]!r} vs {y.reshape(-1)[first]!r}")
                    else:
                        print(f"{group}/{name}: differs ({x.shape} {x.dtype} vs {y.shape} {y.dtype})")
                    return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
