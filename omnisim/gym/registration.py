"""The entry points ``omnisim/OmniNav-v0`` and ``omnisim/OmniNavKinematic-v0`` are registered with: each
environment in the ``TimeLimit`` of its own episode.

A registered ``max_episode_steps`` is one number for every environment of the id, but the episode's length follows
the task: duration × control rate, 500 steps at the defaults (20 s at 25 Hz), 2500 for paper simulation 4 (25 s at
100 Hz), 1000 with ``control_rate=50``. So ``import omnisim`` registers both ids without a fixed limit and
:func:`create` and :func:`create_kinematic` wrap each environment in ``TimeLimit(env, env.max_steps)`` themselves
(Gymnasium 1.x accepts wrappers added by an entry point). ``env.spec.max_episode_steps`` is then that environment's
own limit, the same for both ids given the same task and rate, and ``gymnasium.make(..., scenario=...,
control_rate=...)`` truncates where the environment does (it also truncates itself, so that
``max_episode_steps=-1`` or a larger limit given to ``gymnasium.make`` does not lengthen it). The kinematic id's
vector entry point (:class:`~omnisim.gym.kinematic_env.OmniNavKinematicVectorEnv`) truncates each of its
environments at the same limit itself.
"""

from __future__ import annotations

from typing import Any

from gymnasium.wrappers import TimeLimit

from omnisim.gym.env import OmniNavEnv
from omnisim.gym.kinematic_env import OmniNavKinematicEnv


def create(**kwargs: Any) -> TimeLimit:
    """``OmniNavEnv(**kwargs)`` in a ``TimeLimit`` of its ``max_steps`` (duration × control rate)."""
    env = OmniNavEnv(**kwargs)
    return TimeLimit(env, env.max_steps)


def create_kinematic(**kwargs: Any) -> TimeLimit:
    """``OmniNavKinematicEnv(**kwargs)`` in a ``TimeLimit`` of its ``max_steps`` (duration × control rate)."""
    env = OmniNavKinematicEnv(**kwargs)
    return TimeLimit(env, env.max_steps)


#: ``gymnasium.make`` reads the creator's render modes from here (its "human" fallback needs them).
create.metadata = OmniNavEnv.metadata  # type: ignore[attr-defined]
create_kinematic.metadata = OmniNavKinematicEnv.metadata  # type: ignore[attr-defined]

__all__ = ["create", "create_kinematic"]
