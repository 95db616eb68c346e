"""Modules imported on first use: the one way hiirs defers a costly import (scipy's).

``special = lazy_module("scipy.special")`` at the top of a module binds a stand-in that
imports ``scipy.special`` when one of its attributes is first read, and keeps each
attribute read. Code using ``special.ive`` is unchanged; the command line then starts
without importing scipy where no function that needs it runs (``hiirs config show``).
The import itself is :func:`importlib.import_module` (thread-safe, the module in
``sys.modules`` is the real one).
"""

from __future__ import annotations

import importlib
import sys
from types import ModuleType

__all__ = ["lazy_module"]


class _LazyModule(ModuleType):
    """Stands in for a module until an attribute is read; each attribute is then kept."""

    def __getattr__(self, attr: str):
        if attr.startswith("__"):
            raise AttributeError(attr)
        value = getattr(importlib.import_module(self.__name__), attr)
        setattr(self, attr, value)
        return value

    def __repr__(self) -> str:
        return f"<module {self.__name__!r} (imported on first use)>"


def lazy_module(name: str) -> ModuleType:
    """The module ``name``, imported when one of its attributes is first read.

    Parameters
    ----------
    name : str
        Dotted module name, e.g. ``"scipy.sparse"``.

    Returns
    -------
    module
        The module itself when it is already imported, else a stand-in for it.
    """
    module = sys.modules.get(name)
    return module if module is not None else _LazyModule(name)
