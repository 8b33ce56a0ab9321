#!/usr/bin/python3
"""The debris cloud's core near the axis, read from axisymmetric runs' HDF5 files (issue 12).

For each run folder (an `hvi run --out DIR` with `output.hdf5=true` and a snapshot before the
debris reaches the rear wall), at the run's last snapshot: the mass of the particles moving toward
the wall (v_z < -1 km/s) within 0.5, 1 and 5 mm of the axis, in mg of the whole ring, and the
mass-weighted radial expansion rate v_r / r within 5 mm (1/ms). A cloud expanding from the impact
point has v_r / r = 1 / t everywhere; a core that keeps less than that is collimated.

    /usr/bin/python3 scripts/debris_core.py RUN_DIR...     (needs python3-h5py and python3-numpy)

docs/studies/failure_transition.md ("The debris core on the axis") reads its figures.
"""
import os
import sys

import h5py
import numpy as np


def core(run_dir):
    with h5py.File(os.path.join(run_dir, "run.h5"), "r") as f:
        snaps = f["snapshots"]
        last = max(snaps.keys(), key=lambda k: snaps[k].attrs["time"])
        g = snaps[last]
        p = g["particles"]
        r = p["coordinates"][:, 0]
        vr, vz = p["velocity"][:, 0], p["velocity"][:, 1]
        mass_mg = p["mass"][:] * 2.0 * np.pi * 1e6  # stored per radian
        toward = vz < -1000.0
        masses = [mass_mg[toward & (r < radius * 1e-3)].sum() for radius in (0.5, 1.0, 5.0)]
        inner = toward & (r < 5e-3) & (r > 0.0)
        rate = np.average(vr[inner] / r[inner], weights=mass_mg[inner]) / 1e3 if inner.any() else float("nan")
        return g.attrs["time"] * 1e6, masses, rate


def main(dirs):
    print("run | t us | m(r<0.5) mg | m(r<1) mg | m(r<5) mg | v_r/r (r<5) 1/ms")
    for d in dirs:
        t, m, rate = core(d)
        print(f"{d} | {t:.2f} | {m[0]:.2f} | {m[1]:.2f} | {m[2]:.2f} | {rate:.1f}")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1:])
