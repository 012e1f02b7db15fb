"""One run's calls of a controller: the inputs built, the commands checked and clipped, what it reports kept.

:class:`ControllerDriver` stands between a loop (the physics loop, the sampled-and-held twin) and a controller of the
interface (:mod:`omnisim.core.controller`). At each control instant it builds the
:class:`~omnisim.core.controller.ControlInput`, calls the controller, checks the command (shape (n_wheels,),
finite: otherwise a :class:`~omnisim.core.controller.ControllerFailure` naming the controller and the time), clips
it to ±u_max and counts the instants it had to, and keeps the controller's ``diagnostics``, ``path`` and
``subgoal`` as columns for the trace. For the trace's law columns (s, V_c, U, N', ν) it returns the law's own
:class:`~omnisim.core.control.ControlOutput` for the built-in velocity laws, else law (11)'s at the measured pose
(``yardstick``, the scenario's λ and penalty): the same Lyapunov function for every controller.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from omnisim.core.control import ControlOutput, LyapunovController
from omnisim.core.controller import ControlInput, ControllerFailure, check_command, read_diagnostics, readonly
from omnisim.core.laws import PoseLaw
from omnisim.core.motion import ObstacleTrack
from omnisim.core.obstacles import Circle, Constraints
from omnisim.core.scan import Scan

#: The prefix of the trace's diagnostics columns (``extra``).
DIAGNOSTICS_PREFIX = "diag."


class ControllerDriver:
    """Calls ``controller`` at the control instants ``times`` [s] of one run.

    Args:
        controller: a controller of the interface (a fresh instance for this run).
        label: its name in messages (the spec it was loaded from).
        n_wheels: the length of a command. u_max: the actuators' bound [m/s]; commands beyond it are clipped.
        times: the control instants (T,) [s]. obstacles: the declared circles, handed to the controller; or their
            :class:`~omnisim.core.motion.ObstacleTrack`, whose moving obstacles it gets where they are at each
            instant, with their velocity.
        yardstick: law (11) of the scenario, for the trace's law columns of a controller without its own.

    Attributes:
        clipped: the number of instants at which some |u_i| exceeded u_max (and was clipped).
        paths: ``{"t": [s], "points": [[x, y], ...]}`` each time the controller's ``path`` changed.
    """

    def __init__(
        self,
        controller: Any,
        label: str,
        n_wheels: int,
        u_max: float,
        times: np.ndarray,
        obstacles: tuple[Circle, ...] | ObstacleTrack,
        yardstick: LyapunovController,
    ) -> None:
        self.controller = controller
        self.label = label
        self.n_wheels = n_wheels
        self.u_max = float(u_max)
        self.times = times
        track = obstacles if isinstance(obstacles, ObstacleTrack) else None
        self.obstacles = track.circles if track is not None else tuple(obstacles)
        self._track = track if track is not None and track.moving else None  # None: the same circles every instant
        self.yardstick = yardstick
        # the built-in velocity laws: bounded and finite by construction, with their own law columns
        self._own = isinstance(controller, PoseLaw)
        self._plans = hasattr(controller, "path") or hasattr(controller, "subgoal")  # global-local, or a user's
        self.clipped = 0
        self.paths: list[dict[str, Any]] = []
        self._last_path: Any = None
        self._subgoal: np.ndarray | None = None
        self._diag: dict[str, np.ndarray] = {}

    @property
    def trusted(self) -> bool:
        """Whether the controller is a built-in velocity law (bounded and finite by construction: its commands are
        neither checked nor clipped, and its own law columns are logged)."""
        return self._own

    def command(
        self,
        k: int,
        q: np.ndarray,
        qdot: np.ndarray,
        constraints: Constraints | None,
        scan: Scan | None = None,
        others: tuple[Circle, ...] = (),
    ) -> tuple[np.ndarray, ControlOutput]:
        """The command for instant k (held until k + 1) at the measured pose q and rate q̇ (fresh arrays, made
        read-only), the constraints and the latest scan (None without a range scanner), and the law columns'
        output. ``others``: circles handed to the controller after the obstacles (the other vehicles of a fleet,
        :mod:`omnisim.core.fleet`).

        Raises:
            ControllerFailure: the controller raised, or returned a wrong shape or a non-finite command.
        """
        t = float(self.times[k])
        ctrl = self.controller
        circles = self.obstacles if self._track is None else self._track.circles_at(t)
        if others:
            circles = (*circles, *others)
        if self._own:  # the built-in laws do not write to their inputs
            u = ctrl(ControlInput(t, q, qdot, constraints, circles, scan))
            out = ctrl.output
        else:
            obs = ControlInput(t, readonly(q), readonly(qdot), constraints, circles, scan)
            try:
                raw = ctrl(obs)
            except Exception as exc:  # the controller's own bug: the run fails, naming it
                raise ControllerFailure(
                    f"controller {self.label} at t = {t:.3f} s: raised {type(exc).__name__}: {exc}"
                ) from exc
            u = check_command(raw, self.n_wheels, self.label, t)
            if float(np.max(np.abs(u))) > self.u_max:
                self.clipped += 1
                u = np.clip(u, -self.u_max, self.u_max)
            diag = read_diagnostics(ctrl, self.label, t)
            if diag:
                self._keep(k, diag)
            out = self.yardstick(q, t, constraints)
        if self._plans:
            self._keep_plan(k, t)
        return u, out

    def _keep(self, k: int, diag: dict[str, float]) -> None:
        cols = self._diag
        for name, value in diag.items():
            col = cols.get(name)
            if col is None:
                col = cols[name] = np.full(self.times.shape[0], math.nan)
            col[k] = value

    def _keep_plan(self, k: int, t: float) -> None:
        ctrl = self.controller
        path = getattr(ctrl, "path", None)
        if path is not None and path is not self._last_path:
            pts = np.asarray(path, dtype=float).reshape(-1, 2)
            self.paths.append({"t": t, "points": pts.tolist()})
            self._last_path = path
        sub = getattr(ctrl, "subgoal", None)
        if sub is not None:
            if self._subgoal is None:
                self._subgoal = np.full((self.times.shape[0], 3), math.nan)
            arr = np.asarray(sub, dtype=float).reshape(-1)[:3]
            self._subgoal[k, : arr.shape[0]] = arr

    def columns(self, n: int) -> dict[str, np.ndarray]:
        """The trace's extra columns of the first n instants: ``diag.<name>`` and ``subgoal`` (T, 3)."""
        out = {DIAGNOSTICS_PREFIX + name: col[:n] for name, col in self._diag.items()}
        if self._subgoal is not None:
            out["subgoal"] = self._subgoal[:n]
        return out

    def info(self) -> dict[str, object]:
        """The trace's facts: the controller's label, the clipped instants and the paths (if any)."""
        out: dict[str, object] = {"controller": self.label, "clipped_commands": self.clipped}
        if self.paths:
            out["paths"] = self.paths
        seen = getattr(self.controller, "seen_log", None)
        if seen:
            out["seen_circles"] = list(seen)  # circles a controller fitted to its scans (the global-local law)
        return out
