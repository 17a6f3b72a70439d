#!/usr/bin/env python3
"""Generates crate/core/src/model/closed_form.rs: A(q), b(q, q̇) + G(q) and G(q) of the PUMA 560 in
closed form, for this lab's parameters (crate/core/src/model/puma560.rs).

Run from the repository root:  python3 crate/core/gen/closed_form_dynamics.py  (plain Python 3, no packages).

The expressions are derived symbolically in the sines s_i, cosines c_i and rates qd_i: the link frames of
the modified-DH chain (AKB 1986), then the composite-rigid-body algorithm for A and the Newton–Euler
recursions for b + G and G, carried out on an expression graph (`expr.py`) whose every parameter is an
exact fraction, so that the zeros of the model (the zero offsets and link lengths, the centres of mass on
the axes, link 1's mass folded into the base, the three wrist axes through one point, α = 0 or ±π/2)
vanish from the algebra, constants multiply out exactly, and equal subexpressions are one node (common
subexpression elimination), equality including sin² + cos² = 1 (each node's value is also kept as a
polynomial reduced by it: a subexpression that is a constant becomes that constant, and one that is a
multiple of an earlier one becomes a product with it; the symmetric inertias of links 4–6 fold this way).
What is left is written as straight-line code. The result is exact for these
parameters (the same algebra, not an approximation); `tests/closed_form_dynamics.rs` checks it against
the general RNEA and CRBA of `dynamics.rs` on random states, to 1e-12.
"""
import pathlib
import sys

from fractions import Fraction

from expr import M, V, const, emit, eye, sym, zeros3, zeros33

# ---- The model: the values of crate/core/src/model/puma560.rs, as exact decimals. ------------------
R = Fraction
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
    return R(str(x)) if not isinstance(x, Fraction) else x


COM = [V([exact(v) for v in row]) for row in COM]
INERTIA_DIAG = [[exact(v) for v in row] for row in INERTIA]
INERTIA = [M([[d[0], 0, 0], [0, d[1], 0], [0, 0, d[2]]]) for d in INERTIA_DIAG]

s = [sym(f"s{i}") for i in range(DOF)]
c = [sym(f"c{i}") for i in range(DOF)]
qd = [sym(f"qd{i}") for i in range(DOF)]
Z = V([0, 0, 1])


def rotation(i):
    """R(i−1, i) = Rx(α) Rz(q) of the modified-DH step (puma560.rs, kinematics.rs)."""
    sa, ca, sq, cq = SIN_ALPHA[i], COS_ALPHA[i], s[i], c[i]
    return M([[cq, -sq, 0], [ca * sq, ca * cq, -sa], [sa * sq, sa * cq, ca]])


def translation(i):
    sa, ca = SIN_ALPHA[i], COS_ALPHA[i]
    return V([LINK_A[i], -sa * LINK_D[i], ca * LINK_D[i]])


PARENT_R = [rotation(i) for i in range(DOF)]
PARENT_P = [translation(i) for i in range(DOF)]


def cross(a, b):
    return a.cross(b)


def outer(a, b):
    return M([[a[i] * b[j] for j in range(3)] for i in range(3)])


def mass_matrix():
    """The composite-rigid-body algorithm in link coordinates (Featherstone's form of Walker & Orin): the
    composite of links i..6 about frame i's origin, in frame i (mass, first moment, rotational inertia),
    then each column's force and moment carried inward through the parents (`to_parent`'s algebra)."""
    mass = [None] * DOF
    first = [None] * DOF
    inertia = [None] * DOF
    for i in reversed(range(DOF)):
        com = COM[i]
        m = const(MASS[i])
        h = com.scale(MASS[i])
        # The link's own inertia about its frame's origin: I_com + m (|c|² 1 − c cᵀ).
        norm = com.dot(com)
        own = INERTIA[i] + (M([[norm if r == k else 0 for k in range(3)] for r in range(3)]) + outer(com, com).scale(-1)).scale(MASS[i])
        if i + 1 < DOF:
            r, p = PARENT_R[i + 1], PARENT_P[i + 1]
            child_h = r * first[i + 1]
            child_i = r * inertia[i + 1] * r.T()
            mc = mass[i + 1]
            # The child composite's inertia about this frame's origin, p away from its own.
            pp = p.dot(p)
            ph = p.dot(child_h)
            shift = M([[(pp * mc + ph * 2) if a == b else 0 for b in range(3)] for a in range(3)])
            shift = shift + outer(p, p).scale(-1).scale(mc) + outer(p, child_h).scale(-1) + outer(child_h, p).scale(-1)
            m = m + mc
            h = h + p.scale(mc) + child_h
            own = own + child_i + shift
        mass[i], first[i], inertia[i] = m, h, own
    a = [[None] * DOF for _ in range(DOF)]
    for j in range(DOF):
        # A unit acceleration of joint j from rest, about its own axis z through its own origin.
        f = Z.cross(first[j])
        n = inertia[j] * Z
        a[j][j] = n[2]
        for i in reversed(range(j)):
            r, p = PARENT_R[i + 1], PARENT_P[i + 1]
            f = r * f
            n = r * n + cross(p, f)
            a[i][j] = n[2]
    return a


def rnea(with_rates, gravity):
    """Newton–Euler with q̈ = 0, each quantity in its own link's frame (dynamics.rs's
    `inverse_dynamics`)."""
    omega = zeros3()
    omega_dot = zeros3()
    v_dot = V([0, 0, GRAVITY if gravity else 0])
    forces, moments = [], []
    for i in range(DOF):
        rt = PARENT_R[i].T()
        p = PARENT_P[i]
        rate = qd[i] if with_rates else 0
        omega_parent = rt * omega
        v_dot = rt * (cross(omega_dot, p) + cross(omega, cross(omega, p)) + v_dot)
        omega_dot = rt * omega_dot + cross(omega_parent, Z.scale(rate))
        omega = omega_parent + Z.scale(rate)
        com = COM[i]
        v_dot_com = cross(omega_dot, com) + cross(omega, cross(omega, com)) + v_dot
        forces.append(v_dot_com.scale(MASS[i]))
        moments.append(INERTIA[i] * omega_dot + cross(omega, INERTIA[i] * omega))
    tau = [None] * DOF
    f, n = zeros3(), zeros3()
    for i in reversed(range(DOF)):
        if i + 1 < DOF:
            f_child = PARENT_R[i + 1] * f
            n_child = PARENT_R[i + 1] * n + cross(PARENT_P[i + 1], f_child)
        else:
            f_child, n_child = zeros3(), zeros3()
        f = f_child + forces[i]
        n = moments[i] + n_child + cross(COM[i], forces[i])
        tau[i] = n[2]
    return tau


def function(name, doc, outputs, args, result_type, build):
    """One Rust function computing `outputs` in straight-line code; its operation count."""
    names = {}
    for k in range(DOF):
        names[f"s{k}"] = f"s[{k}]"
        names[f"c{k}"] = f"c[{k}]"
        names[f"qd{k}"] = f"qd[{k}]"
    lines, results, ops = emit(outputs, names)
    returns = "" if result_type == "()" else f" -> {result_type}"
    return [*doc, f"pub fn {name}({args}){returns} {{", *lines, "    " + build(results), "}"], ops


def joints(entries):
    """The body that returns six expressions as a `Joints`."""
    return "Joints::new(\n        " + ",\n        ".join(entries) + ",\n    )"


def main():
    out = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "crate/core/src/model/closed_form.rs")
    a = mass_matrix()
    upper = [a[i][j] for i in range(DOF) for j in range(i, DOF)]
    b_plus_g = rnea(True, True)
    g = rnea(False, True)
    mass_lines, mass_ops = function(
        "write_mass_matrix",
        [
            "/// A(q) without rotor inertia [kg·m²], from the sines `s` and cosines `c` of the joint angles, written",
            "/// into `a` (the tick's A is kept, not copied there: a `memory.copy` in wasm).",
        ],
        upper,
        "s: &[f64; DOF], c: &[f64; DOF], a: &mut MassMatrix",
        "()",
        lambda e: "let upper = [\n        " + ",\n        ".join(e) + ",\n    ];\n    fill_symmetric(a, &upper);",
    )
    bg_lines, bg_ops = function(
        "coriolis_and_gravity",
        ["/// b(q, q̇) + G(q) [N·m], from the sines `s`, cosines `c` and rates `qd` [rad/s]."],
        b_plus_g,
        "s: &[f64; DOF], c: &[f64; DOF], qd: &Joints",
        "Joints",
        joints,
    )
    g_lines, g_ops = function(
        "gravity_torque",
        ["/// G(q) [N·m], from the sines `s` and cosines `c` of the joint angles."],
        g,
        "s: &[f64; DOF], c: &[f64; DOF]",
        "Joints",
        joints,
    )
    header = [
        "//! A(q), b(q, q̇) + G(q) and G(q) of the PUMA 560 in closed form, for this lab's parameters.",
        "//!",
        "//! GENERATED by `python3 crate/core/gen/closed_form_dynamics.py`: do not edit by hand; change",
        "//! the generator (or `puma560.rs` and the generator's copy of its constants) and run it again. The",
        "//! expressions are the composite-rigid-body and Newton–Euler algorithms carried out symbolically in",
        "//! sin q_i, cos q_i and q̇_i with exact parameters (the model's zeros and unit factors fold away,",
        "//! constants multiply out, subexpressions equal up to a constant factor, sin² + cos² = 1 included,",
        "//! are computed once), in straight-line code:",
        f"//! {mass_ops} floating-point operations for A, {bg_ops} for b + G, {g_ops} for G.",
        "//! `tests/closed_form_dynamics.rs` checks them against `dynamics.rs` on random states.",
        "",
        "#![allow(clippy::all, clippy::pedantic, clippy::nursery, unused_parens)]",
        "#![cfg_attr(rustfmt, rustfmt_skip)]",
        "",
        "use super::puma560::DOF;",
        "use crate::math::{Joints, MassMatrix};",
        "",
        "/// Writes the symmetric 6×6 matrix whose upper triangle, row by row, is `upper` into `a`.",
        "fn fill_symmetric(a: &mut MassMatrix, upper: &[f64; 21]) {",
        "    let mut k = 0;",
        "    for i in 0..DOF {",
        "        for j in i..DOF {",
        "            a[(i, j)] = upper[k];",
        "            a[(j, i)] = upper[k];",
        "            k += 1;",
        "        }",
        "    }",
        "}",
        "",
        "/// A(q) without rotor inertia [kg·m²], from the sines `s` and cosines `c` of the joint angles.",
        "pub fn mass_matrix(s: &[f64; DOF], c: &[f64; DOF]) -> MassMatrix {",
        "    let mut a = MassMatrix::zeros();",
        "    write_mass_matrix(s, c, &mut a);",
        "    a",
        "}",
        "",
    ]
    text = "\n".join(header + mass_lines + [""] + bg_lines + [""] + g_lines) + "\n"
    out.write_text(text)
    print(f"wrote {out}: A {mass_ops} ops, b + G {bg_ops} ops, G {g_ops} ops")


if __name__ == "__main__":
    main()
