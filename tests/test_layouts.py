"""Other circuit layouts are written in the configuration file, without code."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from hiirs.cli.main import main
from hiirs.config import build_system, load_config
from hiirs.energy import motor_branches
from hiirs.system import frequency_response

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def test_shared_motor_layout_loads_and_solves():
    cfg = load_config(EXAMPLES / "shared_motor.toml")
    system = build_system(cfg)
    assert [name for name, _ in motor_branches(system)] == ["motor"]
    assert {"hp", "lp"} <= set(cfg.network.nodes)
    r = frequency_response(system, 2j * np.pi * np.array([1.0, 5.0]))
    # flow conservation at the shared high-pressure node: both inlet chains feed the motor and ha
    q_in = r.flow("in_a.3", "outlet") + r.flow("in_b.3", "outlet")
    q_out = r.flow("motor", "inlet") + r.shunt_flow[:, r.shunt_names.index("ha"), :]
    np.testing.assert_allclose(q_in, q_out, rtol=1e-10, atol=1e-18)


def test_anti_synchronous_by_overrides():
    cfg = load_config(None, ["circuit.chains.0.to=right_upper", "circuit.chains.1.from=left_lower",
                             "circuit.chains.1.to=right_lower"])
    ends = [(b.inlet, b.outlet) for b in cfg.network.branches if b.name in ("a.11", "b.11")]
    assert ends == [("a.x11", "right_upper"), ("b.x11", "right_lower")]


def test_power_command_on_the_example(capsys):
    assert main(["power", "--config", str(EXAMPLES / "shared_motor.toml"), "--road-class", "C",
                 "--speed", "72", "--points", "400"]) == 0
    assert "harvested W" in capsys.readouterr().out


def test_quickstart_example_runs(tmp_path):
    import subprocess
    import sys

    proc = subprocess.run([sys.executable, str(EXAMPLES / "quickstart.py"), str(tmp_path)],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert "certificate holds: True" in proc.stdout
    assert (tmp_path / "quickstart_frf.png").stat().st_size > 0
