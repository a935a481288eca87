# SPDX-License-Identifier: BSD-3-Clause
"""Hostile use of the isoplane Python module: other threads, FIFOs, files that change underneath.

Each scenario that could kill the interpreter runs in a child interpreter of its own with a
timeout, so that a crash or a hang fails its test instead of ending the whole pytest run.
"""
import os
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import isoplane

ENV = dict(os.environ)


def run_child(code, timeout=300):
    """Runs `code` in a fresh interpreter; returns (returncode, stdout + stderr)."""
    try:
        result = subprocess.run([sys.executable, "-c", textwrap.dedent(code)], capture_output=True, text=True,
                                timeout=timeout, env=ENV)
    except subprocess.TimeoutExpired as e:
        pytest.fail(f"the child hung for {timeout} s: {e.stdout} {e.stderr}")
    return result.returncode, result.stdout + result.stderr


def test_lookups_survive_a_thread_writing_out_of_range_values(tmp_path):
    # The look-ups run with the GIL released; a writer thread flips the last 2,048 tuples between
    # all 0 and all 255 (>= r) all the while, so that a check made at one moment and look-ups
    # made at another disagree. Every call must either answer or raise ValueError, never read
    # past the table (all-255 tuples index far past an r = 6 table: SIGSEGV).
    code, out = run_child(f"""
        import threading, numpy as np, isoplane
        t = isoplane.generate({str(tmp_path / 'r6.iptab')!r}, r=6, zstd_level=0)
        a = np.zeros((1 << 20, 8), np.uint8)
        stop = False
        def writer():
            while not stop:
                a[-2048:] = 255
                a[-2048:] = 0
        th = threading.Thread(target=writer)
        th.start()
        answered = refused = 0
        for i in range(300):
            for call in (t.lookup_planes, t.lookup):
                try:
                    call(a)
                    answered += 1
                except ValueError as e:
                    assert "found 255" in str(e), e
                    refused += 1
        stop = True
        th.join()
        print("answered", answered, "refused", refused)
    """)
    assert code == 0, out
    assert "answered" in out


def test_lookups_of_a_private_copy_answer_as_before(small_table):
    rng = np.random.default_rng(5)
    tuples = rng.integers(0, 3, size=(10000, 8), dtype=np.uint8)
    planes = small_table.lookup_planes(tuples)
    full = small_table.lookup(tuples)
    for i in (0, 4095, 4096, 9999):  # both sides of a block boundary
        one = small_table.lookup(tuples[i:i + 1])
        assert np.array_equal(one.normal[0], full.normal[i]) and one.area[0] == full.area[i]
        assert np.array_equal(planes[i, :3], full.normal[i]) and planes[i, 3] == full.area[i]
    bad = tuples.copy()
    bad[9000, 2] = 3
    with pytest.raises(ValueError, match="found 3"):
        small_table.lookup_planes(bad)
    with pytest.raises(ValueError, match="found 3"):
        small_table.lookup(bad)
    wide = np.zeros((4, 8), np.int32)
    wide[2, 1] = 256  # would narrow to 0
    with pytest.raises(ValueError, match=r"found 0\.\.256"):
        small_table.lookup(wide)


@pytest.fixture(scope="module")
def small_table(tmp_path_factory):
    return isoplane.generate(str(tmp_path_factory.mktemp("tables") / "r3.iptab"), r=3)


@pytest.mark.parametrize("name", ["t.iptab", "v.npy", "v.nrrd", "v.nii", "v.h5"])
def test_a_fifo_is_refused_not_waited_on(tmp_path, name):
    fifo = tmp_path / name
    os.mkfifo(fifo)
    if name.endswith(".iptab"):
        call = f"isoplane.Table.open({str(fifo)!r})"
    elif name.endswith(".h5"):
        call = f"isoplane.load_volume({str(fifo) + ':/volume'!r})"
    else:
        call = f"isoplane.load_volume({str(fifo)!r})"
    code, out = run_child(f"""
        import isoplane
        try:
            {call}
        except isoplane.Error as e:
            print("refused:", e)
    """, timeout=60)
    assert code == 0, out
    assert "not a regular file (a FIFO)" in out and name in out, out


def test_a_fortran_order_npy_renders_as_its_numpy_load(tmp_path):
    z, y, x = np.mgrid[0:24, 0:32, 0:40].astype(np.float32)
    # Not symmetric under any swap of axes, so that a transposed read would change the image.
    vol = np.sqrt((x - 22.0) ** 2 + ((y - 14.0) * 1.3) ** 2 + ((z - 11.0) * 1.7) ** 2).astype(np.float32)
    path = tmp_path / "f.npy"
    np.save(path, np.asfortranarray(vol))
    loaded = np.load(path)
    assert loaded.flags.f_contiguous and np.array_equal(loaded, vol)
    from_file = isoplane.render(str(path), 9.0, threads=1)
    from_array = isoplane.render(loaded, 9.0, threads=1)
    assert np.array_equal(from_file.view(np.uint32), from_array.view(np.uint32))
    assert (from_file[..., 3] > 0).sum() > 100


HDF5_VOLUME = os.path.join(os.path.dirname(__file__), "..", "..", "fuzz", "corpus", "fuzz_volume_hdf5",
                           "chunked-deflate.h5")


def test_hdf5_loads_from_two_threads_at_once_never_hang():
    # The HDF5 reader reads each file in a child process first; two threads loading at once once
    # forked while the other held a lock, and the child and its parent waited forever.
    code, out = run_child(f"""
        import threading, isoplane
        spec = {os.path.abspath(HDF5_VOLUME) + ':/volume'!r}
        shapes = []
        def load():
            shapes.append(isoplane.load_volume(spec).shape)
        for i in range(20):
            threads = [threading.Thread(target=load) for _ in range(2)]
            for t in threads:
                t.start()
            for t in threads:
                t.join()
        print("loaded", len(shapes), set(shapes))
    """, timeout=120)
    assert code == 0, out
    assert "loaded 40 {(3, 4, 5)}" in out, out


SHRINK_SETUP = """
    import os, numpy as np, isoplane
    path = {path!r}
    vol = (np.arange(64 * 64 * 64) % 251).astype(np.uint8).reshape(64, 64, 64)
    np.save(path, vol)
"""


def test_a_volume_read_by_default_survives_its_file_shrinking(tmp_path):
    code, out = run_child(SHRINK_SETUP.format(path=str(tmp_path / "v.npy")) + """
    v = isoplane.load_volume(path)
    assert not v.mapped
    os.truncate(path, 200)
    print("range", v.range(), isoplane.render(v, 100.0, r=3, tables={tables!r}).shape)
    """.format(tables=str(tmp_path)))
    assert code == 0, out
    assert "range (0.0, 250.0)" in out, out


def test_a_mapped_volume_whose_file_shrinks_ends_with_a_message_not_sigbus(tmp_path):
    path = tmp_path / "v.npy"
    code, out = run_child(SHRINK_SETUP.format(path=str(path)) + """
    v = isoplane.load_volume(path, mmap=True)
    assert v.mapped
    os.truncate(path, 200)
    v.range()
    print("read a truncated mapping")
    """)
    assert code == 1, (code, out)
    assert f"the file '{path}' shrank or was truncated while it was mapped" in out, out


def test_a_numpy_memmap_whose_file_shrank_is_refused_before_the_render(tmp_path):
    path = tmp_path / "m.raw"
    code, out = run_child(f"""
        import os, numpy as np, isoplane
        mm = np.memmap({str(path)!r}, dtype=np.uint8, mode="w+", shape=(64, 64, 64), offset=100)
        mm[:] = (np.arange(64 ** 3) % 251).reshape(64, 64, 64)
        mm.flush()
        assert isoplane.Volume(mm).data_address == mm.ctypes.data  # used in place
        os.truncate({str(path)!r}, 100 + 64 * 64 * 32)
        for call in (lambda: isoplane.render(mm, 100.0, r=3, tables={str(tmp_path)!r}),
                     lambda: isoplane.render(np.asarray(mm)[32:], 100.0, r=3, tables={str(tmp_path)!r}),
                     lambda: isoplane.reference(mm, 100.0),
                     lambda: isoplane.Volume(mm).range()):
            try:
                call()
                print("rendered")
            except isoplane.Error as e:
                print("refused:", e)
        print("half", isoplane.render(np.asarray(mm)[:31], 100.0, r=3, tables={str(tmp_path)!r}).shape)
    """)
    assert code == 0, (code, out)
    assert out.count("refused: " + str(path) + ": the file of the numpy.memmap holds") == 4, out
    assert "half" in out, out


def test_a_mapped_table_whose_file_shrinks_ends_with_a_message_not_sigbus(tmp_path):
    path = tmp_path / "r4.iptab"
    code, out = run_child(f"""
        import os, numpy as np, isoplane
        t = isoplane.generate({str(path)!r}, r=4, zstd_level=0)
        t = isoplane.Table.open({str(path)!r}, verify="structure", load="map")
        tuples = np.random.default_rng(1).integers(0, 4, size=(100000, 8), dtype=np.uint8)
        t.lookup_planes(tuples)
        os.truncate({str(path)!r}, 4096)
        t.lookup_planes(tuples)
        print("looked up in a truncated mapping")
    """)
    assert code == 1, (code, out)
    assert f"the file '{path}' shrank or was truncated while it was mapped" in out, out


HOSTILE_FILES = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "hostile", "files")


@pytest.mark.parametrize("name, words", [
    ("every-area-zero-crc-valid.iptab", "give no area to cells that cross the level"),
    ("nan-normals-crc-valid.iptab", "not a finite number"),
])
def test_a_table_whose_answers_cannot_be_right_fails_the_render(name, words):
    # Valid checksums, wrong values: the render must not return a quiet blank or wrong image.
    table = isoplane.Table.open(os.path.join(HOSTILE_FILES, name))
    with pytest.raises(isoplane.Error, match=words):
        isoplane.render("builtin:sphere:64", table=table)


def test_a_sound_table_renders_without_a_warning_about_its_answers(recwarn):
    image = isoplane.render("builtin:sphere:64", r=3, tables=os.environ.get("ISOPLANE_TABLES"))
    assert image[..., 3].max() > 0
    assert not [w for w in recwarn if "answers" in str(w.message)]
