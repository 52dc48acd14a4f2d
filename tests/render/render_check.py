#!/usr/bin/env python3
"""tools/icedem-render on a real run (tests/cases/tiny.toml with snapshots):
  render_check.py --icedem BIN --case TOML --work DIR --backend matplotlib|paraview
- one PNG per chosen snapshot, a GIF with one frame per snapshot;
- the pictures show the physics: no damaged element at t = 0, many at the
  end (the tiny sheet breaks ~280 bonds against the pile); the pile drawn
  in every frame; the speed colouring and the contact-force colouring run;
- a folder without snapshots: exit 2, one line naming the fix.
The paraview backend is checked only where pvpython and Xvfb exist (exit
77, skipped, otherwise: ParaView is not installed by install-deps)."""
import argparse
import os
import shutil
import subprocess
import sys

import numpy as np
from PIL import Image

HERE = os.path.dirname(os.path.abspath(__file__))
RENDER = os.path.join(HERE, "..", "..", "tools", "icedem-render")


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def run(cmd, rc=0):
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=600,
                       env=dict(os.environ, OMP_NUM_THREADS="1"))
    if p.returncode != rc:
        fail("%s: exit %d, expected %d\n%s\n%s" % (" ".join(cmd), p.returncode, rc, p.stdout[-2000:],
                                                   p.stderr[-2000:]))
    return p


def rgb(path):
    return np.asarray(Image.open(path).convert("RGB")).astype(int)


def bright(img):
    """Pixels of the upper half of both colour maps (inferno: orange to
    yellow; viridis: green to yellow): a damaged, loaded or moving element."""
    r, g, b = img[..., 0], img[..., 1], img[..., 2]
    return int(((g > 120) & (b < 110) & (r + g > 300)).sum())


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--icedem", required=True)
    ap.add_argument("--case", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--python", default=sys.executable)
    ap.add_argument("--backend", default="matplotlib")
    a = ap.parse_args()
    if a.backend == "paraview" and not (shutil.which("pvpython") and shutil.which("Xvfb")):
        print("SKIPPED: ParaView (pvpython) or Xvfb not installed")
        sys.exit(77)
    shutil.rmtree(a.work, ignore_errors=True)
    out = os.path.join(a.work, "tiny")
    run([a.icedem, "run", a.case, "--out", out, "--quiet", "--set", "output.snapshot_interval=0.01"])
    n_snap = len([f for f in os.listdir(os.path.join(out, "snapshots")) if f.endswith(".h5")])
    render = [a.python, RENDER]
    p = run(render + [out, "--backend", a.backend, "--snapshots", "first,last", "--movie", "gif",
                      "--out", os.path.join(a.work, "damage")])
    print(p.stdout.strip())
    first = os.path.join(a.work, "damage", "damage_000000.png")
    last = os.path.join(a.work, "damage", "damage_%06d.png" % (n_snap - 1))
    gif = os.path.join(a.work, "damage", "damage.gif")
    for f in (first, last, gif):
        if not os.path.exists(f):
            fail("missing " + f)
    frames = Image.open(gif).n_frames
    if frames != n_snap:
        fail("the GIF has %d frames, the run %d snapshots" % (frames, n_snap))
    img0, img1 = rgb(first), rgb(last)
    # The colour bar is bright in both; the elements only at the end (no
    # damage at t = 0): a disc of damage >= ~0.55 is ~100 pixels.
    if bright(img1) - bright(img0) < 1000:
        fail("damage colouring: %d bright pixels at t = 0, %d at the end (expected many more)"
             % (bright(img0), bright(img1)))
    # The pile: a dark grey disc (matplotlib 0.15 grey, ParaView's shaded cylinder).
    for name, img in (("first", img0), ("last", img1)):
        dark = int((np.abs(img - 38).max(axis=2) <= 12).sum())
        if dark < 500:
            fail("no pile in the %s picture (%d dark pixels)" % (name, dark))
    print("damage: %d frames; bright pixels %d at t = 0, %d at the end" % (frames, bright(img0),
                                                                          bright(img1)))
    for field in ("velocity", "contact_force"):
        d = os.path.join(a.work, field)
        run(render + [out, "--backend", a.backend, "--color", field, "--snapshots", "first,t=0.05",
                      "--movie", "none", "--out", d])
        png = sorted(f for f in os.listdir(d) if f.endswith(".png"))
        # At rest (t = 0) nothing moves or touches; at 0.05 s the crushing does.
        b = [bright(rgb(os.path.join(d, f))) for f in png]
        if len(png) != 2 or b[1] - b[0] < 200:
            fail("%s colouring: %s, bright pixels %s (expected many more at 0.05 s)" % (field, png, b))
        print("%s: %s, bright pixels %s" % (field, png, b))
    # Bad input: one line, exit 2.
    empty = os.path.join(a.work, "empty")
    os.makedirs(empty)
    p = run(render + [empty], rc=2)
    if len(p.stderr.strip().splitlines()) != 1 or "history.h5" not in p.stderr:
        fail("bad input message: %r" % p.stderr)
    shutil.copy(os.path.join(out, "history.h5"), empty)
    p = run(render + [empty], rc=2)
    if len(p.stderr.strip().splitlines()) != 1 or "output.snapshot_interval" not in p.stderr:
        fail("no-snapshot message: %r" % p.stderr)
    print("PASS")


if __name__ == "__main__":
    main()
