# SPDX-License-Identifier: BSD-3-Clause
"""Loads a shearjam run directory into numpy arrays (Debian's python3-h5py and numpy only).

    from shearjam_analysis import runs
    run = runs.load("runs/quickstart")
    run.summary["eta_r"]             # summary.json as a dict
    run.series["eta_r"]              # series.csv: one array per column
    run.strain, run.time             # per trajectory frame (F)
    run.position                     # F x N x 3 [a], wrapped into the box
    run.velocity, run.angular_velocity
    run.radius, run.species          # N
    run.edges                        # F x 3 x 3 sheared cell vectors as rows
    run.offset                       # F: Lees-Edwards x shift of the image at y + Ly
    run.observables["Z"]             # F: strain, shear_rate, eta_r, N1, N2, pressure, Z, ...
    c = run.contacts(k)              # frame k: dict of pair (C x 2), branch, normal_force,
                                     # tangential_force, rolling_torque, state (C ...)
    run.nonaffine_velocity           # F x N x 3: velocity minus the affine gammadot*y e_x

Contact state bits: 1 in contact, 2 sliding, 4 rolling capped, 8 friction active.
`python3 -m shearjam_analysis.runs DIR...` prints a short description of each run.
"""
import os
import sys

import h5py
import numpy as np

from .tables import read_columns, read_json

IN_CONTACT, SLIDING, ROLLING_CAPPED, FRICTION_ACTIVE = 1, 2, 4, 8


class Run:
    def __init__(self, directory):
        self.directory = directory
        self.summary = read_json(os.path.join(directory, "summary.json"), missing_ok=True)
        self.series = read_columns(os.path.join(directory, "series.csv"), missing_ok=True)
        path = os.path.join(directory, "trajectory.h5")
        self._file = h5py.File(path, "r") if os.path.exists(path) else None
        if self._file is None:
            return
        f = self._file
        part = f["particles/all"]
        self.radius = part["radius"][()]
        self.species = part["species"][()]
        self.position = part["position/value"][()]
        self.velocity = part["velocity/value"][()]
        self.angular_velocity = part["angular_velocity/value"][()]
        self.step = part["position/step"][()]
        self.time = part["position/time"][()]
        self.edges = part["box/edges/value"][()]
        obs = f["observables"]
        self.observables = {k: obs[k]["value"][()] for k in obs if "value" in obs[k]}
        self.strain = self.observables["strain"]
        self.offset = self.observables["lees_edwards_offset"]
        self.shear_rate = self.observables["shear_rate"]
        self.input = f["parameters"].attrs["shearjam_input"]
        if isinstance(self.input, bytes):
            self.input = self.input.decode()

    @property
    def frames(self):
        return 0 if self._file is None else len(self.strain)

    @property
    def box(self):
        """Lx, Ly, Lz (constant over the run)."""
        e = self.edges[0]
        return np.array([e[0, 0], e[1, 1], e[2, 2]])

    @property
    def nonaffine_velocity(self):
        v = self.velocity.copy()
        v[:, :, 0] -= self.shear_rate[:, None] * self.position[:, :, 1]
        return v

    def contacts(self, frame):
        """The touching pairs of one frame (forces in the run's force unit)."""
        f = self._file
        n = int(f["observables/contacts/count/value"][frame])
        out = {"pair": f["connectivity/contacts/value"][frame, :n]}
        for name in ("branch", "normal_force", "tangential_force", "rolling_torque", "state"):
            out[name] = f["observables/contacts/" + name + "/value"][frame, :n]
        return out

    def minimum_image(self, d, frame):
        """Lees-Edwards minimum image of separations d (... x 3) at one frame."""
        L = self.box
        d = np.array(d, dtype=float)
        up = d[..., 1] > 0.5 * L[1]
        down = d[..., 1] < -0.5 * L[1]
        d[..., 1] -= L[1] * up - L[1] * down
        d[..., 0] -= self.offset[frame] * up - self.offset[frame] * down
        for a in (0, 2):
            d[..., a] -= L[a] * np.floor(d[..., a] / L[a] + 0.5)
        return d


def load(directory):
    return Run(directory)




if __name__ == "__main__":
    for d in sys.argv[1:] or ["."]:
        r = load(d)
        print(f"{d}: {r.frames} frames, {len(r.radius) if r.frames else 0} particles, "
              f"strain {r.strain[-1] if r.frames else 0:.4g}, "
              f"eta_r {r.summary.get('eta_r', float('nan')):.5g}")
