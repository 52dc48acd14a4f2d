"""A movie from the frame PNGs: MP4 (H.264) through ffmpeg where it exists,
an animated GIF through Pillow otherwise (Pillow comes with matplotlib)."""
import shutil
import subprocess

from .run_data import RenderError


def movie_format(requested):
    if requested == "auto":
        return "mp4" if shutil.which("ffmpeg") else "gif"
    if requested == "mp4" and not shutil.which("ffmpeg"):
        raise RenderError("--movie mp4: ffmpeg not found (apt-get install ffmpeg); "
                          "--movie gif needs nothing more")
    return requested


def write_movie(frames, path, fmt, fps):
    if fmt == "mp4":
        # ffmpeg's concat of numbered PNGs; even width and height for yuv420p.
        pattern = frames[0].rsplit("_", 1)[0] + "_%05d.png"
        cmd = ["ffmpeg", "-y", "-loglevel", "error", "-framerate", str(fps), "-i", pattern,
               "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264", "-pix_fmt", "yuv420p",
               path]
        p = subprocess.run(cmd, capture_output=True, text=True)
        if p.returncode != 0:
            raise RuntimeError(f"ffmpeg failed: {p.stderr.strip()[-300:]}")
        return
    from PIL import Image

    images = [Image.open(f).convert("RGB") for f in frames]
    # One palette for all frames (the first's), so colours do not shift.
    first = images[0].quantize(colors=255)
    rest = [im.quantize(palette=first) for im in images[1:]]
    first.save(path, save_all=True, append_images=rest, duration=int(round(1000.0 / fps)), loop=0)
