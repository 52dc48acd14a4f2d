#!/usr/bin/env python3
"""Fault injection (issue 19): what a hostile but realistic user does to a run.

Each scenario runs the real `icedem` program on tests/cases/tiny.toml, injects
one fault and checks what docs/output-format.md ("After a fault") promises:
the exit code, one line of error and no crash, and what survives on disk,
down to the bit where a restart must continue exactly.

  disk_full_history      a tmpfs fills while the history is written
  disk_full_checkpoint   a tmpfs fills in the middle of a checkpoint write
  corrupt_checkpoint     bytes flipped inside datasets of a checkpoint
  restart_refusals       another run's folder, an end time already passed,
                         --force with another time step
  inputs                 absurd inputs and command lines, refused in one line
  signals                SIGINT, the history on disk after a SIGKILL, SIGTERM
                         to mpirun with 2 ranks
  files                  an unreadable history (one line, no HDF5 stack),
                         --overwrite with a symlink out of the run folder

The disk-full scenarios mount a small tmpfs; where mounting is not permitted
they print one line and exit 77 (skipped). Needs Debian's /usr/bin/python3
(h5py, numpy).
"""
import argparse
import glob
import os
import resource
import shutil
import signal
import subprocess
import sys
import time

import h5py
import numpy as np

ARGS = None
SKIP = 77
END = 0.02  # [s] of tiny.toml: contact at ~0.011 s, bond failures from ~0.013 s
# Runs that a fault must meet still stepping, however fast the machine: the
# fault comes ~1 s after a mark (a file appearing), the run lasts far longer.
LONG = 0.15  # 0.05 s finished within the second on 2 ranks after the 2026-12-17 speed-ups
# The runs a signal stops are asked for 2.0 s (a minute of a quiet core) so
# that the signal lands before their end whatever the machine's load: at
# LONG, a quiet 2-rank run finished 1 s after its history appeared, before
# the SIGTERM sent then. Their restarts stop at LONG, the reference's end.
SIGNALLED = "2.0"


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def env(extra=None):
    e = dict(os.environ)
    e["OMP_NUM_THREADS"] = "1"
    e.pop("ICEDEM_TEST_CHECKPOINT_DELAY_MS", None)
    e.update(extra or {})
    return e


def command(args, np_=1):
    exe = [ARGS.icedem] + [str(a) for a in args]
    if np_ == 1:  # singleton MPI: the process is icedem itself (signals reach it)
        return exe
    return [ARGS.mpiexec, ARGS.np_flag, str(np_), "--allow-run-as-root", "--oversubscribe",
            "--bind-to", "none"] + exe


def run(args, rc=0, np_=1, extra_env=None, timeout=300):
    p = subprocess.run(command(args, np_), env=env(extra_env), capture_output=True, text=True,
                       timeout=timeout)
    if rc is not None and p.returncode != rc:
        fail("%s: exit code %d, expected %d\nstdout:\n%s\nstderr:\n%s" %
             (" ".join(command(args, np_)), p.returncode, rc, p.stdout[-3000:], p.stderr[-3000:]))
    return p


def start(args, np_=1, extra_env=None):
    return subprocess.Popen(command(args, np_), env=env(extra_env), stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)


def one_error_line(stderr, expect):
    """Exactly one 'icedem: error' line containing `expect` (or one of a tuple of
    alternatives); no crash, no HDF5 stack."""
    lines = [l for l in stderr.splitlines() if l.startswith("icedem:")]
    alternatives = expect if isinstance(expect, tuple) else (expect,)
    if (len(lines) != 1 or not lines[0].startswith("icedem: error")
            or not any(e in lines[0] for e in alternatives)):
        fail("expected one line 'icedem: error...%s...', got:\n%s" % (expect, stderr))
    bad = [k for k in ("Segmentation", "Aborted", "terminate called", "HDF5-DIAG", "Traceback",
                       "signal", "MPI_ABORT") if k in stderr]
    if bad:
        fail("crash or HDF5 error stack in the output: %s\n%s" % (bad, stderr))
    return lines[0]


def fresh(name):
    d = os.path.join(ARGS.work, name)
    # A tmpfs left mounted by a test killed on its timeout goes first.
    subprocess.run(["umount", "-l", os.path.join(d, "tmpfs")], capture_output=True)
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(d, exist_ok=True)
    return d


def checkpoints(out):
    return sorted(glob.glob(os.path.join(out, "checkpoints", "ckpt_" + "[0-9]" * 12 + ".h5")))


def history(path):
    with h5py.File(path, "r") as f:
        return {k: f["history"][k][:] for k in f["history"]}


def same_history(ref, got, what):
    """Bit for bit, as h5diff without tolerance."""
    a, b = history(ref), history(got)
    if a.keys() != b.keys() or any(not np.array_equal(a[k], b[k]) for k in a):
        n = (len(a["time"]), len(b["time"]))
        fail("%s: the history differs from the uninterrupted run's (%d and %d rows)" % ((what,) + n))


def prefix_of(ref, got, what):
    """Every row of `got` (as far as the reference goes) is the reference's row
    of the same index, bit for bit; returns the rows of `got`."""
    a, b = history(ref), history(got)
    n = len(b["time"])
    if n == 0:
        fail("%s: no history row survived" % what)
    m = min(n, len(a["time"]))
    for k in a:
        if not np.array_equal(a[k][:m], b[k][:m]):
            fail("%s: row data of %s differ from the uninterrupted run's" % (what, k))
    return n


def reference(w, extra=(), end=END):
    ref = os.path.join(w, "ref")
    run(["run", ARGS.case, "--out", ref, "--quiet", "--end-time", end] + list(extra))
    return os.path.join(ref, "history.h5")


def restart_matches(ref, out, what, np_=1):
    """Restarts the signalled run `out` to LONG and compares it with the
    reference: bit for bit where its checkpoint lies before LONG, else (the
    signal came after LONG) its rows as far as the reference goes. Says
    which."""
    if history(os.path.join(out, "history.h5"))["time"][-1] >= float(LONG):
        prefix_of(ref, os.path.join(out, "history.h5"), what)
        return "%s: stopped after %s s, its rows the reference's" % (what, LONG)
    run(["restart", out, "--quiet", "--end-time", LONG], np_=np_)
    same_history(ref, os.path.join(out, "history.h5"), what)
    return "%s: bit for bit" % what


def info():
    import json
    return json.loads(run(["info", ARGS.case, "--json"]).stdout)


def exit_status(out):
    """OUT/exit_status, or a note that there is none (the ranks were killed
    before they could write it): the caller's check then fails with it."""
    try:
        with open(os.path.join(out, "exit_status")) as f:
            return f.read()
    except FileNotFoundError:
        return "(no exit_status)"


# ---------------------------------------------------------------------------
# A full disk


class Tmpfs:
    """A small tmpfs at `path`; exits 77 (skipped) where mounting is not permitted."""

    def __init__(self, path, size):
        self.path = path
        os.makedirs(path, exist_ok=True)
        p = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=%s" % size, "tmpfs", path],
                           capture_output=True, text=True)
        if p.returncode != 0:
            print("SKIP: cannot mount a tmpfs here (%s): the disk-full test needs root and mount"
                  % (p.stderr.strip() or "mount exit %d" % p.returncode))
            sys.exit(SKIP)

    def fill(self):
        """Fills it to the last byte."""
        with open(os.path.join(self.path, "filler"), "wb") as f:
            block = b"\0" * 65536
            try:
                while True:
                    f.write(block)
                    f.flush()
            except OSError:
                pass
        free = shutil.disk_usage(self.path).free
        if free > 65536:
            fail("the tmpfs did not fill (%d bytes free)" % free)

    def free_space(self):
        os.remove(os.path.join(self.path, "filler"))

    def close(self):
        subprocess.run(["umount", "-l", self.path], capture_output=True)


def wait_for(path, p, what, deadline=120):
    t0 = time.time()
    while not os.path.exists(path):
        if p.poll() is not None or time.time() - t0 > deadline:
            p.kill()
            so, se = p.communicate()
            fail("the run ended before %s (exit %s)\n%s\n%s" % (what, p.returncode, so, se))
        time.sleep(0.01)


def scenario_disk_full_history():
    w = fresh("disk_full_history")
    inf = info()
    # The checkpoint at 600 flushes the history; after the fill, the next
    # flush (2 s of wall time, or the one before the checkpoint at 1200)
    # finds no room.
    steps = ["--set", "output.checkpoint_steps=600"]
    ref = reference(w, steps, LONG)
    fs = Tmpfs(os.path.join(w, "tmpfs"), "8m")
    try:
        out = os.path.join(fs.path, "out")
        p = start(["run", ARGS.case, "--out", out, "--quiet", "--end-time", LONG] + steps)
        # The checkpoint flushes the history first: rows to step 600 are on disk.
        wait_for(os.path.join(out, "checkpoints", "ckpt_000000000600.h5"), p, "its checkpoint")
        fs.fill()
        so, se = p.communicate(timeout=300)
        if p.returncode != 1:
            fail("disk full during the history: exit code %d, expected 1\n%s\n%s"
                 % (p.returncode, so, se))
        line = one_error_line(se, "no room for the history")
        print("disk full during the history: exit 1, " + line)
        n = prefix_of(ref, os.path.join(out, "history.h5"), "after the disk filled")
        every = int(round(0.0005 / inf["dt"]))
        if n < 600 // every + 1:
            fail("only %d rows survived; the rows to the checkpoint at step 600 were on disk" % n)
        print("history.h5 readable: %d rows, each the uninterrupted run's" % n)
        if checkpoints(out)[0] != os.path.join(out, "checkpoints", "ckpt_000000000600.h5"):
            fail("the checkpoint of step 600 is gone: %s" % checkpoints(out))
        if any(f.endswith(".tmp") for f in os.listdir(os.path.join(out, "checkpoints"))):
            fail("a partial checkpoint was left: %s" % os.listdir(os.path.join(out, "checkpoints")))
        # Room again: the restart continues from the checkpoint, without a gap.
        fs.free_space()
        run(["restart", out, "--quiet"])
        same_history(ref, os.path.join(out, "history.h5"), "restart after the disk was freed")
        print("after freeing the disk, the restart completes the history bit for bit")
    finally:
        fs.close()


def scenario_disk_full_checkpoint():
    w = fresh("disk_full_checkpoint")
    ref = reference(w, ["--set", "output.checkpoint_steps=300"])
    fs = Tmpfs(os.path.join(w, "tmpfs"), "8m")
    try:
        out = os.path.join(fs.path, "out")
        # 41 datasets at 30 ms each: the fill lands inside the second write.
        p = start(["run", ARGS.case, "--out", out, "--quiet", "--end-time", END,
                   "--set", "output.checkpoint_steps=300"],
                  extra_env={"ICEDEM_TEST_CHECKPOINT_DELAY_MS": "30"})
        tmp = os.path.join(out, "checkpoints", "ckpt_000000000600.h5.tmp")
        wait_for(tmp, p, "its second checkpoint write")
        time.sleep(0.2)
        fs.fill()
        so, se = p.communicate(timeout=300)
        if p.returncode != 1:
            fail("disk full during a checkpoint: exit code %d, expected 1\n%s\n%s"
                 % (p.returncode, so, se))
        # (On a machine too loaded to fill 8 MB within the write's 1.2 s, the
        # next checkpoint's room check meets the full disk instead.)
        line = one_error_line(se, ("cannot write the checkpoint", "no room for the checkpoint"))
        inside = "cannot write the checkpoint" in line
        if not inside:
            print("(the fill came after the write: the next checkpoint's check refused)")
        print("disk full during a checkpoint: exit 1, " + line)
        left = sorted(os.listdir(os.path.join(out, "checkpoints")))
        if left != (["ckpt_000000000300.h5"] if inside else
                    ["ckpt_000000000300.h5", "ckpt_000000000600.h5"]):
            fail("expected the previous checkpoint only (no .tmp, no reserve): %s" % left)
        if not exit_status(out).startswith("1 "):
            fail("exit_status: " + exit_status(out))
        prefix_of(ref, os.path.join(out, "history.h5"), "after the failed checkpoint")
        fs.free_space()
        r = run(["restart", out])
        if "checksums verified" not in r.stdout or os.path.basename(left[-1]) not in r.stdout:
            fail("the restart did not continue from the verified previous checkpoint:\n" + r.stdout)
        same_history(ref, os.path.join(out, "history.h5"), "restart from the previous checkpoint")
        print("previous checkpoint intact; the restart completes the history bit for bit")
    finally:
        fs.close()


# ---------------------------------------------------------------------------
# Corrupt checkpoints


def flip(path, dataset, byte):
    """Flips one bit of byte `byte` of `dataset`'s data, on disk (not through HDF5)."""
    with h5py.File(path, "r") as f:
        off = f[dataset].id.get_offset()
        size = f[dataset].id.get_storage_size()
    if off is None or byte >= size:
        fail("cannot locate %s in %s" % (dataset, path))
    with open(path, "r+b") as f:
        f.seek(off + byte)
        b = f.read(1)
        f.seek(off + byte)
        f.write(bytes([b[0] ^ 0x10]))


def scenario_corrupt_checkpoint():
    w = fresh("corrupt_checkpoint")
    ref = reference(w)
    out = os.path.join(w, "out")
    # A run killed after its checkpoints at steps 300 and 600 (0.0078 s).
    run(["run", ARGS.case, "--out", out, "--quiet", "--end-time", "0.0078",
         "--set", "output.checkpoint_steps=300", "--set", "output.checkpoint_keep=5"])
    ck300, ck600 = checkpoints(out)[:2]
    for later in checkpoints(out)[2:]:  # the end of the run: as if killed after step 600
        os.remove(later)
    # Row 100's x (a position) and a partner gid in row 200's contact slots.
    flip(ck600, "particles/x", 8 * 100 + 3)
    for name, dataset, byte in (("positions", "particles/x", 8 * 100 + 3),
                                ("contact partners", "particles/contact_partner", 8 * (16 * 200) + 1)):
        bad = os.path.join(w, "bad_%s.h5" % dataset.split("/")[1])
        shutil.copy(ck300, bad)
        flip(bad, dataset, byte)
        r = run(["run", ARGS.case, "--out", os.path.join(w, "r"), "--quiet", "--restart", bad], rc=2)
        one_error_line(r.stderr, "corrupt: dataset /%s does not match its checksum" % dataset)
        if os.path.exists(os.path.join(w, "r")):
            fail("a refused restart wrote into its --out folder")
        print("flipped bit in %s: refused with exit 2" % name)
    # A folder: the newest does not verify, the older one does.
    r = run(["restart", out, "--quiet", "--end-time", END])
    if "warning: cannot restart from %s: corrupt" % ck600 not in r.stdout or ck300 not in r.stdout:
        fail("no warning naming the skipped checkpoint and the one taken:\n" + r.stdout)
    same_history(ref, os.path.join(out, "history.h5"), "fallback to the older checkpoint")
    print("folder restart: the corrupt newest skipped with a warning, the older one continues "
          "bit for bit")


# ---------------------------------------------------------------------------
# Restarts that must be refused, and --force with another time step


def scenario_restart_refusals():
    w = fresh("restart_refusals")
    mine = os.path.join(w, "mine")
    run(["run", ARGS.case, "--out", mine, "--quiet", "--end-time", "0.005",
         "--set", "output.checkpoint_steps=200"])
    ck = checkpoints(mine)[0]  # step 200
    # Another run's history in --out: refused, untouched.
    other = os.path.join(w, "other")
    run(["run", ARGS.case, "--out", other, "--quiet", "--end-time", "0.001",
         "--set", "ice.speed=0.9"])
    before = open(os.path.join(other, "history.h5"), "rb").read()
    r = run(["restart", ck, "--out", other, "--quiet"], rc=2)
    one_error_line(r.stderr, "holds the history of another run")
    if open(os.path.join(other, "history.h5"), "rb").read() != before:
        fail("a refused restart changed the other run's history")
    print("restart into another run's folder: refused, its history untouched")
    # An end time the checkpoint has passed.
    with h5py.File(ck, "r") as f:
        t_ck = float(f.attrs["time"])
    for args in (["restart", ck, "--out", os.path.join(w, "early"), "--end-time", "%.6g" % (t_ck / 2)],
                 ["run", ARGS.case, "--restart", ck, "--out", os.path.join(w, "early"),
                  "--end-time", "%.6g" % (t_ck / 2)]):
        r = run(args + ["--quiet"], rc=2)
        one_error_line(r.stderr, "--end-time = %.6g: is not later than the time of the checkpoint"
                       % (t_ck / 2))
        if os.path.exists(os.path.join(w, "early")):
            fail("a refused restart wrote its --out folder")
    print("restart with an end time before the checkpoint: refused")
    # --force with another density: another time step; time continues.
    forced = os.path.join(w, "forced")
    r = run(["run", ARGS.case, "--restart", ck, "--out", forced, "--force", "--quiet",
             "--set", "ice.density=700", "--end-time", "0.01"])
    if "the time step changes" not in r.stdout:
        fail("no warning about the new time step:\n" + r.stdout)
    with h5py.File(os.path.join(forced, "history.h5"), "r") as f:
        t = f["history/time"][:]
        interval = float(f.attrs["sample_interval"])
        dt = float(f.attrs["time_step"])
    d = np.diff(t)
    # Time goes on across the restart: no row goes back or leaps. (The new
    # run samples on its own grid of round(0.0005 s / dt) steps, so the one
    # interval across the restart may be shorter, never longer.)
    if not (np.all(d > 0) and d.max() <= interval + 2.0 * dt):
        i = int(np.argmax(np.abs(d - interval)))
        fail("history time jumps at the restart: %.9g -> %.9g s (interval %.6g s)"
             % (t[i], t[i + 1], interval))
    print("--force with another time step: history times continue (largest step %.6g s, "
          "interval %.6g s)" % (d.max(), interval))


# ---------------------------------------------------------------------------
# Absurd inputs


def write_case(w, name, extra):
    path = os.path.join(w, name + ".toml")
    text = open(ARGS.case).read()
    with open(path, "w") as f:
        f.write(text + "\n" + extra + "\n")
    return path


def scenario_inputs():
    w = fresh("inputs")
    out = os.path.join(w, "out")
    big = write_case(w, "big", "")
    cases = [
        # The key that makes the step count absurd, or a bound of time.dt itself.
        (["run", ARGS.case, "--set", "time.dt=1e-300"], ("steps", "time.dt")),
        (["run", ARGS.case, "--set", "time.end_time=1e300"], "time.end_time"),
        (["run", ARGS.case, "--set", "ice.density=1e-300"], ("steps", "ice.density")),
        (["run", ARGS.case, "--end-time", "-1"], "--end-time = -1"),
        (["run", ARGS.case, "--end-time", "nan"], "--end-time = nan"),
        (["bench", ARGS.case, "--steps", "-5"], "--steps = -5"),
        (["run", ARGS.case, "--set", "ice.thickness=0.001"], "ice.thickness"),
        (["run", ARGS.case, "--set", "pile.y=50"], "pile.y"),
        (["run", ARGS.case, "--set", "ice.speed=1e300"], "ice.speed"),
        (["run", ARGS.case, "--set", "case.description=\"%s\"" % ("x" * 70000)], "case.description"),
        (["run", w], "not a case file"),
        (["run", "/dev/null"], "not a case file"),
        # ~1e9 elements: the memory estimate against what this machine has.
        (["run", big, "--set", "ice.length=600", "--set", "ice.width=600", "--set",
          "ice.thickness=0.18"], "GB are available per rank"),
        # 1e27: beyond any index.
        (["run", big, "--set", "ice.length=1e9", "--set", "ice.width=1e9", "--set",
          "ice.thickness=1e9"], "beyond what icedem can index"),
    ]
    for args, expect in cases:
        t0 = time.time()
        before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
        r = run(args + ["--out", out, "--quiet"] if args[0] == "run" else args, rc=2)
        took = time.time() - t0
        rss = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss  # kB, largest child so far
        line = one_error_line(r.stderr, expect)
        if os.path.exists(out):
            fail("a refused input wrote %s" % out)
        # Refused before allocating: seconds, not minutes, and no large allocation.
        if took > 20 or max(rss, before) > 400000:
            fail("refusal took %.1f s and %d kB: the work began before the check" % (took, rss))
        print("refused: " + line[:160])
    # After the long description was refused, the folder takes the next run.
    run(["run", "--set", "ice.speed=0.5", ARGS.case, "--out", out, "--quiet", "--end-time", "0.001"])
    print("run --set k=v CASE parses; the folder of a refused input takes the next run")
    # info counts without building the lattice: a 2e7-element sheet in seconds.
    t0 = time.time()
    r = run(["info", big, "--json", "--set", "ice.length=100", "--set", "ice.width=100"])
    took = time.time() - t0
    import json
    j = json.loads(r.stdout)
    # Two layers: 3 bonds per element in each layer, 1.5 between them (edges fewer).
    if not (j["particles"] > 1e7 and j["bonds"] > 4 * j["particles"] and took < 10):
        fail("info: %d particles, %d bonds in %.1f s" % (j["particles"], j["bonds"], took))
    print("info on %d elements: %.2f s (counted, not built)" % (j["particles"], took))


# ---------------------------------------------------------------------------
# Signals and the history's flushing


def signalled_run(w, name, sig, after, np_=2, extra_env=None):
    """A run sent `sig` `after` seconds into its stepping (on 2 ranks, to
    mpirun; on 1, to icedem itself, which must then exit 3): it must leave
    one checkpoint and exit_status 3. Returns its folder."""
    out = os.path.join(w, name)
    p = start(["run", ARGS.case, "--out", out, "--quiet", "--end-time", SIGNALLED], np_=np_,
              extra_env=extra_env)
    wait_for(os.path.join(out, "history.h5"), p, "it started stepping")
    time.sleep(after)
    p.send_signal(sig)
    so, se = p.communicate(timeout=120)
    status = exit_status(out)
    what = signal.Signals(sig).name + (" to mpirun" if np_ > 1 else "")
    if np_ == 1 and p.returncode != 3:
        fail("%s: exit %d (expected 3)\n%s\n%s" % (what, p.returncode, so, se))
    if not status.startswith("3 ") or len(checkpoints(out)) != 1:
        fail("%s: exit_status %r, checkpoints %s\n%s" % (what, status, checkpoints(out), se))
    print("%s (%d rank(s)): exit %d, exit_status %r" % (what, np_, p.returncode, status.strip()))
    return out


def scenario_signals():
    w = fresh("signals")
    ref = reference(w, end=LONG)
    # SIGINT (Ctrl-C): as SIGTERM, a checkpoint and exit 3.
    out = signalled_run(w, "int", signal.SIGINT, 0.5, np_=1)
    print(restart_matches(ref, out, "restart after SIGINT"))
    # Rows reach the disk every few seconds of wall time: after a SIGKILL
    # 4.5 s into the run, the file is readable and holds rows (256-row
    # buffering held none).
    out = os.path.join(w, "kill")
    p = start(["run", ARGS.case, "--out", out, "--quiet", "--end-time", "1.0"])
    wait_for(os.path.join(out, "history.h5"), p, "it started stepping")
    time.sleep(4.5)
    p.kill()
    p.communicate()
    n = prefix_of(ref, os.path.join(out, "history.h5"), "after SIGKILL")
    if n < 2:
        fail("after SIGKILL 4.5 s into the run: %d history rows on disk" % n)
    print("SIGKILL after 4.5 s: %d history rows on disk, each the reference's" % n)
    # SIGTERM to mpirun: the ranks checkpoint and exit 3; exit_status says so
    # whatever mpirun itself returns. Open MPI's mpirun sends SIGKILL
    # odls_base_sigkill_timeout seconds after the SIGTERM it forwards (1 s
    # by default): on a loaded machine the ranks had not reached their
    # checkpoint by then (seen with both cores busy: no exit_status). The
    # wait is fixed, mpirun exits after it however soon the ranks do, so
    # 10 s here: what docs/output-format.md ("Signals") tells a user who
    # signals mpirun with SIGTERM (SIGUSR1, below, needs nothing).
    out = signalled_run(w, "mpirun", signal.SIGTERM, 0.1,
                        extra_env={"OMPI_MCA_odls_base_sigkill_timeout": "10"})
    # (mpirun takes seconds to pass SIGTERM on: the ranks step on past LONG
    # on a quiet machine, so the restart is checked after SIGUSR1 below)
    prefix_of(ref, os.path.join(out, "history.h5"), "the history after SIGTERM to mpirun")
    # SIGUSR1 to mpirun: forwarded to the ranks and never followed by a
    # SIGKILL, so it needs no setting (the advice for an mpirun run).
    out = signalled_run(w, "usr1", signal.SIGUSR1, 1.0)
    print(restart_matches(ref, out, "restart on 2 ranks after SIGUSR1 to mpirun", np_=2))


# ---------------------------------------------------------------------------
# Files that are not what they seem


def scenario_files():
    w = fresh("files")
    out = os.path.join(w, "out")
    run(["run", ARGS.case, "--out", out, "--quiet", "--end-time", "0.004",
         "--set", "output.checkpoint_steps=150"])
    # An HDF5 error (the history is not HDF5 any more): one line naming the file.
    with open(os.path.join(out, "history.h5"), "wb") as f:
        f.write(b"not an HDF5 file\n" * 64)
    r = run(["restart", out, "--quiet", "--end-time", "0.006"], rc=1)
    one_error_line(r.stderr, os.path.join(out, "history.h5"))
    print("unreadable history: exit 1, one line, no HDF5 error stack")
    # --overwrite with checkpoints/ a link out of the run folder.
    elsewhere = os.path.join(w, "elsewhere")
    os.makedirs(elsewhere)
    precious = os.path.join(elsewhere, "ckpt_000000000150.h5")
    shutil.copy(checkpoints(out)[0], precious)
    shutil.rmtree(os.path.join(out, "checkpoints"))
    os.symlink(elsewhere, os.path.join(out, "checkpoints"))
    r = run(["run", ARGS.case, "--out", out, "--quiet", "--end-time", "0.001", "--overwrite"], rc=2)
    one_error_line(r.stderr, "is a symbolic link to")
    if not os.path.exists(precious) or not os.path.exists(os.path.join(out, "history.h5")):
        fail("--overwrite deleted files although it refused")
    print("--overwrite with checkpoints/ a link out of the folder: refused, nothing deleted")


def main():
    global ARGS
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--icedem", required=True)
    ap.add_argument("--case", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--mpiexec", default="mpirun")
    ap.add_argument("--np-flag", default="-np")
    ap.add_argument("scenario")
    ARGS = ap.parse_args()
    os.makedirs(ARGS.work, exist_ok=True)
    fn = globals().get("scenario_" + ARGS.scenario)
    if fn is None:
        fail("unknown scenario " + ARGS.scenario)
    fn()
    print("PASS")


if __name__ == "__main__":
    main()
