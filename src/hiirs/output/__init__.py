"""The output layer: safe files, provenance, units in headers, resource guards.

Every command writes through this package (``hiirs.output.files`` is the same API under its old
name): :mod:`hiirs.output.files` (atomic replacement of regular files only, the umask,
``-`` for standard output), :mod:`hiirs.output.provenance` (what every JSON, CSV, figure
and report carries), :mod:`hiirs.output.guards` (memory estimates checked before
allocating). For notebooks and the data ecosystem: :mod:`hiirs.output.html` (the one HTML
table and inline figure behind every result's ``_repr_html_``) and
:mod:`hiirs.output.frames` (pandas, xarray and Parquet, optional: ``pip install hiirs[io]``).
"""

from hiirs.output.files import (STDOUT, OutputPathError, atomic_open, atomic_write_bytes, atomic_write_text,
                                check_input_path, check_output_path, json_default, new_file_mode, remove_stale)
from hiirs.output.guards import ResourceError, check_memory, memory_limit
from hiirs.output.provenance import (SCHEMA_VERSION, Provenance, column, current, from_config, set_command,
                                     set_current, split_column, unit_text)

__all__ = ["STDOUT", "OutputPathError", "atomic_open", "atomic_write_bytes", "atomic_write_text",
           "check_input_path", "check_output_path", "json_default", "new_file_mode", "remove_stale", "ResourceError", "check_memory",
           "memory_limit", "SCHEMA_VERSION", "Provenance", "column", "current", "from_config",
           "set_command", "set_current", "split_column", "unit_text"]
