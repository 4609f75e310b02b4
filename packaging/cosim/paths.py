"""Where the tools look by default for what the build makes: the checkout this package comes
from (`packaging/cosim` -> the repository root), whatever the working directory. Every default
has an option (`--ssp`, `--native`, `--dist`) for files elsewhere."""

import os

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DIST = os.path.join(ROOT, "dist")
NATIVE = os.path.join(ROOT, "target", "release", "cosim-native")


def dist(name):
    """A file the build writes into dist/ (an FMU, an SSP)."""
    return os.path.join(DIST, name)
