"""``hiirs export statespace``: the rational LTI model against the exact (Bessel-line) FRF,
its stability, its files and their loader, and its balanced truncation."""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np
import pytest

import hiirs
from hiirs import outputs
from hiirs.cli.main import main
from hiirs.numerics.grid import hz_to_s
from hiirs.export import balanced_truncation, load_statespace, read_statespace, statespace_from_config

SCHEMAS = Path(__file__).resolve().parents[1] / "schemas"
F = np.geomspace(0.1, 50.0, 160)


def _exact(cfg):
    """The exact FRF with the export's convention: the chamber compliances as shunts at the ports."""
    model = hiirs.build_model(cfg, linear=True)
    return model.system, model.frequency_response(hz_to_s(F), chamber_compliance=True)


@pytest.fixture(scope="module")
def paper():
    cfg = hiirs.load_config("paper")
    return cfg, statespace_from_config(cfg), *_exact(cfg)


def _errors(h, ref):
    return 100 * np.abs(np.abs(h) / np.abs(ref) - 1).max(), np.degrees(np.abs(np.angle(h / ref))).max()


def test_body_accelerations_match_the_exact_frf(paper):
    _, model, system, ref = paper
    h = model.road_transfer(F)
    for name in ("heave_acc", "roll_acc"):
        mag, phase = _errors(h[:, model.output_index(name)], outputs.transfer(ref, system.mechanics, name))
        assert mag < 1.0 and phase < 1.0, (name, mag, phase)


def test_every_other_output_matches_the_exact_frf(paper):
    _, model, system, ref = paper
    h = model.road_transfer(F)
    for ch in model.outputs:
        if ch.name.startswith("motor_speed["):
            branch = ch.name[len("motor_speed["):-1]
            element = next(b.element for b in system.network.branches if b.name == branch)
            expected = ref.flow(branch) * element.flow_to_speed
        else:
            expected = outputs.transfer(ref, system.mechanics, ch.name)
        mag, phase = _errors(h[:, model.output_index(ch.name)], expected)
        assert mag < 1.0 and phase < 1.0, (ch.name, mag, phase)


def test_stable_and_named(paper):
    _, model, system, _ = paper
    assert np.all(model.eigenvalues.real < 0) and model.metadata["stable"]
    assert model.metadata["eliminated_states"]          # the conserved oil volume
    names = {o.name for o in model.outputs}
    assert {"heave_acc", "roll_acc", "travel[left]", "tyre_load[right]", "motor_speed[a.6]"} <= names
    assert {f"pressure[{n}]" for n in system.network.all_nodes} <= names
    assert [i.name for i in model.inputs] == ["road[left]", "road[right]"]
    assert all(s.unit for s in model.states) and len(model.states) == model.a.shape[0]


def test_tyre_damping_adds_rate_inputs():
    cfg = hiirs.load_config("paper", ["vehicle.left.tyre_damping=500", "vehicle.right.tyre_damping=500"])
    model = statespace_from_config(cfg)
    assert [i.name for i in model.inputs][2:] == ["road_rate[left]", "road_rate[right]"]
    system, ref = _exact(cfg)
    h = model.road_transfer(F)
    for name in ("heave_acc", "tyre_load[left]"):
        mag, phase = _errors(h[:, model.output_index(name)], outputs.transfer(ref, system.mechanics, name))
        assert mag < 1.0 and phase < 1.0, (name, mag, phase)


@pytest.mark.parametrize("suffix", [".npz", ".mat", ".json"])
def test_files_round_trip(tmp_path, capsys, paper, suffix):
    _, model, _, _ = paper
    out = tmp_path / f"model{suffix}"
    assert main(["export", "statespace", "--out", str(out)]) == 0
    assert f"{model.a.shape[0]} states" in capsys.readouterr().out
    back = read_statespace(out)
    for x, y in zip((back.a, back.b, back.c, back.d), (model.a, model.b, model.c, model.d)):
        np.testing.assert_allclose(x, y, rtol=1e-14, atol=0)
    assert back.outputs == model.outputs and back.inputs == model.inputs and back.states == model.states
    ss = load_statespace(out)
    assert type(ss).__name__.startswith("StateSpace") and ss.A.shape == model.a.shape
    if suffix == ".json":
        jsonschema = pytest.importorskip("jsonschema")
        doc = json.loads(out.read_text())
        jsonschema.validate(doc, json.loads((SCHEMAS / "statespace.schema.json").read_text()))
        assert doc["provenance"]["configuration"] == "paper"


def test_a_file_that_is_not_an_exported_state_space_is_refused_naming_it(tmp_path, capsys):
    """Each of these ended in a JSONDecodeError, TypeError or KeyError, a nan model, or (a FIFO) a read that
    never returned."""
    from hiirs.errors import ConfigError

    assert main(["export", "statespace", "--out", str(tmp_path / "good.json")]) == 0
    capsys.readouterr()
    doc = json.loads((tmp_path / "good.json").read_text())
    nan_a = dict(doc, A=[[float("nan")] * len(doc["A"][0])] + doc["A"][1:])
    cases = {"empty.json": "", "list.json": "[1, 2]", "nan.json": json.dumps(nan_a),
             "short.json": json.dumps({k: v for k, v in doc.items() if k != "states"}), "zip.npz": "not a zip"}
    for name, text in cases.items():
        (tmp_path / name).write_text(text)
    np.savez(tmp_path / "other.npz", x=np.zeros(3))
    os.mkfifo(tmp_path / "fifo.json")
    for name, words in (("empty.json", "JSONDecodeError"), ("list.json", "written by hiirs export statespace"),
                        ("nan.json", "finite matrices (A is not)"), ("short.json", "no entry 'states'"),
                        ("zip.npz", "written by hiirs"), ("other.npz", "no entry 'input_names'"),
                        ("fifo.json", "a FIFO"), ("missing.json", "a readable file")):
        with pytest.raises(ConfigError) as exc:
            load_statespace(tmp_path / name)
        assert exc.value.key == "path" and words in str(exc.value) and "\n" not in str(exc.value), name


def test_python_control_when_installed(tmp_path, paper):
    control = pytest.importorskip("control")
    _, model, _, _ = paper
    out = tmp_path / "m.npz"
    assert main(["export", "statespace", "--out", str(out)]) == 0
    sys_ = load_statespace(out, kind="control")
    assert isinstance(sys_, control.StateSpace) and sys_.nstates == model.a.shape[0]


def test_balanced_truncation_order_and_bound(paper):
    _, model, _, _ = paper
    h = model.frequency_response(F)
    for order in (30, 60):
        red = balanced_truncation(model, order)
        info = red.metadata["reduction"]
        assert red.a.shape == (order, order) and info["order"] == order and info["full_order"] == model.a.shape[0]
        assert np.all(red.eigenvalues.real < 0)
        sv = np.array(info["hankel_singular_values"])
        assert np.all(np.diff(sv) <= 0) and info["error_bound"] == pytest.approx(2 * sv[order:].sum())
        w = np.array([info["output_weights"][o.name] for o in model.outputs])
        err = max(np.linalg.norm(e, 2) for e in w[None, :, None] * (h - red.frequency_response(F)))
        assert err <= info["error_bound"] * (1 + 1e-6)


def test_reduced_file_states_its_order(tmp_path, capsys):
    out = tmp_path / "r.json"
    assert main(["export", "statespace", "--out", str(out), "--order", "60"]) == 0
    text = capsys.readouterr().out
    assert "309 -> 60 states" in text and "error bound" in text
    meta = json.loads(out.read_text())["metadata"]
    assert meta["order"] == 60 and meta["reduction"]["error_bound"] < 1e-3


@pytest.mark.parametrize("argv", [["--out", "{d}/m.txt"], ["--out", "{d}/m.npz", "--order", "0"],
                                  ["--out", "{d}/m.npz", "--config", "no_such_preset"],
                                  ["--out", "{d}/m.npz", "--order", "100000"]])
def test_bad_input_is_one_line_and_leaves_nothing(tmp_path, capsys, argv):
    code = main(["export", "statespace", *[a.format(d=tmp_path) for a in argv]])
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1 and "error" in err
    assert not list(tmp_path.iterdir())
