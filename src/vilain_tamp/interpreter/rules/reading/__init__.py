"""The semantic reader of instructions (see reader.py for the stages and instructions.py for use).

Names are imported on first use, so the vocabulary (words.py) can be imported alone.
"""

from vilain_tamp import _lazy_exports

_EXPORTS = {"Reading": ".reader", "read": ".reader"}

__all__ = sorted(_EXPORTS)

__getattr__, __dir__ = _lazy_exports(__name__, _EXPORTS)
