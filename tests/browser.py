"""The browser page driven in a real browser: Debian's chromium, headless, by Playwright (pytest-playwright's
``browser`` fixture, launched as conftest.browser_type_launch_args says).

Helpers the page's tests share (tests/test_view_page.py, and tests/test_gui.py, whose round trip starts from
a file the page saved).
"""

from __future__ import annotations

from typing import Any

from playwright.sync_api import Browser, Page, ViewportSize

VIEWPORT: ViewportSize = {"width": 1400, "height": 820}
READY_MS = 60_000
"""How long a page may take to load its model and three.js (SwiftShader renders in software)."""


def open_page(browser: Browser, url: str, viewport: ViewportSize | None = None) -> Page:
    """A new page at ``url``, once the page says it is ready; its console errors fail it."""
    page = browser.new_page(viewport=viewport or VIEWPORT)
    errors: list[str] = []
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    page.goto(url)
    page.wait_for_function("document.body.dataset.ready", timeout=READY_MS)
    state = page.evaluate("document.body.dataset.ready")
    assert state == "true", f"{url}: the page did not start ({page.text_content('#status')}): {errors}"
    page.errors = errors  # type: ignore[attr-defined]
    return page


SET_BY_SLIDERS = """(values) => {
  for (const [name, value] of Object.entries(values)) {
    const slider = document.querySelector(`.parameter[data-name="${name}"] input.slider`);
    if (!slider) throw new Error(`no slider for ${name}`);
    slider.value = String(value);
    if (Math.abs(Number(slider.value) - value) > 1e-9) throw new Error(`${name}: the slider took ${slider.value} for ${value}`);
    slider.dispatchEvent(new Event("input", { bubbles: true }));
  }
  return window.armature.pose();
}"""
"""Move each slider to its value as a person's drag does (the range input's value, then its input event)."""


def set_by_sliders(page: Page, values: dict[str, float]) -> dict[str, float]:
    """Move the sliders to ``values``; the page's pose after."""
    return page.evaluate(SET_BY_SLIDERS, values)


def worlds(page: Page) -> dict[str, list[float]]:
    """Node -> its world matrix as the page's three.js holds it (matrixWorld, 16 numbers, row-major, mm)."""
    return page.evaluate("Object.fromEntries(armature.nodes().map((n) => [n, armature.world(n)]))")


def save_as(page: Page, name: str) -> str:
    """Type ``name`` and press "save as"; the status line the page shows after the server answered."""
    page.fill("#save-name", name)
    page.evaluate("document.getElementById('status').textContent = ''")
    page.click("#save-as")
    page.wait_for_function("document.getElementById('status').textContent !== ''", timeout=30_000)
    return page.text_content("#status") or ""


def status(page: Page) -> dict[str, Any]:
    """The status line: its text and whether it shows a refusal."""
    return page.evaluate(
        "(() => { const s = document.getElementById('status');"
        " return {text: s.textContent, refused: s.classList.contains('refused')}; })()"
    )
