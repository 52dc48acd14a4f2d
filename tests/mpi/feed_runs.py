#!/usr/bin/env python3
"""Whole-run tests of endless ice (ice.feed, docs/physics.md section 10) on
tests/cases/feed_strip.toml (a 0.4 m sheet at 2 m/s: a column fed every
22 ms, clearing from about 0.1 s on):

  ranks                the history is bit for bit the same on 1, 2 and 3 ranks
                       (h5diff, no tolerance) through feed events and removals
  restart NP1 NP2      a run checkpointed mid-feed (after removals began) and
                       continued on NP2 ranks equals the uninterrupted run:
                       /history, the final checkpoint's particles and feed state
  bounded              to 0.3 s: 0.6 m of ice through a 0.4 m sheet; the count
                       stays bounded, most of the fed ice is cleared, the pile
                       is loaded at the end
  plain                the fed sheet against the equally long plain sheet until
                       the plain one's x- end would matter: identical before
                       the first feed event, the same impulse on the pile

Needs h5py and h5diff (hdf5-tools), like checkpoint_restart.py.
"""
import argparse
import glob
import json
import os
import shutil
import subprocess
import sys

import h5py
import numpy as np

ARGS = None


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def command(np_, args):
    exe = [ARGS.icedem] + [str(a) for a in args]
    if np_ == 1:
        return exe
    return [ARGS.mpiexec, ARGS.np_flag, str(np_), "--allow-run-as-root", "--oversubscribe",
            "--bind-to", "none"] + exe


def run(np_, args):
    e = dict(os.environ)
    e["OMP_NUM_THREADS"] = "1"
    p = subprocess.run(command(np_, args), env=e, capture_output=True, text=True, timeout=600)
    if p.returncode != 0:
        fail("%s: exit code %d\nstdout:\n%s\nstderr:\n%s" % (" ".join(command(np_, args)),
             p.returncode, p.stdout[-3000:], p.stderr[-3000:]))
    return p.stdout


def fresh(name):
    d = os.path.join(ARGS.work, name)
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(d)
    return d


def h5diff(a, b, obj):
    p = subprocess.run(["h5diff", "-r", a, b, obj, obj], capture_output=True, text=True)
    if p.returncode != 0:
        fail("h5diff %s %s %s: differences\n%s" % (a, b, obj,
             "\n".join(p.stdout.splitlines()[:40]) + p.stderr))


def history(out):
    with h5py.File(os.path.join(out, "history.h5"), "r") as f:
        return {k: f["history"][k][()] for k in f["history"]}, dict(f.attrs)


def dt():
    return json.loads(run(1, ["info", ARGS.case, "--json"]))["dt"]


def feed_run(np_, out, end, extra=()):
    return run(np_, ["run", ARGS.case, "--out", out, "--quiet", "--end-time", "%.9g" % end]
               + list(extra))


def scenario_ranks():
    # 0.14 s: six columns fed, elements cleared downstream from about 0.1 s.
    w = fresh("ranks")
    for np_ in (1, 2, 3):
        feed_run(np_, os.path.join(w, "np%d" % np_), 0.14)
    for np_ in (2, 3):
        h5diff(os.path.join(w, "np1", "history.h5"), os.path.join(w, "np%d" % np_, "history.h5"),
               "/history")
    h, _ = history(os.path.join(w, "np1"))
    fed, removed = int(h["particles_fed_total"][-1]), int(h["particles_removed_total"][-1])
    # The comparison means something only with both kinds of event in it.
    if fed == 0 or removed == 0:
        fail("ranks: fed %d, removed %d: the run has no feed or no removal, too weak" % (fed, removed))
    if int(h["bond_failures_total"][-1]) == 0 or int(h["pile_contacts"].max()) == 0:
        fail("ranks: no crushing in the compared run, too weak")
    print("1, 2 and 3 ranks: identical histories through %d fed and %d removed elements"
          % (fed, removed))


def scenario_restart(np1, np2):
    w = fresh("restart_%dto%d" % (np1, np2))
    step = int(round(0.12 / dt()))  # mid-feed: after the first removals
    end = 0.15
    common = ["--set", "output.checkpoint_steps=%d" % step, "--set", "output.checkpoint_keep=10"]
    ref, part = os.path.join(w, "ref"), os.path.join(w, "part")
    feed_run(np1, ref, end, common)
    feed_run(np1, part, (step + 40) * dt(), common)  # a run killed past its checkpoint
    ck = os.path.join(part, "checkpoints", "ckpt_%012d.h5" % step)
    if not os.path.exists(ck):
        fail("no checkpoint at step %d" % step)
    with h5py.File(ck, "r") as f:
        if "feed_state" not in f:
            fail("the checkpoint carries no /feed_state")
        fs = f["feed_state"][()]
        if fs[1] < 1 or fs[3] < 1:
            fail("checkpoint at step %d is not mid-feed (columns fed %d, removed %d)"
                 % (step, fs[1], fs[3]))
        n = int(f.attrs["particles"])
        gid = f["particles"]["gid"][()]
        if len(gid) != n or np.any(np.diff(gid) <= 0) or gid[-1] < n:
            fail("checkpoint rows: gids must ascend with the gaps of the removed")
    run(np2, ["run", ARGS.case, "--out", part, "--quiet", "--end-time", "%.9g" % end,
              "--restart", ck] + common)
    h5diff(os.path.join(ref, "history.h5"), os.path.join(part, "history.h5"), "/history")
    last = lambda o: sorted(glob.glob(os.path.join(o, "checkpoints", "ckpt_*.h5")))[-1]
    a, b = last(ref), last(part)
    if os.path.basename(a) != os.path.basename(b):
        fail("final checkpoints at different steps: %s %s" % (a, b))
    h5diff(a, b, "/particles")
    h5diff(a, b, "/feed_state")
    print("restart mid-feed %d -> %d ranks at step %d (%d columns fed, %d removed): bit for bit"
          % (np1, np2, step, fs[1], fs[3]))


def scenario_bounded():
    w = fresh("bounded")
    feed_run(1, w, 0.3)
    h, _ = history(w)
    n0 = int(h["particles"][0])
    fed, removed = int(h["particles_fed_total"][-1]), int(h["particles_removed_total"][-1])
    # The ice travelled (0.6 m) farther than the sheet is long (0.4 m): a
    # plain sheet of this length would have run out; the feed brought more
    # elements than the sheet had.
    if fed <= n0:
        fail("bounded: %d fed of %d: the run is too short to prove anything" % (fed, n0))
    # Bounded: in the second half the count does not grow with the ice fed.
    # A column arrives every 22 ms, so the count swings by a column or two
    # around its steady level; it must stay below the initial count plus the
    # debris region, and half the fed ice (at least) has been cleared.
    half = h["time"] >= 0.5 * h["time"][-1]
    growth = int(h["particles"][half].max()) - int(h["particles"][half].min())
    fed_second_half = int(h["particles_fed_total"][-1] - h["particles_fed_total"][half][0])
    if growth >= fed_second_half:
        fail("bounded: the count grew by %d in the second half, as much as was fed (%d)"
             % (growth, fed_second_half))
    if removed < fed // 2:
        fail("bounded: %d removed of %d fed" % (removed, fed))
    if int(h["particles"][-1]) != n0 + fed - removed:
        fail("bounded: particles %d != initial + fed - removed" % int(h["particles"][-1]))
    # Still crushing at the end: at 2 m/s on a fixed pile the front breaks
    # and rebounds, so contact is intermittent (an eighth of the samples);
    # over the last 0.05 s (a dozen impacts) the pile must be hit, bonds must
    # keep failing and the mean load must push the pile downstream.
    tail = h["time"] >= h["time"][-1] - 0.05
    hit = float((h["pile_contacts"][tail] > 0).mean())
    broke = int(h["bond_failures_total"][-1] - h["bond_failures_total"][tail][0])
    load = float(h["force_x"][tail].mean())
    if hit == 0.0 or broke == 0 or load <= 0.0:
        fail("bounded: the pile is not loaded at the end (contact in %.0f %% of the samples, "
             "%d failures, mean force %.4g N)" % (100 * hit, broke, load))
    print("bounded: %d elements at the start, %d to %d in the second half, %d fed, %d removed "
          "(%.3f kg); at the end: contact in %.0f %% of the samples, %d failures, mean load %.4g N"
          % (n0, h["particles"][half].min(), h["particles"][half].max(), fed, removed,
             h["removed_mass_total"][-1], 100 * hit, broke, load))


def scenario_plain():
    """The fed sheet against the same plain sheet (equally long, 0.4 m) until
    the plain one's x- end would matter: its boundary rows reach 2 Dp from
    the pile at (L - 2 Dp) / V = 0.1 s. The feed is bookkeeping, so the
    loads must agree until then."""
    w = fresh("plain")
    # icedem info: the domain each needs. Without feed L >= V t_end + 2 Dp
    # = 2 x 0.3 + 0.2 = 0.8 m; with it nb D + L + r + gap + Dp/2 + clearing
    # = 0.1344 + 0.4 + 0.0224 + 0.005 + 0.05 + 0.15 = 0.7618 m.
    text = run(1, ["info", ARGS.case])
    line = [l for l in text.splitlines() if l.startswith("domain length")]
    if not line or "= 0.8 m" not in line[0] or "0.7618 m of domain" not in line[0]:
        fail("plain: icedem info does not print the domain lengths: %s" % line)
    end = 0.1
    h = {}
    for name, extra in (("fed", []), ("plain", ["--set", "ice.feed=false"])):
        feed_run(1, os.path.join(w, name), end, extra)
        h[name], _ = history(os.path.join(w, name))
    fed, plain = h["fed"], h["plain"]
    if int(fed["particles_fed_total"][-1]) == 0 or int(plain["particles_fed_total"][-1]) != 0:
        fail("plain: the fed run must feed, the plain one must not")
    # Identical states until the first feed event: the feed's bookkeeping
    # (the drift sum, the extra rebuild) changes nothing by itself.
    first = int(np.nonzero(fed["particles_fed_total"] > 0)[0][0])
    for k in ("force_x", "force_y", "pile_contacts", "bond_failures_total"):
        if not np.array_equal(fed[k][:first], plain[k][:first]):
            fail("plain: %s differs before the first feed event" % k)
    # Afterwards the sheets differ upstream (a released row and a new driven
    # one behind it, against a row still driven), and the crushing at the
    # pile is chaotic, so a rounding-level difference changes the failure
    # sequence: compare the impulse on the pile over the window. Runs of
    # the plain sheet that differ in rounding only (pile.gap moved by 1e-12
    # m) differ by up to 2.9 % in it (measured, docs/physics.md section 10);
    # --impulse-tol allows about three times that, 10 %.
    dt_s = float(fed["time"][1] - fed["time"][0])
    impulse = {k: float(v["force_x"].sum()) * dt_s for k, v in h.items()}
    rel = abs(impulse["fed"] - impulse["plain"]) / abs(impulse["plain"])
    print("plain: identical for %d samples (to the first feed); impulse on the pile to %.2f s: "
          "fed %.4g N s, plain %.4g N s (%.1f %%)" % (first, end, impulse["fed"],
                                                     impulse["plain"], 100 * rel))
    if rel > ARGS.impulse_tol:
        fail("plain: the fed sheet's impulse differs by %.1f %% (allowed %.0f %%)"
             % (100 * rel, 100 * ARGS.impulse_tol))


def main():
    global ARGS
    ap = argparse.ArgumentParser()
    ap.add_argument("--icedem", required=True)
    ap.add_argument("--case", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--mpiexec", default="mpirun")
    ap.add_argument("--np-flag", default="-np")
    # plain: the relative impulse difference allowed (see scenario_plain).
    ap.add_argument("--impulse-tol", type=float, default=0.10)
    ap.add_argument("scenario")
    ap.add_argument("args", nargs="*")
    ARGS = ap.parse_args()
    os.makedirs(ARGS.work, exist_ok=True)
    s = ARGS.scenario
    if s == "ranks":
        scenario_ranks()
    elif s == "restart":
        scenario_restart(int(ARGS.args[0]), int(ARGS.args[1]))
    elif s == "bounded":
        scenario_bounded()
    elif s == "plain":
        scenario_plain()
    else:
        fail("unknown scenario " + s)


if __name__ == "__main__":
    main()
