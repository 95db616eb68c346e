"""The C data of an FMU (``model_data.h``): the tables of :mod:`hiirs.export.fmu_tables` as
constant arrays, every number written so that the compiler reads it back exactly."""

from __future__ import annotations

import math

import numpy as np

from hiirs.export.fmu_tables import FmuTables
from hiirs.laws.packing import KIND_GAS, KIND_ORIFICE, KIND_VALVE

__all__ = ["model_data"]

#: numbers per line of an emitted array
_PER_LINE = 6


def _real(v: float) -> str:
    """A double literal that reads back as ``v`` (``repr`` round-trips; infinities as ``HUGE_VAL``)."""
    v = float(v)
    if math.isinf(v):
        return "HUGE_VAL" if v > 0 else "-HUGE_VAL"
    if math.isnan(v):
        raise ValueError("a NaN cannot be written to the FMU's data")
    return repr(v)


def _array(ctype: str, name: str, values, fmt) -> str:
    """``static const ctype name[n] = {...};`` (one zero for an empty array: C has none of length 0)."""
    items = [fmt(v) for v in np.asarray(values).ravel()] or ["0"]
    lines = [", ".join(items[i:i + _PER_LINE]) for i in range(0, len(items), _PER_LINE)]
    return f"static const {ctype} {name}[{len(items)}] = {{\n    " + ",\n    ".join(lines) + "\n};\n"


def _csr(prefix: str, m) -> str:
    """A sparse matrix as its ``PTR``, ``IDX`` and ``VAL`` arrays."""
    m = m.tocsr()
    m.sort_indices()
    return (_array("int", f"{prefix}_PTR", m.indptr, str) + _array("int", f"{prefix}_IDX", m.indices, str)
            + _array("double", f"{prefix}_VAL", m.data, _real))


def _string(text: str) -> str:
    """A C string literal (ASCII; other characters escaped)."""
    out = []
    for ch in text:
        if ch in '\\"':
            out.append("\\" + ch)
        elif 32 <= ord(ch) < 127:
            out.append(ch)
        else:
            out.extend(f"\\{b:03o}" for b in ch.encode("utf-8"))
    return '"' + "".join(out) + '"'


def model_data(t: FmuTables, guid: str, identifier: str) -> str:
    """The text of ``model_data.h`` for ``fmu_model.c``.

    Parameters
    ----------
    t : FmuTables
    guid : str
        The FMU's GUID (checked by ``fmi2Instantiate``).
    identifier : str
        The model identifier.

    Returns
    -------
    str
    """
    n_parts = int(t.law_ints[2]) if t.law_ints.size > 2 and t.law_ints[0] > 0 else 0
    defines = {"NX": len(t.states), "NU": len(t.inputs), "NY_LIN": t.n_linear_outputs, "NP": t.power_gain.size,
               "NHARV": int(len(t.outputs) > t.n_linear_outputs + t.power_gain.size), "NS": t.s_index.size,
               "NLIM": t.limit_index.size, "N_PARTS": n_parts,
               "KIND_VALVE": KIND_VALVE, "KIND_GAS": KIND_GAS, "KIND_ORIFICE": KIND_ORIFICE}
    head = ["/* The data of fmu_model.c, written by hiirs export fmu. */", "#ifndef HIIRS_MODEL_DATA_H",
            "#define HIIRS_MODEL_DATA_H", "#include <math.h>",
            f"#define MODEL_GUID {_string(guid)}", f"#define MODEL_IDENTIFIER {_string(identifier)}"]
    head += [f"#define {k} {v}" for k, v in defines.items()]
    body = [_csr("A", t.a), _csr("B", t.b), _array("double", "C0", t.c, _real),
            _array("double", "START", t.start, _real), _array("double", "NOMINAL", t.nominal, _real),
            _array("int", "S_IDX", t.s_index, str), _array("long long", "LAW_INTS", t.law_ints, lambda v: f"{v}LL"),
            _array("double", "LAW_FLOATS", t.law_floats, _real), _csr("YC", t.out_c), _csr("YD", t.out_d),
            _array("double", "Y_E", t.out_e, _real), _array("int", "POW_OF", t.power_of, str),
            _array("double", "POW_GAIN", t.power_gain, _real), _array("int", "LIM_IDX", t.limit_index, str),
            _array("double", "LIM_LO", t.limit_low, _real), _array("double", "LIM_HI", t.limit_high, _real)]
    names = [_string(n) for n in t.limit_names] or ['""']
    body.append(f"static const char *const LIM_NAME[{len(names)}] = {{{', '.join(names)}}};\n")
    return "\n".join(head) + "\n\n" + "\n".join(body) + "\n#endif\n"
