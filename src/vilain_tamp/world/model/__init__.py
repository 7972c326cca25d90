"""The kitchen's MuJoCo model, composed in code from small parts (`MjSpec`): `kitchen` builds the
whole model from a scene (`build_model`, `KitchenModel`); `robots`, `locations`, `items`, `scenery`
and `geoms` add their parts; `names` is the one place body and geom names are made; `ref` holds a
model weakly. The names below are the package's public face, imported on first use, so that
reading a name (`names.slices_name`) does not load MuJoCo.
"""

from vilain_tamp import _lazy_exports

_EXPORTS = {
    **{name: ".kitchen" for name in ("KitchenModel", "MovableObject", "build_model", "compose_spec")},
    **{name: ".names" for name in ("slices_name", "wall_name")},
    **{name: ".items" for name in ("slices_shape", "slices_size")},
    **{name: ".scenery" for name in ("CAMERA_EYE", "CAMERA_FOVY", "CAMERA_NAME", "CAMERA_TARGET")},
}

__all__ = sorted(_EXPORTS)

__getattr__, __dir__ = _lazy_exports(__name__, _EXPORTS)
