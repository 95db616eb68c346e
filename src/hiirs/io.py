"""Atomic file output (the output layer under its first name; see :mod:`hiirs.output`)."""

from __future__ import annotations

from hiirs.output.files import (STDOUT, OutputPathError, atomic_open, atomic_write_bytes, atomic_write_text,
                                check_output_path, json_default, new_file_mode)

__all__ = ["STDOUT", "OutputPathError", "atomic_open", "atomic_write_text", "atomic_write_bytes",
           "check_output_path", "json_default", "new_file_mode"]
