"""The report of some paths: every source read and checked first (:func:`omnisim.report.sources.find_sources`), then
the page, then one atomic write. A bad path writes nothing."""

from __future__ import annotations

import platform
import sys
from collections.abc import Sequence
from datetime import UTC, datetime
from pathlib import Path

from omnisim.errors import ReportError
from omnisim.report.page import document, esc, table
from omnisim.report.sources import Campaign, Group, Run, Source, find_sources

REPORT_FILE = "report.html"


def read_sources(paths: Sequence[Path]) -> list[Source]:
    """Every source under ``paths``, checked (a ReportError names the first that is not)."""
    sources: list[Source] = []
    for path in paths:
        sources.extend(find_sources(Path(path)))
    return sources


def _runs(sources: Sequence[Source]) -> list[Run]:
    out: list[Run] = []
    for s in sources:
        if isinstance(s, Run):
            out.append(s)
        elif isinstance(s, Group):
            out.extend(s.runs)
    return out


def _generator() -> str:
    """Who made the report: omnisim, matplotlib, NumPy, Python, the OS and the CPU."""
    import matplotlib
    import numpy

    from omnisim import __version__

    cpu = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text(encoding="utf-8").splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    rows = [
        ["omnisim", __version__],
        ["matplotlib", matplotlib.__version__],
        ["numpy", numpy.__version__],
        ["python", sys.version.split()[0]],
        ["os", platform.platform()],
        ["cpu", cpu],
        ["written", datetime.now(UTC).strftime("%Y-%m-%d %H:%M UTC")],
    ]
    return "<h3>This report was written by</h3>" + table(["", "version"], rows)


def render(sources: Sequence[Source], here: Path) -> str:
    """The page of the sources; links relative to ``here`` (the folder the report goes to)."""
    from omnisim.report.run_section import comparison, overview, run_section

    runs = _runs(sources)
    campaigns = [s for s in sources if isinstance(s, Campaign)]
    title = "omnisim report: " + ", ".join([s.name for s in sources][:4]) + (" ..." if len(sources) > 4 else "")
    passed = sum(1 for r in runs if r.metrics.get("passed"))
    body = [f"<h1>{esc(title)}</h1>"]
    summary = []
    if runs:
        summary.append(f"{passed} of {len(runs)} runs met their expectations")
    if campaigns:
        summary.append(f"{len(campaigns)} campaign{'s' if len(campaigns) > 1 else ''}")
    body.append(f"<p>{esc('; '.join(summary))}.</p>")
    if runs:
        body.append("<h2>Runs</h2>" + overview(runs))
    for s in sources:
        if isinstance(s, Group):
            body.append(comparison(s))
    for s in sources:
        if isinstance(s, Run):
            body.append(run_section(s, here))
        elif isinstance(s, Group):
            body.extend(run_section(r, here) for r in s.runs)
        else:
            from omnisim.report.campaign_section import campaign_section  # the campaign schema: only when needed

            body.append(campaign_section(s, here))
    body.append(_generator())
    return document(title, "\n".join(body))


def write_sources(sources: Sequence[Source], out: Path) -> Path:
    """Write the report of ``sources`` to ``out`` (whole or not at all); returns ``out``."""
    from omnisim.atomic import atomic_write_text

    atomic_write_text(Path(out), render(sources, Path(out).resolve().parent))
    return Path(out)


def write_report(paths: Sequence[Path], out: Path) -> Path:
    """Read ``paths``, write their report to ``out`` (whole or not at all); returns ``out``.

    Raises:
        ReportError: a path holds no run, a half-written campaign or an incomplete run folder; matplotlib is missing.
    """
    from omnisim.report.figures import pyplot

    pyplot()  # matplotlib missing: the error before anything is read
    return write_sources(read_sources(paths), out)


def write_batch(out: Path, runs: Sequence[tuple[str, str | None]]) -> Path:
    """``OUT/report.html`` of the runs of one ``omnisim run --out OUT --report`` (not the older ones in OUT):
    ``runs`` are (name, controller folder or None); a run that ended in an error has no folder and is left out.

    Raises:
        ReportError: no run of the batch finished, or a run folder lacks its trace.
    """
    from omnisim.report.sources import read_run, read_run_or_fleet
    from omnisim.runs.output import METRICS_FILE

    sources: list[Source] = []
    groups: dict[str, Group] = {}
    for name, controller in dict.fromkeys(runs):
        folder = Path(out) / name if controller is None else Path(out) / name / controller
        if not (folder / METRICS_FILE).is_file():
            continue
        if controller is None:
            sources.append(read_run_or_fleet(folder))  # several vehicles: a group of its vehicles' runs
            continue
        run = read_run(folder, controller=controller)
        if name in groups:
            groups[name].runs.append(run)
        else:
            groups[name] = Group(Path(out) / name, [run])
            sources.append(groups[name])
    if not sources:
        raise ReportError(f"{out}: no run of this batch finished, so there is no report")
    return write_sources(sources, Path(out) / REPORT_FILE)
