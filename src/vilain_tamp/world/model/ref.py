"""A renderer's hold on its model: weak, so a cache keyed by the model can let both go.

Renderers are cached per model in a `weakref.WeakKeyDictionary` (set-up costs a tenth of a
second). An entry goes when its key dies, which it never does while the value holds the key:
each renderer's GL buffers and scene then stayed for the life of the process (measured: about
200 MB per perceived episode, out of memory after a few hundred in one process).
"""

from __future__ import annotations

import weakref

from vilain_tamp.world.model.kitchen import KitchenModel

__all__ = ["HoldsModelWeakly"]


class HoldsModelWeakly:
    """Base of objects cached per KitchenModel: `model` is the live model (ReferenceError once gone)."""

    def _hold_model(self, model: KitchenModel) -> None:
        self._model_ref = weakref.ref(model)

    @property
    def model(self) -> KitchenModel:
        model = self._model_ref()
        if model is None:
            raise ReferenceError("the KitchenModel this object was made for is gone")
        return model
