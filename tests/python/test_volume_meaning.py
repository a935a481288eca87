# SPDX-License-Identifier: BSD-3-Clause
"""The Python module reads volumes through the same readers as the tools (formats/volume/SPEC.md):
a NIfTI's scl_slope/scl_inter make render()'s iso physical, and its sform mirrors the image; a
list of DICOM slice files is one series. The NIfTI files are written by nibabel and the DICOM
slices by hand from the standard: writers other than the C++ tests' own headers and GDCM.
"""
import os
import subprocess

import numpy as np
import pytest

import isoplane

nib = pytest.importorskip("nibabel", reason="python3-nibabel (scripts/setup.sh) writes the NIfTI files")

BIN = os.environ.get("ISOPLANE_BIN", "")


def field():
    """A ball at low x with a bar to high x (no mirror symmetry), uint8 indexed [x, y, z]."""
    x, y, z = np.meshgrid(np.arange(24), np.arange(20), np.arange(16), indexing="ij")
    ball = np.sqrt((x - 7.0) ** 2 + (y - 8.0) ** 2 + (z - 8.0) ** 2) - 5
    bar = np.maximum.reduce([np.maximum(0, abs(x - 14.0) - 7), abs(y - 11.0) - 2, abs(z - 8.0) - 2])
    return np.clip(125 - 40 * np.minimum(ball, bar), 0, 250).round().astype(np.uint8)


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    d = tmp_path_factory.mktemp("nifti")
    f = field()
    nib.save(nib.Nifti1Image(f, np.eye(4)), str(d / "plain.nii"))
    mirror = np.eye(4)
    mirror[0, 0] = -1
    nib.save(nib.Nifti1Image(f, mirror), str(d / "mirror.nii"))
    scaled = nib.Nifti1Image(f.astype(np.int16), np.eye(4))
    scaled.header.set_slope_inter(2.0, -1000.0)
    nib.save(scaled, str(d / "scaled.nii"))
    return d


@pytest.fixture(scope="module")
def table(tmp_path_factory):
    return isoplane.generate(str(tmp_path_factory.mktemp("tables") / "r4.iptab"), r=4)


def test_scaled_nifti_renders_at_its_physical_isovalue(files, table):
    v = isoplane.Volume(files / "scaled.nii")
    assert (v.value_scale, v.value_offset) == (2.0, -1000.0)
    assert v.range() == (0, 250)  # stored units
    plain = isoplane.render(files / "plain.nii", iso=100.5, table=table, view=(90, 0), threads=2)
    scaled = isoplane.render(v, iso=2 * 100.5 - 1000, table=table, view=(90, 0), threads=2)
    assert plain[..., 3].sum() > 50
    assert np.array_equal(plain.view(np.uint32), scaled.view(np.uint32))


def test_sform_mirrored_nifti_renders_mirrored(files, table):
    v = isoplane.Volume(files / "mirror.nii")
    assert v.orientation["source"] == "sform" and v.orientation["file_axes"] == "LAS" and v.orientation["reoriented"]
    assert np.array_equal(v.array(), field()[::-1].transpose(2, 1, 0))  # [z, y, x], x reversed
    plain = isoplane.render(files / "plain.nii", iso=100.5, table=table, view=(90, 0), threads=2)
    mirrored = isoplane.render(v, iso=100.5, table=table, view=(90, 0), threads=2)
    assert not np.array_equal(plain, mirrored)
    assert np.array_equal(plain[:, ::-1].view(np.uint32), mirrored.view(np.uint32))


@pytest.mark.skipif(not os.path.isfile(os.path.join(BIN, "volinfo")), reason="ISOPLANE_BIN has no volinfo")
def test_volinfo_reads_nibabel_files_alike(files):
    out = subprocess.run([os.path.join(BIN, "volinfo"), str(files / "mirror.nii")], capture_output=True, text=True)
    assert out.returncode == 0
    assert '"file_axes":"LAS"' in out.stdout


def test_reference_ray_caster_takes_physical_isovalues_too(files):
    plain = isoplane.reference(files / "plain.nii", 100.5, rays=1, view=(90, 0), threads=2)
    scaled = isoplane.reference(files / "scaled.nii", -799.0, rays=1, view=(90, 0), threads=2)
    mirrored = isoplane.reference(files / "mirror.nii", 100.5, rays=1, view=(90, 0), threads=2)
    assert plain[..., 3].sum() > 50
    assert np.array_equal(plain.view(np.uint32), scaled.view(np.uint32))
    # The ray caster's pixel centres are symmetric too: its mirrored image is exact.
    assert np.array_equal(plain[:, ::-1].view(np.uint32), mirrored.view(np.uint32))


def dicom_slice(path, pixels, position, series_uid, intercept):
    """One CT slice as a DICOM Part 10 file (explicit VR little endian), written from the standard
    (PS3.5, PS3.10) by hand: a third writer next to GDCM's and nibabel's."""
    import struct

    def element(group, elem, vr, value):
        if isinstance(value, str):
            value = value.encode()
            if len(value) % 2:
                value += b"\0" if vr == "UI" else b" "
        head = struct.pack("<HH", group, elem) + vr.encode()
        if vr in ("OB", "OW", "SQ", "UN"):
            return head + b"\0\0" + struct.pack("<I", len(value)) + value
        return head + struct.pack("<H", len(value)) + value

    ct = "1.2.840.10008.5.1.4.1.1.2"
    instance = series_uid + "." + str(int(position[2] * 1000) + 5000)
    meta = (element(0x0002, 0x0001, "OB", b"\0\1") + element(0x0002, 0x0002, "UI", ct) +
            element(0x0002, 0x0003, "UI", instance) + element(0x0002, 0x0010, "UI", "1.2.840.10008.1.2.1"))
    rows, cols = pixels.shape
    ds = b"".join([
        element(0x0008, 0x0016, "UI", ct), element(0x0008, 0x0018, "UI", instance),
        element(0x0008, 0x0060, "CS", "CT"),
        element(0x0020, 0x000D, "UI", series_uid + ".1"), element(0x0020, 0x000E, "UI", series_uid),
        element(0x0020, 0x0032, "DS", "\\".join("%g" % p for p in position)),
        element(0x0020, 0x0037, "DS", "1\\0\\0\\0\\1\\0"),
        element(0x0028, 0x0002, "US", struct.pack("<H", 1)),
        element(0x0028, 0x0004, "CS", "MONOCHROME2"),
        element(0x0028, 0x0010, "US", struct.pack("<H", rows)), element(0x0028, 0x0011, "US", struct.pack("<H", cols)),
        element(0x0028, 0x0030, "DS", "0.5\\0.5"),
        element(0x0028, 0x0100, "US", struct.pack("<H", 16)), element(0x0028, 0x0101, "US", struct.pack("<H", 16)),
        element(0x0028, 0x0102, "US", struct.pack("<H", 15)), element(0x0028, 0x0103, "US", struct.pack("<H", 1)),
        element(0x0028, 0x1052, "DS", "%g" % intercept), element(0x0028, 0x1053, "DS", "1"),
        element(0x7FE0, 0x0010, "OW", pixels.astype("<i2").tobytes()),
    ])
    group_length = element(0x0002, 0x0000, "UL", struct.pack("<I", len(meta)))
    with open(path, "wb") as f:
        f.write(b"\0" * 128 + b"DICM" + group_length + meta + ds)


def test_a_list_of_dicom_slices_is_one_volume(tmp_path):
    f = field().transpose(2, 1, 0).astype(np.int16)  # [z, y, x]
    paths = []
    for k in range(f.shape[0]):
        paths.append(tmp_path / ("slice%02d.dcm" % ((7 * k + 3) % f.shape[0])))
        dicom_slice(paths[-1], f[k] + 1024, (0, 0, 2.0 * k), "1.2.826.0.1.3680043.9.7777", -1024)
    v = isoplane.Volume(paths[::-1])  # any order
    assert v.spacing == (2.0, 0.5, 0.5) and (v.value_scale, v.value_offset) == (1.0, -1024.0)
    assert v.orientation["file_axes"] == "LPS" and v.orientation["source"] == "ImagePositionPatient"
    assert np.array_equal(v.array(), f[:, ::-1, ::-1] + 1024)  # LPS -> RAS: x and y reversed
    # The folder through the tools reads the same slices.
    if os.path.isfile(os.path.join(BIN, "volinfo")):
        out = subprocess.run([os.path.join(BIN, "volinfo"), str(tmp_path)], capture_output=True, text=True)
        assert out.returncode == 0 and '"dims":[24,20,16]' in out.stdout and '"value_offset":-1024' in out.stdout
    with pytest.raises(Exception, match="notes.txt"):
        (tmp_path / "notes.txt").write_text("not a slice")
        isoplane.Volume(paths + [tmp_path / "notes.txt"])
