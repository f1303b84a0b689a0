"""Closed-form equations from the engine's own graph: CasADi SX functions translated to sympy.

The translator walks the algorithm of an SX :class:`casadi.Function` (its instruction list:
``n_instructions``, ``instruction_id``, ``instruction_input``, ``instruction_output``,
``instruction_constant``) and rebuilds every operation as a sympy expression of named symbols.
Nothing is derived a second time: the expressions are the engine's m^S = H_Sᵀ m^H H_S and
f^S = H_Sᵀ (f^H − m^H (Ḣ_S S + Ḣ_S̄)) (seed 001, eqs. 6-7; docs/method.md), only written in
sympy so that they can be simplified and printed beside a paper's.

:func:`reduced_equations_sympy` does this for a model's m^S and f^S. By default the declared loads
(rotors, drag, ...) are replaced by symbolic wrenches — a force F'_<body> at the centre of mass and
a torque N'_<body>, both in body axes, per loaded body — as seed 001 keeps F'_OA, N'_OA, F'_OB,
N'_OB in eqs. (25)-(26); gravity, joint springs and the inertial terms stay as the engine builds
them.

References
----------
.. [1] Meurer et al., SymPy: symbolic computing in Python, PeerJ Comput. Sci. 3:e103 (2017).
.. [2] Andersson et al., CasADi, Math. Prog. Comp. 11, 1-36 (2019), section 3 (SX algorithms).
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass, field

import casadi as ca
import sympy as sp

__all__ = ["function_to_sympy", "ReducedEquations", "reduced_equations_sympy", "symbolic_load_spec",
           "latex_symbol_names"]

_UNARY = {
    ca.OP_NEG: lambda a: -a,
    ca.OP_SQ: lambda a: a**2,
    ca.OP_TWICE: lambda a: 2 * a,
    ca.OP_INV: lambda a: 1 / a,
    ca.OP_SQRT: sp.sqrt,
    ca.OP_EXP: sp.exp,
    ca.OP_LOG: sp.log,
    ca.OP_SIN: sp.sin,
    ca.OP_COS: sp.cos,
    ca.OP_TAN: sp.tan,
    ca.OP_ASIN: sp.asin,
    ca.OP_ACOS: sp.acos,
    ca.OP_ATAN: sp.atan,
    ca.OP_SINH: sp.sinh,
    ca.OP_COSH: sp.cosh,
    ca.OP_TANH: sp.tanh,
    ca.OP_ASINH: sp.asinh,
    ca.OP_ACOSH: sp.acosh,
    ca.OP_ATANH: sp.atanh,
    ca.OP_FABS: sp.Abs,
    ca.OP_SIGN: sp.sign,
    ca.OP_FLOOR: sp.floor,
    ca.OP_CEIL: sp.ceiling,
    ca.OP_ERF: sp.erf,
    ca.OP_EXPM1: lambda a: sp.exp(a) - 1,
    ca.OP_LOG1P: lambda a: sp.log(1 + a),
    ca.OP_NOT: lambda a: sp.Piecewise((1, sp.Eq(a, 0)), (0, True)),
}

_BINARY = {
    ca.OP_ADD: lambda a, b: a + b,
    ca.OP_SUB: lambda a, b: a - b,
    ca.OP_MUL: lambda a, b: a * b,
    ca.OP_DIV: lambda a, b: a / b,
    ca.OP_POW: lambda a, b: a**b,
    ca.OP_CONSTPOW: lambda a, b: a**b,
    ca.OP_ATAN2: sp.atan2,
    ca.OP_FMIN: lambda a, b: sp.Min(a, b, evaluate=False),
    ca.OP_FMAX: lambda a, b: sp.Max(a, b, evaluate=False),
    ca.OP_HYPOT: lambda a, b: sp.sqrt(a**2 + b**2),
    ca.OP_COPYSIGN: lambda a, b: sp.Abs(a) * sp.sign(b),
    ca.OP_FMOD: sp.Mod,
    ca.OP_LT: lambda a, b: sp.Piecewise((1, sp.StrictLessThan(a, b)), (0, True)),
    ca.OP_LE: lambda a, b: sp.Piecewise((1, sp.LessThan(a, b)), (0, True)),
    ca.OP_EQ: lambda a, b: sp.Piecewise((1, sp.Eq(a, b)), (0, True)),
    ca.OP_NE: lambda a, b: sp.Piecewise((1, sp.Ne(a, b)), (0, True)),
    ca.OP_AND: lambda a, b: sp.Piecewise((1, sp.And(sp.Ne(a, 0), sp.Ne(b, 0))), (0, True)),
    ca.OP_OR: lambda a, b: sp.Piecewise((1, sp.Or(sp.Ne(a, 0), sp.Ne(b, 0))), (0, True)),
    ca.OP_IF_ELSE_ZERO: lambda a, b: sp.Piecewise((b, sp.Ne(a, 0)), (0, True)),
}

_OP_NAMES = {getattr(ca, n): n for n in dir(ca) if n.startswith("OP_")}


def _constant(value: float) -> sp.Expr:
    """Exact integers and dyadic fractions (0.5, 0.25, ...) as rationals, other numbers as floats."""
    if math.isfinite(value):
        for k in range(11):
            scaled = value * 2**k
            if scaled == int(scaled) and abs(scaled) < 2**53:
                return sp.Rational(int(scaled), 2**k)
    return sp.Float(value)


def function_to_sympy(f: ca.Function, args: Sequence[Sequence[sp.Expr] | sp.Matrix], *,
                      shared: list | None = None) -> list[sp.Matrix]:
    """Translate an SX :class:`casadi.Function` into sympy by walking its algorithm.

    Parameters
    ----------
    f : casadi.Function
        An SX function (``f.is_a("SXFunction")``); MX functions must be expanded first.
    args : sequence of sequences of sympy expressions
        One entry per input of ``f``: its nonzeros in CasADi's (column-major) order, e.g. the
        symbols of a dense column vector.

    shared : list, optional
        If given, every intermediate result used more than once becomes a symbol ``w<k>`` and the
        pair ``(w<k>, expression)`` is appended to this list, in evaluation order; the outputs are
        then written in these symbols. Without it the DAG is inlined into one tree per output,
        which grows exponentially for iterated graphs (inflow Newton iterations, flapping loops):
        use it for graphs with loads.

    Returns
    -------
    list of sympy.Matrix
        The outputs, with the shapes of ``f``'s outputs (structural zeros as 0).

    Raises
    ------
    TypeError, ValueError
        Not an SX function, wrong number or size of arguments.
    NotImplementedError
        An operation without a sympy counterpart (the code is named).
    """
    if not f.is_a("SXFunction"):
        raise TypeError(f"function_to_sympy needs an SX function, got {f.class_name()}")
    if len(args) != f.n_in():
        raise ValueError(f"{f.name()} has {f.n_in()} inputs, got {len(args)} argument lists")
    values_in = []
    for k, a in enumerate(args):
        a = list(a)
        if len(a) != f.nnz_in(k):
            raise ValueError(f"input {f.name_in(k)} of {f.name()} has {f.nnz_in(k)} nonzeros, got {len(a)}")
        values_in.append([sp.sympify(v) for v in a])
    outputs = [[sp.Integer(0)] * f.nnz_out(k) for k in range(f.n_out())]
    work: dict[int, sp.Expr] = {}
    uses: dict[tuple[int, int], int] = {}       # (work slot, defining instruction) -> number of reads
    if shared is not None:
        define: dict[int, int] = {}
        for k in range(f.n_instructions()):
            if f.instruction_id(k) != ca.OP_INPUT:        # OP_INPUT's "inputs" are argument indices
                for slot in f.instruction_input(k):
                    if slot in define:
                        uses[(slot, define[slot])] = uses.get((slot, define[slot]), 0) + 1
            if f.instruction_id(k) != ca.OP_OUTPUT:
                define[f.instruction_output(k)[0]] = k
    for k in range(f.n_instructions()):
        op = f.instruction_id(k)
        o = f.instruction_output(k)
        i = f.instruction_input(k)
        if op == ca.OP_INPUT:
            work[o[0]] = values_in[i[0]][i[1]]
        elif op == ca.OP_OUTPUT:
            outputs[o[0]][o[1]] = work[i[0]]
        elif op == ca.OP_CONST:
            work[o[0]] = _constant(float(f.instruction_constant(k)))
        elif op == ca.OP_ASSIGN:
            work[o[0]] = work[i[0]]
        elif op in _UNARY:
            work[o[0]] = _UNARY[op](work[i[0]])
        elif op in _BINARY:
            work[o[0]] = _BINARY[op](work[i[0]], work[i[1]])
        else:
            raise NotImplementedError(f"CasADi operation {_OP_NAMES.get(op, op)} has no sympy translation")
        if shared is not None and uses.get((o[0], k), 0) > 1 and not work[o[0]].is_Atom:
            w = sp.Symbol(f"w{len(shared)}")
            shared.append((w, work[o[0]]))
            work[o[0]] = w
    result = []
    for k, nz in enumerate(outputs):
        sparsity = f.sparsity_out(k)
        M = sp.zeros(sparsity.size1(), sparsity.size2())
        rows, cols = sparsity.get_triplet()
        for v, r, c in zip(nz, rows, cols):
            M[r, c] = v
        result.append(M)
    return result


def symbolic_load_spec(spec):
    """A copy of a vehicle description whose declared loads are replaced by symbolic wrenches:
    per loaded body, inputs ``F_<body>_x, _y, _z`` [N] (a force at the centre of mass) and
    ``N_<body>_x, _y, _z`` [N m] (a torque), both in body axes. Returns (spec, names of the new
    inputs)."""
    from ..spec import spec_from_dict

    data = spec.model_dump(mode="json", by_alias=True, exclude_none=True)
    bodies = []
    for load in spec.loads:
        body = getattr(load, "body", None)
        if body is None and not load.bodies():
            continue                   # applies no wrench (a drivetrain's power channels)
        if body is None:
            raise NotImplementedError(f"load {getattr(load, 'name', load.type)!r} has no single body")
        if body not in bodies:
            bodies.append(body)
    taken = {i.name for i in spec.inputs} | {p.name for p in spec.parameters}
    new_inputs, loads = [], []
    for body in bodies:
        f = [f"F_{body}_{c}" for c in "xyz"]
        n = [f"N_{body}_{c}" for c in "xyz"]
        clash = taken.intersection(f + n)
        if clash:
            raise ValueError(f"cannot name the symbolic wrench of {body!r}: {sorted(clash)} already used")
        new_inputs += [{"name": s, "default": 0.0, "unit": "N", "description": f"Applied force on {body}, body axes"}
                       for s in f]
        new_inputs += [{"name": s, "default": 0.0, "unit": "N m", "description": f"Applied torque on {body}, body axes"}
                       for s in n]
        loads.append({"type": "force", "body": body, "force": f, "frame": "body"})
        loads.append({"type": "torque", "body": body, "torque": n, "frame": "body"})
    data["loads"] = loads
    data["inputs"] = list(data.get("inputs", [])) + new_inputs
    data["simulation"] = {}
    return spec_from_dict(data, source=f"{spec.name} (symbolic loads)"), [i["name"] for i in new_inputs]


def latex_symbol_names(symbols: Sequence[sp.Symbol]) -> dict[sp.Symbol, str]:
    r"""LaTeX names that keep rotorlab's dotted names readable: ``base.vx`` → ``\mathrm{base.vx}``."""
    return {s: r"\mathrm{" + s.name.replace("_", r"\_") + "}" for s in symbols}


@dataclass
class ReducedEquations:
    """m^S Ṡ = f^S of a model in sympy (seed 001, eq. 3), with the symbols they are written in."""

    m_S: sp.Matrix
    f_S: sp.Matrix
    t: sp.Symbol
    x: list[sp.Symbol]
    u: list[sp.Symbol]
    p: list[sp.Symbol]
    velocity_names: list[str]
    load_inputs: list[str] = field(default_factory=list)
    simplified: bool = False
    seconds: float = 0.0
    shared: list[tuple[sp.Symbol, sp.Expr]] = field(default_factory=list)
    """Shared subexpressions (w<k>, expression) in evaluation order, used by m_S and f_S (empty
    unless the loads' own graphs were kept: see :func:`function_to_sympy`)."""

    @property
    def symbols(self) -> list[sp.Symbol]:
        return [self.t, *self.x, *self.u, *self.p]

    def lambdify(self, modules: str = "numpy"):
        """A numerical function ``(t, *x, *u, *p) -> (m_S, f_S)`` of these expressions (sympy's
        ``lambdify``, the shared subexpressions evaluated once, in order)."""
        shared = self.shared
        return sp.lambdify(self.symbols, [self.m_S, self.f_S], modules=modules,
                           cse=(lambda exprs: (list(shared), exprs)) if shared else False)

    def latex(self) -> str:
        r"""Both objects as LaTeX: ``m^S = \begin{bmatrix}...`` and ``f^S = ...``, entry by entry
        (after the shared subexpressions ``w_k = ...``, if any)."""
        names = latex_symbol_names(self.symbols)
        lines = [f"{sp.latex(w)} = {sp.latex(e, symbol_names=names)}" for w, e in self.shared]
        for i in range(self.m_S.rows):
            for j in range(i, self.m_S.cols):
                lines.append(f"m^S_{{{i + 1}{j + 1}}} = {sp.latex(self.m_S[i, j], symbol_names=names)}")
        for i in range(self.f_S.rows):
            lines.append(f"f^S_{{{i + 1}}} = {sp.latex(self.f_S[i], symbol_names=names)}")
        return "\n".join(lines)


def _unit_quaternion(expr: sp.Expr, quats: list[tuple[sp.Symbol, ...]]) -> sp.Expr:
    for w, x, y, z in quats:
        expr = expr.subs(w**2 + x**2 + y**2 + z**2, 1)
    return expr


def _reduce_pythagoras(expr: sp.Expr, pairs: list[tuple[sp.Symbol, sp.Symbol]]) -> sp.Expr:
    """Rewrite an expanded polynomial with s² = 1 − c² for each (s, c) = (sin a, cos a) pair until
    no s appears squared (a canonical form: every s to degree ≤ 1)."""
    for _ in range(8):
        changed = False
        terms = []
        for term in sp.Add.make_args(expr):
            powers = term.as_powers_dict()
            for s, c in pairs:
                k = powers.get(s, 0)
                if k >= 2 and k == int(k):
                    k = int(k)
                    term = sp.expand(term / s**k * s ** (k % 2) * (1 - c**2) ** (k // 2))
                    changed = True
                    powers = None
                    break
            terms.append(term)
        expr = sp.expand(sp.Add(*terms))
        if not changed:
            break
    return expr


def _simplify_entry(expr: sp.Expr, quats, collect_in) -> sp.Expr:
    """Unit quaternions, then sin/cos of each angle as symbols s, c with s² + c² = 1 (polynomial
    reduction, fast and exact), back to sin/cos, collected in the velocities and wrenches."""
    expr = _unit_quaternion(expr, quats)
    trig = sorted(expr.atoms(sp.sin, sp.cos), key=sp.default_sort_key)
    args = sorted({f.args[0] for f in trig}, key=sp.default_sort_key)
    pairs, forward, back = [], {}, {}
    for k, a in enumerate(args):
        s, c = sp.Dummy(f"s{k}"), sp.Dummy(f"c{k}")
        forward[sp.sin(a)], forward[sp.cos(a)] = s, c
        back[s], back[c] = sp.sin(a), sp.cos(a)
        pairs.append((s, c))
    expr = sp.expand(expr.xreplace(forward))
    expr = _reduce_pythagoras(expr, pairs)
    for w, x, y, z in quats:
        expr = sp.expand(expr.subs(w**2, 1 - x**2 - y**2 - z**2))
    expr = expr.xreplace(back)
    return sp.collect(expr, [s for s in collect_in if s in expr.free_symbols], func=sp.factor_terms)


def reduced_equations_sympy(model, *, symbolic_loads: bool = True, simplify: bool = False) -> ReducedEquations:
    r"""The model's m^S and f^S (seed 001, eqs. 6-7) as sympy expressions of its states, inputs and
    parameters, translated from the engine's CasADi graph (:func:`function_to_sympy`).

    .. math:: \mathbf m^S = H_S^T \mathbf m^H H_S, \qquad
              \mathbf f^S = H_S^T\{\mathbf f^H - \mathbf m^H (\dot H_S S + \dot H_{\bar S})\}

    Parameters
    ----------
    model : rotorlab.Model
    symbolic_loads : bool
        Replace the declared loads by symbolic body-axis wrenches F'_<body>, N'_<body> at each
        loaded body's centre of mass (:func:`symbolic_load_spec`), as seed 001 writes f^S; False:
        the loads' own graphs, with shared subexpressions ``w<k>`` (``ReducedEquations.shared``;
        thousands for rotor models; ``simplify`` is then refused).
    simplify : bool
        Per entry: unit quaternions (w² + x² + y² + z² → 1), expand, ``trigsimp``, collect in the
        velocities and wrenches. Without it the entries are the graph as built.

    Returns
    -------
    ReducedEquations
        Symbols: ``t``, the state names (``base.vx``, ``C.tilt_pitch``, ...), the input names (with
        the symbolic wrenches), the parameter names. Made once per description and option pair and
        shared by every model of that description in the process (``Model.derived``): the
        simplification takes minutes for rotor models, and sympy expressions are immutable.
    """
    if hasattr(model, "require_tree"):
        model.require_tree("the symbolic reduced equations")
    if simplify and not symbolic_loads and model.spec.loads:
        raise ValueError("simplify=True needs symbolic_loads=True: the loads' own graphs (iterated inflow, "
                         "quadrature) are kept as shared subexpressions, not simplified")
    make = lambda m: _reduced_equations_sympy(m, symbolic_loads, simplify)     # noqa: E731
    if hasattr(model, "derived"):
        return model.derived(("reduced_equations_sympy", symbolic_loads, simplify), make)
    return make(model)


def _reduced_equations_sympy(model, symbolic_loads: bool, simplify: bool) -> ReducedEquations:
    from ..model import build_model

    t0 = time.perf_counter()
    load_inputs: list[str] = []
    spec = model.spec
    if symbolic_loads and spec.loads:
        spec, load_inputs = symbolic_load_spec(spec)
    # the seeds' products m^S = H_Sᵀ m^H H_S, f^S = H_Sᵀ(f^H − m^H Ḣ) (seed 001, eqs. 6-7): the recursive
    # evaluation gives the same values, but its deeper sharing expands into much longer sympy trees
    if getattr(spec, "mass_matrix", "vtm") != "vtm":
        spec = spec.model_copy(update={"mass_matrix": "vtm"})
    if spec is not model.spec:
        model = build_model(spec)
    t = sp.Symbol("t")
    x = [sp.Symbol(n) for n in model.state_names]
    u = [sp.Symbol(n) for n in model.input_names]
    p = [sp.Symbol(n) for n in model.parameter_names]
    shared: list[tuple[sp.Symbol, sp.Expr]] = []
    m_S, f_S = function_to_sympy(model.functions["reduced"], [[t], x, u, p],
                                 shared=None if load_inputs or not model.spec.loads else shared)
    simplified = False
    if simplify:
        quats = [tuple(x[sl.start:sl.stop]) for sl in model.quaternion_slices]
        collect_in = [x[k] for k in range(model.nq, model.nq + model.nv)]
        collect_in += [s for s in u if s.name in load_inputs] + [sp.Symbol("g")]
        m_S = m_S.applyfunc(lambda e: _simplify_entry(e, quats, collect_in))
        f_S = f_S.applyfunc(lambda e: _simplify_entry(e, quats, collect_in))
        simplified = True
    return ReducedEquations(m_S=m_S, f_S=f_S, t=t, x=x, u=u, p=p,
                            velocity_names=list(model.state_names[model.nq:model.nq + model.nv]),
                            load_inputs=load_inputs, simplified=simplified, seconds=time.perf_counter() - t0,
                            shared=shared)
