"""A tiny expression DAG: constants fold, x·0 = 0, x·1 = x, x + 0 = x, equal subexpressions are one node,
and subexpressions equal by sin² + cos² = 1 are one node (or a constant)."""
from fractions import Fraction

_table = {}
_nodes = []


class E:
    __slots__ = ("op", "args", "value", "id", "uses", "poly")

    def __init__(self, op, args=(), value=None):
        self.op, self.args, self.value = op, args, value
        self.id = len(_nodes)
        self.uses = 0
        _nodes.append(self)

    # --- construction with folding ---
    def __add__(self, o): return add(self, lift(o))
    def __radd__(self, o): return add(lift(o), self)
    def __sub__(self, o): return add(self, neg(lift(o)))
    def __rsub__(self, o): return add(lift(o), neg(self))
    def __mul__(self, o): return mul(self, lift(o))
    def __rmul__(self, o): return mul(lift(o), self)
    def __neg__(self): return neg(self)


# ---- Each node's value as a polynomial in the symbols, reduced by sin² + cos² = 1. ----------------------
# A polynomial is a dict from monomials (sorted tuples of (symbol, power)) to exact coefficients, with every
# s_i of power at most 1 (s_i² is written 1 − c_i², which makes the form unique). Two nodes with the same
# polynomial are one node, a node whose polynomial is a constant is that constant, and one whose
# polynomial is a multiple of a kept node's is a product with that node: so the identity folds, e.g.
# c·(k c) − s·(−k s) = k and c·(k s) − s·(k c) = 0. Polynomials past MAX_TERMS terms are not kept (their
# nodes are compared by structure only).
MAX_TERMS = 400
_by_poly = {}


def _reduce(monomial, coefficient, out):
    """Adds coefficient · monomial to `out`, with each s_i² replaced by 1 − c_i²."""
    for k, (name, power) in enumerate(monomial):
        if name[0] == "s" and power >= 2:
            cosine = "c" + name[1:]
            rest = dict(monomial[:k] + monomial[k + 1:])
            if power > 2:
                rest[name] = power - 2
            _reduce(tuple(sorted(rest.items())), coefficient, out)
            rest[cosine] = rest.get(cosine, 0) + 2
            _reduce(tuple(sorted(rest.items())), -coefficient, out)
            return
    total = out.get(monomial, 0) + coefficient
    if total == 0:
        out.pop(monomial, None)
    else:
        out[monomial] = total


def _poly(op, args, value):
    if op == "const":
        return {(): value} if value != 0 else {}
    if op == "sym":
        return {((value, 1),): Fraction(1)}
    polys = [a.poly for a in args]
    if any(q is None for q in polys):
        return None
    if op == "neg":
        return {m: -k for m, k in polys[0].items()}
    if op in ("add", "sub"):
        out = dict(polys[0])
        sign = 1 if op == "add" else -1
        for m, k in polys[1].items():
            _reduce(m, sign * k, out)
        return out if len(out) <= MAX_TERMS else None
    if op == "mul":
        if len(polys[0]) * len(polys[1]) > 8 * MAX_TERMS:
            return None
        out = {}
        for m1, k1 in polys[0].items():
            for m2, k2 in polys[1].items():
                merged = dict(m1)
                for name, power in m2:
                    merged[name] = merged.get(name, 0) + power
                _reduce(tuple(sorted(merged.items())), k1 * k2, out)
        return out if len(out) <= MAX_TERMS else None
    raise ValueError(op)


def _key(poly):
    """The polynomial up to a constant factor, and that factor (its first term's coefficient)."""
    lead = poly[min(poly)]
    return frozenset((m, k / lead) for m, k in poly.items()), lead


_scaling = False


def node(op, args=(), value=None):
    key = (op, tuple(a.id for a in args), value)
    hit = _table.get(key)
    if hit is not None:
        return hit
    poly = _poly(op, args, value)
    if poly is not None and op not in ("const", "sym"):
        if not poly:
            return const(0)
        if len(poly) == 1 and () in poly:
            return const(poly[()])
        shape, lead = _key(poly)
        kept = _by_poly.get(shape)
        if kept is not None:
            same, same_lead = kept
            ratio = lead / same_lead
            if ratio == 1:
                _table[key] = same
                return same
            global _scaling
            if not _scaling:
                # A multiple of a kept node: one product (or negation) instead of this subexpression.
                _scaling = True
                try:
                    scaled = neg(same) if ratio == -1 else mul(const(ratio), same)
                finally:
                    _scaling = False
                _table[key] = scaled
                return scaled
    hit = E(op, tuple(args), value)
    hit.poly = poly
    _table[key] = hit
    if poly is not None and poly:
        _by_poly.setdefault(_key(poly)[0], (hit, _key(poly)[1]))
    return hit


def const(v):
    return node("const", (), Fraction(v))


def sym(name):
    return node("sym", (), name)


def lift(x):
    return x if isinstance(x, E) else const(Fraction(str(x)) if isinstance(x, float) else x)


def is_const(x, v=None):
    return x.op == "const" and (v is None or x.value == v)


def neg(a):
    if a.op == "const":
        return const(-a.value)
    if a.op == "neg":
        return a.args[0]
    if a.op == "mul" and is_const(a.args[0]):
        return mul(const(-a.args[0].value), a.args[1])
    return node("neg", (a,))


def add(a, b):
    if is_const(a, 0): return b
    if is_const(b, 0): return a
    if a.op == "const" and b.op == "const": return const(a.value + b.value)
    if b.op == "neg" and a.op != "neg":
        return node("sub", (a, b.args[0]))
    if a.op == "neg" and b.op != "neg":
        return node("sub", (b, a.args[0]))
    if a.op == "neg" and b.op == "neg":
        return neg(add(a.args[0], b.args[0]))
    if a.id > b.id: a, b = b, a
    return node("add", (a, b))


def mul(a, b):
    if is_const(a, 0) or is_const(b, 0): return const(0)
    if is_const(a, 1): return b
    if is_const(b, 1): return a
    if is_const(a, -1): return neg(b)
    if is_const(b, -1): return neg(a)
    if a.op == "const" and b.op == "const": return const(a.value * b.value)
    if a.op == "neg": return neg(mul(a.args[0], b))
    if b.op == "neg": return neg(mul(a, b.args[0]))
    if b.op == "const": a, b = b, a
    if a.op == "const" and b.op == "mul" and is_const(b.args[0]):
        return mul(const(a.value * b.args[0].value), b.args[1])
    if a.op != "const" and a.id > b.id: a, b = b, a
    return node("mul", (a, b))


ZERO = None


class V:
    """A 3-vector of expressions."""
    def __init__(self, x): self.x = [lift(e) for e in x]
    def __getitem__(self, i): return self.x[i]
    def __add__(self, o): return V([a + b for a, b in zip(self.x, o.x)])
    def __sub__(self, o): return V([a - b for a, b in zip(self.x, o.x)])
    def __neg__(self): return V([-a for a in self.x])
    def scale(self, k): return V([lift(k) * a for a in self.x])
    def dot(self, o):
        out = const(0)
        for a, b in zip(self.x, o.x): out = out + a * b
        return out
    def cross(self, o):
        a, b = self.x, o.x
        return V([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


class M:
    """A 3×3 matrix of expressions, by rows."""
    def __init__(self, rows): self.r = [[lift(e) for e in row] for row in rows]
    def __mul__(self, o):
        if isinstance(o, V):
            return V([V(row).dot(o) for row in self.r])
        cols = o.T().r
        return M([[V(row).dot(V(col)) for col in cols] for row in self.r])
    def __add__(self, o): return M([[a + b for a, b in zip(r1, r2)] for r1, r2 in zip(self.r, o.r)])
    def T(self): return M([[self.r[j][i] for j in range(3)] for i in range(3)])
    def col(self, j): return V([self.r[i][j] for i in range(3)])
    def scale(self, k): return M([[lift(k) * a for a in row] for row in self.r])


def eye(): return M([[1, 0, 0], [0, 1, 0], [0, 0, 1]])
def zeros3(): return V([0, 0, 0])
def zeros33(): return M([[0] * 3 for _ in range(3)])


def literal(v):
    text = repr(float(v))
    return text


def emit(outputs, names):
    """Straight-line Rust for `outputs`: one `let` per node used more than once, inlined otherwise."""
    order, seen = [], set()
    def visit(e):
        if e.id in seen: return
        seen.add(e.id)
        for a in e.args: visit(a)
        order.append(e)
    for o in outputs: visit(o)
    uses = {}
    for e in order:
        for a in e.args: uses[a.id] = uses.get(a.id, 0) + 1
    text, lines, ops = {}, [], 0
    k = 0
    for e in order:
        if e.op == "const":
            v = literal(e.value)
            text[e.id] = f"({v})" if v.startswith("-") else v
            continue
        if e.op == "sym":
            text[e.id] = names[e.value]
            continue
        ops += 1
        a = [text[x.id] for x in e.args]
        expr = {"add": lambda: f"{a[0]} + {a[1]}", "sub": lambda: f"{a[0]} - {a[1]}",
                "mul": lambda: f"{a[0]} * {a[1]}", "neg": lambda: f"-{a[0]}"}[e.op]()
        if uses.get(e.id, 0) > 1:
            name = f"t{k}"; k += 1
            lines.append(f"    let {name} = {expr};")
            text[e.id] = name
        else:
            text[e.id] = f"({expr})"
    return lines, [text[o.id] for o in outputs], ops
