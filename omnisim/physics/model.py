"""Platform model files: find an MJCF file, parse it into the scene template, compile it.

A platform is named ``omni3``, ``omni4``, ``robot_soccer_kit``, ``mecanum4`` or ``summit_xls`` (the files in
``models/``) or given as a path to any vehicle-only MJCF file (read as its author wrote it:
:mod:`omnisim.physics.adapter`). The vehicle
is always compiled inside the scene template ``models/scene.xml`` (floor, light, sky), whose ``<include>`` is
pointed at the chosen vehicle file, so that every model runs in the same world.

The compiled model must have the named elements of :mod:`omnisim.physics.elements`.
The kinematic parameters are read back from the compiled model by :mod:`omnisim.physics.geometry`.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import mujoco

from omnisim.errors import ModelError, ModelNotFoundError
from omnisim.package_data import data_dir
from omnisim.physics.adapter import Adaptation, adapt_spec
from omnisim.physics.elements import validate_model

#: The folder of the built-in models (``omni3.xml``, ``omni4.xml``, ``scene.xml``): ``models/`` of the repository,
#: carried by the wheel as package data (see :mod:`omnisim.package_data`).
MODELS_DIR = data_dir("models")
#: Built-in platform names and their vehicle files: omnisim's two, then the shipped models of their own folders
#: (external models read as their authors wrote them, and a generated mecanum platform; ``models/README.md``).
BUILTIN_MODELS = {
    "omni3": "omni3.xml",
    "omni4": "omni4.xml",
    "robot_soccer_kit": "robot_soccer_kit/robot_soccer_kit.xml",
    "mecanum4": "mecanum4/mecanum4.xml",
    "summit_xls": "summit_xls/summit_xls.xml",
}
#: The scene template every vehicle is compiled in, and the scenes for viewing each built-in platform.
SCENE_TEMPLATE = "scene.xml"
VIEW_SCENES = {"omni3": "scene.xml", "omni4": "scene_omni4.xml"}

#: contype/conaffinity bits (a geom's contype is what it is, its conaffinity what it touches).
BIT_FLOOR, BIT_ROLLER, BIT_CHASSIS, BIT_OBSTACLE = 1, 2, 4, 8


@dataclass(frozen=True)
class ModelPaths:
    """Where a platform model lives.

    Attributes:
        name: ``omni3``, ``omni4`` or the file's stem.
        vehicle: the vehicle-only MJCF file.
        scene_template: the scene file whose ``<include>`` is pointed at ``vehicle`` to compile the platform.
        view_scene: a ready scene file to open in a viewer (built-in models only, else None).
    """

    name: str
    vehicle: Path
    scene_template: Path
    view_scene: Path | None = None

    def __post_init__(self) -> None:
        if not self.vehicle.is_absolute():
            raise ModelError(f"model {self.name}: the vehicle path must be absolute, got {self.vehicle}")

    @property
    def label(self) -> str:
        """The model's name and file, for messages."""
        return f"{self.name} ({self.vehicle})"

    def scene_xml(self) -> str:
        """The scene template's XML with its (single) ``<include>`` pointed at this vehicle file."""
        try:
            root = ET.fromstring(self.scene_template.read_text())
        except (OSError, ET.ParseError) as exc:
            raise ModelError(f"scene template {self.scene_template}: cannot be read: {exc}") from exc
        includes = root.findall("include")
        if len(includes) != 1:
            raise ModelError(
                f"scene template {self.scene_template}: needs exactly one <include>, found {len(includes)}"
            )
        includes[0].set("file", str(self.vehicle))
        return ET.tostring(root, encoding="unicode")


def resolve_model(model: str | Path) -> ModelPaths:
    """The paths of a platform: ``"omni3"``, ``"omni4"`` or a path to an MJCF vehicle file.

    Raises:
        ModelNotFoundError: the name is not built in and no such file exists (the message names both).
    """
    text = str(model)
    if text in BUILTIN_MODELS:
        vehicle = MODELS_DIR / BUILTIN_MODELS[text]
        if not vehicle.is_file():
            raise ModelNotFoundError(f"model {text}: the built-in model file {vehicle} is missing")
        view = VIEW_SCENES.get(text)
        return ModelPaths(text, vehicle, MODELS_DIR / SCENE_TEMPLATE, None if view is None else MODELS_DIR / view)
    path = Path(text).expanduser()
    if not path.is_file():
        what = "is a directory, not an MJCF file" if path.is_dir() else "no such file"
        raise ModelNotFoundError(
            f"model {text!r}: not a built-in model ({', '.join(BUILTIN_MODELS)}) and {path.resolve()}: {what}"
        )
    return ModelPaths(path.stem, path.resolve(), MODELS_DIR / SCENE_TEMPLATE)


def load_spec(paths: ModelPaths) -> mujoco.MjSpec:
    """The scene spec of a platform (vehicle included), not compiled, adapted (:func:`load_adapted_spec`)."""
    return load_adapted_spec(paths)[0]


def load_adapted_spec(paths: ModelPaths) -> tuple[mujoco.MjSpec, Adaptation]:
    """The scene spec of a platform (vehicle included), not compiled, and what was adapted in it so that omnisim
    reads the model as its author wrote it (:func:`omnisim.physics.adapter.adapt_spec`).

    The vehicle file is parsed on its own first, so that an XML error names that file and line. Asset files of the
    vehicle (meshes, textures, height fields, skins) are resolved as MuJoCo resolves them for the vehicle file alone,
    its ``meshdir`` and ``texturedir`` included (an ``<include>`` would resolve them next to the file, without).
    """
    try:
        alone = mujoco.MjSpec.from_file(str(paths.vehicle))
    except ValueError as exc:
        raise ModelError(f"model {paths.name} ({paths.vehicle}): {_one_line(exc)}") from exc
    try:
        spec = mujoco.MjSpec.from_string(paths.scene_xml())
    except ValueError as exc:
        raise ModelError(f"model {paths.name} ({paths.vehicle}) in {paths.scene_template}: {_one_line(exc)}") from exc
    spec.modelfiledir = str(paths.vehicle.parent)
    base = paths.vehicle.parent
    for kind, folder in (
        ("meshes", alone.meshdir),
        ("hfields", alone.meshdir),
        ("skins", alone.meshdir),
        ("textures", alone.texturedir),
    ):
        files = {a.name: a.file for a in getattr(alone, kind) if a.file}
        for asset in getattr(spec, kind):
            if asset.name in files and not Path(files[asset.name]).is_absolute():
                asset.file = str(base / folder / files[asset.name])
    return spec, adapt_spec(spec, f"{paths.name} ({paths.vehicle})")


def compile_spec(spec: mujoco.MjSpec, paths: ModelPaths) -> mujoco.MjModel:
    """Compile a scene spec; a MuJoCo compile error becomes a :class:`ModelError` naming the model file."""
    try:
        return spec.compile()
    except ValueError as exc:
        raise ModelError(f"model {paths.name} ({paths.vehicle}): does not compile: {_one_line(exc)}") from exc


def load_model(model: str | Path) -> tuple[ModelPaths, mujoco.MjModel]:
    """Resolve, compile (in the scene template) and validate a platform; returns its paths and compiled model."""
    paths = resolve_model(model)
    compiled = compile_spec(load_spec(paths), paths)  # adapted: omnisim's names given where missing
    validate_model(compiled, paths.label)
    return paths, compiled


def _one_line(exc: BaseException) -> str:
    return " ".join(str(exc).split())
