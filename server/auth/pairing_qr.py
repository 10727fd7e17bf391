"""The pairing address as a QR code (an SVG made here, no service on the internet involved)."""

from __future__ import annotations

import io

import segno

# Each module 5 px: about 225 px for a pairing address (a version 5 code), which a tablet's
# camera reads from a laptop screen at arm's length.
SCALE = 5


def qr_svg(text: str, *, title: str) -> bytes:
    """A QR code of ``text`` as a standalone SVG document.

    Args:
        text: what the code holds (the pairing address: a secret, never logged here).
        title: the SVG's own title (not ``text``: the image may be described aloud).

    Returns:
        The SVG, UTF-8, black on white with the standard 4-module quiet zone.
    """
    # make_qr, not make: segno's make picks a Micro QR for short texts, which tablets'
    # readers mostly do not read. Level M survives a smudged or glaring screen.
    code = segno.make_qr(text, error="m")
    out = io.BytesIO()
    code.save(
        out,
        kind="svg",
        scale=SCALE,
        border=4,
        xmldecl=False,
        title=title,
        dark="#000",
        light="#fff",
    )
    return out.getvalue()
