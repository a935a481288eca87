"""The Python module reads volumes through the same readers as the tools (formats/volume/SPEC.md):
a NIfTI's scl_slope/scl_inter make render()'s iso physical, and its sform mirrors the image. The
NIfTI files are written by nibabel, a second writer next to the C++ tests' own headers.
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
