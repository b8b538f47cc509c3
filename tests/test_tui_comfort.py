"""What a student noticed in an hour with the app at 120×40 and 80×24: toasts, forms, names of keys, the
numbers shown after a conversion, the preview while jogging, long comments."""

from __future__ import annotations

import pytest
from tui_helpers import messages

pytestmark = pytest.mark.tui


async def test_toasts_do_not_pile_up_over_the_panes(app_pilot):
    app = app_pilot.app
    await app_pilot.press(*["r"] * 8, *["ctrl+z"] * 8)
    await app_pilot.pause()
    assert messages(app) == ["undid: record P7"]  # the newest only, in place of the others
    assert len(app.screen.query("Toast")) <= 1
