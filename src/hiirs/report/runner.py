"""Run every analysis of the paper and write the report folder.

Each analysis is a step returning a :class:`Section`; a step that raises is recorded as
a failed section (its error in the report and a non-zero exit code) and the others still
run. The folder is written as a whole (:func:`hiirs.output.folders.atomic_folder`): its
paths are checked before anything is computed, the files are built in a temporary folder
beside it and moved into place at the end, so a report that fails late leaves nothing
half-written; ``results.json`` holds every number and is identical between runs.
"""

from __future__ import annotations

import json
import time
import traceback
from dataclasses import dataclass
from pathlib import Path

from hiirs.config import Config
from hiirs.output import atomic_write_bytes, atomic_write_text, current, from_config, json_default
from hiirs.output.folders import atomic_folder, check_output_folder
from hiirs.output.progress import Progress
from hiirs.output.provenance import SCHEMA_VERSION, Provenance
from hiirs.report.document import Section
from hiirs.report.render import to_html, to_markdown

__all__ = ["ReproductionRun", "reproduce", "write_report"]


@dataclass(frozen=True)
class ReproductionRun:
    """What a reproduction produced.

    Attributes
    ----------
    sections : tuple of Section
    files : tuple of str
        Paths written, relative to the output folder.
    failed : tuple of str
        Keys of the sections whose analysis failed.
    elapsed : float
        Wall time in s.
    """

    sections: tuple[Section, ...]
    files: tuple[str, ...]
    failed: tuple[str, ...]
    elapsed: float

    def _repr_html_(self) -> str:
        """The sections (failed ones marked), the files written and the time taken."""
        from hiirs.output import html

        rows = [(s.key, s.title, "failed" if s.key in self.failed else "ok") for s in self.sections]
        return html.block("ReproductionRun", html.table(rows, header=("section", "title", ""),
                                                        caption=f"{len(self.files)} files in "
                                                                f"{html.number(self.elapsed, 3)} s"))


def _provenance_text(prov: Provenance) -> str:
    overrides = ("**Overrides applied:** " + ", ".join(f"`{o}`" for o in prov.overrides)
                 if prov.overrides else "**Overrides applied:** none")
    source = f"file `{prov.config_file}`" if prov.config_file else "the built-in preset"
    return (f"{overrides}\n\n"
            f"- configuration `{prov.configuration}` from {source}, SHA-256 `{prov.config_sha256[:16]}`\n"
            f"- hiirs {prov.hiirs_version}, schema {prov.schema_version}\n"
            + (f"- command `{' '.join(prov.command)}`\n" if prov.command else ""))


def _preamble(cfg: Config, prov: Provenance) -> str:
    return (
        "This report is produced by `hiirs reproduce` from the configuration "
        f"`{prov.label}`. Every table shows the paper's value, the value computed here and "
        "the relative difference; cells where the paper contradicts itself are flagged "
        "with the reason. Values the paper does not state are listed, with the reason for "
        "each, in the section *Assumed parameters*. Equations as implemented and the "
        "errata of the paper are in `docs/model.md`."
    )


def reproduce(cfg: Config, out_dir: str | Path, *, quiet: bool = False, steps=None,
              provenance: Provenance | None = None) -> ReproductionRun:
    """Run the analyses and write ``report.html``, ``report.md``, ``results.json``, CSVs and PNGs.

    Parameters
    ----------
    cfg : Config
    out_dir : path-like
        Created if missing; existing files of the same names are replaced atomically.
    quiet : bool
        No progress output.
    steps : sequence of (key, title, callable), optional
        The analyses; default :data:`hiirs.report.steps.STEPS`. Each callable takes
        ``(cfg, context)`` and returns a :class:`Section`; ``context`` is a dict shared
        by the steps (results of earlier steps).
    provenance : Provenance, optional
        Stamped on every file and shown at the top of the report; default: the current
        command's (:func:`hiirs.output.current`), else that of ``cfg`` without overrides.

    Returns
    -------
    ReproductionRun
    """
    if steps is None:
        from hiirs.report.steps import STEPS as steps
    prov = provenance or current() or from_config(cfg)
    return write_report(cfg, out_dir, steps=steps, title="hiirs: reproduction of the HIIRS frequency-domain paper",
                        intro=_preamble(cfg, prov), quiet=quiet, provenance=prov)


def _write_files(out: Path, sections, results: dict, title: str, preamble: str, prov: Provenance) -> list[str]:
    """Every file of the report into the folder ``out``; their names."""
    files: list[str] = []
    for s in sections:
        for t in s.tables:
            atomic_write_text(out / f"{t.key}.csv", prov.csv_comment() + t.to_csv())
            files.append(f"{t.key}.csv")
        for f in s.figures:
            atomic_write_bytes(out / f"{f.key}.png", f.png)
            files.append(f"{f.key}.png")
    atomic_write_text(out / "results.json",
                      json.dumps(results, indent=2, sort_keys=True, default=json_default,
                                 allow_nan=True) + "\n")
    atomic_write_text(out / "report.md", to_markdown(title, preamble, sections))
    atomic_write_text(out / "report.html", to_html(title, preamble, sections))
    return files + ["results.json", "report.md", "report.html"]


def write_report(cfg: Config, out_dir: str | Path, *, steps, title: str, intro: str, quiet: bool,
                 provenance: Provenance | None) -> ReproductionRun:
    """Run report steps and write the report folder (the engine of every hiirs report).

    Parameters
    ----------
    cfg : Config
    out_dir : path-like
        Created if missing; existing files of the same names are replaced atomically.
    steps : sequence of (key, title, callable)
        Each callable takes ``(cfg, context)`` and returns a :class:`Section`.
    title : str
        Title of the report.
    intro : str
        Markdown shown under the provenance at the top.
    quiet : bool
        No progress output.
    provenance : Provenance or None
        Stamped on every file; None: the current command's, else that of ``cfg``.

    Returns
    -------
    ReproductionRun
    """
    prov = provenance or current() or from_config(cfg)
    check_output_folder(out_dir, "--out")   # before anything is computed
    progress = Progress(len(steps), label="report", unit="steps", enabled=not quiet)
    context: dict = {}
    sections: list[Section] = []
    failed: list[str] = []
    for key, step_title, fn in steps:
        progress.step = f"{step_title} ..."
        progress.update(0)
        t0 = time.perf_counter()
        try:
            section = fn(cfg, context)
            ok = True
        except Exception as exc:  # a failed analysis must not stop the others
            tb = traceback.extract_tb(exc.__traceback__)
            where = f" (at {Path(tb[-1].filename).name}:{tb[-1].lineno})" if tb else ""
            section = Section(key, step_title, error=f"{type(exc).__name__}: {exc}{where}")
            failed.append(key)
            ok = False
        sections.append(section)
        progress.step = ""
        progress.note(f"{progress.done + 1}/{len(steps)} {step_title}: {'ok' if ok else 'FAILED'} "
                      f"({time.perf_counter() - t0:.2f} s)")
        progress.update(1)
    results = {"configuration": cfg.name, "failed": failed, "schema_version": SCHEMA_VERSION,
               "provenance": prov.to_dict(),
               "sections": {s.key: {"title": s.title, "error": s.error, "numbers": s.numbers,
                                    "tables": {t.key: t.to_records() for t in s.tables}}
                            for s in sections}}
    with atomic_folder(out_dir, "--out") as out:   # the folder as a whole, or nothing of it
        files = _write_files(out, sections, results, title, _provenance_text(prov) + "\n" + intro, prov)
    elapsed = progress.close()
    if progress.enabled:
        progress.stream.write(f"done in {elapsed:.1f} s\n")
    return ReproductionRun(tuple(sections), tuple(files), tuple(failed), elapsed)
