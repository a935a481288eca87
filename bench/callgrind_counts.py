# SPDX-License-Identifier: BSD-3-Clause
"""The self instructions per function of a callgrind output, as callgrind_annotate prints them.

Shared by the benches that attribute a frame's instructions to stages or functions, so that
they read the same lines the same way.
"""

import re
import subprocess


def annotated_counts(path):
    """(program total, [(self instructions, function name as printed), ...]) of callgrind output
    `path`, every function above callgrind_annotate's 100 % threshold of none (all of them)."""
    text = subprocess.run(["callgrind_annotate", "--threshold=100", path], capture_output=True, text=True,
                          check=True).stdout
    total, rows = 0, []
    for line in text.splitlines():
        m = re.match(r"\s*([\d,]+) \([^)]*\)\s+(\S.*)$", line)
        if not m:
            continue
        count, name = int(m.group(1).replace(",", "")), m.group(2)
        if "PROGRAM TOTALS" in name:
            total = count
        else:
            rows.append((count, name))
    return total, rows
