"""The image as a model receives it: its size in pixels, read from the encoded bytes.

A Qwen answer's pixels refer to the image Qwen's processor made of the one sent
(`answers.boxes.qwen_input_size`), and the authors' prompting shows boxes in pixels of the image
the model sees; both need the sent image's size, which only its header holds (PIL reads the
header, not the pixels).
"""

from __future__ import annotations

import io

from vilain_tamp.errors import InputError


def image_size(data: bytes) -> tuple[int, int]:
    """(width, height) in pixels of an encoded image; InputError when it is not one."""
    from PIL import Image, UnidentifiedImageError

    try:
        with Image.open(io.BytesIO(data)) as image:
            width, height = image.size
    except (UnidentifiedImageError, OSError, ValueError) as error:
        raise InputError(f"the observation image cannot be read: {error}") from None
    return int(width), int(height)
