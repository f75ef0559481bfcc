"""JSBSim ``<function>`` XML of the 360-degree polars (:mod:`ifd.polar360`): the one expression tree that numpy
evaluates, walked node by node into JSBSim's math elements, so that the JSBSim model uses literally the same
function as ``ifd`` (the post-stall cross-check of issue 6). ``alpha`` is JSBSim's ``aero/alpha-rad``, in
(-pi, pi] like the tree's wrapped alpha."""
from __future__ import annotations

from ..polar360 import Abs, Alpha, Const, Cos, Diff, Expr, ExprPolar, IfLt, Prod, Sin, Sum

ALPHA_PROPERTY = "aero/alpha-rad"
_BINARY = {Sum: "sum", Diff: "difference", Prod: "product"}
_UNARY = {Sin: "sin", Cos: "cos", Abs: "abs"}


def _value(v: float) -> str:
    return f"<value>{float(v)!r}</value>"


def expression_xml(expr: Expr, var: str = ALPHA_PROPERTY) -> str:
    """The bare JSBSim math element of ``expr`` (``<product>...``), ``var`` the alpha property [rad]."""
    kind = type(expr)
    if kind is Const:
        return _value(expr.v)
    if kind is Alpha:
        return f"<property>{var}</property>"
    if kind in _BINARY:
        tag = _BINARY[kind]
        return f"<{tag}>{expression_xml(expr.x, var)}{expression_xml(expr.y, var)}</{tag}>"
    if kind in _UNARY:
        tag = _UNARY[kind]
        return f"<{tag}>{expression_xml(expr.x, var)}</{tag}>"
    if kind is IfLt:  # then where x < c, else other
        return (f"<ifthen><lt>{expression_xml(expr.x, var)}{_value(expr.c)}</lt>"
                f"{expression_xml(expr.then, var)}{expression_xml(expr.other, var)}</ifthen>")
    raise TypeError(f"no JSBSim element for expression node {kind.__name__}")


def _tree(polar: ExprPolar, which: str) -> Expr:
    expr = {"CL": polar.CL_expr, "CD": polar.CD_expr}.get(which)
    if expr is None:
        raise KeyError(f"which must be 'CL' or 'CD', got {which!r}")
    return expr


def polar_expression_xml(polar: ExprPolar, which: str, alpha_property: str = ALPHA_PROPERTY) -> str:
    """The bare JSBSim math element for ``C_L`` (``which="CL"``) or ``C_D`` of ``polar``, to embed in a larger
    function (e.g. ``<sum>`` with a control term)."""
    return expression_xml(_tree(polar, which), alpha_property)


def function_xml(polar: ExprPolar, which: str, name: str | None = None, alpha_property: str = ALPHA_PROPERTY) -> str:
    """The JSBSim ``<function>`` computing ``C_L`` (``which="CL"``) or ``C_D`` of ``polar`` from
    ``alpha_property`` (rad, in (-pi, pi]); ``name`` becomes the function's property name."""
    head = f'<function name="{name}">' if name else "<function>"
    return f"{head}{polar_expression_xml(polar, which, alpha_property)}</function>"


def polar_terms(polar: ExprPolar, prefix: str = "ifd/", alpha_property: str = ALPHA_PROPERTY) -> dict:
    """Everything a JSBSim model needs to use ``polar``: the two ``<function>`` elements (named ``{prefix}CL`` and
    ``{prefix}CD``, to be placed in ``<aerodynamics>`` before the axes), the bare expressions, the formula as
    text and its parameters."""
    return {
        "CL": function_xml(polar, "CL", prefix + "CL", alpha_property),
        "CD": function_xml(polar, "CD", prefix + "CD", alpha_property),
        "CL_expression": polar_expression_xml(polar, "CL", alpha_property),
        "CD_expression": polar_expression_xml(polar, "CD", alpha_property),
        "alpha_property": alpha_property,
        "formula": polar.formula,
        "CL_text": polar.CL_expr.text(),
        "CD_text": polar.CD_expr.text(),
        "params": dict(polar.params),
    }
