"""The API description in OpenAPI 3.0 form, for the Swagger UI that ``/docs`` ships.

FastAPI describes the API in OpenAPI 3.1 (``/openapi.json``, the reference). The Swagger UI
packaged for offline use (``swagger-ui-bundle``) reads only 3.0 and shows "Unable to render this
definition" for 3.1. :func:`as_openapi_30` rewrites the few 3.1 forms FastAPI uses into their 3.0
equivalents: ``anyOf`` with ``{"type": "null"}`` becomes ``nullable``, ``prefixItems`` (a fixed
length array such as a point) becomes ``items`` with ``minItems``/``maxItems``, numeric
``exclusiveMinimum``/``exclusiveMaximum`` become the 3.0 boolean form, ``const`` an ``enum`` and
``examples`` one ``example``.

Example:
    >>> as_openapi_30({"openapi": "3.1.0", "x": {"anyOf": [{"type": "integer"}, {"type": "null"}]}})
    {'openapi': '3.0.3', 'x': {'type': 'integer', 'nullable': True}}
    >>> as_openapi_30({"p": {"type": "array", "prefixItems": [{"type": "number"}, {"type": "number"}]}})
    {'p': {'type': 'array', 'items': {'type': 'number'}, 'minItems': 2, 'maxItems': 2}}
"""

from __future__ import annotations

from typing import Any

__all__ = ["as_openapi_30"]

_NULL = {"type": "null"}


def as_openapi_30(node: Any) -> Any:
    """A copy of an OpenAPI 3.1 document (or any part of it) in OpenAPI 3.0 form."""
    if isinstance(node, list):
        return [as_openapi_30(v) for v in node]
    if not isinstance(node, dict):
        return node
    out: dict[str, Any] = {}
    for key, value in node.items():
        if key == "openapi" and isinstance(value, str):
            out[key] = "3.0.3"
        elif key == "prefixItems" and isinstance(value, list):
            items = [as_openapi_30(v) for v in value]
            out["items"] = items[0] if all(i == items[0] for i in items) else {"anyOf": items}
            out["minItems"] = out["maxItems"] = len(items)
        elif key in ("exclusiveMinimum", "exclusiveMaximum") and not isinstance(value, bool):
            out["minimum" if key == "exclusiveMinimum" else "maximum"] = value
            out[key] = True
        elif key == "const":
            out["enum"] = [value]
        elif key == "examples" and isinstance(value, list) and "properties" not in node:
            if value:
                out["example"] = as_openapi_30(value[0])
        else:
            out[key] = as_openapi_30(value)
    for key in ("anyOf", "oneOf"):
        alts = out.get(key)
        if isinstance(alts, list) and _NULL in alts:
            rest = [a for a in alts if a != _NULL]
            del out[key]
            if len(rest) == 1 and isinstance(rest[0], dict):
                out = {**rest[0], **out}
            elif rest:
                out[key] = rest
            out["nullable"] = True
    return out
