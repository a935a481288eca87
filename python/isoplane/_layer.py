# SPDX-License-Identifier: BSD-3-Clause
# The isoplane package's Python layer over the compiled module (isoplane._isoplane), whose names it
# takes as its own and re-exports through isoplane/__init__.py: what is easier said in Python
# than through pybind11.
#   Image: the premultiplied image arrays the module returns, displayed by Jupyter (_repr_png_).
#   show(): turn a volume and slide its isovalue in a notebook (ipywidgets), on a kept Renderer.
#   Short TypeErrors: pybind11 answers a call whose arguments do not match with every overload and
#   the repr of every argument (a whole volume); each function is wrapped to say instead, in one
#   line, which keyword or argument is wrong.
import difflib as _difflib
import functools as _functools
import os as _os
import re as _re

import numpy as _numpy

from . import _isoplane as _compiled
from ._isoplane import *  # noqa: F401,F403 (wrapped below, then re-exported by the package)


class Image(_numpy.ndarray):
    """A premultiplied RGBA image, an (H, W, 4) float32 numpy array (render(), reference() and
    read_image() return one). In Jupyter it displays itself: _repr_png_ gives the bytes write_png
    writes (png_bytes). Everything else is the numpy array's."""

    def _repr_png_(self):
        if self.ndim != 3 or self.shape[2] != 4 or self.shape[0] < 1 or self.shape[1] < 1:
            return None
        return png_bytes(_numpy.asarray(self))


def show(volume, iso=None, *, view=(30.0, 20.0), **options):
    """Turn a volume and slide its isovalue in a Jupyter notebook: returns an ipywidgets box with
    the image, azimuth and elevation sliders, an isovalue slider over the data range and a line of
    figures (size, render time, surface cells). volume: anything Renderer() takes, or a Renderer,
    whose state (min-max blocks, intensity table, the isovalue's surface cells) is kept from image
    to image. options: render()'s keywords; frame defaults to "sphere" so that every view has the
    same size. The box's `controls` dict holds the sliders ("azimuth", "elevation", "iso"), its
    `image` the ipywidgets.Image, its `renderer` the Renderer."""
    import ipywidgets as widgets

    renderer = volume if isinstance(volume, Renderer) else Renderer(volume)
    value_range = renderer.volume.range()
    if value_range is None:
        raise ValueError("every sample of the volume is NaN: it has no isosurface to show")
    lo, hi = value_range
    iso = 0.5 * (lo + hi) if iso is None else float(iso)
    options.setdefault("frame", "sphere")
    options["keep_cells"] = True
    options["stats"] = True
    step = (hi - lo) / 256 if hi > lo else 1.0
    controls = {
        "azimuth": widgets.FloatSlider(value=float(view[0]), min=-180.0, max=180.0, step=1.0, description="azimuth"),
        "elevation": widgets.FloatSlider(value=float(view[1]), min=-90.0, max=90.0, step=1.0, description="elevation"),
        "iso": widgets.FloatSlider(value=iso, min=min(lo, iso), max=max(hi, iso), step=step, description="isovalue",
                                   readout_format=".4g"),
    }
    picture = widgets.Image(format="png")
    figures = widgets.HTML()  # a Label would cut the line short

    def draw(change=None):
        image, stats = renderer.render(controls["iso"].value,
                                       view=(controls["azimuth"].value, controls["elevation"].value), **options)
        picture.value = png_bytes(image)
        # Shown at its own size: one image pixel per screen pixel, as the PNG output of render().
        picture.width, picture.height = str(stats["width"]), str(stats["height"])
        figures.value = "%dx%d, %.1f ms, %d surface cells (%s)" % (
            stats["width"], stats["height"], 1000 * stats["render_s"], stats["surface_cells"],
            stats["surface_cells_kept"])

    for slider in controls.values():
        slider.observe(draw, names="value")
    draw()
    box = widgets.VBox([picture, widgets.HBox([controls["azimuth"], controls["elevation"]]), controls["iso"], figures])
    box.controls, box.image, box.figures, box.renderer = controls, picture, figures, renderer
    return box


# ---- short TypeErrors ----

_SIGNATURE = _re.compile(r"^(?:\d+\. )?(\w+)\((.*)\) -> ")


class _Param:
    """One parameter of a pybind11 signature line: "name: kind" or "name: kind = default"."""

    def __init__(self, text, keyword_only):
        name, _, rest = text.partition(":")
        kind, has_default, _ = rest.partition(" = ")
        self.name, self.kind = name.strip(), kind.strip()
        self.required, self.keyword_only = not has_default, keyword_only


def _split_top_level(text):
    """text split at the commas outside brackets and quotes."""
    parts, depth, quote, start = [], 0, None, 0
    for i, c in enumerate(text):
        if quote:
            quote = None if c == quote else quote
        elif c in "'\"":
            quote = c
        elif c in "([{":
            depth += 1
        elif c in ")]}":
            depth -= 1
        elif c == "," and depth == 0:
            parts.append(text[start:i].strip())
            start = i + 1
    if text[start:].strip():
        parts.append(text[start:].strip())
    return parts


def _signatures(function, is_method):
    """The parameters of each overload, read from pybind11's docstring (self left out)."""
    found = []
    for line in (getattr(function, "__doc__", None) or "").splitlines():
        match = _SIGNATURE.match(line.strip())
        if not match or match.group(2) in ("*args, **kwargs",):
            continue
        params, keyword_only = [], False
        for text in _split_top_level(match.group(2)):
            if text == "*":
                keyword_only = True
            elif not text.startswith("*"):
                params.append(_Param(text, keyword_only))
        if is_method and params and params[0].name == "self":
            params = params[1:]
        found.append(params)
    return found


def _accepts(kind, value):
    """Whether pybind11 can convert value for a parameter documented as kind (True when unsure)."""
    if kind == "str":
        return isinstance(value, (str, bytes))
    if kind == "float":
        return not isinstance(value, (str, bytes)) and (hasattr(type(value), "__float__") or hasattr(type(value), "__index__"))
    if kind == "int":
        return hasattr(type(value), "__index__")
    if kind == "bool":
        return value is None or isinstance(value, (bool, _numpy.bool_)) or hasattr(type(value), "__bool__")
    if kind == "os.PathLike":
        return isinstance(value, (str, bytes, _os.PathLike))
    if kind.startswith("isoplane."):
        cls = globals().get(kind.rsplit(".", 1)[1])
        return cls is None or isinstance(value, cls)
    return True


def _mismatch(name, params, args, kwargs):
    """What is wrong with a call of one overload, in a sentence, or None."""
    positional = [p for p in params if not p.keyword_only]
    names = [p.name for p in params]
    if len(args) > len(positional):
        return "%s() takes at most %d positional argument%s (%d given)" % (
            name, len(positional), "" if len(positional) == 1 else "s", len(args))
    for key in kwargs:
        if key not in names:
            close = _difflib.get_close_matches(key, names, 1)
            return "%s() got an unexpected keyword argument '%s'%s" % (
                name, key, " (did you mean '%s'?)" % close[0] if close else "")
    given = dict(zip((p.name for p in positional), args))
    for key in kwargs:
        if key in given:
            return "%s() got multiple values for argument '%s'" % (name, key)
    given.update(kwargs)
    for p in params:
        if p.required and p.name not in given:
            return "%s() missing required argument '%s'" % (name, p.name)
    for p in params:
        if p.name in given and not _accepts(p.kind, given[p.name]):
            return "%s(): argument '%s' must be %s, not %s" % (name, p.name, p.kind, type(given[p.name]).__name__)
    return None


def _short_message(name, function, is_method, args, kwargs):
    overloads = _signatures(function, is_method)
    reasons = [_mismatch(name, params, args, kwargs) for params in overloads]
    reasons = [r for r in reasons if r]
    if len(reasons) == 1 or (reasons and len(set(reasons)) == 1):
        return reasons[0]
    shown = " | ".join("%s(%s)" % (name, ", ".join(p.name for p in params)) for params in overloads)
    return "%s(): the arguments do not match %s; see help()" % (name, shown or name + "(...)")


def _with_short_errors(function, name, is_method):
    @_functools.wraps(function)
    def call(*args, **kwargs):
        try:
            return function(*args, **kwargs)
        except TypeError as error:
            text = str(error)
            if "incompatible function arguments" not in text and "incompatible constructor arguments" not in text:
                raise
            shown_args = args[1:] if is_method else args
            message = _short_message(name, function, is_method, shown_args, kwargs)
        raise TypeError(message) from None

    return call


def _wrap_module():
    builtin = type(len)
    for key, value in list(globals().items()):
        if isinstance(value, builtin) and getattr(value, "__module__", None) == _compiled.__name__:
            globals()[key] = _with_short_errors(value, key, False)
        elif isinstance(value, type) and value.__module__ == _compiled.__name__:
            for attr, member in list(vars(value).items()):
                if attr.startswith("__") and attr != "__init__":
                    continue
                if isinstance(member, staticmethod) and isinstance(member.__func__, builtin):
                    setattr(value, attr, staticmethod(_with_short_errors(member.__func__, "%s.%s" % (key, attr), False)))
                elif type(member).__name__ == "instancemethod":
                    shown = key if attr == "__init__" else "%s.%s" % (key, attr)
                    setattr(value, attr, _with_short_errors(member.__func__, shown, True))


_wrap_module()
