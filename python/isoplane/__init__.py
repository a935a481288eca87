# SPDX-License-Identifier: BSD-3-Clause
"""isoplane: table-driven non-polygonal isosurface rendering (Durkin & Hughes 1994).

Volumes are numpy arrays indexed [z, y, x] (C order, used in place); see docs/guide/python.md. The
compiled module is isoplane._isoplane; this package re-exports it, and ``python3 -m isoplane``
runs the command-line tools installed with it (isoplane/__main__.py).
"""
from . import _isoplane, _layer
from ._layer import *  # noqa: F401,F403 (the compiled module's API, wrapped by _layer.py)

__version__ = _isoplane.__version__
__all__ = [name for name in dir(_layer) if not name.startswith("_")]
