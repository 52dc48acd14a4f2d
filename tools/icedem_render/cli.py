"""Command line of icedem-render: choose the snapshots, the colouring and the
backend; write the PNGs and the movie."""
import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile

from . import matplotlib_frames
from .colour_scale import colour_range
from .movie import movie_format, write_movie
from .run_data import FIELDS, RenderError, choose, load_run
from .virtual_display import available as xvfb_available, virtual_display

HERE = os.path.dirname(os.path.abspath(__file__))


def paraview_available():
    return shutil.which("pvpython") is not None and xvfb_available()


def parse(argv):
    ap = argparse.ArgumentParser(prog="icedem-render", description=__doc__)
    ap.add_argument("run_dir", metavar="RUN_DIR", help="a run's --out folder (snapshots.xdmf, history.h5)")
    ap.add_argument("--color", "--colour", dest="field", choices=sorted(FIELDS), default="damage",
                    help="element colouring (default damage: mean bond damage, broken = 1)")
    ap.add_argument("--snapshots", default="last",
                    help="PNGs of: last (default), first, all, or indices and times, e.g. 0,25,t=0.5")
    ap.add_argument("--movie", choices=("auto", "mp4", "gif", "none"), default="auto",
                    help="a movie of every snapshot: mp4 where ffmpeg exists, else gif (auto)")
    ap.add_argument("--fps", type=float, default=10.0, help="movie frames per second (default 10)")
    ap.add_argument("--backend", choices=("auto", "paraview", "matplotlib"), default="auto",
                    help="auto: ParaView where pvpython and Xvfb exist, else matplotlib")
    ap.add_argument("--out", help="output folder (default RUN_DIR/render)")
    return ap.parse_args(argv)


def frame_title(run, snap, field):
    return f"{run.case_name}: t = {snap.time:.3f} s (snapshot {snap.index}), {FIELDS[field][1]}"


def render_paraview(run, jobs, field, vrange, box):
    """jobs: [(snapshot, png)] rendered by one pvpython on a private Xvfb."""
    size = (1200, max(400, int(1200 * (box[3] - box[2]) / (box[1] - box[0])) + 120))
    spec = {"xdmf": os.path.join(run.folder, "snapshots.xdmf"), "field": field,
            "array": FIELDS[field][0], "label": FIELDS[field][1], "range": list(vrange),
            "element_diameter": run.element_diameter, "pile_diameter": run.pile_diameter,
            "pile_height": 10.0 * run.element_diameter, "box": list(box), "size": list(size),
            "frames": [{"time": s.time, "pile": list(run.pile_centre(s.time)), "png": png,
                        "title": frame_title(run, s, field)} for s, png in jobs]}
    with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as f:
        json.dump(spec, f)
    try:
        with virtual_display(*size) as env:
            p = subprocess.run(["pvpython", os.path.join(HERE, "paraview_frames.py"), f.name],
                               capture_output=True, text=True, env=env)
    finally:
        os.unlink(f.name)
    missing = [png for _, png in jobs if not os.path.exists(png)]
    if p.returncode != 0 or missing:
        raise RuntimeError(f"pvpython failed (exit {p.returncode}): {p.stderr.strip()[-400:]}; "
                           f"--backend matplotlib renders without ParaView")


def render(run, jobs, field, vrange, box, backend):
    if backend == "paraview":
        render_paraview(run, jobs, field, vrange, box)
    else:
        for snap, png in jobs:
            matplotlib_frames.draw(run, snap, field, vrange, box, png)


def main(argv=None):
    a = parse(sys.argv[1:] if argv is None else argv)
    try:
        run = load_run(a.run_dir)
        chosen = choose(run, a.snapshots)
        fmt = None if a.movie == "none" else movie_format(a.movie)
        if a.fps <= 0:
            raise RenderError(f"--fps {a.fps:g}: must be positive")
        backend = a.backend
        if backend == "auto":
            backend = "paraview" if paraview_available() else "matplotlib"
        elif backend == "paraview" and not paraview_available():
            raise RenderError("--backend paraview: pvpython and Xvfb are needed "
                              "(apt-get install paraview xvfb); --backend matplotlib needs neither")
    except RenderError as e:
        print(f"icedem-render: error: {e}", file=sys.stderr)
        return 2
    out = os.path.abspath(a.out or os.path.join(run.folder, "render"))
    os.makedirs(out, exist_ok=True)
    movie_snaps = run.snapshots if fmt else []
    every = sorted({s.path: s for s in chosen + movie_snaps}.values(), key=lambda s: s.time)
    vrange = colour_range(every, a.field)
    box = matplotlib_frames.view_box(run, every)
    pngs = [(s, os.path.join(out, f"{a.field}_{s.index:06d}.png")) for s in chosen]
    render(run, pngs, a.field, vrange, box, backend)
    for _, png in pngs:
        print(f"picture: {png}")
    if fmt:
        with tempfile.TemporaryDirectory(prefix="icedem-render-") as tmp:
            frames = [(s, os.path.join(tmp, f"frame_{k:05d}.png")) for k, s in enumerate(movie_snaps)]
            render(run, frames, a.field, vrange, box, backend)
            path = os.path.join(out, f"{a.field}.{fmt}")
            write_movie([f for _, f in frames], path, fmt, a.fps)
        print(f"movie: {path} ({len(movie_snaps)} frames, {a.fps:g} fps, {backend})")
    return 0
