"""What the figure scripts share: the command line (INPUT_JSON OUT_PNG), matplotlib without a
display, and the PNG written beside its target and renamed, so a failed plot never leaves half a
file."""
import json
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after the backend is chosen)


def read_input(usage):
    """The JSON named by the first argument; exits with `usage` unless there are exactly two."""
    if len(sys.argv) != 3:
        sys.exit(usage)
    with open(sys.argv[1]) as f:
        return json.load(f)


def save(fig, dpi):
    tmp = sys.argv[2] + ".tmp.png"
    fig.savefig(tmp, dpi=dpi)
    os.replace(tmp, sys.argv[2])
