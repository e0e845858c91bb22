"""The book's figures and players render with the fonts a reader has."""
from __future__ import annotations

import html
import re

from springgrasp.plotting.artists import offline_jshtml

#: The classes of the Font Awesome icons of matplotlib's ``to_jshtml`` player.
PLAYER_ICONS = ["fa fa-play fa-flip-horizontal", "fa fa-fast-backward", "fa fa-step-backward",
                "fa fa-fast-forward", "fa fa-step-forward", "fa fa-pause", "fa fa-minus", "fa fa-plus",
                "fa fa-play"]


def test_player_buttons_avoid_missing_media_glyphs() -> None:
    # U+2300-23FF (Miscellaneous Technical: the media symbols) render as empty boxes in
    # many fonts; every button is drawn with text, none of it from that block
    page = "".join(f'<button><i class="{cls}"></i></button>' for cls in PLAYER_ICONS)
    out = html.unescape(offline_jshtml(page))
    assert "<i " not in out
    labels = re.findall(r"<button>(.*?)</button>", out)
    assert len(labels) == len(PLAYER_ICONS) and all(labels)
    assert not [ch for ch in "".join(labels) if 0x2300 <= ord(ch) <= 0x23FF]
    assert len(set(labels)) == len(labels)  # every button tells itself apart
