"""The page and the API documentation, both from files shipped in the package.

Example:
    >>> [r.path for r in router.routes]
    ['/', '/docs']
"""

from __future__ import annotations

from importlib import resources

from fastapi import APIRouter
from fastapi.openapi.docs import get_swagger_ui_html
from fastapi.responses import HTMLResponse

from fuzzypass.web.middleware import csp_with_inline_scripts

__all__ = ["router", "static_dir"]

router = APIRouter(include_in_schema=False)


def static_dir() -> str:
    """The folder of the page's static files."""
    return str(resources.files("fuzzypass").joinpath("web", "static"))


@router.get("/", response_class=HTMLResponse)
def index() -> HTMLResponse:
    """The simulation page."""
    html = resources.files("fuzzypass").joinpath("web", "static", "index.html").read_text("utf-8")
    return HTMLResponse(html)


@router.get("/docs")
def docs() -> HTMLResponse:
    """Swagger UI from packaged assets (FastAPI's default pulls them from a CDN).

    Its policy allows its one start-up script by hash (see :func:`csp_with_inline_scripts`).
    """
    page = get_swagger_ui_html(
        openapi_url="/openapi.json",
        title="fuzzypass simulator API",
        swagger_js_url="/docs-assets/swagger-ui-bundle.js",
        swagger_css_url="/docs-assets/swagger-ui.css",
        swagger_favicon_url="/static/favicon.svg",
    )
    page.headers["content-security-policy"] = csp_with_inline_scripts(bytes(page.body).decode("utf-8"))
    return page
