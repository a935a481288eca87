# SPDX-License-Identifier: BSD-3-Clause
"""The registry rows as Python sees them (docs/design/registries.md): isoplane.methods and
isoplane.standard_methods are runtime/methods.h's rows, the same list the tools' --help gives
and the C header numbers; the Volume docstring lists the volume format rows."""
import os
import re
import subprocess

import pytest

import isoplane

BIN = os.environ.get("ISOPLANE_BIN", "")
SOURCE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")


def test_methods_are_the_c_enumerators_in_order():
    with open(os.path.join(SOURCE, "runtime", "isoplane_c.h"), encoding="utf-8") as f:
        header = f.read()
    assert len(isoplane.methods) == 4
    for value, name in enumerate(isoplane.methods):
        twin = "ISOPLANE_METHOD_" + name.upper().replace("-", "_")
        m = re.search(r"\b%s\s*=\s*(\d+)" % twin, header)
        assert m, twin
        assert int(m.group(1)) == value


def test_standard_methods_are_the_manifests():
    with open(os.path.join(SOURCE, "tables", "MANIFEST.tsv"), encoding="utf-8") as f:
        rows = [line.split("\t") for line in f if line.strip() and not line.startswith("#")]
    manifest = []
    for row in rows:
        if row[2] not in manifest:
            manifest.append(row[2])
    assert list(isoplane.standard_methods) == manifest
    assert set(isoplane.standard_methods) < set(isoplane.methods)


def test_every_method_makes_its_table_and_an_unknown_one_is_named(tmp_path):
    for name in isoplane.methods:
        table = isoplane.generate(str(tmp_path / (name + ".iptab")), r=2, method=name, threads=1)
        assert table.info["method"] == name
        assert name in isoplane.standard_table_name(r=2, method=name)
    with pytest.raises(ValueError) as e:
        isoplane.standard_table_name(r=2, method="edge-crossing")
    assert ", ".join(isoplane.methods) in str(e.value)


@pytest.mark.skipif(not os.path.isfile(os.path.join(BIN, "tablegen")), reason="ISOPLANE_BIN has no tablegen")
def test_tools_list_the_same_methods():
    for tool, separator in (("tablegen", ","), ("isorender", " | ")):
        out = subprocess.run([os.path.join(BIN, tool), "--help"], capture_output=True, text=True).stdout
        assert separator.join(isoplane.methods) in out, tool


def test_volume_docstring_lists_every_format():
    doc = " ".join(isoplane.Volume.__doc__.split())
    for name in (".nhdr/.nrrd", ".nii/.nii.gz", ".npy", "FILE.h5:/dataset", "a DICOM series folder or file",
                 "builtin:sphere[:N] / builtin:marschner-lobb[:N]"):
        assert name in doc
