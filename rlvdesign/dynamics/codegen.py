"""Python source generation for a :class:`~rlvdesign.dynamics.symbolic.ModelSpec`.

Each model becomes one module that imports only ``math`` and ``numpy``:

``STATES``, ``INPUTS``, ``EXOGENOUS``, ``PARAMETERS``
    Names, in the order of the last axis of ``x``, ``u``, ``e`` and of ``p``.
``GROUPS``
    ``(name, output names, number of arguments)`` of every look-up group, in
    evaluation order.
``ARGUMENTS``
    ``{group: (vectorised, scalar)}`` functions ``(x, u, e, p, values) ->
    tuple`` giving a group's argument values (``values`` maps the names of the
    outputs of earlier groups to their values).
``rates(x, u, e, p, values)``
    ``f`` on stacked points, arrays ``(..., n)`` in and out.
``rates_scalar(x, u, e, p, values)``
    ``f`` at one point from plain sequences of floats: a list of ``n`` floats
    (plain Python arithmetic, for the simulator's inner loop).
``jacobians(x, u, e, p, values, partials)``
    ``(f, A, B)`` on stacked points, shapes ``(..., n)``, ``(..., n, n)``,
    ``(..., n, m)``; ``partials`` maps :func:`~rlvdesign.dynamics.symbolic.partial_name`
    names to look-up partials. Present when the spec asks for Jacobians.

Common subexpressions are eliminated (``sympy.cse``) over all outputs of a
function together, so ``f``, ``A`` and ``B`` share their work; only the
non-zero entries of ``A`` and ``B`` are computed. The vectorised ``rates`` of
a model with Jacobians is printed from that same elimination, keeping only
the subexpressions ``f`` needs: it computes ``f`` with exactly the arithmetic
of ``jacobians``, so code that integrates with ``rates`` and linearises with
``jacobians`` (the SCvx discretisation) sees one ``f`` to the last bit.
"""

from __future__ import annotations

from typing import Iterable, Sequence

import sympy as sp
from sympy.printing.numpy import NumPyPrinter
from sympy.printing.pycode import PythonCodePrinter

from .symbolic import ModelSpec, model_jacobians

_INDENT = "    "


class _Printer:
    """One backend: how to print expressions and read inputs."""

    def __init__(self, vectorised: bool):
        self.vectorised = vectorised
        settings = {"fully_qualified_modules": True, "standard": "python3"}
        self._printer = NumPyPrinter(settings) if vectorised else PythonCodePrinter(settings)

    def expression(self, expr: sp.Expr) -> str:
        return self._printer.doprint(expr)

    def read_vector(self, name: str, symbols: Sequence[sp.Symbol], used: set) -> list[str]:
        if not any(s in used for s in symbols):
            return []
        if self.vectorised:
            return [f"{s.name} = {name}[..., {i}]" for i, s in enumerate(symbols) if s in used]
        targets = ", ".join(s.name if s in used else "_" for s in symbols)
        return [f"{targets}, = {name}" if len(symbols) == 1 else f"{targets} = {name}"]


def _read_inputs(printer: _Printer, spec: ModelSpec, used: set, with_partials: bool) -> list[str]:
    lines = []
    for name, symbols in (
        ("x", spec.states),
        ("u", spec.inputs),
        ("e", spec.exogenous),
        ("p", spec.parameters),
    ):
        lines += printer.read_vector(name, symbols, used)
    for group in spec.groups:
        for i, output in enumerate(group.outputs):
            if output in used:
                lines.append(f'{output.name} = values["{output.name}"]')
            for j in range(len(group.arguments)) if with_partials else ():
                partial = group.partial(i, j)
                if partial in used:
                    lines.append(f'{partial.name} = partials["{partial.name}"]')
    return lines


def _eliminate(outputs: Sequence[sp.Expr]) -> tuple[list, list]:
    """Common subexpressions of ``outputs`` taken together: ``(replacements, reduced outputs)``."""
    return sp.cse(list(outputs), symbols=sp.numbered_symbols("_t"), order="none")


def _body(printer: _Printer, elimination: tuple[list, list], count: int | None = None) -> tuple[list[str], list[str], set]:
    """Assignments, printed outputs and free symbols used, for the first ``count``
    outputs of an elimination (all by default), with only the subexpressions they need."""
    replacements, reduced = elimination
    reduced = [sp.sympify(expr) for expr in reduced[:count]]
    needed = set().union(*(expr.free_symbols for expr in reduced))
    kept = []
    for symbol, value in reversed(replacements):
        if symbol in needed:
            kept.append((symbol, value))
            needed |= value.free_symbols
    kept.reverse()
    lines = [f"{symbol.name} = {printer.expression(value)}" for symbol, value in kept]
    return lines, [printer.expression(expr) for expr in reduced], needed - {symbol for symbol, _ in kept}


def _cse_body(printer: _Printer, outputs: Sequence[sp.Expr]) -> tuple[list[str], list[str], set]:
    """Common subexpressions as assignments, the printed outputs, and the free symbols used."""
    return _body(printer, _eliminate(outputs))


def _function(name: str, arguments: str, body: Iterable[str]) -> str:
    return f"def {name}({arguments}):\n" + "".join(f"{_INDENT}{line}\n" for line in body) + "\n\n"


def _arguments_functions(spec: ModelSpec, printer: _Printer, suffix: str) -> str:
    text = ""
    for group in spec.groups:
        lines, printed, used = _cse_body(printer, group.arguments)
        head = _read_inputs(printer, spec, used, with_partials=False)
        result = ", ".join(printed) + ("," if len(printed) == 1 else "")
        text += _function(f"arguments_{group.name}{suffix}", "x, u, e, p, values", head + lines + [f"return ({result})"])
    return text


def _shape_line() -> str:
    return "shape = numpy.broadcast_shapes(x.shape[:-1], u.shape[:-1], e.shape[:-1])"


def _rates_function(spec: ModelSpec, printer: _Printer, jacobian_elimination: tuple[list, list] | None = None) -> str:
    """``rates`` (vectorised) or ``rates_scalar``; from ``jacobian_elimination``
    (that of :func:`_jacobian_entries`, whose first outputs are ``f``) when given."""
    if jacobian_elimination is None:
        lines, printed, used = _cse_body(printer, spec.rates)
    else:
        lines, printed, used = _body(printer, jacobian_elimination, len(spec.rates))
    head = _read_inputs(printer, spec, used, with_partials=False)
    if not printer.vectorised:
        return _function("rates_scalar", "x, u, e, p, values", head + lines + [f"return [{', '.join(printed)}]"])
    n = len(spec.rates)
    tail = [_shape_line(), f"f = numpy.empty(shape + ({n},))"]
    tail += [f"f[..., {i}] = {text}" for i, text in enumerate(printed)]
    return _function("rates", "x, u, e, p, values", head + lines + tail + ["return f"])


def _jacobian_entries(spec: ModelSpec) -> list[tuple[str, tuple[int, ...], sp.Expr]]:
    """``(array, index, expression)`` of every entry of ``f`` and of the non-zero entries of ``A`` and ``B``, ``f`` first."""
    a, b = model_jacobians(spec)
    entries = [("f", (i,), expr) for i, expr in enumerate(spec.rates)]
    for name, matrix in (("A", a), ("B", b)):
        entries += [
            (name, (i, j), matrix[i, j]) for i in range(matrix.rows) for j in range(matrix.cols) if matrix[i, j] != 0
        ]
    return entries


def _jacobians_function(spec: ModelSpec, printer: _Printer, entries: list, elimination: tuple[list, list]) -> str:
    lines, printed, used = _body(printer, elimination)
    head = _read_inputs(printer, spec, used, with_partials=True)
    n, m = len(spec.states), len(spec.inputs)
    tail = [
        _shape_line(),
        f"f = numpy.empty(shape + ({n},))",
        f"A = numpy.zeros(shape + ({n}, {n}))",
        f"B = numpy.zeros(shape + ({n}, {m}))",
    ]
    tail += [f"{name}[..., {', '.join(map(str, index))}] = {text}" for (name, index, _), text in zip(entries, printed)]
    return _function("jacobians", "x, u, e, p, values, partials", head + lines + tail + ["return f, A, B"])


def _names(symbols: Sequence[sp.Symbol]) -> str:
    return "(" + "".join(f'"{s.name}", ' for s in symbols) + ")"


def generate_source(spec: ModelSpec) -> str:
    """Python source of the generated module of a model (see the module docstring).

    Parameters
    ----------
    spec : ModelSpec

    Returns
    -------
    str
        Module text (without the cache header).
    """
    vectorised, scalar = _Printer(vectorised=True), _Printer(vectorised=False)
    groups = "".join(f'("{g.name}", {_names(g.outputs)}, {len(g.arguments)}), ' for g in spec.groups)
    argument_table = "".join(f'"{g.name}": (arguments_{g.name}, arguments_{g.name}_scalar), ' for g in spec.groups)
    text = (
        f'"""Generated from the symbolic model "{spec.name}" by rlvdesign.dynamics.codegen; do not edit."""\n\n'
        "import math\n\nimport numpy\n\n"
        f"STATES = {_names(spec.states)}\n"
        f"INPUTS = {_names(spec.inputs)}\n"
        f"EXOGENOUS = {_names(spec.exogenous)}\n"
        f"PARAMETERS = {_names(spec.parameters)}\n"
        f"GROUPS = ({groups})\n\n\n"
    )
    text += _arguments_functions(spec, vectorised, "")
    text += _arguments_functions(spec, scalar, "_scalar")
    entries = _jacobian_entries(spec) if spec.with_jacobians else None
    elimination = _eliminate([expr for _, _, expr in entries]) if entries else None
    text += _rates_function(spec, vectorised, elimination)
    text += _rates_function(spec, scalar)
    if entries:
        text += _jacobians_function(spec, vectorised, entries, elimination)
    text += f"ARGUMENTS = {{{argument_table}}}\n"
    return text
