# SPDX-License-Identifier: BSD-3-Clause
"""The --variant LABEL=BINDIR[,FLAGS] option the side-by-side benchmarks share (cold_image.py,
sequence_frames.py): a label for the output, the folder of the build's programs, and the
programs' extra options separated by spaces."""

import os
import sys


def parse_variant(text):
    label, _, rest = text.partition("=")
    bindir, _, flags = rest.partition(",")
    if not label or not bindir:
        script = os.path.basename(sys.argv[0])
        raise SystemExit(f"{script}: --variant expects LABEL=BINDIR[,FLAGS], got '{text}'")
    return label, bindir, flags.split()
