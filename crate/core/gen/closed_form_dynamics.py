#!/usr/bin/env python3
"""Generates crate/core/src/model/closed_form.rs: A(q), b(q, q̇) + G(q) and G(q) of the PUMA 560 in
closed form, for this lab's parameters (crate/core/src/model/puma560.rs).

Run from the repository root:  python3 crate/core/gen/closed_form_dynamics.py  (needs sympy, from PyPI).

The expressions are derived symbolically in the sines s_i, cosines c_i and rates qd_i: the link frames of
the modified-DH chain (AKB 1986), then the composite-rigid-body algorithm for A and the Newton–Euler
recursions for b + G and G, with every parameter an exact rational, so that the zeros of the model (the
zero offsets and link lengths, the centres of mass on the axes, link 1's mass folded into the base, the
three wrist axes through one point) vanish from the algebra. sympy's common-subexpression elimination
then turns the three results into straight-line code. The result is exact for these parameters (it is
the same algebra, not an approximation); `tests/closed_form_dynamics.rs` checks it against the general
RNEA and CRBA of `dynamics.rs` on random states.
"""
import pathlib
import sys

import sympy as sp

# ---- The model: the values of crate/core/src/model/puma560.rs, as exact decimals. ------------------
R = sp.Rational
DOF = 6
SIN_ALPHA = [0, -1, 0, 1, -1, 1]
COS_ALPHA = [1, 0, 1, 0, 0, 0]
A2, A3, D2, D3, D4 = R("0.4318"), R("-0.0203"), R("0.2435"), R("-0.0934"), R("0.4331")
LINK_A = [0, 0, A2, A3, 0, 0]
LINK_D = [0, D2, D3, D4, 0, 0]
GRAVITY = R("9.81")
MASS = [R(0), R("17.4"), R("4.8"), R("0.82"), R("0.34"), R("0.09")]
COM = [
    [0, 0, 0],
    ["0.068", "0.006", "-0.016"],
    [0, "-0.070", "0.014"],
    [0, 0, "-0.019"],
    [0, 0, 0],
    [0, 0, "0.032"],
]
INERTIA = [
    [0, 0, "0.35"],
    ["0.13", "0.524", "0.539"],
    ["0.066", "0.0125", "0.086"],
    ["1.8e-3", "1.8e-3", "1.3e-3"],
    ["0.3e-3", "0.3e-3", "0.4e-3"],
    ["0.15e-3", "0.15e-3", "0.04e-3"],
]


def exact(x):
    return R(str(x)) if not isinstance(x, sp.Basic) else x


COM = [sp.Matrix([exact(v) for v in row]) for row in COM]
INERTIA = [sp.diag(*[exact(v) for v in row]) for row in INERTIA]

s = sp.symbols("s0:6")
c = sp.symbols("c0:6")
qd = sp.symbols("qd0:6")
Z = sp.Matrix([0, 0, 1])


def rotation(i):
    """R(i−1, i) = Rx(α) Rz(q) of the modified-DH step (puma560.rs, kinematics.rs)."""
    sa, ca, sq, cq = SIN_ALPHA[i], COS_ALPHA[i], s[i], c[i]
    return sp.Matrix([[cq, -sq, 0], [ca * sq, ca * cq, -sa], [sa * sq, sa * cq, ca]])


def translation(i):
    sa, ca = SIN_ALPHA[i], COS_ALPHA[i]
    return sp.Matrix([LINK_A[i], -sa * LINK_D[i], ca * LINK_D[i]])


PARENT_R = [rotation(i) for i in range(DOF)]
PARENT_P = [translation(i) for i in range(DOF)]


def cross(a, b):
    return a.cross(b)


def mass_matrix():
    """CRBA in the base frame about the base origin (the algorithm of dynamics.rs's `mass_matrix`)."""
    base_r, base_p = [], []
    r, p = sp.eye(3), sp.zeros(3, 1)
    for i in range(DOF):
        p = r * PARENT_P[i] + p
        r = r * PARENT_R[i]
        base_r.append(r)
        base_p.append(p)
    axes = [(base_r[i][:, 2], cross(base_p[i], base_r[i][:, 2])) for i in range(DOF)]
    a = [[None] * DOF for _ in range(DOF)]
    mass, first, inertia = 0, sp.zeros(3, 1), sp.zeros(3, 3)
    for j in reversed(range(DOF)):
        com = base_r[j] * COM[j] + base_p[j]
        mass += MASS[j]
        first += MASS[j] * com
        inertia += base_r[j] * INERTIA[j] * base_r[j].T
        inertia += MASS[j] * (sp.eye(3) * (com.T * com)[0] - com * com.T)
        z_j, v_j = axes[j]
        f = mass * v_j + cross(z_j, first)
        n = cross(first, v_j) + inertia * z_j
        for i in range(j + 1):
            z_i, m_i = axes[i]
            a[i][j] = (z_i.T * n)[0] + (m_i.T * f)[0]
    return a


def rnea(with_rates, gravity):
    """Newton–Euler with q̈ = 0, each quantity in its own link's frame (dynamics.rs's
    `inverse_dynamics`)."""
    omega = sp.zeros(3, 1)
    omega_dot = sp.zeros(3, 1)
    v_dot = sp.Matrix([0, 0, GRAVITY if gravity else 0])
    forces, moments = [], []
    for i in range(DOF):
        rt = PARENT_R[i].T
        p = PARENT_P[i]
        rate = qd[i] if with_rates else 0
        omega_parent = rt * omega
        v_dot = rt * (cross(omega_dot, p) + cross(omega, cross(omega, p)) + v_dot)
        omega_dot = rt * omega_dot + cross(omega_parent, Z * rate)
        omega = omega_parent + Z * rate
        com = COM[i]
        v_dot_com = cross(omega_dot, com) + cross(omega, cross(omega, com)) + v_dot
        forces.append(MASS[i] * v_dot_com)
        moments.append(INERTIA[i] * omega_dot + cross(omega, INERTIA[i] * omega))
    tau = [None] * DOF
    f, n = sp.zeros(3, 1), sp.zeros(3, 1)
    for i in reversed(range(DOF)):
        if i + 1 < DOF:
            f_child = PARENT_R[i + 1] * f
            n_child = PARENT_R[i + 1] * n + cross(PARENT_P[i + 1], f_child)
        else:
            f_child, n_child = sp.zeros(3, 1), sp.zeros(3, 1)
        f = f_child + forces[i]
        n = moments[i] + n_child + cross(COM[i], forces[i])
        tau[i] = n[2]
    return tau


def literal(x):
    v = float(x)
    text = repr(v)
    if "e" not in text and "." not in text:
        text += ".0"
    return text + "_f64" if text.lstrip("-").isdigit() else text


def rust(expr, names):
    """A Rust expression for `expr`, with symbols renamed through `names`."""
    if expr.is_Symbol:
        return names[expr]
    if expr.is_Number:
        text = literal(expr)
        return f"({text})" if text.startswith("-") else text
    if expr.is_Add:
        terms = [rust(t, names) for t in expr.args]
        out = terms[0]
        for t in terms[1:]:
            out = f"{out} - {t[2:-1]}" if t.startswith("(-") and t.endswith(")") and "(" not in t[2:-1] else f"{out} + {t}"
        return f"({out})"
    if expr.is_Mul:
        num = [a for a in expr.args if a.is_Number]
        rest = [a for a in expr.args if not a.is_Number]
        factors = [rust(a, names) for a in rest]
        if num:
            k = num[0]
            if k == -1:
                return "(-" + " * ".join(factors) + ")"
            factors.insert(0, rust(k, names))
        return "(" + " * ".join(factors) + ")"
    if expr.is_Pow:
        base, e = expr.args
        b = rust(base, names)
        if e.is_Integer and 2 <= e <= 4:
            return "(" + " * ".join([b] * int(e)) + ")"
        raise ValueError(f"unexpected power {expr}")
    raise ValueError(f"unexpected expression {expr!r}")


def function(name, doc, outputs, args, result_type, build):
    """One Rust function: the CSE of `outputs`, then `build(list of output expressions)`."""
    replacements, reduced = sp.cse(outputs, symbols=sp.numbered_symbols("t"), optimizations="basic")
    names = {}
    for k in range(DOF):
        names[s[k]] = f"s[{k}]"
        names[c[k]] = f"c[{k}]"
        names[qd[k]] = f"qd[{k}]"
    lines = [*doc, f"pub fn {name}({args}) -> {result_type} {{"]
    ops = 0
    for sym, value in replacements:
        names[sym] = str(sym)
        lines.append(f"    let {sym} = {rust(value, names)};")
        ops += sp.count_ops(value)
    ops += sum(sp.count_ops(e) for e in reduced)
    lines.append("    " + build([rust(e, names) for e in reduced]))
    lines.append("}")
    return lines, ops


def main():
    out = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "crate/core/src/model/closed_form.rs")
    a = mass_matrix()
    upper = [a[i][j] for i in range(DOF) for j in range(i, DOF)]
    b_plus_g = rnea(True, True)
    g = rnea(False, True)
    mass_lines, mass_ops = function(
        "mass_matrix",
        ["/// A(q) without rotor inertia [kg·m²], from the sines `s` and cosines `c` of the joint angles."],
        upper,
        "s: &[f64; DOF], c: &[f64; DOF]",
        "MassMatrix",
        lambda e: "let upper = [" + ", ".join(e) + "];\n    symmetric(&upper)",
    )
    bg_lines, bg_ops = function(
        "coriolis_and_gravity",
        ["/// b(q, q̇) + G(q) [N·m], from the sines `s`, cosines `c` and rates `qd` [rad/s]."],
        b_plus_g,
        "s: &[f64; DOF], c: &[f64; DOF], qd: &Joints",
        "Joints",
        lambda e: "Joints::new(" + ", ".join(e) + ")",
    )
    g_lines, g_ops = function(
        "gravity_torque",
        ["/// G(q) [N·m], from the sines `s` and cosines `c` of the joint angles."],
        g,
        "s: &[f64; DOF], c: &[f64; DOF]",
        "Joints",
        lambda e: "Joints::new(" + ", ".join(e) + ")",
    )
    header = [
        "//! A(q), b(q, q̇) + G(q) and G(q) of the PUMA 560 in closed form, for this lab's parameters.",
        "//!",
        "//! GENERATED by `python3 crate/core/gen/closed_form_dynamics.py` (sympy): do not edit by hand; change",
        "//! the generator (or `puma560.rs` and the generator's copy of its constants) and run it again. The",
        "//! expressions are the composite-rigid-body and Newton–Euler algorithms carried out symbolically in",
        "//! sin q_i, cos q_i and q̇_i with exact parameters (the model's zeros fold away), then reduced to",
        "//! common subexpressions by sympy's CSE, in straight-line code:",
        f"//! about {mass_ops} operations for A, {bg_ops} for b + G, {g_ops} for G.",
        "//! `tests/closed_form_dynamics.rs` checks them against `dynamics.rs` on random states.",
        "",
        "#![allow(clippy::all, clippy::pedantic, clippy::nursery, unused_parens)]",
        "#![cfg_attr(rustfmt, rustfmt_skip)]",
        "",
        "use super::puma560::DOF;",
        "use crate::math::{Joints, MassMatrix};",
        "",
        "/// The symmetric 6×6 matrix whose upper triangle, row by row, is `upper`.",
        "fn symmetric(upper: &[f64; 21]) -> MassMatrix {",
        "    let mut a = MassMatrix::zeros();",
        "    let mut k = 0;",
        "    for i in 0..DOF {",
        "        for j in i..DOF {",
        "            a[(i, j)] = upper[k];",
        "            a[(j, i)] = upper[k];",
        "            k += 1;",
        "        }",
        "    }",
        "    a",
        "}",
        "",
    ]
    text = "\n".join(header + mass_lines + [""] + bg_lines + [""] + g_lines) + "\n"
    out.write_text(text)
    print(f"wrote {out}: A {mass_ops} ops, b + G {bg_ops} ops, G {g_ops} ops")


if __name__ == "__main__":
    main()
