"""``omnisim check-model omni3|omni4|PATH [--json] [-q] [--tolerance 0.03]``: the open-loop fidelity check.

Prints a table of commanded versus measured body twists (or, with ``--json``, only a JSON document on stdout).
Exit 0 when every motion is within the tolerance, 1 when one is not, 2 on a bad model or argument (via
:mod:`omnisim.cli`): a path that is not a regular file (a FIFO is never opened), a non-finite or out-of-range
number, a timestep below 10 µs or more than :data:`MAX_STEPS` physics steps per motion.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

from omnisim.commands.printing import emit_json, say
from omnisim.errors import OmnisimError
from omnisim.physics.fidelity import DEFAULT_DURATION, DEFAULT_SETTLE, DEFAULT_TOLERANCE, check_model
from omnisim.physics.model import BUILTIN_MODELS

#: The shortest --timestep [s], and the most physics steps (settle + duration) / timestep of one motion.
MIN_TIMESTEP = 1e-5
MAX_STEPS = 1_000_000


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "model", help="omni3, omni4, robot_soccer_kit, mecanum4, summit_xls or a path to a vehicle MJCF file"
    )
    parser.add_argument(
        "--tolerance", type=float, default=DEFAULT_TOLERANCE, help="largest relative error (and direction [rad])"
    )
    parser.add_argument("--settle", type=float, default=DEFAULT_SETTLE, help="transient before measuring [s]")
    parser.add_argument("--duration", type=float, default=DEFAULT_DURATION, help="measurement window [s]")
    parser.add_argument("--timestep", type=float, default=0.002, help="physics step [s]")
    parser.add_argument(
        "--wheel-radius",
        type=float,
        default=None,
        help="rolling radius the commands assume [m] (default: the model's own; a wrong one must fail)",
    )


def check_arguments(args: argparse.Namespace) -> None:
    """Refuse, before any work, a model path that is not a regular file and nonsense numbers.

    Raises:
        OmnisimError: naming the argument and its value.
    """
    if args.model not in BUILTIN_MODELS:
        path = Path(args.model).expanduser()
        if path.exists() and not path.is_file() and not path.is_dir():
            raise OmnisimError(f"model {args.model!r}: not a regular file (a FIFO, a socket or a device)")
    for flag, value in (
        ("--tolerance", args.tolerance),
        ("--settle", args.settle),
        ("--duration", args.duration),
        ("--timestep", args.timestep),
        ("--wheel-radius", args.wheel_radius),
    ):
        if value is not None and not math.isfinite(value):
            raise OmnisimError(f"{flag}: must be a finite number, got {value}")
    if args.timestep < MIN_TIMESTEP:
        raise OmnisimError(f"--timestep: at least {MIN_TIMESTEP:g} s, got {args.timestep:g}")
    steps = (max(0.0, args.settle) + max(0.0, args.duration)) / args.timestep
    if steps > MAX_STEPS:
        raise OmnisimError(
            f"--timestep: {args.timestep:g} s over --settle {args.settle:g} s + --duration {args.duration:g} s is "
            f"{steps:.3g} physics steps per motion, more than {MAX_STEPS:.3g}"
        )


def run(args: argparse.Namespace) -> int:
    check_arguments(args)
    report = check_model(
        args.model,
        tolerance=args.tolerance,
        settle=args.settle,
        duration=args.duration,
        timestep=args.timestep,
        wheel_radius=args.wheel_radius,
    )
    emit_json(args, report.to_dict())
    say(args, report.table())
    return 0 if report.passed else 1
