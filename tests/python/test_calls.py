# SPDX-License-Identifier: BSD-3-Clause
"""Tests of how the isoplane module is called (docs/guide/python.md): short TypeErrors, os.PathLike paths,
Ctrl-C and progress during a render, size=/frame= and straight_alpha, each against the tools or
the module's own default output where there is one to compare with."""
import os
import pathlib
import signal
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest

import isoplane

BIN = os.environ.get("ISOPLANE_BIN", "")
needs_tools = pytest.mark.skipif(not os.path.isfile(os.path.join(BIN, "isorender")), reason="ISOPLANE_BIN has no isorender")


def sphere(n=48):
    return isoplane.Volume("builtin:sphere:%d" % n).array()


@pytest.fixture(scope="module")
def table_path(tmp_path_factory):
    path = tmp_path_factory.mktemp("tables") / "r4.iptab"
    isoplane.generate(path, r=4)
    return path


@pytest.fixture(scope="module")
def table(table_path):
    return isoplane.Table.open(table_path)


def error_text(call):
    with pytest.raises(TypeError) as caught:
        call()
    return str(caught.value)


# ---- short TypeErrors -------------------------------------------------------------------------

def test_a_mistyped_keyword_names_itself_in_one_short_line(table):
    vol = np.random.default_rng(1).random((64, 64, 64))
    text = error_text(lambda: isoplane.render(vol, 0.5, table=table, scael=2))
    assert text == "render() got an unexpected keyword argument 'scael' (did you mean 'scale'?)"
    # No array dumped, however the call went wrong.
    for call, expected in [
        (lambda: isoplane.render(vol, 0.5, scale="big"), "render(): argument 'scale' must be float, not str"),
        (lambda: isoplane.render(vol, 0.5, 3), "render() takes at most 2 positional arguments (3 given)"),
        (lambda: isoplane.render(vol, 0.5, iso=0.5), "render() got multiple values for argument 'iso'"),
        (lambda: isoplane.render(), "render() missing required argument 'volume'"),
        (lambda: isoplane.render(vol, 0.5, threads=1.5), "render(): argument 'threads' must be int, not float"),
        (lambda: isoplane.Renderer(vol).render(0.5, bogus=1), "render() got an unexpected keyword argument 'bogus'"),
        (lambda: isoplane.reference(vol, 0.5, rayz=2), "reference() got an unexpected keyword argument 'rayz' (did you mean 'rays'?)"),
        (lambda: isoplane.Volume(vol, spacng=(1, 1, 1)), "Volume() got an unexpected keyword argument 'spacng' (did you mean 'spacing'?)"),
        (lambda: isoplane.Table.open("x.iptab", verfy="full"), "Table.open() got an unexpected keyword argument 'verfy' (did you mean 'verify'?)"),
        (lambda: table.lookup(tuples=vol, extra=1), "Table.lookup() got an unexpected keyword argument 'extra'"),
        (lambda: isoplane.write_png(5, vol), "write_png(): argument 'path' must be os.PathLike, not int"),
    ]:
        text = error_text(call)
        assert text == expected
        assert "\n" not in text and len(text) < 120


def test_short_errors_keep_the_functions_docs_and_other_errors():
    assert "premultiplied" in isoplane.render.__doc__
    assert isoplane.render.__name__ == "render"
    with pytest.raises(TypeError, match="volume dtype complex128"):
        isoplane.render(np.zeros((4, 4, 4), complex))
    with pytest.raises(TypeError, match="progress must be callable"):
        isoplane.render(sphere(8), 127.5, progress=3)


# ---- paths ------------------------------------------------------------------------------------

def test_every_path_argument_takes_a_pathlib_path(tmp_path, table):
    path = tmp_path / "t.iptab"
    generated = isoplane.generate(path, r=3)
    assert isoplane.Table.open(path).info == generated.info
    image = isoplane.render(sphere(), 127.5, table=pathlib.Path(path))
    isoplane.write_png(tmp_path / "a.png", image)
    isoplane.write_png(str(tmp_path / "b.png"), image)
    assert (tmp_path / "a.png").read_bytes() == (tmp_path / "b.png").read_bytes()
    isoplane.write_raw_image(tmp_path / "a.rgba", image)
    assert np.array_equal(isoplane.read_image(tmp_path / "a.rgba"), image)
    np.save(tmp_path / "v.npy", sphere(16))
    assert isoplane.load_volume(tmp_path / "v.npy").shape == (16, 16, 16)
    assert isoplane.Volume(tmp_path / "v.npy").shape == (16, 16, 16)
    assert isoplane.render(tmp_path / "v.npy", 127.5, r=4, tables=tmp_path).shape[2] == 4


# ---- Ctrl-C and progress ----------------------------------------------------------------------

def test_progress_is_reported_and_ends_at_one(table):
    seen = []
    image = isoplane.render(sphere(96), 127.5, table=table, scale=2, progress=seen.append)
    assert seen[-1] == 1.0
    assert all(0 <= f <= 1 for f in seen) and seen == sorted(seen)
    assert np.array_equal(image, isoplane.render(sphere(96), 127.5, table=table, scale=2))


def test_an_exception_in_progress_stops_the_render(table):
    def stop(fraction):
        raise RuntimeError("stop here")

    renderer = isoplane.Renderer(sphere(200))
    with pytest.raises(RuntimeError, match="stop here"):
        renderer.render(127.5, table=table, scale=4, threads=1, progress=stop)
    # The renderer still gives the image a fresh one gives.
    assert np.array_equal(renderer.render(127.5, table=table, view=(10, 5)),
                          isoplane.render(sphere(200), 127.5, table=table, view=(10, 5)))


def test_the_reference_ray_caster_reports_progress_and_stops_on_an_exception():
    seen = []
    image = isoplane.reference("builtin:sphere:48", 127.5, rays=1, threads=2, progress=seen.append)
    assert seen[-1] == 1.0 and seen == sorted(seen) and all(0 <= f <= 1 for f in seen)
    assert np.array_equal(image, isoplane.reference("builtin:sphere:48", 127.5, rays=1, threads=2))

    def stop(fraction):
        if fraction > 0:
            raise RuntimeError("enough rows")

    with pytest.raises(RuntimeError, match="enough rows"):
        isoplane.reference("builtin:sphere:200", 127.5, rays=4, scale=3, threads=1, progress=stop)


def test_ctrl_c_stops_a_long_render_within_a_fraction_of_a_second(table_path):
    """A child process renders for seconds; SIGINT must end the render with KeyboardInterrupt soon."""
    child = textwrap.dedent("""
        import sys, time, isoplane
        renderer = isoplane.Renderer("builtin:marschner-lobb:320")
        table = isoplane.Table.open(sys.argv[1])
        renderer.render(None, table=table, threads=1)
        print("one_image", flush=True)
        print("rendering", flush=True)
        try:
            for _ in range(100):
                renderer.render(None, table=table, scale=2, threads=1)
            print("finished", flush=True)
        except KeyboardInterrupt:
            print("interrupted", time.monotonic(), flush=True)
    """)
    proc = subprocess.Popen([sys.executable, "-c", child, str(table_path)],
                            stdout=subprocess.PIPE, text=True, env=dict(os.environ))
    raise_if_bad = None
    try:
        assert proc.stdout.readline().strip() == "one_image"
        assert proc.stdout.readline().strip() == "rendering"
        time.sleep(0.5)
        sent = time.monotonic()
        proc.send_signal(signal.SIGINT)
        line = proc.stdout.readline().split()
        latency = float(line[1]) - sent if line and line[0] == "interrupted" else None
        raise_if_bad = line
    finally:
        proc.wait(timeout=60)
    assert raise_if_bad and raise_if_bad[0] == "interrupted", raise_if_bad
    print("Ctrl-C to KeyboardInterrupt: %.1f ms" % (1000 * latency))
    assert latency < 0.5


# ---- size, frame, straight alpha --------------------------------------------------------------

@needs_tools
def test_size_and_frame_equal_isorender_size_and_frame(tmp_path, table_path, table):
    vol = isoplane.Volume("builtin:sphere:48")
    for args, kwargs in [(["--size", "200x120"], {"size": (200, 120)}),
                         (["--frame", "sphere", "--view", "75,-10"], {"frame": "sphere", "view": (75, -10)}),
                         (["--size", "64x64", "--frame", "sphere"], {"size": (64, 64), "frame": "sphere"})]:
        out = tmp_path / "x.rgba"
        subprocess.run([os.path.join(BIN, "isorender"), "builtin:sphere:48", "--table", str(table_path),
                        "--raw-out", str(out), *args], check=True, capture_output=True)
        image = isoplane.render(vol, None, table=table_path, **kwargs)
        assert np.array_equal(image.view(np.uint32), isoplane.read_image(out).view(np.uint32))
    assert isoplane.render(vol, None, table=table, size=(200, 120)).shape == (120, 200, 4)
    assert isoplane.reference(vol, 127.5, rays=1, size=(200, 120), frame="sphere").shape == (120, 200, 4)
    with pytest.raises(ValueError, match="size or scale"):
        isoplane.render(vol, None, table=table, size=(200, 120), scale=2)
    with pytest.raises(ValueError, match="frame must be"):
        isoplane.render(vol, None, table=table, frame="circle")
    with pytest.raises(ValueError, match="size is"):
        isoplane.render(vol, None, table=table, size=(0, 10))


def test_sphere_framing_gives_a_turntable_one_frame_size(table):
    renderer = isoplane.Renderer(np.zeros((20, 60, 90), np.uint8) + np.arange(90, dtype=np.uint8))
    boxes, spheres = set(), set()
    for k in range(8):
        boxes.add(renderer.render(40.5, table=table, view=(45 * k + 10, 20)).shape)
        spheres.add(renderer.render(40.5, table=table, view=(45 * k + 10, 20), frame="sphere").shape)
    assert len(boxes) > 1 and len(spheres) == 1


def test_straight_alpha_is_the_premultiplied_image_divided_by_alpha(table):
    pre = isoplane.render(sphere(), 127.5, table=table)
    straight = isoplane.render(sphere(), 127.5, table=table, straight_alpha=True)
    assert type(straight) is np.ndarray and isinstance(pre, isoplane.Image)
    assert np.array_equal(straight, isoplane.straight_alpha(pre))
    a = pre[..., 3:]
    covered = a[..., 0] > 0
    assert covered.any() and (~covered).any()
    expected = np.clip(pre[..., :3].astype(np.float64) / np.where(a > 0, a, 1), 0, 1).astype(np.float32)
    assert np.array_equal(straight[covered][:, :3], expected[covered])
    assert np.all(straight[~covered][:, :3] == 0) and np.array_equal(straight[..., 3], pre[..., 3])
