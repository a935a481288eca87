# SPDX-License-Identifier: BSD-3-Clause
"""render()'s and reference()'s keywords are the tools' declared options: the same names, checked by
the same code, refused with the same words; render()'s stats dict is isorender's --stats line."""
import json
import os
import re
import subprocess

import pytest

import isoplane
from isoplane import _isoplane

BIN = os.environ.get("ISOPLANE_BIN", "")
needs_tools = pytest.mark.skipif(not os.path.isfile(os.path.join(BIN, "isorender")), reason="ISOPLANE_BIN has no isorender")

# The keywords that stand for no option of the tools: the input, and what only Python has.
PYTHON_ONLY = {"volume", "iso", "spacing", "axes", "keep_cells", "straight_alpha", "progress"}
REFERENCE_PYTHON_ONLY = {"volume", "iso", "spacing", "axes", "straight_alpha", "progress"}


def keywords(function):
    signature = function.__doc__.splitlines()[0]
    return re.findall(r"(\w+): [\w.]+(?: = [^,]+)?", signature[signature.index("(") + 1:])


def test_render_takes_exactly_the_declared_keywords():
    declared = _isoplane._declared_keywords()
    assert len(declared) == len(set(declared))
    assert set(keywords(_isoplane.render)) - PYTHON_ONLY == set(declared)
    for name in ("view", "threads", "method", "composite", "lights", "skip"):
        assert name in declared


def test_reference_takes_exactly_the_declared_keywords():
    declared = _isoplane._declared_keywords("reference")
    assert set(keywords(_isoplane.reference)) - REFERENCE_PYTHON_ONLY == set(declared)
    assert {"rays", "normals", "front_only", "analytic", "view", "threads"} <= set(declared)
    assert "method" not in declared


# (keyword, value, the same setting on isorender's command line)
BAD_VALUES = [
    ("threads", 300, ["--threads", "300"]),
    ("threads", -2, ["--threads", "-2"]),
    ("frame", "circle", ["--frame", "circle"]),
    ("composite", "max", ["--composite", "max"]),
    ("normals", "flat", ["--normals", "flat"]),
    ("quant", "none", ["--quant", "none"]),
    ("method", "marching", ["--method", "marching"]),
    ("r", 11, ["--r", "11"]),
    ("level", -1, ["--level", "-1"]),
    ("clamp_step", 0, ["--clamp-step", "0"]),
    ("refine", -1, ["--refine", "-1"]),
    ("window", (1, 2, 3), ["--window", "1,2,3"]),
    ("view", (1, 2, 3), ["--view", "1,2,3"]),
    ("view_dir", (0, float("nan"), 1), ["--view-dir", "0,nan,1"]),
    ("scale", 0.0001, ["--scale", "0.0001"]),
    ("size", (0, 10), ["--size", "0x10"]),
    ("color", (2, 0, 0), ["--color", "2,0,0"]),
    ("lights", [(0, 0, 0)], ["--light", "0,0,0"]),
]


REFERENCE_BAD_VALUES = [
    ("rays", 0, ["--rays", "0"]),
    ("rays", 65, ["--rays", "65"]),
    ("normals", "gouraud", ["--normals", "gouraud"]),
    ("threads", 1000, ["--threads", "1000"]),
    ("frame", "disc", ["--frame", "disc"]),
]


@needs_tools
@pytest.mark.parametrize("keyword,value,args", REFERENCE_BAD_VALUES, ids=[f"{k}={v}" for k, v, _ in REFERENCE_BAD_VALUES])
def test_reference_refuses_a_bad_value_with_isorefs_words(keyword, value, args, tmp_path):
    tool = subprocess.run([os.path.join(BIN, "isoref"), "builtin:sphere:8", "--iso", "127.5", *args,
                           "-o", str(tmp_path / "x.png")], capture_output=True, text=True)
    assert tool.returncode == 2
    found = re.search(r"isoref: option " + re.escape(args[0]) + r": (.*) \(see isoref --help\)", tool.stderr)
    assert found, tool.stderr
    with pytest.raises(ValueError) as caught:
        isoplane.reference("builtin:sphere:8", 127.5, **{keyword: value})
    assert str(caught.value) == keyword + ": " + found.group(1)


@needs_tools
@pytest.mark.parametrize("keyword,value,args", BAD_VALUES, ids=[f"{k}={v}" for k, v, _ in BAD_VALUES])
def test_a_bad_value_is_refused_with_the_tools_words(keyword, value, args, tmp_path):
    tool = subprocess.run([os.path.join(BIN, "isorender"), "builtin:sphere:8", *args, "-o", str(tmp_path / "x.png")],
                          capture_output=True, text=True)
    assert tool.returncode == 2
    found = re.search(r"isorender: option " + re.escape(args[0]) + r": (.*) \(see isorender --help\)", tool.stderr)
    assert found, tool.stderr
    with pytest.raises(ValueError) as caught:
        isoplane.render("builtin:sphere:8", 127.5, **{keyword: value})
    assert str(caught.value) == keyword + ": " + found.group(1)


@needs_tools
def test_the_stats_dict_is_the_stats_line(tmp_path):
    """render(stats=True) returns isorender's --stats figures: the same keys in the same order, the
    same values (timings aside)."""
    line = subprocess.run([os.path.join(BIN, "isorender"), "builtin:sphere:24", "--iso", "127.5", "--stats",
                           "--threads", "2", "--quiet", "-o", str(tmp_path / "x.png")],
                          capture_output=True, text=True, check=True).stdout
    tool = json.loads(line)
    _, stats = isoplane.render("builtin:sphere:24", 127.5, threads=2, stats=True)
    keys = list(tool)
    figures = keys[keys.index("width"):]  # the renderer's, after isorender's own members
    assert list(stats) == figures
    for key in figures:
        if not key.endswith("_s"):
            assert stats[key] == tool[key], key
    assert stats["cells_changing"] is None  # not audited: null in the line
    assert stats["surface_cells"] > 0 and isinstance(stats["projected_area"], float)
