"""Scene files: what stands where in the dual-arm kitchen, read strictly from JSON.

A scene names the robots (base poses), fixtures (the table, obstacles), locations (tray,
cutting board, knife holder, plates, bowls: places where things can stand) and items (foods and
tools, each standing on one location). Everything downstream (the MuJoCo model, the initial
world state, the rendered observation, the grounding of PDDL objects) is derived from it.

Scene files are untrusted input: unknown fields, wrong types, impossible sizes, duplicate
names, items that float or stand on nothing are rejected with a `SceneError` naming the JSON
path of the field, what was wrong and what was expected. Nothing is ever evaluated.

Conventions (metres, radians, world frame: z up, table top z = 0.77):
- `size` is always the full extent of the object's bounding box along its own x, y, z.
  Cylinders and capsules take their axis along the one extent that differs from the other two
  (which are the diameter); with three equal extents the axis is z. Spheres need three equal
  extents. Box and ellipsoid take any three.
- item `pose.xyz` is the centre of that bounding box, `pose.yaw` a rotation about world z.
- a location is axis aligned: `centre` [x, y], `size` [x extent, y extent, height]; plates and
  bowls are round (x extent = y extent = diameter). It stands on a fixture (`on`, default "table").

The ideas live in their own modules and are re-exported here, so `vilain_tamp.world.scene`
stays the one name to import: `types` (the records and their vocabulary), `defaults` (what a
file may leave out), `fields` and `checks` (field and physics checks), `geometry`, `home`,
`reader` (`parse`), `io` (`load`, `save`, `to_dict`, `dumps`), `examples` (the shipped example
scenes).

The names are imported on first use, so reading one module of the package (`examples`, say)
does not load the others.
"""

from vilain_tamp import _lazy_exports

_EXPORTS = {
    **{name: ".defaults" for name in ("default_robots", "default_table",)},
    **{name: ".examples" for name in ("example_scene_path", "list_example_scenes", "resolve_scene",)},
    **{name: ".io" for name in ("dumps", "load", "save", "to_dict",)},
    **{name: ".reader" for name in ("parse",)},
    **{name: ".types" for name in ("BOWL_FLOOR", "BOWL_FLOOR_FRACTION", "BOWL_WALL", "FIXTURE_KINDS", "FORMAT_VERSION", "Fixture", "ITEM_KINDS", "ITEM_SHAPES", "Item", "LOCATION_KINDS", "Location", "Part", "Pose", "ROBOT_MODELS", "Robot", "Scene", "SceneError", "TRAY_FLOOR", "TRAY_WALL",)},
}

__all__ = sorted(_EXPORTS)

__getattr__, __dir__ = _lazy_exports(__name__, _EXPORTS)
