"""The jinja2 environment over templates/, found from a checkout, an editable install or a
built wheel (which ships templates/ inside the package as shgen/templates)."""

from __future__ import annotations

from functools import lru_cache
from importlib import resources
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import jinja2


def template_root() -> Path:
    shipped = Path(str(resources.files("shgen"))) / "templates"  # inside a built wheel
    if (shipped / "snippet.j2").is_file():
        return shipped
    return Path(__file__).resolve().parent.parent / "templates"  # a checkout or an editable install


@lru_cache(maxsize=1)
def environment() -> jinja2.Environment:
    import jinja2  # here, not at the top: a bake renders no template

    return jinja2.Environment(
        loader=jinja2.FileSystemLoader(str(template_root())),
        undefined=jinja2.StrictUndefined,
        keep_trailing_newline=True,
        trim_blocks=True,
        lstrip_blocks=True,
        autoescape=False,
    )


def render(template: str, **context: object) -> str:
    return environment().get_template(template).render(**context)
