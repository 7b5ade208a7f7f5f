"""Formulas: a factor's value as an expression of the model's parameters, in JSON, for the browser page.

The page computes every ``M_local`` itself (:mod:`armature.view.description`
exports the factors, this module the values they take). A formula is plain
JSON, so the page's JavaScript evaluates it without a parser:

- a number: itself;
- a string: a variable, the value of the parameter of that name (``"phi"``),
  or inside a scene's instance template ``"i"``, the instance's index;
- a list ``[op, arg, ...]``: ``op`` applied to its evaluated arguments:
  ``"+"``, ``"*"`` (any number of arguments), ``"-"``, ``"/"`` (two),
  ``"floor"``, ``"sin"`` (one; degrees, as OpenSCAD's), ``"mod"`` (two; the
  remainder of a floored division, as Python's ``%``), ``"min"``, ``"max"``
  (any number).

The car's wheel spin is ``["*", 1.90986, "distance"]``, the crowd's arms
``["*", -170, ["sin", ["min", ["max", ["-", "phase", ...], 0], 180]]]``.
:func:`evaluate` is the Python reading, which holds a description equal to
the tree it came from; ``page/kinematics.js`` is the page's own.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

from armature.errors import Refused

Formula = Any
"""A JSON formula: a number, a variable's name, or ``[op, arg, ...]``."""

ARITY = {"+": None, "*": None, "-": 2, "/": 2, "floor": 1, "sin": 1, "mod": 2, "min": None, "max": None}
"""Each operation and how many arguments it takes (``None``: one or more)."""


class FormulaError(Refused):
    """A formula the page could not evaluate: an unknown operation or variable, a wrong number of arguments."""


def _apply(op: str, args: list[float]) -> float:
    if op == "+":
        return sum(args)
    if op == "*":
        out = 1.0
        for a in args:
            out *= a
        return out
    if op == "-":
        return args[0] - args[1]
    if op == "/":
        return args[0] / args[1]
    if op == "floor":
        return float(math.floor(args[0]))
    if op == "sin":
        return math.sin(math.radians(args[0]))
    if op == "mod":
        return args[0] - args[1] * math.floor(args[0] / args[1])
    if op == "min":
        return min(args)
    return max(args)


def evaluate(formula: Formula, env: Mapping[str, float]) -> float:
    """The value of ``formula`` with the variables of ``env``.

    Args:
        formula: a JSON formula (see the module's docstring).
        env: variable -> value (the pose's parameters, and ``i`` in a template).

    Returns:
        The value, a float.

    Raises:
        FormulaError: an unknown variable or operation, or a wrong number of arguments.
    """
    if isinstance(formula, bool):
        raise FormulaError(f"formula {formula!r}: a boolean is no number")
    if isinstance(formula, (int, float)):
        return float(formula)
    if isinstance(formula, str):
        if formula not in env:
            raise FormulaError(f"formula variable {formula!r} is not a parameter (it has: {', '.join(env)})")
        return float(env[formula])
    if not isinstance(formula, list) or not formula or formula[0] not in ARITY:
        raise FormulaError(f"formula {formula!r}: not a number, a variable or [op, ...] of {', '.join(ARITY)}")
    op, args = formula[0], formula[1:]
    wanted = ARITY[op]
    if (wanted is None and not args) or (wanted is not None and len(args) != wanted):
        raise FormulaError(f"formula {formula!r}: {op} takes {wanted or 'one or more'} arguments")
    return _apply(op, [evaluate(a, env) for a in args])


def scaled(ratio: float, variable: str) -> Formula:
    """``ratio * variable``, or the variable alone for a ratio of 1 (a joint its parameter drives)."""
    return variable if ratio == 1 else ["*", float(ratio), variable]


def variables(formula: Formula) -> set[str]:
    """The variable names ``formula`` reads."""
    if isinstance(formula, str):
        return {formula}
    if isinstance(formula, list):
        return set().union(*(variables(a) for a in formula[1:])) if len(formula) > 1 else set()
    return set()
