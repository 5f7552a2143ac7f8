"""The page and the API documentation, both from files shipped in the package.

Example:
    >>> [r.path for r in router.routes]
    ['/', '/docs', '/openapi-3.0.json']
"""

from __future__ import annotations

from importlib import resources

from fastapi import APIRouter, Request
from fastapi.openapi.docs import get_swagger_ui_html
from fastapi.responses import HTMLResponse, JSONResponse

from fuzzypass.web.middleware import csp_with_inline_scripts
from fuzzypass.web.openapi import as_openapi_30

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
    The packaged Swagger UI reads OpenAPI 3.0, so it is given ``/openapi-3.0.json``; the
    reference description stays ``/openapi.json`` (3.1).
    """
    page = get_swagger_ui_html(
        openapi_url="/openapi-3.0.json",
        title="fuzzypass simulator API",
        swagger_js_url="/docs-assets/swagger-ui-bundle.js",
        swagger_css_url="/docs-assets/swagger-ui.css",
        swagger_favicon_url="/static/favicon.svg",
    )
    page.headers["content-security-policy"] = csp_with_inline_scripts(bytes(page.body).decode("utf-8"))
    return page


@router.get("/openapi-3.0.json")
def openapi_30(request: Request) -> JSONResponse:
    """The API description of ``/openapi.json`` in OpenAPI 3.0 form (what ``/docs`` reads)."""
    return JSONResponse(as_openapi_30(request.app.openapi()))
