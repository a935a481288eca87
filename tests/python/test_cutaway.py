# SPDX-License-Identifier: BSD-3-Clause
"""Cut-aways from Python (docs/guide/isorender.md, "Cutting the volume open"): clip=, crop= and cap=
draw isorender's --clip, --crop and --cap image bit for bit, and bad cuts raise with the reason."""
import os
import subprocess

import numpy as np
import pytest

import isoplane

BIN = os.environ.get("ISOPLANE_BIN", "")
needs_tools = pytest.mark.skipif(not os.path.isfile(os.path.join(BIN, "isorender")), reason="ISOPLANE_BIN has no isorender")


@pytest.fixture(scope="module")
def table_path(tmp_path_factory):
    path = tmp_path_factory.mktemp("tables") / "r4.iptab"
    isoplane.generate(path, r=4)
    return path


@needs_tools
def test_clip_crop_and_cap_equal_isorender(tmp_path, table_path):
    vol = isoplane.Volume("builtin:sphere:48")
    cases = [(["--clip", "1,0,0,23.5", "--cap"], {"clip": [(1, 0, 0, 23.5)], "cap": True}),
             (["--crop", "2:30,0:47,5.5:40"], {"crop": ((2, 30), (0, 47), (5.5, 40))}),
             (["--clip", "0.2,0.9,-0.3,20", "--clip", "-1,0,0,-10", "--crop", "0:40,3:44,0:47", "--cap"],
              {"clip": [(0.2, 0.9, -0.3, 20), (-1, 0, 0, -10)], "crop": ((0, 40), (3, 44), (0, 47)), "cap": True})]
    whole = isoplane.render(vol, 127.5, table=table_path)
    for args, kwargs in cases:
        out = tmp_path / "x.rgba"
        subprocess.run([os.path.join(BIN, "isorender"), "builtin:sphere:48", "--iso", "127.5", "--table",
                        str(table_path), "--raw-out", str(out), *args], check=True, capture_output=True)
        image = isoplane.render(vol, 127.5, table=table_path, **kwargs)
        assert np.array_equal(image.view(np.uint32), isoplane.read_image(out).view(np.uint32)), args
        assert not np.array_equal(image, whole)


def test_a_crop_of_the_whole_volume_is_the_uncut_image(table_path):
    vol = isoplane.Volume("builtin:sphere:40")
    whole = isoplane.render(vol, 127.5, table=table_path, view=(200, -30))
    cropped = isoplane.render(vol, 127.5, table=table_path, view=(200, -30), crop=((0, 39), (0, 39), (0, 39)), cap=True)
    assert np.array_equal(whole.view(np.uint32), cropped.view(np.uint32))


def test_bad_cuts_raise_with_the_reason(table_path):
    vol = isoplane.Volume("builtin:sphere:32")
    with pytest.raises((ValueError, RuntimeError), match="outside the volume's samples 0:31"):
        isoplane.render(vol, 127.5, table=table_path, crop=((0, 40), (0, 31), (0, 31)))
    with pytest.raises((ValueError, RuntimeError), match="at most 6 clip planes"):
        isoplane.render(vol, 127.5, table=table_path, clip=[(1, 0, 0, k) for k in range(7)])
    with pytest.raises((ValueError, RuntimeError), match="need coverage compositing"):
        isoplane.render(vol, 127.5, table=table_path, crop=((0, 10), (0, 10), (0, 10)), paper=True)
