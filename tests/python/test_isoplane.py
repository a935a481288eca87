# SPDX-License-Identifier: BSD-3-Clause
"""Tests of the isoplane Python module (python/, docs/guide/python.md) against the C++ tools.

Run by ctest (tests/python/CMakeLists.txt) as ISOPLANE_PYTHON -m pytest with the built module on
PYTHONPATH and ISOPLANE_BIN naming the tools' folder: every answer of the module is checked
against the tool that gives the same answer from the command line, bit for bit where the tool
writes floats exactly.
"""
import json
import os
import struct
import subprocess
import threading
import time

import numpy as np
import pytest

import isoplane

BIN = os.environ.get("ISOPLANE_BIN", "")
DATA = os.environ.get("ISOPLANE_SHARED_DATA", "")
ENGINE_NHDR = os.path.join(DATA, "engine", "engine.nhdr")
ENGINE_RAW = os.path.join(DATA, "engine", "engine_256x256x128_uint8.raw")
HEADSQ_NHDR = os.path.join(DATA, "headsq", "headsq.nhdr")

needs_tools = pytest.mark.skipif(not os.path.isfile(os.path.join(BIN, "isorender")), reason="ISOPLANE_BIN has no isorender")
needs_engine = pytest.mark.skipif(not os.path.isfile(ENGINE_RAW), reason="no shared engine volume")


def tool(name, *args, stdin=None):
    """Runs one of the isoplane tools and returns its stdout; a failure fails the test."""
    result = subprocess.run([os.path.join(BIN, name), *map(str, args)], input=stdin, capture_output=True, text=True)
    assert result.returncode == 0, f"{name} {args}: {result.stderr}"
    return result.stdout


def read_raw_rgba(path):
    """The raw float RGBA file of formats/image/SPEC.md, read by its spec, not by the module."""
    with open(path, "rb") as f:
        data = f.read()
    assert data[:8] == b"IPRGBA32"
    width, height, reserved = struct.unpack("<III", data[8:20])
    assert reserved == 0 and len(data) == 20 + width * height * 16
    return np.frombuffer(data, dtype="<f4", offset=20).reshape(height, width, 4)


def assert_bit_identical(a, b):
    assert a.shape == b.shape and a.dtype == np.float32 and b.dtype == np.float32
    # Bit patterns, so that -0.0 against 0.0 or one NaN payload against another would fail too.
    assert np.array_equal(a.view(np.uint32), np.ascontiguousarray(b).view(np.uint32))


def engine_array():
    """The engine CT as scikit-image or h5py users hold it: a C-contiguous (z, y, x) array."""
    return np.fromfile(ENGINE_RAW, dtype=np.uint8).reshape(128, 256, 256)


@pytest.fixture(scope="module")
def small_table(tmp_path_factory):
    return isoplane.generate(str(tmp_path_factory.mktemp("tables") / "r3.iptab"), r=3)


# ---- tables ---------------------------------------------------------------------------------

@needs_tools
def test_generate_writes_the_bytes_tablegen_writes(tmp_path):
    table = isoplane.generate(str(tmp_path / "py.iptab"), r=4, method="all-voxels", level=1.5)
    tool("tablegen", "--r", 4, "--method", "all-voxels", "--level", 1.5, "--out", tmp_path, "--quiet")
    name = isoplane.standard_table_name(4, "all-voxels", "exact48", 1.5)
    assert name == "isoplane-r4-all-voxels-exact48-L1.5.iptab"
    assert (tmp_path / "py.iptab").read_bytes() == (tmp_path / name).read_bytes()
    assert table.r == 4 and table.level == 1.5


@needs_tools
def test_table_info_matches_tableinfo(tmp_path):
    path = tmp_path / "r3.iptab"
    isoplane.generate(str(path), r=3)
    expected = json.loads(tool("tableinfo", path, "--json"))
    info = isoplane.Table.open(str(path)).info
    for key in ("r", "level", "method", "scheme", "entries", "index_entries", "scene_subset", "generator"):
        assert info[key] == expected[key], key


@needs_tools
def test_lookup_matches_tableaudit(tmp_path):
    path = tmp_path / "r3.iptab"
    isoplane.generate(str(path), r=3)
    table = isoplane.Table.open(str(path))
    rng = np.random.default_rng(7)
    tuples = rng.integers(0, 3, size=(3000, 8), dtype=np.uint8)
    got = table.lookup(tuples)
    lines = tool("tableaudit", "lookup", path, stdin="".join(" ".join(map(str, t)) + "\n" for t in tuples)).splitlines()
    assert len(lines) == len(tuples)
    flag_bits = {"empty": 1, "ambiguous": 2, "hole": 4, "missing": 8}
    for i, line in enumerate(lines):
        area, nx, ny, nz, flags = line.split()
        # tableaudit prints %.9g, which round-trips a float32 exactly.
        assert np.float32(area) == got.area[i]
        assert [np.float32(nx), np.float32(ny), np.float32(nz)] == list(got.normal[i])
        expected_flags = 0 if flags == "-" else sum(flag_bits[f] for f in flags.split(","))
        assert expected_flags == got.flags[i]
    assert got.normal.shape == (3000, 3) and got.area.dtype == np.float32 and got.flags.dtype == np.uint8
    assert got.residual.shape == (3000,) and got.entry.dtype == np.uint32
    # The fast path gives the same planes.
    planes = table.lookup_planes(tuples)
    assert np.array_equal(planes[:, :3], got.normal) and np.array_equal(planes[:, 3], got.area)


def test_lookup_shapes_dtypes_and_errors(small_table):
    t = small_table
    one = t.lookup(np.array([0, 0, 0, 0, 0, 0, 0, 2], dtype=np.uint8))  # a single tuple: shape (8,)
    assert one.normal.shape == (3,) and one.area.shape == ()
    grid = t.lookup(np.zeros((2, 5, 8), dtype=np.uint8))
    assert grid.normal.shape == (2, 5, 3) and np.all(grid.flags & 1)  # all-zero cells are empty
    as_int64 = t.lookup([[0, 0, 0, 0, 0, 0, 0, 2], [2, 2, 2, 2, 2, 2, 2, 0]])
    as_uint8 = t.lookup(np.array([[0, 0, 0, 0, 0, 0, 0, 2], [2, 2, 2, 2, 2, 2, 2, 0]], dtype=np.uint8))
    assert np.array_equal(as_int64.normal, as_uint8.normal) and np.array_equal(as_int64.entry, as_uint8.entry)
    assert t.lookup(np.zeros((0, 8), dtype=np.uint8)).area.shape == (0,)
    with pytest.raises(ValueError, match="0..2"):
        t.lookup(np.full((4, 8), 3, dtype=np.uint8))  # 3 is outside r = 3: would index past the table
    with pytest.raises(ValueError, match="0..2"):
        t.lookup([[0, 0, 0, 0, 0, 0, 0, 259]])  # not wrapped to 3 by narrowing
    with pytest.raises(ValueError, match="0..2"):
        t.lookup([[0, 0, 0, 0, 0, 0, 0, -1]])
    with pytest.raises(TypeError, match="integer"):
        t.lookup(np.zeros((4, 8), dtype=np.float32))
    with pytest.raises(ValueError, match=r"\(n, 8\)"):
        t.lookup(np.zeros((4, 7), dtype=np.uint8))


def test_table_open_errors(tmp_path):
    with pytest.raises(isoplane.Error, match="absent.iptab"):
        isoplane.Table.open(str(tmp_path / "absent.iptab"))
    bad = tmp_path / "bad.iptab"
    bad.write_bytes(b"not a table at all" * 40)
    with pytest.raises(isoplane.Error, match="bad.iptab"):
        isoplane.Table.open(str(bad))
    with pytest.raises(ValueError):
        isoplane.Table.open(str(bad), verify="some")
    with pytest.raises(ValueError, match="2..10"):
        isoplane.generate(str(tmp_path / "x.iptab"), r=11)
    with pytest.raises(isoplane.Error):
        isoplane.generate(str(tmp_path / "x.iptab"), r=4, level=9)
    assert issubclass(isoplane.Error, RuntimeError)


# ---- volumes --------------------------------------------------------------------------------

def test_c_order_zyx_array_is_used_in_place():
    a = np.arange(4 * 5 * 6, dtype=np.uint16).reshape(4, 5, 6)  # z, y, x
    v = isoplane.Volume(a, spacing=(3.0, 2.0, 1.0))
    assert not v.copied and v.data_address == a.ctypes.data
    assert v.dims_xyz == (6, 5, 4) and v.shape == (4, 5, 6)
    assert v.spacing == (3.0, 2.0, 1.0) and v.spacing_xyz == (1.0, 2.0, 3.0)
    view = v.array()
    assert np.shares_memory(view, a) and np.array_equal(view, a) and not view.flags.writeable
    # Fortran order indexed [x, y, z] is the same memory layout.
    f = np.asfortranarray(a.transpose(2, 1, 0))
    vf = isoplane.Volume(f, axes="xyz", spacing=(1.0, 2.0, 3.0))
    assert not vf.copied and vf.data_address == f.ctypes.data and vf.dims_xyz == (6, 5, 4)
    assert vf.spacing_xyz == (1.0, 2.0, 3.0)
    assert np.array_equal(vf.array(), f.transpose(2, 1, 0))
    # Other layouts and byte orders are copied once, with the same values.
    for other in (a[:, :, ::-1], a.transpose(2, 1, 0), a.astype(">u2")):
        w = isoplane.Volume(other)
        assert w.copied and np.array_equal(w.array(), np.ascontiguousarray(other).astype("=u2"))
    assert isoplane.Volume([[[1.0, 2.0]]]).dtype == "float64"


def test_volume_errors(tmp_path):
    with pytest.raises(TypeError, match="int64"):
        isoplane.Volume(np.zeros((2, 2, 2), dtype=np.int64))
    with pytest.raises(TypeError, match="bool"):
        isoplane.render(np.zeros((2, 2, 2), dtype=bool), 0.5)
    with pytest.raises(ValueError, match="3-D"):
        isoplane.Volume(np.zeros((4, 4), dtype=np.uint8))
    with pytest.raises(ValueError, match="axes"):
        isoplane.Volume(np.zeros((2, 2, 2), dtype=np.uint8), axes="yxz")
    with pytest.raises(ValueError, match="spacing"):
        isoplane.Volume(np.zeros((2, 2, 2), dtype=np.uint8), spacing=(1, 0, 1))
    with pytest.raises(ValueError, match="spacing"):
        isoplane.Volume(np.zeros((2, 2, 2), dtype=np.uint8), spacing=(1, 1))
    with pytest.raises(isoplane.Error, match="missing.nhdr"):
        isoplane.render(str(tmp_path / "missing.nhdr"), 80)
    bad = tmp_path / "bad.npy"
    bad.write_bytes(b"\x93NUMPY\x01\x00\x10\x00{'descr': 3}   \n")
    with pytest.raises(isoplane.Error, match="bad.npy.*descr"):
        isoplane.load_volume(str(bad))
    with pytest.raises(ValueError, match="view"):
        isoplane.render("builtin:sphere:16", 127.5, view=(1, 2, 3))
    with pytest.raises(ValueError, match="composite"):
        isoplane.render("builtin:sphere:16", 127.5, composite="max")
    with pytest.raises(ValueError, match="paper"):
        isoplane.render("builtin:sphere:16", 127.5, paper=True, normals="central")


def test_npy_files_load_as_numpy_saved_them(tmp_path):
    a = (np.arange(3 * 4 * 5) * 7 % 251).reshape(3, 4, 5)
    for dtype in ("u1", "i1", "<u2", ">u2", "<i2", ">i2", "<u4", ">i4", "<f4", ">f4", "<f8", ">f8"):
        for fortran in (False, True):
            path = tmp_path / f"v{dtype.replace('<', 'le').replace('>', 'be')}{int(fortran)}.npy"
            data = a.astype(dtype)
            # Either order holds the array numpy.load gives back: the same volume.
            np.save(path, np.asfortranarray(data) if fortran else data)
            v = isoplane.load_volume(str(path))
            assert v.dims_xyz == (5, 4, 3) and not v.mapped, path
            assert np.array_equal(v.array(), data) and np.array_equal(v.array(), np.load(path)), path
            # With mmap=True, C-order samples in the machine's byte order are mapped, not read.
            m = isoplane.load_volume(str(path), mmap=True)
            native = np.dtype(dtype).byteorder in "=|" or np.dtype(dtype).isnative
            assert m.mapped == (native and not fortran) and np.array_equal(m.array(), data), path


# ---- rendering ------------------------------------------------------------------------------

@needs_tools
@needs_engine
def test_render_of_a_numpy_array_equals_isorender_bit_for_bit(tmp_path):
    volume = engine_array()
    cases = [
        ([], {}),  # the defaults: coverage compositing, central-difference normals, view 30,20
        (["--paper", "--view", "-60,35", "--r", "6"], dict(paper=True, view=(-60, 35), r=6)),
        (["--normals", "gradient", "--quant", "clamp", "--clamp-step", "12", "--light", "1,0.5,1,1,0.8,0.7", "--headlight",
          "--color", "0.5,0.7,0.9", "--scale", "1.5"],
         dict(normals="gradient", quant="clamp", clamp_step=12, lights=[(1, 0.5, 1, 1, 0.8, 0.7)], headlight=True,
              color=(0.5, 0.7, 0.9), scale=1.5)),
    ]
    for i, (args, kwargs) in enumerate(cases):
        raw = tmp_path / f"engine{i}.rgba"
        tool("isorender", ENGINE_NHDR, "--iso", 80, *args, "--raw-out", raw)
        image = isoplane.render(volume, 80, **kwargs)
        assert image.ndim == 3 and image.shape[2] == 4 and image.dtype == np.float32 and image.flags.c_contiguous
        assert_bit_identical(image, read_raw_rgba(raw))
        assert image[..., 3].sum() > 1000, "the engine is visible"


@needs_tools
@needs_engine
def test_array_npy_file_and_nhdr_render_alike(tmp_path):
    volume = engine_array()
    assert not isoplane.Volume(volume).copied
    npy = tmp_path / "engine.npy"
    np.save(npy, volume)
    from_array, stats = isoplane.render(volume, 190, view=(120, 10), stats=True)
    from_npy = isoplane.render(str(npy), 190, view=(120, 10))
    from_nhdr = isoplane.render(ENGINE_NHDR, 190, view=(120, 10))
    # The PNG too: write_png writes the bytes isorender -o writes.
    png = tmp_path / "engine190.png"
    tool("isorender", ENGINE_NHDR, "--iso", 190, "--view", "120,10", "-o", png)
    isoplane.write_png(str(tmp_path / "py.png"), from_array)
    assert (tmp_path / "py.png").read_bytes() == png.read_bytes()
    assert_bit_identical(from_array, from_npy)
    assert_bit_identical(from_array, from_nhdr)
    assert stats["width"] == from_array.shape[1] and stats["height"] == from_array.shape[0] and stats["surface_cells"] > 0
    # isorender reads the .npy file too, and writes the same image.
    raw = tmp_path / "npy.rgba"
    tool("isorender", npy, "--iso", 190, "--view", "120,10", "--raw-out", raw)
    assert_bit_identical(from_array, read_raw_rgba(raw))
    # A copy forced by a non-contiguous view changes nothing in the image.
    strided = np.ascontiguousarray(volume[:, :, ::-1])[:, :, ::-1]
    assert isoplane.Volume(strided).copied
    assert_bit_identical(isoplane.render(strided, 190, view=(120, 10)), from_array)


@needs_tools
@pytest.mark.skipif(not os.path.isfile(HEADSQ_NHDR), reason="no shared headsq volume")
def test_spacing_is_given_in_the_arrays_axis_order(tmp_path):
    # headsq: 64 x 64 x 93 int16 with spacing 3.2 x 3.2 x 1.5 (x, y, z).
    loaded = isoplane.load_volume(HEADSQ_NHDR)
    assert loaded.spacing_xyz == pytest.approx((3.2, 3.2, 1.5)) and loaded.spacing == pytest.approx((1.5, 3.2, 3.2))
    array = np.array(loaded.array())  # an independent copy, (z, y, x)
    raw = tmp_path / "headsq.rgba"
    tool("isorender", HEADSQ_NHDR, "--iso", 1150, "--raw-out", raw)
    image = isoplane.render(array, 1150, spacing=loaded.spacing)
    assert_bit_identical(image, read_raw_rgba(raw))
    # The x, y, z order is the other way round, and gives another image.
    assert isoplane.render(array, 1150, spacing=loaded.spacing_xyz).shape != image.shape


def test_render_releases_the_gil():
    # Large enough that one render without skipping lasts well over 50 ms (sphere 384: about 90 ms
    # on the 2-core test machine; sphere 256 came down to about 40 ms once its buffers stopped
    # faulting in page by page).
    volume = isoplane.Volume("builtin:sphere:384")
    done = threading.Event()
    result = {}

    def work():
        result["image"] = isoplane.render(volume, 127.5, threads=1, skip=False)
        done.set()

    worker = threading.Thread(target=work)
    start = time.perf_counter()
    worker.start()
    ticks = 0
    while not done.is_set():  # runs only while the render does not hold the GIL
        ticks += 1
        time.sleep(0.001)
    worker.join()
    elapsed = time.perf_counter() - start
    assert result["image"][..., 3].sum() > 1000
    # A render holding the GIL would let this loop run once or twice in all; released, it ticks
    # about once per millisecond of the render (less on a loaded machine, whose sleeps overrun).
    assert elapsed > 0.05 and ticks >= 10, (ticks, elapsed)


def test_empty_image_warns():
    with pytest.warns(UserWarning, match="no cell straddles"):
        image = isoplane.render("builtin:sphere:16", 300)
    assert image[..., 3].sum() == 0


# ---- reference and metrics -----------------------------------------------------------------

@needs_tools
def test_reference_and_compare_match_isoref_and_isocompare(tmp_path):
    spec = "builtin:sphere:64"
    ref_raw, img_raw = tmp_path / "ref.rgba", tmp_path / "img.rgba"
    tool("isoref", spec, "--iso", 127.5, "--rays", 3, "--normals", "central", "--view", "40,25", "--raw-out", ref_raw)
    tool("isorender", spec, "--iso", 127.5, "--view", "40,25", "--raw-out", img_raw)
    reference = isoplane.reference(spec, 127.5, rays=3, normals="central", view=(40, 25))
    assert_bit_identical(reference, read_raw_rgba(ref_raw))
    image = isoplane.render(isoplane.Volume(spec).array(), 127.5, view=(40, 25))
    assert_bit_identical(image, read_raw_rgba(img_raw))
    metrics = isoplane.compare(reference, image)
    expected = json.loads(tool("isocompare", ref_raw, img_raw, "--json"))
    for key, value in expected.items():
        if value is None:  # JSON's stand-in for an infinite PSNR
            assert metrics[key] == float("inf"), key
        else:
            assert metrics[key] == pytest.approx(value, rel=1e-6, abs=1e-12), key
    assert 20 < metrics["psnr"] < 80 and metrics["ssim"] > 0.9
    # Files work as well as arrays, and an image against itself is perfect.
    assert isoplane.compare(str(ref_raw), str(img_raw)) == metrics
    assert isoplane.compare(image, image)["psnr"] == float("inf")
    with pytest.raises(ValueError, match="differ in size"):
        isoplane.compare(image, image[1:])
    with pytest.raises(ValueError, match=r"\(H, W, 4\)"):
        isoplane.compare(image[..., :3], image[..., :3])
    # The analytic sphere is the exact surface.
    analytic_raw = tmp_path / "analytic.rgba"
    tool("isoref", spec, "--iso", 127.5, "--analytic", "--rays", 2, "--view", "40,25", "--raw-out", analytic_raw)
    analytic = isoplane.reference(spec, 127.5, analytic=True, rays=2, view=(40, 25))
    assert_bit_identical(analytic, read_raw_rgba(analytic_raw))
    with pytest.raises(ValueError, match="analytic"):
        isoplane.reference(np.zeros((4, 4, 4), dtype=np.uint8), 1, analytic=True)


@needs_tools
def test_reference_scene_keywords_match_isorefs_options(tmp_path):
    spec = "builtin:sphere:40"
    args = ["--surface", "90,0.3,0.9,0.8,0.7", "--surface", "170", "--clip", "1,0.2,0,20", "--cap",
            "--eye", "70,60,50", "--look-at", "19.5,19.5,19.5", "--size", "48x40", "--rays", 2]
    raw = tmp_path / "scene.rgba"
    tool("isoref", spec, *args, "--raw-out", raw)
    image = isoplane.reference(spec, surfaces=[(90, 0.3, (0.9, 0.8, 0.7)), 170], clip=[(1, 0.2, 0, 20)], cap=True,
                               eye=(70, 60, 50), look_at=(19.5, 19.5, 19.5), size=(48, 40), rays=2)
    assert_bit_identical(image, read_raw_rgba(raw))
    assert 0 < image[..., 3].sum() < 48 * 40
    assert_bit_identical(isoplane.reference(spec, surfaces=[127.5]), isoplane.reference(spec, 127.5))
    with pytest.raises(ValueError, match="exclude each other"):
        isoplane.reference(spec, 127.5, surfaces=[127.5])


def test_write_and_read_raw_images(tmp_path):
    image = isoplane.render("builtin:marschner-lobb:24", 0.5)
    path = tmp_path / "ml.rgba"
    isoplane.write_raw_image(str(path), image)
    assert_bit_identical(read_raw_rgba(path), image)
    assert_bit_identical(isoplane.read_image(str(path)), image)


@needs_tools
def test_float_volume_from_numpy_equals_isorender_without_shared_data(tmp_path):
    # The built-in Marschner-Lobb volume (float32) as a numpy array, in both pipelines: needs no
    # shared data, so the bit-for-bit check runs on every machine.
    spec = "builtin:marschner-lobb:40"
    array = np.array(isoplane.Volume(spec).array())
    assert array.dtype == np.float32 and array.shape == (40, 40, 40)
    for args, kwargs in (([], {}), (["--paper", "--view", "200,-30"], dict(paper=True, view=(200, -30))),
                         (["--quant", "scale", "--normals", "table", "--r", "5"], dict(quant="scale", normals="table", r=5))):
        raw = tmp_path / "ml.rgba"
        tool("isorender", spec, "--iso", 0.5, *args, "--raw-out", raw)
        assert_bit_identical(isoplane.render(array, 0.5, **kwargs), read_raw_rgba(raw))


def test_renderer_keeps_surface_cells_for_a_turntable():
    volume = np.array(isoplane.Volume("builtin:sphere:96").array())
    renderer = isoplane.Renderer(volume)
    for kwargs in ({}, dict(paper=True)):
        for k, azimuth in enumerate((0, 1, 120, 250)):
            image, stats = renderer.render(127.5, view=(azimuth, 15), keep_cells=True, stats=True, **kwargs)
            assert stats["surface_cells_kept"] == ("built" if k == 0 else "reused")
            assert_bit_identical(image, isoplane.render(volume, 127.5, view=(azimuth, 15), **kwargs))
    # A one-off render has no next image to keep them for.
    assert isoplane.render(volume, 127.5, keep_cells=True, stats=True)[1]["surface_cells_kept"] == "off"


def test_renderer_keeps_state_and_gives_the_same_images():
    volume = np.array(isoplane.Volume("builtin:sphere:96").array())
    renderer = isoplane.Renderer(volume)
    assert renderer.volume.data_address == volume.ctypes.data
    for azimuth in (0, 40, 80, 80, 300):
        for kwargs in ({}, dict(paper=True)):
            assert_bit_identical(renderer.render(127.5, view=(azimuth, 15), **kwargs),
                                 isoplane.render(volume, 127.5, view=(azimuth, 15), **kwargs))
    renderer.render(127.5, view=(80, 15))
    image, stats = renderer.render(127.5, view=(80, 15), stats=True)
    assert stats["intensity_reused"] is True  # same view, lighting and table as the image before
    assert isoplane.render(volume, 127.5, view=(80, 15), stats=True)[1]["intensity_reused"] is False
    with pytest.raises(ValueError, match="keeps the spacing"):
        isoplane.render(renderer, 127.5, spacing=(1, 1, 2))
    with pytest.raises(TypeError):
        renderer.render(127.5, no_such_option=1)
    # Threads sharing one Renderer wait for each other and still get the right images.
    expected = {az: isoplane.render(volume, 127.5, view=(az, 15)) for az in (10, 70, 130, 190)}
    results = {}
    workers = [threading.Thread(target=lambda az=az: results.__setitem__(az, renderer.render(127.5, view=(az, 15))))
               for az in expected]
    for w in workers:
        w.start()
    for w in workers:
        w.join()
    for az, image in expected.items():
        assert_bit_identical(results[az], image)



def test_renderer_reuses_a_freed_image_buffer_and_never_a_held_one():
    volume = np.array(isoplane.Volume("builtin:sphere:96").array())
    renderer = isoplane.Renderer(volume)
    for kwargs in ({}, dict(paper=True)):
        # A held image keeps its pixels while later images of the same renderer are drawn.
        held = renderer.render(100.0, view=(30, 20), **kwargs)
        copy = held.copy()
        later = [renderer.render(iso, view=(30, 20), **kwargs) for iso in (60.0, 140.0, 180.0)]
        assert_bit_identical(held, copy)
        del later
        # The freed buffers come back: the next image is drawn into one of them (its old pixels
        # cleared by the bands) and equals the one-off render's, which draws into a fresh buffer.
        for iso, view, scale in ((127.5, (30, 20), 1.0), (90.0, (200, -40), 0.5), (150.0, (10, 70), 1.5)):
            image = renderer.render(iso, view=view, scale=scale, **kwargs)
            assert_bit_identical(image, isoplane.render(volume, iso, view=view, scale=scale, **kwargs))
            image[::3, ::5] = np.float32(-1.0)  # stale pixels for the image after it
            del image
        image = renderer.render(100.0, view=(30, 20), **kwargs)
        assert_bit_identical(image, copy)
        assert image.ctypes.data != held.ctypes.data
        del held
        # With no other spare, the next image is drawn in the buffer of the one freed last.
        fresh = isoplane.Renderer(volume)
        first = fresh.render(100.0, view=(30, 20), **kwargs)
        address = first.ctypes.data
        first[...] = np.float32(7.0)  # stale pixels the next image must not show
        del first
        second = fresh.render(140.0, view=(30, 20), **kwargs)
        assert second.ctypes.data == address
        assert_bit_identical(second, isoplane.render(volume, 140.0, view=(30, 20), **kwargs))


# ---- the table cache ------------------------------------------------------------------------

def test_table_cache_settings_and_refusals(tmp_path):
    """set_table_cache overrides the environment; an unsafe folder is refused with a message."""
    source = str(tmp_path / "r6.iptab")
    isoplane.generate(source, r=6)  # 1.3 MB decoded: above the size the cache keeps
    expected = isoplane.Table.open(source).lookup(np.zeros((1, 8), np.uint8)).area
    try:
        folder = tmp_path / "cache"
        isoplane.set_table_cache(folder=str(folder))
        first, second = isoplane.Table.open(source, verify="structure"), isoplane.Table.open(source, verify="structure")
        assert (first.info["cache"], second.info["cache"]) in {("written", "hit"), ("hit", "hit")}
        assert second.info["cache_file"].startswith(str(folder) + "/")
        assert oct(os.stat(folder).st_mode & 0o777) == "0o700"
        del first, second

        shared = tmp_path / "shared"
        shared.mkdir(mode=0o700)
        os.chmod(shared, 0o777)
        isoplane.set_table_cache(folder=str(shared))
        t = isoplane.Table.open(source, verify="structure")
        assert t.info["cache"] == "refused"
        assert "is writable by its group or by others (mode 0777)" in t.info["cache_message"]
        assert np.array_equal(t.lookup(np.zeros((1, 8), np.uint8)).area, expected)
        assert os.listdir(shared) == []

        isoplane.set_table_cache(False)
        assert isoplane.Table.open(source).info["cache"] == "none"
        with pytest.raises(isoplane.Error, match="relative path"):
            isoplane.set_table_cache(folder="relative/cache")
    finally:
        isoplane.reset_table_cache()


@needs_tools
def test_surfaces_draw_translucent_layers_as_isorender_does(tmp_path):
    # Nested spheres: the outer layer at opacity 0.5 over the inner, opaque one.
    layers = [(60, 0.5, (0.9, 0.3, 0.2)), 127.5]
    image = isoplane.render("builtin:sphere:48", surfaces=layers)
    raw = tmp_path / "layers.rgba"
    tool("isorender", "builtin:sphere:48", "--surface", "60,0.5,0.9,0.3,0.2", "--surface", "127.5", "--raw-out", raw)
    assert_bit_identical(image, read_raw_rgba(raw))
    assert image[..., 3].max() == 1.0 and 0.49 < image[..., 3][image[..., 3] < 1].max() < 1
    # One opaque layer is the plain isosurface bit for bit.
    assert_bit_identical(isoplane.render("builtin:sphere:48", surfaces=[127.5]), isoplane.render("builtin:sphere:48", 127.5))
    with pytest.raises(isoplane.Error, match="--iso and --surface"):
        isoplane.render("builtin:sphere:48", 127.5, surfaces=layers)
