"""The HTML of a run: its verdict with the expectations, the paper's figures, the metrics table, an ensemble's
spread, the scenario as run and the provenance; a comparison table of several controllers; the overview table."""

from __future__ import annotations

import os
import re
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from omnisim.report.ensemble_figures import ensemble_figures
from omnisim.report.page import esc, figures, num, table, verdict
from omnisim.report.run_figures import fleet_trajectory, run_figures
from omnisim.report.sources import Group, Run

#: The rows of the metrics table: a mode block's keys, in the contract's order, with their units.
MODE_KEYS = (
    ("reached_goal", ""),
    ("time_to_goal", "[s]"),
    ("final_error", "[m, m, rad]"),
    ("max_abs_u", "[m/s]"),
    ("u_max", "[m/s]"),
    ("min_clearance", "[m]"),
    ("collided", ""),
    ("max_active_constraints", ""),
    ("constraints_ever_active", ""),
    ("lyapunov_monotone", ""),
    ("control_sign_changes", ""),
    ("singular_time", "[s]"),
    ("clipped_commands", ""),
    ("steps", ""),
    ("sim_time", "[s]"),
)
ENSEMBLE_FIGURES = ("time_to_goal", "min_clearance", "max_position_error")


def anchor(run: Run) -> str:
    """The section's id."""
    return "run-" + re.sub(r"[^A-Za-z0-9_-]+", "-", run.title).strip("-")


def link(target: Path, here: Path) -> str:
    """A relative link from the report's folder to ``target``."""
    return os.path.relpath(target, here).replace(os.sep, "/")


def _row(run: Run) -> dict[str, Any]:
    m = run.metrics
    blocks = [b for b in (m.get("physics"), m.get("kinematic")) if b]
    clear = [b["min_clearance"] for b in blocks if b.get("min_clearance") is not None]
    return {
        "t_phys": (m.get("physics") or {}).get("time_to_goal"),
        "t_twin": (m.get("kinematic") or {}).get("time_to_goal"),
        "clear": min(clear) if clear else None,
        "u": max((b["max_abs_u"] for b in blocks), default=None),
        "track": (m.get("tracking") or {}).get("max_position_error"),
        "wall": m.get("wall_time"),
    }


def overview(runs: Sequence[Run]) -> str:
    """Every run in one table, each linked to its section."""
    rows = []
    for run in runs:
        r = _row(run)
        cells = [
            f'<a href="#{anchor(run)}">{esc(run.title)}</a>',
            verdict(run.metrics["passed"], run.metrics.get("error")),
        ]
        cells += [esc(num(r[k], ".3g")) for k in ("t_phys", "t_twin", "clear", "u", "track", "wall")]
        cells.append("yes" if run.metrics.get("ensemble") else "")
        rows.append(cells)
    head = ["run", "result", "t_goal physics [s]", "t_goal twin [s]", "min clearance [m]", "max |u| [m/s]"]
    head += ["max tracking error [m]", "wall [s]", "ensemble"]
    return table(head, rows, raw=True)


def comparison(group: Group) -> str:
    """One row per controller of a scenario."""
    rows = []
    for run in group.runs:
        r = _row(run)
        cells = [f'<a href="#{anchor(run)}">{esc(run.controller)}</a>', esc(run.metrics.get("controller", ""))]
        cells.append(verdict(run.metrics["passed"], run.metrics.get("error")))
        cells += [esc(num(r[k], ".3g")) for k in ("t_phys", "t_twin", "clear", "u", "track", "wall")]
        rows.append(cells)
    head = [
        group.kind,
        "controller" if group.kind == "vehicle" else "spec",
        "result",
        "t_goal physics [s]",
        "t_goal twin [s]",
        "min clearance [m]",
    ]
    head += ["max |u| [m/s]", "max tracking error [m]", "wall [s]"]
    html = f"<h3>{esc(group.name)}: the {group.kind}s compared</h3>" + table(head, rows, raw=True)
    if group.kind == "vehicle":  # several vehicles on one floor: all of them in one figure
        html += figures([fleet_trajectory(group.runs, group.name)])
    return html


def _expectations(m: dict[str, Any]) -> str:
    rows = [
        [esc(k), esc(num(v.get("expected"))), verdict(v.get("met"))]
        for k, v in m.get("expectations", {}).items()
        if isinstance(v, dict)
    ]
    return table(["expectation", "expected", "met"], rows, raw=True)


def _metrics(m: dict[str, Any]) -> str:
    phys, kin = m.get("physics"), m.get("kinematic")
    rows = [
        [
            f"{key} {unit}".strip(),
            num((phys or {}).get(key)) if phys else "-",
            num((kin or {}).get(key)) if kin else "-",
        ]
        for key, unit in MODE_KEYS
        if (phys and key in phys) or (kin and key in kin)
    ]
    text = "<h4>Metrics</h4>" + table(["figure", "physics", "twin"], rows)
    if m.get("tracking"):
        text += table(["tracking", "value"], [[k, v] for k, v in m["tracking"].items()])
    facts = [[k, m[k]] for k in ("vehicle", "controller", "loop", "reference", "penalty_c", "wall_time") if k in m]
    text += table(["run", "value"], facts)
    if isinstance(m.get("optimal"), dict):
        opt = m["optimal"]
        text += table(["time-optimal bound", "value"], [[k, v] for k, v in opt.items() if not isinstance(v, dict)])
    return text


def _flat(doc: dict[str, Any], prefix: str = "") -> list[tuple[str, Any]]:
    out: list[tuple[str, Any]] = []
    for k, v in doc.items():
        if isinstance(v, dict):
            out += _flat(v, f"{prefix}{k}.")
        else:
            out.append((f"{prefix}{k}", v))
    return out


def _provenance(m: dict[str, Any]) -> str:
    prov = m.get("provenance")
    if not isinstance(prov, dict):
        return '<p class="muted">Provenance: not recorded in this metrics.json (an omnisim before provenance).</p>'
    return "<h4>Provenance</h4>" + table(["key", "value"], _flat(prov))


def _ensemble(run: Run) -> str:
    ens = run.metrics.get("ensemble")
    if not isinstance(ens, dict):
        return ""
    parts = [f"<h4>Ensemble: {esc(num(ens.get('runs')))} runs</h4>"]
    facts = []
    if isinstance(ens.get("perturbation"), dict):
        facts.append("perturbation " + ", ".join(f"{k} {num(v)}" for k, v in ens["perturbation"].items()))
    if "members_passed" in ens:
        facts.append(f"{num(ens['members_passed'])} members passed")
    if "sensitive_fraction" in ens:
        facts.append(f"sensitive when the [p05, p95] spread exceeds {num(ens['sensitive_fraction'])} of the median")
    if facts:
        parts.append(f"<p>{esc('; '.join(facts))}.</p>")
    rows = []
    for mode in ("physics", "kinematic"):
        block = ens.get(mode)
        if not isinstance(block, dict):
            continue
        ci = block.get("success_ci") or [None, None]
        cells = [esc(mode), esc(f"{num(block.get('success_rate'), '.0%')} [{num(ci[0], '.0%')}, {num(ci[1], '.0%')}]")]
        for key in ENSEMBLE_FIGURES:
            s = block.get(key) or {}
            cells.append(esc(f"{num(s.get('median'))} [{num(s.get('p05'))}, {num(s.get('p95'))}]"))
        sensitive, which = block.get("sensitive"), block.get("sensitive_figures") or []
        flag = '<span class="warn">sensitive</span>' + (f" ({esc(', '.join(map(str, which)))})" if which else "")
        cells.append(flag if sensitive else esc(num(sensitive)))
        rows.append(cells)
    head = ["mode", "success [95 % CI]", "time to goal [s]", "min clearance [m]", "max position error [m]", "sensitive"]
    parts.append(table(head, rows, raw=True))
    parts.append('<p class="muted">Figures as median [p05, p95] over the members.</p>')
    spread = ensemble_figures(run)
    if spread:
        parts.append(figures(spread, "ensemble"))
    elif run.metrics.get("ensemble"):
        parts.append('<p class="muted">No member run folder with a trace.npz below this run: no spread drawn.</p>')
    return "".join(parts)


def run_section(run: Run, here: Path, level: int = 2) -> str:
    """The section of one run; links relative to ``here`` (the report's folder)."""
    m = run.metrics
    h = f"h{level}"
    files = [f'<a href="{esc(link(run.folder / "metrics.json", here))}">metrics.json</a>']
    if run.recording is not None:
        files.append(f'<a href="{esc(link(run.recording, here))}">recording.rrd</a> (omnisim view)')
    parts = [
        f'<section class="run" id="{anchor(run)}"><{h}>{esc(run.title)} {verdict(m["passed"], m.get("error"))}</{h}>',
        f'<p class="muted">{esc(run.folder)} · {" · ".join(files)} · mode {esc(run.meta.get("mode", "?"))}</p>',
    ]
    if m.get("error"):
        parts.append(f'<p class="fail">{esc(m["error"])}</p>')
    parts.append(_expectations(m))
    parts.append(figures(run_figures(run)))
    parts.append(_ensemble(run))
    parts.append(_metrics(m))
    parts.append(_provenance(m))
    parts.append(
        f"<details open><summary>Scenario as run</summary><pre>{esc(run.meta.get('scenario', ''))}</pre></details>"
    )
    parts.append("</section>")
    return "\n".join(parts)
