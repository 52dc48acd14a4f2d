"""A private X server for pvpython (Debian's pvpython renders only into an
X window: --force-offscreen-rendering segfaults).

Why not `xvfb-run -a`: an X server resets when its last client disconnects,
and pvpython disconnects and reconnects three times while it probes OpenGL
and opens its render window. A reconnection that lands in the reset
(seconds on a loaded machine) fails, and vtkXOpenGLRenderWindow aborts with
"bad X server connection" (SIGABRT): the render_paraview test failed 2 runs
in 3 beside other tests, and never alone. Hence `-noreset`. The server also
picks its own free display number (`-displayfd`: no scan of /tmp/.X*-lock
that two renders could race for), accepts only clients holding its random
cookie, listens on no TCP port, and is stopped by its PID."""
import contextlib
import os
import secrets
import select
import shutil
import struct
import subprocess
import tempfile

START_SECONDS = 60.0  # Xvfb starts in well under a second; a loaded machine gets room


def available():
    return shutil.which("Xvfb") is not None


def _write_cookie(path):
    """An Xauthority file with one MIT-MAGIC-COOKIE-1 entry of the wildcard
    family (any display of this host): the server's -auth file and the
    client's XAUTHORITY alike, so no xauth call is needed once the display
    number is known."""
    def field(b):
        return struct.pack(">H", len(b)) + b
    entry = (struct.pack(">H", 0xFFFF) + field(b"") + field(b"") + field(b"MIT-MAGIC-COOKIE-1")
             + field(secrets.token_bytes(16)))
    fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600)
    with os.fdopen(fd, "wb") as f:
        f.write(entry)


@contextlib.contextmanager
def virtual_display(width, height):
    """Starts Xvfb and yields the environment (DISPLAY, XAUTHORITY) of a
    client; the server is stopped on leaving, however the block ends."""
    tmp = tempfile.mkdtemp(prefix="icedem-xvfb-")
    auth = os.path.join(tmp, "Xauthority")
    _write_cookie(auth)
    log = open(os.path.join(tmp, "Xvfb.log"), "w+")
    r, w = os.pipe()
    server = None
    try:
        server = subprocess.Popen(
            ["Xvfb", "-displayfd", str(w), "-auth", auth, "-nolisten", "tcp", "-noreset",
             "-screen", "0", "%dx%dx24" % (max(width, 640), max(height, 480))],
            pass_fds=(w,), stdin=subprocess.DEVNULL, stdout=log, stderr=log)
        os.close(w)
        w = None
        number = b""
        while not number.endswith(b"\n"):
            ready, _, _ = select.select([r], [], [], START_SECONDS)
            chunk = os.read(r, 32) if ready else b""
            if not chunk:  # the server ended (or hung) before it was ready
                log.seek(0)
                raise RuntimeError("Xvfb did not start: %s" % (log.read().strip()[-300:] or
                                                               "no display within %gs" % START_SECONDS))
            number += chunk
        yield dict(os.environ, DISPLAY=":" + number.decode().strip(), XAUTHORITY=auth)
    finally:
        if w is not None:
            os.close(w)
        os.close(r)
        if server is not None and server.poll() is None:
            server.terminate()
            try:
                server.wait(timeout=10)
            except subprocess.TimeoutExpired:
                server.kill()
                server.wait()
        log.close()
        shutil.rmtree(tmp, ignore_errors=True)
