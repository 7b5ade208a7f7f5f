"""MkDocs hook (mkdocs.yml ``hooks:``): every model live in the docs site, as ``armature view --static`` writes it.

After the site is built, :func:`armature.view.static.write_site` writes one
static page per model into ``<site>/live/<model>/`` (one copy of three.js in
``<site>/live/three/``), and each model's page of the "Live models" section
(``docs/live/<model>.md``) shows it in a frame. A model without its page in
``docs/live/`` fails the build, so a new model is never left out; a strict
build with a warning (which then fails) writes none.
"""

from __future__ import annotations

import logging
from pathlib import Path


class _Warnings(logging.Handler):
    """The build's warnings so far: a strict build that has any fails after on_post_build, so it writes no
    live page."""

    def __init__(self) -> None:
        super().__init__(logging.WARNING)
        self.count = 0

    def emit(self, record: logging.LogRecord) -> None:
        self.count += 1


_WARNINGS = _Warnings()


def on_config(config):
    _WARNINGS.count = 0
    logging.getLogger("mkdocs").addHandler(_WARNINGS)
    return config


FRAME = (
    '<iframe class="armature-live" src="{model}/index.html" title="{model}, live" '
    'style="width: 100%; height: 78vh; min-height: 560px; border: 1px solid #d5dbe1; border-radius: 4px"></iframe>'
)


def on_pre_build(config) -> None:
    from armature import models

    docs = Path(config["docs_dir"]) / "live"
    missing = [m for m in models.names() if not (docs / f"{m}.md").is_file()]
    if missing:
        raise SystemExit(f"docs/live/: no page for {', '.join(missing)} (each model has one: docs/view.md)")


def on_page_markdown(markdown: str, page, config, files) -> str:
    if page.file.src_uri.startswith("live/"):
        page.meta["hide"] = ["navigation", "toc"]  # the Material theme: the page's width for the model
    return markdown


def on_page_content(html: str, page, config, files) -> str:
    src = page.file.src_uri
    if src.startswith("live/") and src.endswith(".md"):
        return html + FRAME.format(model=Path(src).stem)
    return html


def on_post_build(config) -> None:
    from armature import models
    from armature.view import static

    if config["strict"] and _WARNINGS.count:
        return  # the build is failing: mkdocs stops on its warnings next

    static.write_site(Path(config["site_dir"]) / "live", models.names())
