"""``hiirs export fmu``: the FMU's derivatives and outputs against the Python assembly, its
model description (fmpy's validation, units, start values, provenance), and bad input."""

from __future__ import annotations

import ctypes
import os
import zipfile
import xml.etree.ElementTree as ET

import numpy as np
import pytest

fmpy = pytest.importorskip("fmpy", reason="fmpy is not installed (extra hiirs[test])")

from fmpy import extract, read_model_description  # noqa: E402
from fmpy.fmi2 import FMU2Model  # noqa: E402
from fmpy.validation import validate_fmu  # noqa: E402

import hiirs  # noqa: E402
from hiirs.cli.main import main  # noqa: E402
from hiirs.export.fmu import export_fmu, physical_model  # noqa: E402
from hiirs.export.fmu_tables import fmu_tables  # noqa: E402

pytestmark = pytest.mark.skipif(not any(os.access(os.path.join(d, "gcc"), os.X_OK)
                                        for d in os.environ.get("PATH", "").split(os.pathsep)),
                                reason="no gcc on PATH")


def _load(path, tmp_path):
    md = read_model_description(str(path))
    fmu = FMU2Model(guid=md.guid, unzipDirectory=extract(str(path), unzipdir=str(tmp_path / "x")),
                    modelIdentifier=md.modelExchange.modelIdentifier, instanceName="car")
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    fmu.enterContinuousTimeMode()
    return md, fmu


@pytest.fixture(scope="module", params=[("physical_hiirs", False), ("paper", True)], ids=["physical", "paper-linear"])
def exported(request, tmp_path_factory):
    name, linear = request.param
    model = physical_model(hiirs.load_config(name), linear=linear)
    path = tmp_path_factory.mktemp("fmu") / "car.fmu"
    export_fmu(model, path, provenance={"config_sha256": "abc", "configuration": name})
    md, fmu = _load(path, tmp_path_factory.mktemp("unzip"))
    yield model, path, md, fmu
    fmu.terminate()
    fmu.freeInstance()


def _magnitude(asm, z, u):
    """``Σ |terms|`` of every row of ``ż`` (the linear part, the input and each law's flow)."""
    z, u = z[:, None], u[:, None]
    parts = [z, u]
    for law, p_rows, x_rows, _, _ in asm._groups:
        q, xd = law.evaluate(z[p_rows], z[x_rows])
        parts += [q.reshape(-1, 1), xd.reshape(-1, 1)]
    return (abs(asm._whole) @ abs(np.concatenate(parts)))[:, 0] + abs(asm.c)


def _set(fmu, nx, z, u):
    fmu.setContinuousStates((ctypes.c_double * nx)(*z), nx)
    fmu.setReal(list(range(2 * nx, 2 * nx + u.size)), list(u))


def test_derivatives_equal_the_assembly(exported):
    model, _, _, fmu = exported
    asm = model.assembly()
    nx, r2 = asm.z0.size, asm.b.shape[1]
    rng = np.random.default_rng(3)
    start = model.initial_state
    for k in range(25):
        z = start + (k > 0) * rng.standard_normal(nx) * asm.scale
        u = rng.standard_normal(r2) * np.repeat([0.01, 0.1], r2 // 2)
        _set(fmu, nx, z, u)
        dx = (ctypes.c_double * nx)()
        fmu.getDerivatives(dx, nx)
        ref = asm.derivative(z, u)
        # to rounding of the terms' sum: the same arithmetic in another order
        assert np.all(np.abs(np.array(dx) - ref) <= 1e-12 * _magnitude(asm, z, u)), k


def test_outputs_equal_the_simulation_outputs(exported):
    model, _, md, fmu = exported
    asm = model.assembly()
    nx = asm.z0.size
    z = model.initial_state + np.random.default_rng(4).standard_normal(nx) * asm.scale
    u = np.array([0.01, -0.02, 0.3, 0.1])
    _set(fmu, nx, z, u)
    outs = {v.name: v.valueReference for v in md.modelVariables if v.causality == "output"}
    got = dict(zip(outs, fmu.getReal(list(outs.values()))))
    zd = asm.derivative(z, u)
    mech = asm.system.mechanics
    for role in ("heave", "roll", "pitch"):
        if mech.has_role(role):
            assert got[f"{role}_acc"] == pytest.approx(zd[mech.n_dof + mech.role_index(role)], rel=1e-12, abs=1e-9)
    total = 0.0
    for sl in asm.slots:
        if hasattr(sl.law, "electrical_power"):
            p = asm.pressure_slice.start + sl.nodes
            w = sl.law.speed((z[p] - asm.reference_pressure)[None, :], z[sl.states][None, :])
            assert got[f"motor_speed[{sl.name}]"] == pytest.approx(w[0], rel=1e-12)
            power = float(sl.law.electrical_power(w)[0])
            assert got[f"electrical_power[{sl.name}]"] == pytest.approx(power, rel=1e-12)
            total += power
    assert got["harvested_power"] == pytest.approx(total, rel=1e-12)
    for k, node in enumerate(asm.system.network.all_nodes):
        assert got[f"pressure[{node}]"] == z[asm.pressure_slice][k]


def test_model_description_validates_with_units_starts_and_provenance(exported):
    model, path, md, _ = exported
    assert validate_fmu(str(path)) == []
    assert md.fmiVersion == "2.0" and md.modelExchange is not None and md.coSimulation is None
    states = [v for v in md.modelVariables if v.name.startswith("state.")]
    np.testing.assert_array_equal([float(v.start) for v in states], model.initial_state)
    units = {v.name: v.unit for v in md.modelVariables}
    assert units["heave_acc"] == "m/s2" and units["harvested_power"] == "W"
    assert units["road[left]"] == "m" and units["road_rate[left]"] == "m/s"
    with zipfile.ZipFile(path) as z:
        names = set(z.namelist())
        root = ET.fromstring(z.read("modelDescription.xml"))
    ident = md.modelExchange.modelIdentifier
    assert {"sources/fmu_model.c", "sources/model_data.h", f"binaries/linux64/{ident}.so"} <= names
    prov = root.find("VendorAnnotations/Tool[@name='hiirs']/Provenance").attrib
    assert prov["hiirs_version"] == hiirs.__version__ and prov["config_sha256"] == "abc"
    assert prov["laws"] == ("linear" if model.linear else "nonlinear")
    assert root.get("generationDateAndTime").endswith("Z")


def test_orifice_laws_are_the_assembly_across_their_opening(tmp_path):
    """The bypass orifices and relief valves of ``examples/levers.toml`` (the C port of the
    orifice kernel): each AC node swept from 1 MPa below the low-pressure side to 1 MPa above
    it, through the relief valves' cracking (0.5 MPa) and full opening (0.7 MPa)."""
    from pathlib import Path

    model = physical_model(hiirs.load_config(Path(__file__).resolve().parents[1] / "examples" / "levers.toml"))
    path = tmp_path / "levers.fmu"
    export_fmu(model, path)
    _, fmu = _load(path, tmp_path)
    asm = model.assembly()
    nodes = asm.system.network.all_nodes
    nx, at = asm.z0.size, asm.pressure_slice.start
    ac = [at + nodes.index(n) for n in ("ra_1", "ra_4", "rb_3", "rb_2")]
    start = model.initial_state
    u = np.zeros(asm.b.shape[1])
    try:
        for dp in (-1e6, -1e5, -1e3, 0.0, 2e4, 3e5, 4.9e5, 5.1e5, 6e5, 6.9e5, 7.1e5, 1e6):
            z = start.copy()
            z[ac] = start[at + nodes.index("lp")] + dp
            _set(fmu, nx, z, u)
            dx = (ctypes.c_double * nx)()
            fmu.getDerivatives(dx, nx)
            ref = asm.derivative(z, u)
            assert np.all(np.abs(np.array(dx) - ref) <= 1e-12 * _magnitude(asm, z, u)), dp
    finally:
        fmu.terminate()
        fmu.freeInstance()


def test_outputs_can_be_chosen():
    model = physical_model(hiirs.load_config("physical_hiirs"))
    t = fmu_tables(model, ["heave_acc", "travel", "harvested_power"])
    # the total needs each motor's power and a power its motor's speed: they ride along
    assert [o.name for o in t.outputs] == ["heave_acc", "travel[left]", "travel[right]", "motor_speed[motor]",
                                           "electrical_power[motor]", "harvested_power"]


def _cli(capsys, *argv):
    code = main(["export", "fmu", *argv])
    return code, capsys.readouterr().err.strip()


@pytest.mark.parametrize("argv, key", [
    (["--config", "physical_hiirs", "--outputs", "heave_acc,bogus"], "--outputs: got 'bogus'"),
    (["--config", "paper"], "--charge-pressure: got None"),
    (["--config", "physical_hiirs", "--linear", "--charge-pressure", "1 MPa"], "--charge-pressure"),
    (["--config", "physical_hiirs", "--charge-pressure", "1 kPa"], "--charge-pressure"),
    # unbounded, it reached the static solver: a LinAlgError traceback, exit 1
    (["--config", "physical_hiirs", "--charge-pressure", "1e300"],
     "--charge-pressure: got '1e300', expected an absolute pressure with 0 < value <= 1e+08 Pa"),
])
def test_bad_options_fail_in_one_line_leaving_nothing(tmp_path, capsys, argv, key):
    code, err = _cli(capsys, *argv, "--out", str(tmp_path / "car.fmu"))
    assert code == 2 and key in err and len(err.splitlines()) == 1
    assert os.listdir(tmp_path) == []


def test_bad_paths_and_no_compiler(tmp_path, capsys, monkeypatch):
    (tmp_path / "file").write_text("x")
    for out, key in ((tmp_path / "file" / "car.fmu", "--out"), (tmp_path / "car.zip", "--out: got"),
                     (tmp_path, "--out")):
        code, err = _cli(capsys, "--config", "physical_hiirs", "--out", str(out))
        assert code == 2 and key in err and len(err.splitlines()) == 1
    monkeypatch.setenv("PATH", str(tmp_path / "nowhere"))
    code, err = _cli(capsys, "--config", "physical_hiirs", "--out", str(tmp_path / "car.fmu"))
    assert code == 2 and err.endswith("expected a C compiler 'gcc' on PATH: the FMU's binary is built at export time")
    assert sorted(os.listdir(tmp_path)) == ["file"]


def test_cli_writes_the_fmu(tmp_path, capsys):
    code = main(["export", "fmu", "--config", "physical_hiirs", "--out", str(tmp_path / "car.fmu")])
    assert code == 0 and "nonlinear laws, 161 states" in capsys.readouterr().out
    assert os.listdir(tmp_path) == ["car.fmu"]
    assert validate_fmu(str(tmp_path / "car.fmu")) == []
