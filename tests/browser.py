"""The browser page driven in a real browser: Debian's chromium, headless, by Playwright (pytest-playwright's
``browser`` fixture, launched as conftest.browser_type_launch_args says).

Helpers the page's tests share (tests/test_view_page.py, and tests/test_gui.py, whose round trip starts from
a file the page saved).
"""

from __future__ import annotations

from collections.abc import Mapping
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


def set_by_sliders(page: Page, values: Mapping[str, float]) -> dict[str, float]:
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


PART_POINT = """(node) => {
  const v = armature.viewer, rect = v.renderer.domElement.getBoundingClientRect();
  const mesh = v.scene.getObjectByName(node);
  mesh.updateMatrixWorld(true);
  const position = mesh.geometry.attributes.position, index = mesh.geometry.index;
  const triangles = (index ? index.count : position.count) / 3;
  for (let t = 0; t < triangles; t++) {
    const centre = mesh.position.clone().set(0, 0, 0);
    for (let k = 0; k < 3; k++) {
      const i = index ? index.getX(3 * t + k) : 3 * t + k;
      centre.x += position.getX(i) / 3; centre.y += position.getY(i) / 3; centre.z += position.getZ(i) / 3;
    }
    const p = mesh.localToWorld(centre).project(v.camera);
    const x = rect.left + ((p.x + 1) / 2) * rect.width, y = rect.top + ((1 - p.y) / 2) * rect.height;
    const hit = v.hit({ clientX: x, clientY: y }, v.pickable);
    if (hit && hit.object === mesh) return [x, y];
  }
  throw new Error(`no point of ${node} is in sight`);
}"""
"""A point of the screen where the pointer lands on ``node``'s part first (the centre of one of its
triangles, projected, that the page's own pick finds)."""


def part_point(page: Page, node: str) -> tuple[float, float]:
    """A point of the page (CSS pixels) where a press lands on ``node``'s part."""
    x, y = page.evaluate(PART_POINT, node)
    return x, y


def drag(
    page: Page, start: tuple[float, float], by: tuple[float, float], shift: bool, moves: int = 4, release: bool = True
) -> None:
    """A real mouse drag with the left button from ``start`` by ``by`` pixels in ``moves`` moves, shift held
    or not; the button left down with ``release=False`` (a drag in progress)."""
    if shift:
        page.keyboard.down("Shift")
    page.mouse.move(*start)
    page.mouse.down()
    page.mouse.move(start[0] + by[0], start[1] + by[1], steps=moves)
    if release:
        page.mouse.up()
        if shift:
            page.keyboard.up("Shift")


def camera(page: Page) -> list[float]:
    """The page's camera: its position and the point it orbits about (6 numbers, mm)."""
    return page.evaluate("[...armature.viewer.camera.position.toArray(), ...armature.viewer.controls.target.toArray()]")
