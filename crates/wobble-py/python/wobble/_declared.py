"""Keyword options made from the library's declarations (``wobble::options``).

An analysis's options — key, type, default, unit, range, one-line doc — are declared once
in the Rust library. :func:`declared` gives a Python function whose options arrive as
``**options`` the signature ``inspect.signature`` shows (keyword-only, with the library's
defaults) and a docstring section listing them, both made from that declaration; the
values are checked on the Rust side with the CLI's words. No default is typed here.
"""

from __future__ import annotations

import inspect
import json
from typing import Any, Callable, Dict, List, Optional

from . import _wobble

_TYPES = {"float": float, "int": int, "str": str, "bool": bool}

#: Every analysis's declared options, by analysis (as ``_wobble.declarations_json()``).
DECLARATIONS: Dict[str, List[Dict[str, Any]]] = json.loads(_wobble.declarations_json())


def offered(analysis: str, face: Optional[str]) -> List[Dict[str, Any]]:
    """The declarations of ``analysis`` that ``face`` ("python", "distributed") offers;
    with ``face=None`` all of them (the default of an option a face uses otherwise, as
    ``Simulation.sample(n)`` uses ``simulate.trajectory``'s ``samples``)."""
    return [d for d in DECLARATIONS[analysis] if face is None or face not in d["omitted"]]


def defaults(analysis: str, face: Optional[str] = "python") -> Dict[str, Any]:
    """The defaults of ``analysis``'s options, by key (``None``: unset, its automatic value)."""
    return {d["key"]: d["default"] for d in offered(analysis, face)}


def _doc_lines(decls: List[Dict[str, Any]]) -> str:
    out = []
    for d in decls:
        t = d["type"]
        if "unset" in d:
            t += ", optional"
        default = d["default"]
        shown = d["unset"] if default is None and "unset" in d else repr(default)
        out.append(f"    {d['key']} : {t}, default {shown}")
        unit = f" [{d['unit']}]" if d["unit"] else ""
        out.append(f"        {d['doc']}{unit}. Allowed: {d['allowed']}.")
    return "\n".join(out)


def declared(analysis: str, face: str = "python") -> Callable[[Callable[..., Any]], Callable[..., Any]]:
    """Decorate ``fn(..., **options)``: its signature gains ``analysis``'s options as
    keyword-only parameters with the library's defaults, and ``{options}`` in its docstring
    becomes their descriptions."""
    decls = offered(analysis, face)

    def wrap(fn: Callable[..., Any]) -> Callable[..., Any]:
        sig = inspect.signature(fn)
        own = [p for p in sig.parameters.values() if p.kind is not p.VAR_KEYWORD]
        positional = [p for p in own if p.kind is not p.KEYWORD_ONLY]
        keyword = [p for p in own if p.kind is p.KEYWORD_ONLY]
        options = [
            inspect.Parameter(
                d["key"],
                inspect.Parameter.KEYWORD_ONLY,
                default=d["default"],
                annotation=_TYPES[d["type"]],
            )
            for d in decls
        ]

        fn.__signature__ = sig.replace(parameters=positional + options + keyword)  # type: ignore[attr-defined]
        if fn.__doc__:
            fn.__doc__ = fn.__doc__.replace("{options}", _doc_lines(decls).lstrip())
        return fn

    return wrap
