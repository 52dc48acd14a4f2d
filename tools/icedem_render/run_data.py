"""What a picture needs from a run folder: the snapshot series (from
snapshots.xdmf, the index ParaView reads too), the element diameter and the
pile's axis, diameter and motion (from history.h5)."""
import os
import tomllib
import xml.etree.ElementTree as ET
from dataclasses import dataclass

import h5py
import numpy as np

# Colourings: name -> (snapshot dataset, label). velocity is its magnitude.
FIELDS = {
    "damage": ("mean_damage", "mean bond damage (broken = 1)"),
    "contact_force": ("contact_force", "contact force [N]"),
    "velocity": ("velocity", "speed [m/s]"),
}


class RenderError(Exception):
    """Bad input: one line, exit code 2."""


@dataclass
class Snapshot:
    index: int
    time: float
    path: str


@dataclass
class Run:
    folder: str
    case_name: str
    snapshots: list
    element_diameter: float
    pile_diameter: float
    pile_axis: tuple          # (x, y) of the pile axis at rest [m]
    history_time: np.ndarray
    pile_x: np.ndarray
    pile_y: np.ndarray

    def pile_centre(self, t):
        """The pile axis at time t (its displacement interpolated in the history)."""
        return (self.pile_axis[0] + float(np.interp(t, self.history_time, self.pile_x)),
                self.pile_axis[1] + float(np.interp(t, self.history_time, self.pile_y)))


def _snapshot_list(folder):
    xdmf = os.path.join(folder, "snapshots.xdmf")
    if not os.path.exists(xdmf):
        raise RenderError(f"{folder}: no snapshots.xdmf; run the case with "
                          f"--set output.snapshot_interval=SECONDS (e.g. 0.02) to get snapshots")
    snaps = []
    for grid in ET.parse(xdmf).getroot().iter("Grid"):
        if grid.get("GridType") == "Collection":
            continue
        time = grid.find("Time")
        item = grid.find("Geometry/DataItem")
        if time is None or item is None:
            continue
        path = os.path.join(folder, item.text.strip().split(":")[0])
        with h5py.File(path, "r") as f:
            index = int(f.attrs["index"])
        snaps.append(Snapshot(index, float(time.get("Value")), path))
    if not snaps:
        raise RenderError(f"{xdmf}: no snapshot listed")
    return sorted(snaps, key=lambda s: s.time)


def load_run(folder):
    folder = os.path.abspath(folder)
    if not os.path.isdir(folder):
        raise RenderError(f"RUN_DIR {folder}: not a folder (give the --out folder of a run)")
    hist = os.path.join(folder, "history.h5")
    if not os.path.exists(hist):
        raise RenderError(f"{folder}: no history.h5 (the pile's position comes from it)")
    snaps = _snapshot_list(folder)
    with h5py.File(hist, "r") as f:
        text = f.attrs["config"]
        cfg = tomllib.loads(text.decode() if isinstance(text, bytes) else str(text))
        t = f["/history/time"][:]
        px, py = f["/history/pile_x"][:], f["/history/pile_y"][:]
        speed = f["/history/ice_speed"][:]
        name = f.attrs["case_name"]
        case_name = name.decode() if isinstance(name, bytes) else str(name)
    d = float(cfg["ice"]["element_diameter"])
    pile_d = float(cfg["pile"]["diameter"])
    gap = float(cfg["pile"]["gap"])
    gap = d if gap < 0 else gap
    # The pile stands gap + r from the sheet's front at t = 0 (src/simulation.cpp):
    # axis x = max lattice x + r + gap + R; y = pile.y, or the sheet's centre.
    first = snaps[0]
    with h5py.File(first.path, "r") as f:
        pos = f["/position"][:].astype(np.float64)
    front = pos[:, 0].max()
    if first.time > 0.0:
        # A series without its t = 0 snapshot: take back the drift since then.
        upto = t <= first.time
        front -= float(np.trapz(speed[upto], t[upto]))
    axis_x = front + 0.5 * d + gap + 0.5 * pile_d
    y_cfg = float(cfg["pile"]["y"])
    axis_y = y_cfg if y_cfg >= 0 else 0.5 * (pos[:, 1].min() + pos[:, 1].max())
    return Run(folder, case_name, snaps, d, pile_d, (axis_x, axis_y), t, px, py)


def read_snapshot(snap, field):
    """Positions [N, 3], the colouring values [N], boundary flags [N]."""
    with h5py.File(snap.path, "r") as f:
        pos = f["/position"][:].astype(np.float64)
        data = f["/" + FIELDS[field][0]][:].astype(np.float64)
        boundary = f["/boundary"][:] != 0
    if data.ndim == 2:
        data = np.linalg.norm(data, axis=1)
    return pos, data, boundary


def choose(run, spec):
    """The snapshots named by --snapshots: all, or a comma list of first, last,
    indices (as in snap_<index>.h5) and times (t=0.5: the nearest)."""
    snaps = run.snapshots
    if spec == "last":
        return [snaps[-1]]
    if spec == "first":
        return [snaps[0]]
    if spec == "all":
        return list(snaps)
    chosen = []
    for part in spec.split(","):
        part = part.strip()
        if part in ("first", "last"):
            chosen.append(snaps[0] if part == "first" else snaps[-1])
        elif part.startswith("t="):
            try:
                t = float(part[2:])
            except ValueError:
                raise RenderError(f"--snapshots {spec}: '{part}' is not a time (t=SECONDS)") from None
            chosen.append(min(snaps, key=lambda s: abs(s.time - t)))
        else:
            try:
                i = int(part)
            except ValueError:
                raise RenderError(f"--snapshots {spec}: '{part}' is neither an index nor t=SECONDS; "
                                  f"use last, first, all, or e.g. 0,25,t=0.5") from None
            match = [s for s in snaps if s.index == i]
            if not match:
                raise RenderError(f"--snapshots {spec}: no snapshot of index {i} (indices "
                                  f"{snaps[0].index} .. {snaps[-1].index})")
            chosen.append(match[0])
    return chosen
