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
