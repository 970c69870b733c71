"""browser.screenshot (the docs' preview figure): a page of one known colour, photographed at
the window size asked for, reads back as that colour at that size."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import OpenImageIO as oiio

from shgen.toolchain import browser


def test_a_screenshot_is_the_page_at_the_size_asked(tmp_path: Path) -> None:
    page = tmp_path / "page.html"
    page.write_text(
        "<!doctype html><html><body style='margin:0;background:rgb(200,40,90)'>"
        "<script>window.ready = true;</script></body></html>"
    )
    browser.open_page(page, "window.ready")
    window = browser._driver().get_window_size()  # given back for the tests after this one
    heights = []
    for width, height in ((320, 400), (417, 437)):
        shot = tmp_path / f"shot-{width}.png"
        browser.screenshot(shot, width, height)
        image = oiio.ImageBuf(str(shot))
        assert image.spec().width == width
        heights.append(image.spec().height)
        pixels = image.get_pixels(oiio.UINT8)[..., :3].reshape(-1, 3)
        assert np.all(pixels == [200, 40, 90])
    browser._driver().set_window_size(window["width"], window["height"])
    # the height asked is the window's: the page gets it less the browser's own bars
    assert heights[1] - heights[0] == 37 and 0 < heights[0] <= 400
