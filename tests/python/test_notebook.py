# SPDX-License-Identifier: BSD-3-Clause
"""Tests of isoplane in notebooks (docs/guide/python.md, "Notebooks"): an image displays itself through
_repr_png_ with the bytes write_png writes, and show() builds its ipywidgets controls and renders
again when one of them changes, driven here through the widgets' observers without a kernel."""
import base64
import os

import numpy as np
import pytest

import isoplane

ipywidgets = pytest.importorskip("ipywidgets", reason="python3-ipywidgets is not installed (scripts/setup.sh installs it)")


@pytest.fixture(scope="module")
def table_path(tmp_path_factory):
    path = tmp_path_factory.mktemp("tables") / "r4.iptab"
    isoplane.generate(path, r=4)
    return path


def test_an_image_shows_itself_as_the_png_write_png_writes(tmp_path, table_path):
    image = isoplane.render("builtin:sphere:40", 127.5, table=table_path)
    assert isinstance(image, isoplane.Image) and isinstance(image, np.ndarray)
    png = image._repr_png_()
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    isoplane.write_png(tmp_path / "x.png", image)
    assert png == (tmp_path / "x.png").read_bytes() == isoplane.png_bytes(image)
    # The PNG decodes to the image's pixels (8 bits of straight colour).
    decoded = isoplane.read_image(tmp_path / "x.png")
    assert decoded.shape == image.shape and np.abs(decoded - image).max() < 1 / 255 + 1e-6
    # Not an image any more: no PNG, Jupyter shows the array's text.
    assert image[..., 3]._repr_png_() is None and image[:0]._repr_png_() is None
    # Everything else is numpy's: arithmetic, reductions, equality with a plain copy.
    assert np.array_equal(np.asarray(image) * 2, image * 2) and float(image.sum()) > 0
    assert isinstance(isoplane.reference("builtin:sphere:16", 127.5, rays=1), isoplane.Image)
    assert isinstance(isoplane.read_image(tmp_path / "x.png"), isoplane.Image)


def test_show_builds_its_controls_and_renders_again_on_each_change(table_path):
    volume = isoplane.Volume("builtin:sphere:48")
    box = isoplane.show(volume, 127.5, table=table_path, view=(30, 20))
    assert isinstance(box, ipywidgets.VBox)
    controls = box.controls
    assert set(controls) == {"azimuth", "elevation", "iso"}
    assert (controls["iso"].min, controls["iso"].max) == volume.range()
    renderer = box.renderer

    def expected(iso, view):
        image = isoplane.render(volume, iso, table=table_path, view=view, frame="sphere")
        return isoplane.png_bytes(image)

    first = box.image.value
    assert first == expected(127.5, (30, 20))
    assert "surface cells" in box.figures.value
    controls["azimuth"].value = 75.0  # the observer renders the new view
    turned = box.image.value
    assert turned != first and turned == expected(127.5, (75, 20))
    assert "(reused)" in box.figures.value  # the isovalue's surface cells were kept while turning
    controls["elevation"].value = -30.0
    assert box.image.value == expected(127.5, (75, -30))
    controls["iso"].value = 100.0
    assert box.image.value == expected(100.0, (75, -30)) and "(built)" in box.figures.value
    assert box.renderer is renderer
    # One frame size for every view (the bounding sphere is framed).
    sizes = {box.image.value[16:24]}
    for az in (0.0, 45.0, 133.0):
        controls["azimuth"].value = az
        sizes.add(box.image.value[16:24])
    assert len(sizes) == 1


def test_show_refuses_a_volume_without_a_surface():
    with pytest.raises(ValueError, match="NaN"):
        isoplane.show(np.full((4, 4, 4), np.nan, np.float32))


def test_a_notebook_displays_a_rendered_image(tmp_path, table_path):
    """Runs a two-cell notebook in a real kernel (nbclient, which jupyter-notebook brings): the
    rendered image's output is its PNG, and show() runs in the kernel."""
    nbclient = pytest.importorskip("nbclient", reason="nbclient (jupyter-notebook's dependency) is not installed")
    nbformat = pytest.importorskip("nbformat")
    notebook = nbformat.v4.new_notebook()
    notebook.cells = [
        nbformat.v4.new_code_cell("import isoplane\nbox = isoplane.show('builtin:sphere:32', table=%r)" % str(table_path)),
        nbformat.v4.new_code_cell("isoplane.render('builtin:sphere:32', 127.5, table=%r)" % str(table_path)),
    ]
    class Client(nbclient.NotebookClient):
        def on_comm_open_jupyter_widget(self, msg):
            # Debian 12's ipywidgets 6 opens a widget's comm without the 'state' that nbclient 0.7
            # reads (ipywidgets 7 sends it); nbclient only needs it to mimic Output widgets.
            if "state" not in msg["content"]["data"]:
                return None
            return super().on_comm_open_jupyter_widget(msg)

    client = Client(notebook, timeout=120, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}})
    # The kernel is a child process started in tmp_path: it finds the built module by absolute path.
    saved = dict(os.environ)
    module_dir = os.path.dirname(os.path.abspath(isoplane.__file__))
    os.environ["PYTHONPATH"] = os.pathsep.join([module_dir] + [p for p in saved.get("PYTHONPATH", "").split(os.pathsep) if p])
    os.environ["PYDEVD_DISABLE_FILE_VALIDATION"] = "1"
    try:
        client.execute()
    finally:
        os.environ.clear()
        os.environ.update(saved)
    outputs = notebook.cells[1].outputs
    assert outputs and "image/png" in outputs[0]["data"]
    png = base64.b64decode(outputs[0]["data"]["image/png"])
    assert png == isoplane.png_bytes(isoplane.render("builtin:sphere:32", 127.5, table=table_path))
