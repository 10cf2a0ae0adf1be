"""The explored map as a ROS map_server pair (trinary PGM + YAML), as bytes and text."""

from __future__ import annotations

import numpy as np

from topocli.explore.occupancy import FREE, OBSTACLE

#: map_server trinary pixel values: free white, occupied black, unknown grey.
PIXEL = {FREE: 254, OBSTACLE: 0}
UNKNOWN_PIXEL = 205


def pgm_bytes(state: np.ndarray) -> bytes:
    """Binary PGM (P5) of a state map; image row 0 is the map's top row."""
    img = np.full(state.shape, UNKNOWN_PIXEL, dtype=np.uint8)
    img[state == FREE] = PIXEL[FREE]
    img[state == OBSTACLE] = PIXEL[OBSTACLE]
    img = img[::-1]
    h, w = img.shape
    return f"P5\n{w} {h}\n255\n".encode("ascii") + img.tobytes()


def map_yaml(image: str, resolution: float, origin: tuple[float, float]) -> str:
    """The map_server YAML naming ``image``."""
    return (f"image: {image}\nresolution: {resolution:g}\norigin: [{origin[0]:g}, {origin[1]:g}, 0.0]\n"
            "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n")
