#!/usr/bin/env python3
"""Symbolic derivation of the 5R arm's dynamics on a moving planar base.

Builds the arm of docs/model.md, The arm as a kinematic chain with SymPy, derives, in the eight coordinates
q = (x, y, θ, q1..q5) of the arm on its moving base (docs/model.md, Frames and coordinates without the platform's wheel
angles, which the arm does not see),

- the arm's mass matrix M_arm(q) = Σ_b (m_b Jv_bᵀ Jv_b + Jω_bᵀ R_b I_b R_bᵀ Jω_b),
- its potential energy V(q) and the gravity vector D = ∂V/∂q,
- the Coriolis matrix from the Christoffel symbols of the first kind (docs/model.md, Full and reduced model),
  C_ij = Σ_k ½ (∂M_ij/∂q_k + ∂M_ik/∂q_j − ∂M_jk/∂q_i) q̇_k,

and writes them as allocation-free Rust (rustfmt-formatted) into `src/generated.rs`.
The physical parameters stay symbols; the Rust functions read them from `ArmParams`.

Usage (from the workspace root):
    python3 crates/arm5r-model/derive/derive.py --out crates/arm5r-model/src/generated.rs
"""

import argparse
import os
import subprocess
import sys
import time
from pathlib import Path

import sympy as sp
from sympy.simplify.fu import TR10i

# SymPy iterates over sets in a few places; a fixed hash seed keeps the output byte-identical
# from run to run, which `.ci/check-generated` relies on.
if os.environ.get("PYTHONHASHSEED") != "0":
    os.environ["PYTHONHASHSEED"] = "0"
    os.execv(sys.executable, [sys.executable, *sys.argv])

CRATE_DIR = Path(__file__).resolve().parent.parent
WORKSPACE_DIR = CRATE_DIR.parent.parent
DEFAULT_OUT = CRATE_DIR / "src" / "generated.rs"
REGENERATE = "python3 crates/arm5r-model/derive/derive.py --out crates/arm5r-model/src/generated.rs"

# The arm's coordinates on the moving base and their rates: the base pose (x, y, θ) and the
# joints (docs/model.md, Frames and coordinates). The Rust code reads coordinate i as q[i].
COORDS = sp.symbols("x y theta q1 q2 q3 q4 q5", real=True)
RATES = sp.symbols("dx dy dtheta dq1 dq2 dq3 dq4 dq5", real=True)
X, Y, THETA, Q1, Q2, Q3, Q4, Q5 = COORDS
FIRST_JOINT = COORDS.index(Q1)
N = len(COORDS)

# Physical parameters, grouped like the fields of `ArmParams` they are read from.
PARAM_FIELDS = {
    "mount": sp.symbols("p0x p0y p0z", real=True),
    "link_lengths": sp.symbols("l1 l2 l3 l4", positive=True),
    "link_masses": sp.symbols("m1 m2 m3 m4", positive=True),
    "gripper_box": sp.symbols("bx by bz", positive=True),
}
P0X, P0Y, P0Z = PARAM_FIELDS["mount"]
L1, L2, L3, _L4 = PARAM_FIELDS["link_lengths"]  # l4 is kept in ArmParams; the box is the gripper
M1, M2, M3, M4 = PARAM_FIELDS["link_masses"]
BX, BY, BZ = PARAM_FIELDS["gripper_box"]
GRAVITY = sp.Symbol("gravity", positive=True)

E_X = sp.Matrix([1, 0, 0])
E_Y = sp.Matrix([0, 1, 0])
E_Z = sp.Matrix([0, 0, 1])


def rot_x(a):
    c, s = sp.cos(a), sp.sin(a)
    return sp.Matrix([[1, 0, 0], [0, c, -s], [0, s, c]])


def rot_y(a):
    c, s = sp.cos(a), sp.sin(a)
    return sp.Matrix([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def rot_z(a):
    c, s = sp.cos(a), sp.sin(a)
    return sp.Matrix([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def reduce_pythagoras(expr):
    """Expand and rewrite sin(a)^n as sin(a)^(n-2) (1 - cos(a)^2) until no sin power remains.

    This is the only trigonometric identity the derivation needs to cancel what must cancel
    (e.g. cos²α + sin²α in the x-x entry); it is exact and cheap, unlike simplify()."""
    expr = sp.expand(expr)
    while True:
        powers = [
            p
            for p in expr.atoms(sp.Pow)
            if isinstance(p.base, sp.sin) and p.exp.is_Integer and p.exp >= 2
        ]
        if not powers:
            return expr
        rewrite = {p: p.base ** (p.exp - 2) * (1 - sp.cos(p.base.args[0]) ** 2) for p in powers}
        expr = sp.expand(expr.xreplace(rewrite))


class Body:
    """One rigid body of the arm, described in the platform frame."""

    def __init__(self, mass, com, rotation, inertia, joints):
        self.mass = mass
        self.com = com  # centre of mass in the platform frame, a function of q1..q5
        self.rotation = rotation  # body frame -> platform frame
        self.inertia = inertia  # about the centre of mass, in the body frame
        self.joints = joints  # the coordinates that move this body


def arm_bodies():
    """The chain of docs/model.md, The arm, in the platform frame (θ enters only through the base below).

    Consecutive rotations about one axis are written with the summed angle (q2 + q3, ...):
    exact, and it keeps the expressions in the sums of angles without any trigsimp."""
    r1 = rot_z(Q1)
    o1 = sp.Matrix([P0X, P0Y, P0Z])  # joint 1: the mount point
    o2 = o1 + r1 * sp.Matrix([0, 0, L1])  # joints 2..4 rotate about the local -y axis
    r2 = r1 * rot_y(-Q2)
    o3 = o2 + r2 * sp.Matrix([L2, 0, 0])
    r3 = r1 * rot_y(-(Q2 + Q3))
    o4 = o3 + r3 * sp.Matrix([L3, 0, 0])
    r4 = r1 * rot_y(-(Q2 + Q3 + Q4))
    r5 = r4 * rot_x(Q5)  # joint 5 rolls about local x at joint 4's point
    # Joint axes in the platform frame; θ turns the whole arm about z like joint 1.
    axes = {THETA: E_Z, Q1: E_Z, Q2: -r1 * E_Y, Q3: -r2 * E_Y, Q4: -r3 * E_Y, Q5: r4 * E_X}

    def rod(m, length, along_z):
        j = m * length**2 / 12
        return sp.diag(j, j, 0) if along_z else sp.diag(0, j, j)

    bodies = [
        Body(M1, o1 + r1 * sp.Matrix([0, 0, L1 / 2]), r1, rod(M1, L1, True), [THETA, Q1]),
        Body(M2, o2 + r2 * sp.Matrix([L2 / 2, 0, 0]), r2, rod(M2, L2, False), [THETA, Q1, Q2]),
        Body(M3, o3 + r3 * sp.Matrix([L3 / 2, 0, 0]), r3, rod(M3, L3, False), [THETA, Q1, Q2, Q3]),
        Body(
            M4,
            o4 + r5 * sp.Matrix([BX / 2, 0, 0]),
            r5,
            M4 / 12 * sp.diag(BY**2 + BZ**2, BX**2 + BZ**2, BX**2 + BY**2),
            [THETA, Q1, Q2, Q3, Q4, Q5],
        ),
    ]
    return bodies, axes


def velocity_jacobian(body):
    """Jacobian of the centre of mass velocity expressed in the platform frame.

    The world velocity is (ẋ, ẏ, 0) + Rz(θ) (θ̇ e_z × s + ∂s/∂q_r q̇_r), s the platform-frame
    position; rotating it by Rz(θ)ᵀ changes no dot product and leaves θ only in the x, y
    columns, so the (θ, q_r) block comes out free of θ, as rotational symmetry demands."""
    jac = sp.zeros(3, N)
    jac[:, 0] = rot_z(THETA).T * E_X
    jac[:, 1] = rot_z(THETA).T * E_Y
    jac[:, 2] = E_Z.cross(body.com)
    for k in range(FIRST_JOINT, N):
        jac[:, k] = body.com.diff(COORDS[k])
    return jac


def angular_jacobian(body, axes):
    """Jacobian of the body-frame angular velocity: Rᵀ times the platform-frame joint axes."""
    jac = sp.zeros(3, N)
    for joint in body.joints:
        jac[:, COORDS.index(joint)] = axes[joint]
    return (body.rotation.T * jac).applyfunc(reduce_pythagoras)


def mass_matrix_and_potential():
    """M_arm (docs/model.md, Full and reduced model) and the arm's potential energy V (gravity along -z, docs/model.md, Frames and coordinates)."""
    bodies, axes = arm_bodies()
    mass = sp.zeros(N, N)
    potential = sp.Integer(0)
    for body in bodies:
        jv = velocity_jacobian(body)
        jw = angular_jacobian(body, axes)
        mass += body.mass * jv.T * jv + jw.T * body.inertia * jw
        potential += GRAVITY * body.mass * body.com[2]
    for i in range(N):
        for j in range(i, N):
            entry = reduce_pythagoras(mass[i, j])
            if i < 2:
                # x, y rows: fold cos θ cos q1 - sin θ sin q1 back into cos(θ + q1).
                entry = reduce_pythagoras(TR10i(entry))
            mass[i, j] = entry
            mass[j, i] = entry
    return mass, sp.expand(potential)


def coriolis_matrix(mass):
    """C from the Christoffel symbols (docs/model.md, Full and reduced model): ½ (Ṁ + A - Aᵀ), A_ij = Σ_k ∂M_ik/∂q_j q̇_k.

    Only the coordinates M depends on (θ, q1..q5; never x, y) are differentiated."""
    depends = [k for k in range(N) if any(e.has(COORDS[k]) for e in mass)]
    partial = {
        k: mass.applyfunc(lambda e, k=k: reduce_pythagoras(e.diff(COORDS[k]))) for k in depends
    }
    coriolis = sp.zeros(N, N)
    for i in range(N):
        for j in range(N):
            mdot_ij = sum(partial[k][i, j] * RATES[k] for k in depends)
            a_ij = sum(partial[j][i, k] * RATES[k] for k in range(N)) if j in depends else 0
            a_ji = sum(partial[i][j, k] * RATES[k] for k in range(N)) if i in depends else 0
            coriolis[i, j] = reduce_pythagoras((mdot_ij + a_ij - a_ji) / 2)
    return coriolis


# ---------------------------------------------------------------------------------------------
# Code generation


def trig_name(func, arg):
    """s_theta, c_q2_q3, ...: the coordinates of the angle in coordinate order."""
    names = [str(c) for c in COORDS if arg.has(c)]
    assert arg == sum(c for c in COORDS if arg.has(c)), arg  # sums of coordinates only
    return ("s_" if func is sp.sin else "c_") + "_".join(names)


def to_polynomials(exprs, table=None):
    """Replace sin/cos atoms by named symbols and collect every expression by its monomials in
    those symbols and the rates, with factored parameter coefficients: the parameter
    combinations (m2 + 2 m3, ...) then appear once and CSE shares them.

    With `table` (a dict, filled as it goes), each coefficient, up to its sign, is replaced by a
    symbol `k<n>` instead, a number that `coefficients` computes once per arm, and each
    expression is collected by the rates and gravity, which shares its trigonometric factors
    among the entries (762 operations for M, C, D become 447)."""
    atoms = sorted({a for e in exprs for a in e.atoms(sp.sin, sp.cos)}, key=sp.default_sort_key)
    trig = {a: sp.Symbol(trig_name(type(a), a.args[0]), real=True) for a in atoms}
    gens = [trig[a] for a in atoms] + list(RATES)
    if table is not None:
        gens.append(GRAVITY)
    out = []
    for e in exprs:
        e = e.xreplace(trig)
        if e == 0:
            out.append(e)
            continue
        poly = sp.Poly(e, *gens)
        terms = []
        for monom, coeff in poly.terms():
            monomial = sp.Mul(*[g**k for g, k in zip(gens, monom)])
            if table is None:
                terms.append(compact(coeff, monomial))
            else:
                terms.append(coefficient(sp.factor(coeff.as_expr()), table) * monomial)
        e = sp.Add(*terms)
        out.append(e if table is None else sp.collect(e, [*RATES, GRAVITY]))
    return out, {trig[a]: a for a in atoms}


def coefficient(coeff, table):
    """`coeff` as ± the symbol of its table entry (a new one for a new coefficient)."""
    if coeff.is_Number:
        return coeff
    sign = -1 if coeff.as_coeff_Mul()[0] < 0 else 1
    return sign * table.setdefault(sign * coeff, sp.Symbol(f"k{len(table)}"))


def compact(coeff, monomial):
    """The shorter of two forms of coefficient × monomial: factored, or collected by masses.

    Factoring finds products like (m1 + m2 + m3 + m4)(p0x² + p0y²); for a sum with a
    rational factor in front SymPy would distribute that factor again, which collecting by
    the masses avoids."""
    masses = PARAM_FIELDS["link_masses"]
    coeff = coeff.as_expr()
    candidates = [
        sp.factor(coeff) * monomial,
        sp.collect(sp.expand(coeff), masses, evaluate=True, func=sp.factor) * monomial,
    ]
    return min(candidates, key=sp.count_ops)


def rust_number(value):
    value = sp.Rational(value)
    if value.q == 1:
        return f"{value.p}.0"
    return repr(float(value))


def rust_expr(expr):
    """Rust source for a polynomial expression (symbols, rationals, +, *, integer powers)."""
    if expr.is_Symbol:
        return str(expr)
    if expr.is_Number:
        return rust_number(expr)
    if expr.is_Add:
        terms = expr.as_ordered_terms()
        text = rust_expr(terms[0])
        for term in terms[1:]:
            if term.could_extract_minus_sign():
                text += " - " + rust_expr(-term)
            else:
                text += " + " + rust_expr(term)
        return text
    if expr.is_Mul:
        coeff, rest = expr.as_coeff_Mul()
        factors = []
        for f in rest.as_ordered_factors():
            s = rust_expr(f)
            factors.append(f"({s})" if f.is_Add else s)
        body = " * ".join(factors)
        if coeff == 1:
            return body
        if coeff == -1:
            return "-" + body
        return f"{rust_number(coeff)} * {body}"
    if expr.is_Pow:
        assert expr.exp.is_Integer and expr.exp >= 2, expr
        base = rust_expr(expr.base)
        if not expr.base.is_Symbol:
            base = f"({base})"
        return f"{base}.powi({expr.exp})"
    raise ValueError(f"cannot print {expr!r}")


def coordinate_index(symbol):
    return list(map(str, COORDS)).index(str(symbol))


def rate_index(symbol):
    return list(map(str, RATES)).index(str(symbol))


def bindings(used, trig, with_rates, given=()):
    """`let` lines for the parameters, trigonometric values and rates an expression set uses.

    The sine and cosine of the angles in `given` are the function's arguments."""
    names = {str(s) for s in used}
    lines = []
    for field, symbols in PARAM_FIELDS.items():
        pattern = [str(s) if str(s) in names else "_" for s in symbols]
        if any(p != "_" for p in pattern):
            lines.append(f"let [{', '.join(pattern)}] = p.{field};")
    bound = {}  # angle -> (sin name, cos name), for angles with both bound
    for sin_sym, cos_sym, arg in trig:
        has_sin, has_cos = str(sin_sym) in names, str(cos_sym) in names
        if not (has_sin or has_cos):
            continue
        split = next(((a, arg - a) for a in bound if arg - a in bound), None)
        if arg in given:
            pass
        elif split is not None:
            # An angle that is the sum of two bound ones: the addition theorem is exact and
            # cheaper than another sin_cos.
            (s_a, c_a), (s_b, c_b) = bound[split[0]], bound[split[1]]
            if has_sin:
                lines.append(f"let {sin_sym} = {s_a} * {c_b} + {c_a} * {s_b};")
            if has_cos:
                lines.append(f"let {cos_sym} = {c_a} * {c_b} - {s_a} * {s_b};")
        else:
            angle = " + ".join(f"q[{coordinate_index(c)}]" for c in COORDS if arg.has(c))
            angle = f"({angle})" if "+" in angle else angle
            if has_sin and has_cos:
                lines.append(f"let ({sin_sym}, {cos_sym}) = {angle}.sin_cos();")
            elif has_sin:
                lines.append(f"let {sin_sym} = {angle}.sin();")
            else:
                lines.append(f"let {cos_sym} = {angle}.cos();")
        if has_sin and has_cos:
            bound[arg] = (sin_sym, cos_sym)
    if with_rates:
        for k, rate in enumerate(RATES):
            if str(rate) in names:
                lines.append(f"let {rate} = dq[{k}];")
    return lines


def trig_pairs(symbol_to_atom):
    """(sin symbol, cos symbol, angle) for every angle; single coordinates first."""
    by_angle = {}
    for sym, atom in symbol_to_atom.items():
        pair = by_angle.setdefault(atom.args[0], [None, None])
        pair[0 if isinstance(atom, sp.sin) else 1] = sym
    pairs = []
    for arg, (s, c) in by_angle.items():
        s = s or sp.Symbol(trig_name(sp.sin, arg))
        c = c or sp.Symbol(trig_name(sp.cos, arg))
        pairs.append((s, c, arg))
    def key(pair):
        indices = [coordinate_index(c) for c in COORDS if pair[2].has(c)]
        return len(indices), indices

    return sorted(pairs, key=key)


def emit_function(signature, outputs, finish, given=(), table=None):
    """A Rust function computing `outputs` [(target, expr)] with shared subexpressions.

    `finish` holds the lines after the assignments (mirroring, the return value); a single
    output with target None is returned directly. The sine and cosine of the angles in `given`
    are arguments of the function (named as `bindings` would name them). With `table`, the
    parameters enter through the coefficients `k` of `to_polynomials`, read from the argument
    `k`."""
    exprs, symbol_to_atom = to_polynomials([e for _, e in outputs], table)
    replacements, reduced = sp.cse(exprs, symbols=sp.numbered_symbols("t"), order="canonical")
    used = set()
    for _, e in replacements:
        used |= e.free_symbols
    for e in reduced:
        used |= e.free_symbols
    lines = [signature + " {"]
    if table is not None:
        names = {str(s) for s in used}
        pattern = [str(k) if str(k) in names else "_" for k in table.values()]
        lines.append(f"let [{', '.join(pattern)}] = *k;")
    lines += bindings(used, trig_pairs(symbol_to_atom), with_rates="dq:" in signature, given=given)
    lines += [f"let {s} = {rust_expr(e)};" for s, e in replacements]
    for (target, _), e in zip(outputs, reduced):
        # A `None` target is the function's value, written as its tail expression.
        lines.append(rust_expr(e) if target is None else f"{target} = {rust_expr(e)};")
    lines += finish
    lines.append("}")
    ops = sum(sp.count_ops(e) for _, e in replacements) + sum(sp.count_ops(e) for e in reduced)
    return lines, ops


def emit_coefficients(table):
    """The Rust function computing the coefficients `k` of `table` from the parameters."""
    replacements, reduced = sp.cse(
        list(table), symbols=sp.numbered_symbols("t"), order="canonical"
    )
    used = set()
    for _, e in replacements:
        used |= e.free_symbols
    for e in reduced:
        used |= e.free_symbols
    lines = [f"pub(crate) fn coefficients(p: &ArmParams) -> [f64; COEFFICIENTS] {{"]
    lines += bindings(used, [], with_rates=False)
    lines += [f"let {s} = {rust_expr(e)};" for s, e in replacements]
    lines.append("[" + ", ".join(rust_expr(e) for e in reduced) + "]")
    lines.append("}")
    doc = "/// The coefficients `k` of the arm of parameters `p`."
    return [f"pub(crate) const COEFFICIENTS: usize = {len(table)};", "", doc, *lines]


def matrix_outputs(name, matrix, symmetric):
    outputs, mirror = [], []
    for i in range(N):
        for j in range(i if symmetric else 0, N):
            if matrix[i, j] != 0:
                outputs.append((f"{name}[({i}, {j})]", matrix[i, j]))
                if symmetric and i != j:
                    mirror.append(f"{name}[({j}, {i})] = {name}[({i}, {j})];")
    return outputs, mirror


def vector_outputs(name, vector):
    return [(f"{name}[{i}]", e) for i, e in enumerate(vector) if e != 0]


HEADER = f"""\
// @generated
// Generated by crates/arm5r-model/derive/derive.py (SymPy {sp.__version__}); do not edit by hand.
// Regenerate from the workspace root with
//     {REGENERATE}
// `.ci/check-generated` fails when this file differs from a fresh derivation.

//! The arm's M, C and D (docs/model.md, The arm, Full and reduced model) as straight-line code with shared subexpressions.
//!
//! Coordinates q = (x, y, θ, q1..q5); `s_a`/`c_a` are the sine and cosine of the sum of
//! the coordinates named in `a` (`s_q2_q3` = sin(q2 + q3)), `t<n>` are common subexpressions,
//! `k<n>` the coefficients: the combinations of the parameters the terms are linear in.

use crate::{{ArmParams, ArmTerms, Matrix8, Vector8}};
"""


def generate():
    mass, potential = mass_matrix_and_potential()
    coriolis = coriolis_matrix(mass)
    gravity_vector = [potential.diff(c) for c in COORDS]

    m_out, m_mirror = matrix_outputs("m", mass, symmetric=True)
    c_out, _ = matrix_outputs("c", coriolis, symmetric=False)
    d_out = vector_outputs("d", gravity_vector)

    # The coefficients of M, C and D, shared by `mass_matrix` and `dynamics`.
    table = {}
    # The heading's sine and cosine come from the caller, who needs them for the platform too.
    theta = COORDS[2]
    dyn_fn, dyn_ops = emit_function(
        "pub(crate) fn dynamics(k: &[f64; COEFFICIENTS], gravity: f64, q: &Vector8, dq: &Vector8,"
        f" ({trig_name(sp.sin, theta)}, {trig_name(sp.cos, theta)}): (f64, f64)) -> ArmTerms",
        m_out + c_out + d_out,
        m_mirror + ["ArmTerms { m, c, d }"],
        given=(theta,),
        table=table,
    )
    dyn_fn[1:1] = [
        "let mut m = Matrix8::zeros();",
        "let mut c = Matrix8::zeros();",
        "let mut d = Vector8::zeros();",
    ]
    mass_fn, mass_ops = emit_function(
        "pub(crate) fn mass_matrix(k: &[f64; COEFFICIENTS], q: &Vector8) -> Matrix8",
        m_out,
        m_mirror + ["m"],
        table=table,
    )
    mass_fn[1:1] = ["let mut m = Matrix8::zeros();"]
    coefficients_fn = emit_coefficients(table)
    pot_fn, pot_ops = emit_function(
        "pub(crate) fn potential_energy(p: &ArmParams, gravity: f64, q: &Vector8) -> f64",
        [(None, potential)],
        [],
    )
    docs = {
        "coefficients": "/// The number of coefficients `k`: the combinations of the arm's parameters that M, C and D\n"
        "/// are linear in, computed once per arm by `coefficients`.",
        "mass": "/// M_arm(q), docs/model.md, Full and reduced model: the upper triangle, then mirrored.",
        "dyn": "/// M_arm(q), C(q, q̇) (Christoffel, docs/model.md, Full and reduced model) and D(q) = ∂V/∂q in one pass, given\n"
        "/// (sin θ, cos θ) of the heading q[2].",
        "pot": "/// The arm's potential energy V(q) (gravity along -z, docs/model.md, Frames and coordinates).",
    }
    text = "\n".join(
        [HEADER, docs["coefficients"], *coefficients_fn, "", docs["mass"], *mass_fn, "", docs["dyn"], *dyn_fn, "", docs["pot"], *pot_fn, ""]
    )
    stats = {"coefficients": len(table), "M entries": len(m_out), "C entries": len(c_out), "D entries": len(d_out),
             "ops mass_matrix": mass_ops, "ops dynamics": dyn_ops, "ops potential": pot_ops}
    return text, stats


def rustfmt(text):
    """Format with the workspace's rustfmt settings so `cargo fmt --check` accepts the file."""
    result = subprocess.run(
        ["rustfmt", "--edition", "2024", "--config-path", str(WORKSPACE_DIR / "rustfmt.toml")],
        input=text,
        capture_output=True,
        text=True,
        check=False,
    )
    if result.returncode != 0:
        sys.exit(f"rustfmt failed:\n{result.stderr}")
    return result.stdout


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=DEFAULT_OUT, help="Rust file to write")
    args = parser.parse_args()
    start = time.perf_counter()
    text, stats = generate()
    text = rustfmt(text)
    args.out.write_text(text)
    elapsed = time.perf_counter() - start
    summary = ", ".join(f"{k} {v}" for k, v in stats.items())
    print(f"wrote {args.out} ({text.count(chr(10))} lines; {summary}) in {elapsed:.1f} s",
          file=sys.stderr)


if __name__ == "__main__":
    main()
