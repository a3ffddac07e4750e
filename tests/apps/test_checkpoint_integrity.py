#!/usr/bin/env python3
"""A checkpoint with a flipped byte never restarts silently (issue 28).

- one flipped byte in each dataset in turn: the restart is refused (exit 2)
  and the message names that dataset;
- a flipped byte in the file's metadata (the superblock): refused;
- random single-byte flips anywhere (seeded): every restart either refuses
  (exit 2) or, where the byte was unused, ends in the same bits as the
  uninterrupted run;
- a snapshot with a flipped byte given to sph-run --ics: refused, naming it;
- a checkpoint written without checksums (as older versions wrote them)
  still restarts, with a note, to the same bits.

    test_checkpoint_integrity.py BIN_DIR COMPARE_SCRIPT WORK [FLIPS]
"""
import os
import random
import shutil
import subprocess
import sys

try:
    import h5py
except ImportError:
    print("h5py is not installed: skipped")
    sys.exit(77)

bin_dir, compare, work = sys.argv[1:4]
flips = int(sys.argv[4]) if len(sys.argv) > 4 else 200
sod = os.path.join(bin_dir, "sph-sod")
run = os.path.join(bin_dir, "sph-run")
quiet = ["--no-plot", "--quiet", "--threads", "1"]
failures = []


def fail(message):
    failures.append(message)
    print("FAIL:", message)


def sh(*args):
    return subprocess.run(list(args), capture_output=True, text=True)


shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
straight, first = os.path.join(work, "straight"), os.path.join(work, "first")
for folder, steps in ((straight, "20"), (first, "10")):
    r = sh(sod, "--n", "200", *quiet, "--max-steps", steps, "--out", folder)
    if r.returncode != 0:
        print("the reference runs failed:", r.stderr)
        sys.exit(1)
checkpoint = os.path.join(first, "checkpoint.hdf5")
image = open(checkpoint, "rb").read()


def restart_with(data, name="flip"):
    """Restarts from a copy of the first half's folder whose checkpoint holds `data`."""
    folder = os.path.join(work, name)
    shutil.rmtree(folder, ignore_errors=True)
    shutil.copytree(first, folder)
    with open(os.path.join(folder, "checkpoint.hdf5"), "wb") as f:
        f.write(data)
    r = sh(sod, "--restart", os.path.join(folder, "checkpoint.hdf5"), "--max-steps", "20", *quiet)
    same = None
    if r.returncode == 0:
        c = sh("/usr/bin/python3", compare, os.path.join(straight, "checkpoint.hdf5"),
               os.path.join(folder, "checkpoint.hdf5"))
        same = c.returncode == 0
    return r, same


def flipped(data, offset, bit=0x10):
    b = bytearray(data)
    b[offset] ^= bit
    return bytes(b)


# The control: the checkpoint as written restarts, to the straight run's bits.
r, same = restart_with(image, "intact")
if r.returncode != 0 or not same:
    fail(f"the intact checkpoint: exit {r.returncode}, same bits: {same}, {r.stderr[-300:]}")

# Where each dataset's data lies in the file.
chunks = []
with h5py.File(checkpoint, "r") as f:
    def visit(name, obj):
        if isinstance(obj, h5py.Dataset) and obj.size > 0:
            if not obj.fletcher32:
                fail(f"dataset {name} has no checksum")
                return
            info = obj.id.get_chunk_info(0)
            chunks.append((name, info.byte_offset, info.size))
    f.visititems(visit)
if len(chunks) < 40:
    fail(f"only {len(chunks)} datasets found in the checkpoint")

for name, offset, size in chunks:
    r, _ = restart_with(flipped(image, offset + size // 2))
    if r.returncode != 2 or f"dataset {name} fails its checksum" not in r.stderr:
        fail(f"a flip in {name}: exit {r.returncode}, {r.stderr.strip()[-300:]}")
print(f"one flipped byte in each of {len(chunks)} datasets: each refused, naming the dataset")

r, _ = restart_with(flipped(image, 20))  # the superblock's end-of-file address
if r.returncode != 2 or "checksum" not in r.stderr and "not an HDF5 file" not in r.stderr:
    fail(f"a flip in the superblock: exit {r.returncode}, {r.stderr.strip()[-300:]}")

rng = random.Random(28)
outcomes = {"refused": 0, "same": 0}
for _ in range(flips):
    offset, bit = rng.randrange(len(image)), 1 << rng.randrange(8)
    r, same = restart_with(flipped(image, offset, bit))
    if r.returncode == 2:
        outcomes["refused"] += 1
    elif r.returncode == 0 and same:
        outcomes["same"] += 1
    else:
        fail(f"a flip at byte {offset} (bit {bit}): exit {r.returncode}, same bits: {same}, "
             f"{r.stderr.strip()[-300:]}")
print(f"{flips} random single-bit flips: {outcomes['refused']} refused, "
      f"{outcomes['same']} unused bytes (same bits as the uninterrupted run)")
if outcomes["refused"] < flips // 2:
    fail(f"only {outcomes['refused']} of {flips} random flips were refused")

# sph-run --ics: a snapshot's checksums are checked too.
snapshot = os.path.join(first, "snapshot_0000.hdf5")
with h5py.File(snapshot, "r") as f:
    info = f["PartType0/Masses"].id.get_chunk_info(0)
bad_ics = os.path.join(work, "bad_ics.hdf5")
with open(bad_ics, "wb") as out:
    out.write(flipped(open(snapshot, "rb").read(), info.byte_offset + 3))
r = sh(run, "--ics", bad_ics, "--gamma", "1.4", *quiet, "--out", os.path.join(work, "bad-ics-run"))
if r.returncode != 2 or "dataset PartType0/Masses fails its checksum" not in r.stderr:
    fail(f"sph-run --ics of a flipped snapshot: exit {r.returncode}, {r.stderr.strip()[-300:]}")
if os.path.exists(os.path.join(work, "bad-ics-run")):
    fail("sph-run refused a corrupt --ics only after creating its --out folder")

# A checkpoint without checksums (an older version's) restarts, with a note.
plain = os.path.join(work, "plain.hdf5")
with h5py.File(checkpoint, "r") as src, h5py.File(plain, "w") as dst:
    for key, value in src.attrs.items():
        dst.attrs[key] = value

    def copy(name, obj):
        if isinstance(obj, h5py.Group):
            group = dst.require_group(name)
            for key, value in obj.attrs.items():
                group.attrs[key] = value
        elif name not in dst:
            dst.create_dataset(name, data=obj[()])
    src.visititems(copy)
r, same = restart_with(open(plain, "rb").read(), "plain")
if r.returncode != 0 or not same or "without checksums" not in r.stderr:
    fail(f"a checkpoint without checksums: exit {r.returncode}, same bits: {same}, {r.stderr[-300:]}")

if failures:
    print(f"test_checkpoint_integrity: {len(failures)} failures")
    sys.exit(1)
print("test_checkpoint_integrity: all checks passed")
