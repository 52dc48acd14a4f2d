#!/usr/bin/env python3
"""Whole-run tests of checkpoints, restarts, signals and snapshots (issue 4).

Each scenario runs the real `icedem` program on tests/cases/tiny.toml and
checks its files with h5py / h5diff / xml.etree:

  restart NP1 NP2 HOW OFFSET      a run to T versus a run to T/2 on NP1 ranks
                                 continued to T on NP2 ranks (HOW: `run --restart`
                                 or `restart`; checkpoint OFFSET steps from a
                                 history sample): /history and the final
                                 checkpoint's particles identical (h5diff, no
                                 tolerance)
  sigkill                        SIGKILL in the middle of a checkpoint write:
                                 the previous checkpoint is intact and
                                 continues exactly; the .tmp is never taken
  signal NP TERM|USR1            the signal leaves a checkpoint, exit code 3;
                                 the restart continues history and snapshots
                                 exactly
  refusals NP                    unusable checkpoints: exit code 2, one line
  no_final_checkpoint            output.checkpoint_at_end = false: the periodic
                                 checkpoints only, none at the end
  snapshots NP                   snapshot files and the XDMF index, read back

Needs Debian's /usr/bin/python3 (h5py) and h5diff (hdf5-tools).
"""
import argparse
import glob
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time
import xml.etree.ElementTree as ET

import h5py
import numpy as np

ARGS = None


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def command(np_, args):
    exe = [ARGS.icedem] + [str(a) for a in args]
    if np_ is None or np_ == 1:  # singleton MPI: the process is icedem itself (signals, kill)
        return exe
    return [ARGS.mpiexec, ARGS.np_flag, str(np_), "--allow-run-as-root", "--oversubscribe",
            "--bind-to", "none"] + exe


def env(extra=None):
    e = dict(os.environ)
    e["OMP_NUM_THREADS"] = "1"
    e.pop("ICEDEM_TEST_CHECKPOINT_DELAY_MS", None)
    e.update(extra or {})
    return e


def run(np_, args, rc=0, extra_env=None):
    p = subprocess.run(command(np_, args), env=env(extra_env), capture_output=True, text=True,
                       timeout=300)
    if rc is not None and p.returncode != rc:
        fail("%s: exit code %d, expected %d\nstdout:\n%s\nstderr:\n%s" %
             (" ".join(command(np_, args)), p.returncode, rc, p.stdout[-3000:], p.stderr[-3000:]))
    return p


def h5diff(a, b, obj):
    p = subprocess.run(["h5diff", "-r", a, b, obj, obj], capture_output=True, text=True)
    if p.returncode != 0:
        fail("h5diff %s %s %s: differences\n%s" % (a, b, obj, "\n".join(p.stdout.splitlines()[:40])
                                                    + p.stderr))


def fresh(name):
    d = os.path.join(ARGS.work, name)
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(d)
    return d


def checkpoints(out):
    return sorted(glob.glob(os.path.join(out, "checkpoints", "ckpt_" + "[0-9]" * 12 + ".h5")))


def info():
    p = run(None, ["info", ARGS.case, "--json"])
    return json.loads(p.stdout)


def check_history(ref, got, t_restart):
    """Same rows as the reference, evenly spaced, failures after the restart."""
    h5diff(ref, got, "/history")
    with h5py.File(got, "r") as f:
        t = f["/history/time"][:]
        total = f["/history/bond_failures_total"][:]
        contacts = f["/history/pile_contacts"][:]
        dt_sample = f.attrs["sample_interval"]
    d = np.diff(t)
    if len(t) < 10 or not np.all(d > 0) or np.max(np.abs(d - dt_sample)) > 1e-9 * dt_sample + 1e-15:
        fail("history times are not one sample apart (duplicated or missing rows)")
    after = t > t_restart
    if not after.any() or total[-1] <= total[~after][-1] or contacts[after].max() <= 0:
        fail("nothing happens after the restart (no failures or no contact): comparison too weak")
    print("history: %d rows identical, %d after the restart at t = %.6g s, %d bond failures in all"
          % (len(t), int(after.sum()), t_restart, int(total[-1])))


# ---------------------------------------------------------------------------


def scenario_restart(np1, np2, how, offset):
    """Checkpoint `offset` steps from the 50th history sample (-1: just before
    it, 0: on it, +1: just after): the edge cases of continuing the history."""
    w = fresh("restart_%dto%d_%s" % (np1, np2, how))
    inf = info()
    every = int(round(0.0005 / inf["dt"]))  # tiny.toml: output.history_interval
    step = 50 * every + offset
    common = ["--quiet", "--set", "output.checkpoint_steps=%d" % step]
    ref, part = os.path.join(w, "ref"), os.path.join(w, "part")
    run(np1, ["run", ARGS.case, "--out", ref] + common)
    # The first run goes on past the checkpoint (as a killed run would have).
    run(np1, ["run", ARGS.case, "--out", part, "--end-time", "%.9g" % ((step + 40) * inf["dt"])] + common)
    ck = os.path.join(part, "checkpoints", "ckpt_%012d.h5" % step)
    if not os.path.exists(ck):
        fail("the first run left no checkpoint at step %d" % step)
    with h5py.File(ck, "r") as f:
        t_restart = float(f.attrs["time"])
        if int(f.attrs["rank_count"]) != np1:
            fail("rank_count attribute")
    if how == "run":
        run(np2, ["run", ARGS.case, "--out", part, "--restart", ck] + common)
    else:  # the configuration stored in the checkpoint, output into its run folder
        run(np2, ["restart", ck, "--end-time", "0.08", "--quiet"])  # tiny.toml: time.end_time
    check_history(os.path.join(ref, "history.h5"), os.path.join(part, "history.h5"), t_restart)
    a, b = checkpoints(ref)[-1], checkpoints(part)[-1]
    if os.path.basename(a) != os.path.basename(b):
        fail("final checkpoints at different steps: %s %s" % (a, b))
    h5diff(a, b, "/particles")
    h5diff(a, b, "/pile_state")
    with h5py.File(a, "r") as fa, h5py.File(b, "r") as fb:
        for k in ("step", "time", "failures_total", "failures_since_sample", "config_hash"):
            if fa.attrs[k] != fb.attrs[k]:
                fail("final checkpoint attribute %s differs: %s %s" % (k, fa.attrs[k], fb.attrs[k]))
    print("restart %d -> %d ranks (%s) at step %d (sample step %+d): bit for bit"
          % (np1, np2, how, step, offset))


def scenario_sigkill():
    w = fresh("sigkill")
    common = ["--quiet", "--set", "output.checkpoint_steps=300", "--set", "output.checkpoint_keep=2"]
    ref, out = os.path.join(w, "ref"), os.path.join(w, "killed")
    run(None, ["run", ARGS.case, "--out", ref] + common)
    ck_dir = os.path.join(out, "checkpoints")
    first = os.path.join(ck_dir, "ckpt_000000000300.h5")
    second_tmp = os.path.join(ck_dir, "ckpt_000000000600.h5.tmp")
    # 41 datasets at 40 ms each: a write takes ~1.6 s, the kill lands inside it.
    p = subprocess.Popen(command(None, ["run", ARGS.case, "--out", out] + common),
                         env=env({"ICEDEM_TEST_CHECKPOINT_DELAY_MS": "40"}),
                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 120
    while not (os.path.exists(first) and os.path.exists(second_tmp)):
        if p.poll() is not None or time.time() > deadline:
            p.kill()
            fail("the run ended before its second checkpoint write began")
        time.sleep(0.02)
    time.sleep(0.5)
    p.send_signal(signal.SIGKILL)
    p.wait()
    if p.returncode != -signal.SIGKILL:
        fail("the run was not killed in the write (exit %s)" % p.returncode)
    if not os.path.exists(second_tmp) or os.path.exists(second_tmp[:-4]):
        fail("expected a half-written %s and no complete file of that name" % second_tmp)
    print("killed during the write of", os.path.basename(second_tmp))
    with h5py.File(first, "r") as f:  # the previous checkpoint is whole
        n = int(f.attrs["particles"])
        if f["particles/x"].shape != (n,) or f["particles/bond_status"].shape != (n, 12):
            fail("previous checkpoint damaged")
    # The half-written file is refused if named explicitly ...
    r = run(None, ["run", ARGS.case, "--out", os.path.join(w, "tmp"), "--restart", second_tmp,
                   "--quiet"], rc=2)
    one_error_line(r.stderr, "")
    # ... and never taken for the latest checkpoint of the folder.
    r = run(None, ["restart", out])
    if "restarted from %s" % first not in r.stdout:
        fail("restart did not continue from the last complete checkpoint:\n" + r.stdout)
    if glob.glob(os.path.join(ck_dir, "*.tmp")):
        fail("a stale .tmp survived the restart")
    check_history(os.path.join(ref, "history.h5"), os.path.join(out, "history.h5"),
                  300 * info()["dt"])
    h5diff(checkpoints(ref)[-1], checkpoints(out)[-1], "/particles")
    print("SIGKILL during a write: previous checkpoint intact, restart exact")


def scenario_signal(np_, name):
    sig = getattr(signal, "SIG" + name)
    w = fresh("signal_%s_np%d" % (name, np_))
    common = ["--quiet", "--end-time", "0.1", "--set", "output.snapshot_interval=0.01"]
    ref, out = os.path.join(w, "ref"), os.path.join(w, "stopped")
    run(np_, ["run", ARGS.case, "--out", ref] + common)
    # One rank runs as the process itself (SIGTERM straight to it); on more,
    # mpirun forwards SIGUSR1 to every rank (SLURM signals every task).
    p = subprocess.Popen(command(None if np_ == 1 else np_, ["run", ARGS.case, "--out", out] + common),
                         env=env(), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    hist = os.path.join(out, "history.h5")
    deadline = time.time() + 120
    while not os.path.exists(hist):
        if p.poll() is not None or time.time() > deadline:
            fail("the run ended before it started stepping")
        time.sleep(0.01)
    time.sleep(0.4)
    p.send_signal(sig)
    so, se = p.communicate(timeout=120)
    if p.returncode != 3:
        fail("SIG%s: exit code %d, expected 3\n%s\n%s" % (name, p.returncode, so, se))
    ck = checkpoints(out)
    if len(ck) != 1:
        fail("expected the one checkpoint of the signal, found %s" % ck)
    with h5py.File(ck[0], "r") as f:
        step, t_stop = int(f.attrs["step"]), float(f.attrs["time"])
    if not 0 < step < info()["steps"] * 2:
        fail("checkpoint step %d" % step)
    print("SIG%s: checkpoint at step %d (t = %.6g s), exit code 3" % (name, step, t_stop))
    run(np_, ["restart", out, "--quiet"])
    check_history(os.path.join(ref, "history.h5"), hist, t_stop)
    # The snapshot series continues: the same files as the uninterrupted run.
    a = sorted(os.path.basename(x) for x in glob.glob(os.path.join(ref, "snapshots", "snap_*.h5")))
    b = sorted(os.path.basename(x) for x in glob.glob(os.path.join(out, "snapshots", "snap_*.h5")))
    if a != b or len(a) != 11:
        fail("snapshot series differ: %s vs %s" % (a, b))
    for s in a:
        for d in ("position", "velocity", "intact_bonds", "mean_damage", "contact_force", "gid"):
            h5diff(os.path.join(ref, "snapshots", s), os.path.join(out, "snapshots", s), "/" + d)
    check_xdmf(out, len(a))


def one_error_line(stderr, expect):
    lines = [l for l in stderr.splitlines() if l.startswith("icedem:")]
    if len(lines) != 1 or not lines[0].startswith("icedem: error: ") or expect not in lines[0]:
        fail("expected one line 'icedem: error: ...%s...', got:\n%s" % (expect, stderr))
    bad = [k for k in ("Segmentation", "Aborted", "terminate called", "HDF5-DIAG", "Traceback")
           if k in stderr]
    if bad:
        fail("crash or HDF5 error stack in the output: %s\n%s" % (bad, stderr))
    return lines[0]


def scenario_refusals(np_):
    w = fresh("refusals_np%d" % np_)
    good_run = os.path.join(w, "good")
    run(np_, ["run", ARGS.case, "--out", good_run, "--quiet", "--end-time", "0.002",
              "--set", "output.checkpoint_steps=50"])
    good = checkpoints(good_run)[-1]
    with h5py.File(good, "r") as f:
        good_hash = "%016x" % int(f.attrs["config_hash"])

    def variant(name, make):
        path = os.path.join(w, name + ".h5")
        shutil.copy(good, path)
        make(path)
        return path

    def truncate(p):
        with open(p, "r+b") as f:
            f.truncate(os.path.getsize(good) // 2)

    def garbage(p):
        with open(p, "wb") as f:
            f.write(b"this is not an HDF5 file\n" * 100)

    def version(p):
        with h5py.File(p, "r+") as f:
            f.attrs["format_version"] = np.int64(99)

    def drop(p):
        with h5py.File(p, "r+") as f:
            del f["particles/vx"]

    empty = os.path.join(w, "empty_folder")
    os.makedirs(empty)
    cases = [
        ("truncated", variant("truncated", truncate), [], "truncated or corrupt"),
        ("not HDF5", variant("garbage", garbage), [], "not a readable HDF5 file"),
        ("other format", variant("version", version), [], "format version 99"),
        ("missing dataset", variant("dropped", drop), [], "missing dataset /particles/vx"),
        ("other case", good, ["--set", "ice.speed=0.9"], "--force overrides"),
        ("other lattice", good, ["--set", "ice.width=0.5", "--force"], "particles"),
        ("no file", os.path.join(w, "none.h5"), [], "no such file"),
        ("no checkpoint in folder", empty, [], "no complete checkpoint"),
    ]
    if np_ > 1:  # the same refusal on every rank, no hang: a few suffice (mpirun's exit is slow)
        cases = [c for c in cases if c[0] in ("truncated", "missing dataset", "other case")]
    for label, path, extra, expect in cases:
        r = run(np_, ["run", ARGS.case, "--out", os.path.join(w, "r"), "--quiet", "--restart", path]
                + extra, rc=2)
        line = one_error_line(r.stderr, expect)
        if label == "other case":
            hashes = re.findall(r"\b[0-9a-f]{16}\b", line)
            if good_hash not in hashes or len(set(hashes)) != 2:
                fail("the message must name both hashes: " + line)
        print("refused (%s): %s" % (label, line))
    r = run(np_, ["restart", variant("truncated2", truncate), "--quiet"], rc=2)
    one_error_line(r.stderr, "truncated or corrupt")
    # --force continues another configuration of the same lattice.
    r = run(np_, ["run", ARGS.case, "--out", os.path.join(w, "forced"), "--end-time", "0.003",
                  "--set", "ice.speed=0.9", "--restart", good, "--force"])
    if "warning: --force" not in r.stdout:
        fail("--force gave no warning:\n" + r.stdout)
    # A restart into a folder holding another run's history is refused (it
    # would join two runs in one history) and leaves that history as it was.
    other = os.path.join(w, "other")
    run(np_, ["run", ARGS.case, "--out", other, "--quiet", "--end-time", "0.001",
              "--set", "ice.speed=0.9"])
    other_history = open(os.path.join(other, "history.h5"), "rb").read()
    r = run(np_, ["restart", good, "--out", other, "--quiet"], rc=2)
    line = one_error_line(r.stderr, "--out = %s: holds the history of another run" % other)
    if good_hash not in line:
        fail("the refusal must name the checkpoint's hash %s: %s" % (good_hash, line))
    if open(os.path.join(other, "history.h5"), "rb").read() != other_history:
        fail("a refused restart changed the history in " + other)
    print("refused (another run's history): " + line)
    # A fresh run into a folder with a run's results is refused and leaves
    # them as they were; --overwrite replaces them (and only them).
    def digest(folder):
        files = [os.path.join(folder, "history.h5")] + checkpoints(folder)
        return {p: open(p, "rb").read() for p in files}
    before = digest(good_run)
    r = run(np_, ["run", ARGS.case, "--out", good_run, "--quiet", "--end-time", "0.001"], rc=2)
    line = one_error_line(r.stderr, "--out = %s: already holds the results of a run" % good_run)
    for part in ("history.h5", "%d checkpoints" % len(checkpoints(good_run)),
                 "--restart " + good_run, "--overwrite"):
        if part not in line:
            fail("the refusal must name %r: %s" % (part, line))
    if digest(good_run) != before:
        fail("a refused run changed the results already in " + good_run)
    print("refused (occupied --out): " + line)
    keep = os.path.join(good_run, "notes.txt")
    with open(keep, "w") as f:
        f.write("the user's own file\n")
    run(np_, ["run", ARGS.case, "--out", good_run, "--quiet", "--end-time", "0.001", "--overwrite",
              "--set", "output.checkpoint_steps=0"])
    if checkpoints(good_run):
        fail("--overwrite left the earlier run's checkpoints: %s" % checkpoints(good_run))
    if not os.path.exists(keep):
        fail("--overwrite removed a file that is not a run result: " + keep)
    with h5py.File(os.path.join(good_run, "history.h5"), "r") as f:
        t_end = float(f["history/time"][-1])
    if not t_end < 0.0015:  # the new run's history (to 0.001 s), not the old one (to 0.002 s)
        fail("--overwrite kept the earlier history (last sample at %g s)" % t_end)
    print("refusals: exit code 2 and one line each; --force overrides the hash; "
          "--overwrite replaces only the run's results")


def scenario_no_final_checkpoint():
    """The jobs/ templates turn the end-of-run checkpoint off (a Bohai one is
    1.2 GB): the periodic ones stay, the last step gets none."""
    w = fresh("no_final_checkpoint")
    steps = info()["steps"]
    every = steps // 3 + 1  # two periodic checkpoints, neither on the last step
    run(None, ["run", ARGS.case, "--out", w, "--quiet", "--set", "output.checkpoint_steps=%d" % every,
               "--set", "output.checkpoint_keep=5", "--set", "output.checkpoint_at_end=false"])
    got = [os.path.basename(c) for c in checkpoints(w)]
    want = ["ckpt_%012d.h5" % (k * every) for k in (1, 2)]
    if got != want:
        fail("checkpoints %s, expected the periodic ones only %s (the run has %d steps)"
             % (got, want, steps))
    print("checkpoint_at_end = false: %s, none at step %d" % (", ".join(got), steps))


def check_xdmf(out, expect_grids, n_expected=None):
    """Every DataItem of the index names an existing dataset of its stated shape and type."""
    root = ET.parse(os.path.join(out, "snapshots.xdmf")).getroot()
    coll = root.find("Domain/Grid")
    if coll is None or coll.get("GridType") != "Collection" or coll.get("CollectionType") != "Temporal":
        fail("snapshots.xdmf: no temporal collection")
    grids = coll.findall("Grid")
    if len(grids) != expect_grids:
        fail("snapshots.xdmf: %d grids, expected %d" % (len(grids), expect_grids))
    times = []
    for g in grids:
        t = float(g.find("Time").get("Value"))
        times.append(t)
        topo = g.find("Topology")
        n = int(topo.get("NumberOfElements"))
        if topo.get("TopologyType") != "Polyvertex" or (n_expected and n != n_expected):
            fail("snapshots.xdmf: topology %s" % topo.attrib)
        geo = g.find("Geometry")
        if geo is None or geo.get("GeometryType") != "XYZ":
            fail("snapshots.xdmf: geometry")
        conn = topo.find("DataItem")
        if conn is None or conn.get("Dimensions") != str(n) or not conn.text.strip().endswith(":/gid"):
            fail("snapshots.xdmf: Polyvertex connectivity must be /gid [N]")
        items = [conn, geo.find("DataItem")] + [a.find("DataItem") for a in g.findall("Attribute")]
        names = set()
        for it in items:
            fname, dset = it.text.strip().split(":")
            dims = tuple(int(x) for x in it.get("Dimensions").split())
            path = os.path.join(out, fname)
            if it.get("Format") != "HDF" or not os.path.exists(path):
                fail("snapshots.xdmf: %s does not exist" % path)
            with h5py.File(path, "r") as f:
                if dset not in f:
                    fail("snapshots.xdmf: %s has no %s" % (path, dset))
                d = f[dset]
                kind = {"Float": "f", "Int": "i"}[it.get("NumberType")]
                if d.shape != dims or d.dtype.kind != kind or d.dtype.itemsize != int(it.get("Precision")):
                    fail("snapshots.xdmf: %s:%s is %s %s, index says %s %s%s" %
                         (path, dset, d.shape, d.dtype, dims, kind, it.get("Precision")))
                if dims[0] != n:
                    fail("snapshots.xdmf: %s rows %d != NumberOfElements %d" % (dset, dims[0], n))
                if abs(float(f.attrs["time"]) - t) > 1e-9 * max(1.0, t):
                    fail("snapshots.xdmf: time %g, file says %g" % (t, f.attrs["time"]))
            names.add(dset)
        for a in g.findall("Attribute"):
            dims = a.find("DataItem").get("Dimensions").split()
            want = "Vector" if len(dims) == 2 else "Scalar"
            if a.get("AttributeType") != want or a.get("Center") != "Node":
                fail("snapshots.xdmf: attribute %s" % a.attrib)
        need = {"/position", "/velocity", "/intact_bonds", "/mean_damage", "/contact_force", "/gid",
                "/boundary"}
        if not need <= names:
            fail("snapshots.xdmf: missing %s" % (need - names))
    if times != sorted(times) or len(set(times)) != len(times):
        fail("snapshots.xdmf: times not increasing")
    try:  # a third-party XDMF reader too, where Debian's python3-meshio is installed
        import meshio
    except ImportError:
        meshio = None
    if meshio is not None:
        with meshio.xdmf.TimeSeriesReader(os.path.join(out, "snapshots.xdmf")) as r:
            _, cells = r.read_points_cells()
            if r.num_steps != len(grids) or cells[0].type != "vertex":
                fail("meshio: %d steps, cells %s" % (r.num_steps, cells[0].type))
            for k in range(r.num_steps):
                t, pdata, _ = r.read_data(k)
                if abs(t - times[k]) > 1e-12 or "mean_damage" not in pdata:
                    fail("meshio: step %d" % k)
        print("meshio reads the series: %d steps" % len(grids))
    print("snapshots.xdmf: %d grids, every dataset present with its stated dimensions" % len(grids))


def scenario_snapshots(np_):
    w = fresh("snapshots_np%d" % np_)
    inf = info()
    every = int(round(0.01 / inf["dt"]))
    common = ["--quiet", "--set", "output.snapshot_interval=0.01", "--set",
              "output.checkpoint_steps=%d" % every, "--set", "output.checkpoint_keep=100"]
    out = os.path.join(w, "np%d" % np_)
    run(np_, ["run", ARGS.case, "--out", out] + common)
    n = inf["particles"]
    snaps = sorted(glob.glob(os.path.join(out, "snapshots", "snap_*.h5")))
    if len(snaps) != int(inf["steps"]) // every + 1:
        fail("%d snapshots" % len(snaps))
    check_xdmf(out, len(snaps), n)
    with h5py.File(os.path.join(out, "history.h5"), "r") as h:
        bonds = int(h.attrs["bonds"])
    for k, s in enumerate(snaps):
        with h5py.File(s, "r") as f:
            step = int(f.attrs["step"])
            if step != k * every or int(f.attrs["index"]) != k:
                fail("%s: step %d index %d" % (s, step, f.attrs["index"]))
            if not np.array_equal(f["gid"][:], np.arange(n)):
                fail("%s: rows are not in gid order" % s)
            if int(f["boundary"][:].sum()) != inf["boundary_particles"]:
                fail("%s: boundary flags" % s)
            md = f["mean_damage"][:]
            if md.min() < 0 or md.max() > 1:
                fail("%s: mean damage outside [0, 1]" % s)
            ck = os.path.join(out, "checkpoints", "ckpt_%012d.h5" % step)
            if step == 0:
                continue
            with h5py.File(ck, "r") as c:
                p = c["particles"]
                pos = np.stack([p["x"][:], p["y"][:], p["z"][:]], axis=1).astype(np.float32)
                vel = np.stack([p["vx"][:], p["vy"][:], p["vz"][:]], axis=1).astype(np.float32)
                st = p["bond_status"][:]
                dmg = np.where(st == 1, p["damage"][:], np.where(st == 2, 1.0, 0.0))
                nb = (st != 0).sum(axis=1)
                mean = np.where(nb > 0, dmg.sum(axis=1) / np.maximum(nb, 1), 0.0).astype(np.float32)
                if not (np.array_equal(f["position"][:], pos) and np.array_equal(f["velocity"][:], vel)):
                    fail("%s: position/velocity differ from the checkpoint of the same step" % s)
                if not np.array_equal(f["intact_bonds"][:], (st == 1).sum(axis=1)):
                    fail("%s: intact bond counts" % s)
                if np.max(np.abs(f["mean_damage"][:] - mean)) > 1e-6:
                    fail("%s: mean damage" % s)
                if f["intact_bonds"][:].sum() // 2 != bonds - int(c.attrs["failures_total"]):
                    fail("%s: intact bonds do not match the failures" % s)
    with h5py.File(snaps[-1], "r") as f:
        if f["contact_force"][:].max() <= 0 or f["mean_damage"][:].max() <= 0:
            fail("last snapshot shows no contact or damage")
    if np_ > 1:  # rank-count independent files
        one = os.path.join(w, "np1")
        run(1, ["run", ARGS.case, "--out", one] + common)
        for s in snaps:
            h5diff(os.path.join(one, "snapshots", os.path.basename(s)), s, "/")
        print("snapshots identical on 1 and %d ranks" % np_)
    print("snapshots: %d files checked against the checkpoints of the same steps" % len(snaps))


def main():
    global ARGS
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--icedem", required=True)
    ap.add_argument("--case", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--mpiexec", default="mpirun")
    ap.add_argument("--np-flag", default="-np")
    ap.add_argument("scenario")
    ap.add_argument("params", nargs="*")
    ARGS = ap.parse_args()
    os.makedirs(ARGS.work, exist_ok=True)
    s, p = ARGS.scenario, ARGS.params
    if s == "restart":
        scenario_restart(int(p[0]), int(p[1]), p[2] if len(p) > 2 else "run",
                         int(p[3]) if len(p) > 3 else 0)
    elif s == "sigkill":
        scenario_sigkill()
    elif s == "signal":
        scenario_signal(int(p[0]), p[1])
    elif s == "refusals":
        scenario_refusals(int(p[0]))
    elif s == "snapshots":
        scenario_snapshots(int(p[0]))
    elif s == "no_final_checkpoint":
        scenario_no_final_checkpoint()
    else:
        fail("unknown scenario " + s)
    print("PASS")


if __name__ == "__main__":
    main()
