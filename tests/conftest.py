"""Shared fixtures: seeded generators and the paper's platforms (unit wheel radius, as in the paper)."""

from __future__ import annotations

import signal

import numpy as np
import pytest

from omnisim.core.vehicle import VehicleGeometry

# A suite started in the background of a non-interactive shell (`sh -c '... &'`) inherits SIGINT ignored, and so
# would every omnisim process it starts: the Ctrl-C tests would find their runs deaf to SIGINT. A Python handler in
# this process is reset to the default at exec, so the children start with Ctrl-C live, as from a terminal.
if signal.getsignal(signal.SIGINT) is signal.SIG_IGN:
    signal.signal(signal.SIGINT, signal.default_int_handler)


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(20091)


@pytest.fixture
def omni3() -> VehicleGeometry:
    return VehicleGeometry.regular(3, d=1.0, wheel_radius=1.0, name="paper3")


@pytest.fixture
def omni4() -> VehicleGeometry:
    return VehicleGeometry.regular(4, d=1.0, wheel_radius=1.0, name="paper4")
