"""Root loci: continuation equals independent certified analyses; ``hiirs locus`` files and errors."""

from __future__ import annotations

import numpy as np
import pytest

from hiirs.cli.main import main
from hiirs.config import build_system, load_config, with_overrides
from hiirs.modal import modal_analysis
from hiirs.modal.locus import root_locus

KEY = "components.ha.mean_pressure"


def _systems(values):
    cfg = load_config()
    return [build_system(with_overrides(cfg, [f"{KEY}={float(v)!r}"])) for v in values]


@pytest.fixture(scope="module")
def locus():
    values = np.linspace(0.8e6, 4e6, 8)  # coarse steps: the continuation must still hold
    return values, root_locus(_systems(values), values, key=KEY, unit="Pa")


def test_tracked_eigenvalues_equal_independent_analyses(locus):
    values, loc = locus
    assert loc.all_certified and loc.methods[0] == "modal_analysis"
    assert loc.methods.count("continuation") >= 6
    assert np.all(loc.counts == 4) and loc.n_tracks == 4
    for k, system in zip((1, 4, 7), _systems(values[[1, 4, 7]])):
        ref = modal_analysis(system, real_interval=None)
        a = np.sort_complex(np.array([m.eigenvalue for m in ref.modes]))
        b = np.sort_complex(loc.eigenvalues[k])
        np.testing.assert_allclose(b, a, rtol=1e-8, atol=0.0)
        by = {m.label: m.eigenvalue for m in ref.modes}
        for j, lab in enumerate(loc.labels[k]):
            np.testing.assert_allclose(loc.eigenvalues[k, j], by[lab], rtol=1e-8, atol=0.0)


def test_result_is_read_only(locus):
    _, loc = locus
    for a in (loc.values, loc.eigenvalues, loc.certified, loc.counts, loc.frequency_hz):
        assert not a.flags.writeable
    assert len(loc.rows()) == loc.n_steps * loc.n_tracks
    assert "Root locus" in loc._repr_html_()


def test_cli_writes_png_and_csv(tmp_path, capsys):
    out = tmp_path / "locus.png"
    assert main(["locus", "--param", KEY, "--range", "0.8 MPa", "4 MPa", "--points", "5", "--out", str(out)]) == 0
    assert out.read_bytes()[:4] == b"\x89PNG"
    lines = (tmp_path / "locus.csv").read_text().splitlines()
    assert lines[0].startswith("# ")
    body = [ln for ln in lines if not ln.startswith("#")]
    assert body[0].split(",")[:2] == ["step [1]", f"{KEY} [Pa]"]
    rows = [r.split(",") for r in body[1:]]
    assert len(rows) == 5 * 4 and {r[-1] for r in rows} == {"1"}
    assert float(rows[0][1]) == pytest.approx(0.8e6, rel=1e-12, abs=0.0)
    assert {r[3] for r in rows} == {"bounce", "roll", "wheel hop synchronous", "wheel hop oppositional"}


@pytest.mark.parametrize("args, where", [
    (["--param", "components.ha.nope", "--range", "1 MPa", "2 MPa"], "--param"),
    (["--param", KEY, "--range", "1 m", "2 m"], "--range"),
    (["--param", KEY, "--range", "2 MPa", "1 MPa"], "--range"),
    (["--param", KEY, "--range", "1 MPa", "2 MPa", "--points", "1"], "--points"),
    # an end outside the configuration's bounds named the field and a step's value (5e+299 kg)
    (["--param", "vehicle.sprung_mass", "--range", "100", "1e300", "--points", "3"],
     "--range: got '1e300', expected a physically plausible value"),
    (["--param", KEY, "--range", "0.1 MPa", "3 MPa"], "--range: got '0.1 MPa', expected at least the pre-charge"),
])
def test_bad_input_is_one_line_exit_2(args, where, tmp_path, capsys):
    assert main(["locus", *args, "--out", str(tmp_path / "x.png")]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and where in err and err.startswith("hiirs locus: error:")
    assert not (tmp_path / "x.png").exists()
