"""What a browser-camera frame may be: read by the web side before a frame reaches the source,
and by the source itself."""

from __future__ import annotations

MAX_JPEG_BYTES = 2 * 1024 * 1024
"""The largest browser-camera frame accepted, encoded (a 1080p JPEG is well under 1 MiB)."""
MAX_FRAME_SIDE = 1920
MAX_FRAME_PIXELS = 1920 * 1080
