"""The compiled executor of orchestrate, built with the package (see orchestrate/compiled).

It is plain C loaded with ctypes (no Python API).  ``optional``: without a C compiler
the package installs all the same, and orchestrate runs every step in Python (it says so
once, as a warning).  In a source tree: ``python orchestrate/compiled/build.py``.
"""

import importlib.util
from pathlib import Path

from setuptools import Extension, setup

_spec = importlib.util.spec_from_file_location(
    "executor_build", Path(__file__).parent / "orchestrate" / "compiled" / "build.py")
build = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(build)

setup(ext_modules=[Extension(
    "orchestrate.compiled." + build.NAME,
    sources=["orchestrate/compiled/executor.c"],
    extra_compile_args=build.FLAGS,
    extra_link_args=build.LINK,
    optional=True,
)])
