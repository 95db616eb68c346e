"""Two findings of the output issue with a test of their own: modes --region, caption Markdown."""

from __future__ import annotations

import json

from hiirs.cli.main import main
from hiirs.report.document import Figure, Section
from hiirs.report.render import to_html


def test_modes_region_sets_the_search_rectangle(capsys):
    assert main(["modes", "--json", "--region=-60,-0.05,1,80"]) == 0
    data = json.loads(capsys.readouterr().out)
    region = data["region"] if "region" in data else data["hiirs"]["region"]
    assert (region["re_min"], region["re_max"], region["im_min"], region["im_max"]) == (-60.0, -0.05, 1.0, 80.0)


def test_caption_markdown_is_rendered_not_shown():
    fig = Figure("f", "a figure", b"\x89PNG\r\n\x1a\n", "the `heave_acc` PSD")
    html = to_html("t", "", [Section("s", "S", "", (), (fig,), {})])
    assert "<code>heave_acc</code>" in html and "`heave_acc`" not in html


def test_frf_outputs_selects_columns(tmp_path):
    out = tmp_path / "frf.csv"
    assert main(["frf", "--points", "8", "--outputs", "y_b,pressure[left_*]", "--out", str(out)]) == 0
    header = [ln for ln in out.read_text("utf-8").splitlines() if not ln.startswith("#")][0].split(",")
    names = {h.split("/")[0] for h in header[1:]}
    assert names == {"y_b", "pressure[left_upper]", "pressure[left_lower]"}
