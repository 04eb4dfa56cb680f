"""What the plot scripts share: reading a run's frames.csv and writing a figure atomically.

Imported by scripts/plot_open_loop.py and scripts/plot_closed_loop.py (their directory is on
sys.path when they run). Debian's /usr/bin/python3 with python3-matplotlib.
"""
import csv
import os
import tempfile


class RunInputError(Exception):
    """A run directory whose frames.csv cannot be read or is empty (the scripts exit with 3)."""


def load_frames(run_dir):
    """The rows of RUN_DIR/frames.csv as dicts keyed by the header."""
    path = os.path.join(run_dir, "frames.csv")
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        raise RunInputError(f"{path}: {e.strerror}") from e
    if not rows:
        raise RunInputError(f"{path}: no frames")
    return rows


def save_figure(fig, out, dpi):
    """Writes fig to out atomically: a temporary file beside it, then renamed; prints out."""
    fd, tmp = tempfile.mkstemp(suffix=".png", dir=os.path.dirname(os.path.abspath(out)))
    os.close(fd)
    fig.savefig(tmp, dpi=dpi)
    os.chmod(tmp, 0o644)  # mkstemp's 0600 would make the figure private to its writer
    os.replace(tmp, out)
    print(out)
