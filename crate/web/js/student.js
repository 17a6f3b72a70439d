// The JavaScript half of the student-code API (`lab.setStudentCode`, see crate/web/src/api/student.rs):
// the `gv` snapshot each student function receives, its matrix helper `gv.la`, and the guarded call that
// times a student function and checks what it returned. The wasm module imports these functions; students
// read them here to know exactly what `gv` holds and what each helper does.
//
// Conventions: a matrix is an array of rows (`m[i][j]`), a vector a plain array of numbers. Every helper
// returns fresh plain arrays (students may modify them) and throws an Error naming the helper and the
// sizes when the sizes do not fit.

const isMatrix = (a) => Array.isArray(a) && a.length > 0 && Array.isArray(a[0]);
const isVector = (a) => (Array.isArray(a) || ArrayBuffer.isView(a)) && !isMatrix(a);
const size = (a) => (isMatrix(a) ? `${a.length}×${a[0].length}` : isVector(a) ? `${a.length} (vector)` : typeof a);

function fail(helper, message) {
  throw new Error(`la.${helper}: ${message}`);
}

function matrixOrFail(helper, m) {
  if (!isMatrix(m)) fail(helper, `expected a matrix (an array of rows), got ${size(m)}`);
  const cols = m[0].length;
  for (const row of m) {
    if (row.length !== cols) fail(helper, `rows of different lengths (${cols} and ${row.length})`);
  }
  return cols;
}

/** Element-wise combination of two values of the same shape (vectors or matrices). */
function zip(helper, a, b, op) {
  if (isMatrix(a) !== isMatrix(b) || a.length !== b.length) fail(helper, `sizes ${size(a)} and ${size(b)} differ`);
  if (!isMatrix(a)) return Array.from(a, (x, i) => op(x, b[i]));
  return a.map((row, i) => {
    if (row.length !== b[i].length) fail(helper, `sizes ${size(a)} and ${size(b)} differ`);
    return Array.from(row, (x, j) => op(x, b[i][j]));
  });
}

/** Gauss–Jordan elimination with partial pivoting: solves a x = b for the columns of b (a matrix). */
function eliminate(helper, a, b) {
  const n = a.length;
  if (matrixOrFail(helper, a) !== n) fail(helper, `expected a square matrix, got ${size(a)}`);
  const m = a.map((row, i) => [...row, ...b[i]]);
  const width = m[0].length;
  const scale = Math.max(...a.map((row) => Math.max(...row.map(Math.abs))), Number.MIN_VALUE);
  for (let col = 0; col < n; col++) {
    let pivot = col;
    for (let r = col + 1; r < n; r++) if (Math.abs(m[r][col]) > Math.abs(m[pivot][col])) pivot = r;
    if (!(Math.abs(m[pivot][col]) > 1e-14 * scale)) fail(helper, `the ${n}×${n} matrix is singular`);
    [m[col], m[pivot]] = [m[pivot], m[col]];
    const p = m[col][col];
    for (let j = col; j < width; j++) m[col][j] /= p;
    for (let r = 0; r < n; r++) {
      const f = m[r][col];
      if (r === col || f === 0) continue;
      for (let j = col; j < width; j++) m[r][j] -= f * m[col][j];
    }
  }
  return m.map((row) => row.slice(n));
}

/**
 * `gv.la`: small linear algebra on arrays of rows (matrices) and plain arrays (vectors).
 * - `mul(a, b)`: matrix × matrix, matrix × vector (a vector), vector × matrix (row vector times matrix, a
 *   vector), or either times a number (scales it).
 * - `transpose(m)`: the transpose of a matrix.
 * - `inv(m)`: the inverse of a square matrix (Gauss–Jordan with partial pivoting); throws when singular.
 * - `solve(a, b)`: x with a x = b, for a square `a` and a vector or matrix `b`; throws when `a` is singular.
 * - `eye(n)`: the n×n identity. `zeros(n)`: a vector of n zeros; `zeros(n, m)`: an n×m zero matrix.
 * - `add(a, b)`, `sub(a, b)`: element-wise, same shapes. `scale(a, s)`: every element times the number s.
 * - `dot(u, v)`: the dot product of two vectors of one length. `cross(u, v)`: of two 3-vectors.
 * - `norm(v)`: the Euclidean length of a vector (the Frobenius norm of a matrix).
 */
export const la = Object.freeze({
  mul(a, b) {
    if (typeof b === 'number') return la.scale(a, b);
    if (typeof a === 'number') return la.scale(b, a);
    if (isMatrix(a)) {
      const inner = matrixOrFail('mul', a);
      if (isMatrix(b)) {
        const cols = matrixOrFail('mul', b);
        if (b.length !== inner) fail('mul', `${size(a)} times ${size(b)}: sizes do not fit`);
        return a.map((row) => {
          const out = new Array(cols).fill(0);
          for (let k = 0; k < inner; k++) for (let j = 0; j < cols; j++) out[j] += row[k] * b[k][j];
          return out;
        });
      }
      if (!isVector(b) || b.length !== inner) fail('mul', `${size(a)} times ${size(b)}: sizes do not fit`);
      return a.map((row) => row.reduce((sum, x, k) => sum + x * b[k], 0));
    }
    if (isVector(a) && isMatrix(b)) {
      const cols = matrixOrFail('mul', b);
      if (a.length !== b.length) fail('mul', `${size(a)} times ${size(b)}: sizes do not fit`);
      const out = new Array(cols).fill(0);
      for (let k = 0; k < a.length; k++) for (let j = 0; j < cols; j++) out[j] += a[k] * b[k][j];
      return out;
    }
    return fail('mul', `cannot multiply ${size(a)} by ${size(b)} (use la.dot for two vectors)`);
  },
  transpose(m) {
    const cols = matrixOrFail('transpose', m);
    return Array.from({ length: cols }, (_, j) => m.map((row) => row[j]));
  },
  inv(m) {
    const n = m.length;
    return eliminate('inv', m, la.eye(n));
  },
  solve(a, b) {
    if (isMatrix(b)) {
      if (b.length !== a.length) fail('solve', `${size(a)} and ${size(b)}: sizes do not fit`);
      return eliminate('solve', a, b);
    }
    if (!isVector(b) || b.length !== a.length) fail('solve', `${size(a)} and ${size(b)}: sizes do not fit`);
    return eliminate('solve', a, Array.from(b, (x) => [x])).map((row) => row[0]);
  },
  eye(n) {
    return Array.from({ length: n }, (_, i) => Array.from({ length: n }, (_, j) => (i === j ? 1 : 0)));
  },
  zeros(n, m) {
    if (m === undefined) return new Array(n).fill(0);
    return Array.from({ length: n }, () => new Array(m).fill(0));
  },
  add(a, b) {
    return zip('add', a, b, (x, y) => x + y);
  },
  sub(a, b) {
    return zip('sub', a, b, (x, y) => x - y);
  },
  scale(a, s) {
    if (typeof s !== 'number') fail('scale', `the factor must be a number, got ${typeof s}`);
    return isMatrix(a) ? a.map((row) => Array.from(row, (x) => x * s)) : Array.from(a, (x) => x * s);
  },
  dot(u, v) {
    if (!isVector(u) || !isVector(v) || u.length !== v.length) fail('dot', `sizes ${size(u)} and ${size(v)} differ`);
    let sum = 0;
    for (let i = 0; i < u.length; i++) sum += u[i] * v[i];
    return sum;
  },
  cross(u, v) {
    if (!isVector(u) || !isVector(v) || u.length !== 3 || v.length !== 3) {
      fail('cross', `expected two 3-vectors, got ${size(u)} and ${size(v)}`);
    }
    return [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]];
  },
  norm(v) {
    const flat = isMatrix(v) ? v.flat() : Array.from(v);
    return Math.sqrt(flat.reduce((sum, x) => sum + x * x, 0));
  },
});

/** The number of entries `buildGv` reads; student.rs writes exactly this many, in this order. */
export const GV_LENGTH = 3 + 6 + 6 + 3 + 9 + 36 + 36 + 6 + 6 + 6 + 7 * 12 + 3 + 3 + 3 + 9 + 5 * 6 + 2 + 6 + 6 + 6 + 3;

/**
 * `gv`, the read-only snapshot of one tick, from the numbers student.rs packs (`data`, a Float64Array of
 * GV_LENGTH entries). Fields (SI units, base frame; matrices are arrays of rows):
 * - `t` [s], `dt` [s] (the servo period), `tick` (servo ticks since the last reset)
 * - `q` [rad], `dq` [rad/s]: the joint angles and rates (6 each)
 * - `x` [m]: the wrist centre; `R`: R06 (3×3), the wrist's orientation
 * - `J`: the wrist-centre Jacobian (6×6, rows [v; ω]); `dJdq`: J̇ q̇ [m/s², rad/s²] (6)
 * - `A`: the mass matrix [kg·m²] (6×6, with the rotor inertia when `rotorInertia` is on)
 * - `b`: the Coriolis and centrifugal torque b(q, q̇) [N·m], `G`: the gravity torque G(q) [N·m] (6 each)
 * - `frames`: 7 entries `{ R, p }`, base-from-frame i for i = 0 (the base) … 6; `R` 3×3 (frame i's axes as
 *   columns), `p` [m] its origin
 * - `singularities`: `{ head, elbow, wrist }`, the lock flags the lab has set this tick
 * - `singularityFunctions`: `{ head, elbow, wrist }` = a2c2 + a3c23 + d4s23 [m], d4c3 − a3s3 [m], s5
 * - `singularityBound`: `{ head, elbow, wrist }`, the bounds the flags are set below (same units)
 * - `goal`: `{ position [m], R (3×3) }`, the pose the mode steers to: the goal in `goto` and `track` (its
 *   end, not the moving point of the trajectory), the pose captured on entering `hold`
 * - `kp`, `kv`: the operational-space gains (6: x, y, z, rx, ry, rz); `kpJoint`, `kvJoint`, `dqMax` [rad/s] (6)
 * - `vMax` [m/s], `wMax` [rad/s]: the goto's velocity limits
 * - `jointLimits`: `{ lower [6], upper [6] }` [rad]; `torqueLimits` [N·m] (6)
 * - `la`: the matrix helper above
 */
export function buildGv(data) {
  if (data.length !== GV_LENGTH) throw new Error(`buildGv: got ${data.length} numbers, expected ${GV_LENGTH}`);
  let at = 0;
  const { freeze } = Object;
  // Plain frozen arrays, filled by loops (a typed-array view per field, or a generic deep freeze over
  // Object.keys, costs several times more per tick).
  const take = (n) => {
    const out = new Array(n);
    for (let i = 0; i < n; i++) out[i] = data[at++];
    return freeze(out);
  };
  const one = () => data[at++];
  const rows = (n, m) => {
    const out = new Array(n);
    for (let i = 0; i < n; i++) out[i] = take(m);
    return freeze(out);
  };
  const flags = () => freeze({ head: one() !== 0, elbow: one() !== 0, wrist: one() !== 0 });
  const triple = () => freeze({ head: one(), elbow: one(), wrist: one() });
  const t = one();
  const dt = one();
  const tick = one();
  const q = take(6);
  const dq = take(6);
  const x = take(3);
  const R = rows(3, 3);
  const J = rows(6, 6);
  const A = rows(6, 6);
  const b = take(6);
  const G = take(6);
  const dJdq = take(6);
  const frames = new Array(7);
  for (let i = 0; i < 7; i++) frames[i] = freeze({ R: rows(3, 3), p: take(3) });
  const singularities = flags();
  const singularityFunctions = triple();
  const goal = freeze({ position: take(3), R: rows(3, 3) });
  const kp = take(6);
  const kv = take(6);
  const kpJoint = take(6);
  const kvJoint = take(6);
  const dqMax = take(6);
  const vMax = one();
  const wMax = one();
  const jointLimits = freeze({ lower: take(6), upper: take(6) });
  const torqueLimits = take(6);
  const singularityBound = triple();
  return freeze({
    t, dt, tick, q, dq, x, R, J, A, b, G, dJdq, frames: freeze(frames), singularities, singularityFunctions,
    goal, kp, kv, kpJoint, kvJoint, dqMax, vMax, wMax, jointLimits, torqueLimits, singularityBound,
    la, // shared by every gv, and frozen itself
  });
}

const OWN_FILE = import.meta.url;

/** What a student function threw, shortened: "Error: boom (line 12)". Never throws. */
function describeThrown(thrown) {
  let text;
  let line = null;
  try {
    if (thrown instanceof Error || (thrown && typeof thrown === 'object' && 'message' in thrown)) {
      text = `${String(thrown.name ?? 'Error')}: ${String(thrown.message)}`;
      const stack = String(thrown.stack ?? '');
      // The first frame outside this file: where the student's code threw (or called what threw).
      for (const frame of stack.split('\n').slice(1)) {
        if (frame.includes(OWN_FILE)) continue;
        const match = frame.match(/:(\d+):(\d+)\)?\s*$/);
        if (match) line = Number(match[1]);
        break;
      }
    } else if (typeof thrown === 'string') {
      text = `'${thrown}'`;
    } else {
      text = String(thrown);
    }
  } catch {
    text = 'a value that cannot be read';
  }
  if (text.length > 120) text = `${text.slice(0, 119)}…`;
  return line === null ? text : `${text} (line ${line})`;
}

function kind(v) {
  if (v === null) return 'null';
  if (Array.isArray(v)) return `an array of ${v.length}`;
  if (v instanceof Promise) return 'a Promise (the functions must not be async)';
  return typeof v === 'object' ? 'an object' : `${typeof v === 'undefined' ? 'undefined' : `a ${typeof v}`}`;
}

/** Checks that `v` is 6 finite numbers; returns them as a Float64Array, or a string saying what is wrong. */
function sixNumbers(v) {
  if (!Array.isArray(v) && !(v instanceof Float64Array)) return `returned ${kind(v)}; expected an array of 6 numbers`;
  if (v.length !== 6) return `returned an array of ${v.length} values; expected 6 numbers`;
  const out = new Float64Array(6);
  for (let i = 0; i < 6; i++) {
    const x = v[i];
    if (typeof x !== 'number') return `returned ${kind(x)} at [${i}]; expected 6 numbers`;
    if (!Number.isFinite(x)) return `returned ${x} at [${i}]; expected finite numbers`;
    out[i] = x;
  }
  return out;
}

/**
 * Checks that `v` is S: 0 to 6 rows of 6 finite numbers (the handout's S has n′ = 6 − the number of locks
 * set rows, `nPrime`, named in the messages); returns them row-major, or a string saying what is wrong.
 */
function selectionRows(v, nPrime) {
  const expected = `expected an array of rows of 6 numbers (the handout's S has n′ = ${nPrime} rows now)`;
  if (!Array.isArray(v)) return `returned ${kind(v)}; ${expected}`;
  const isRow = (row) => Array.isArray(row) || row instanceof Float64Array;
  const count = (n) => `${n} ${n === 1 ? 'row' : 'rows'}`;
  if (v.length > 6 && isRow(v[0])) {
    return `returned ${count(v.length)}; expected at most 6 rows of 6 numbers (n′ = ${nPrime} now)`;
  }
  if (v.length > 6 || !v.every(isRow)) return `returned an array of ${v.length} that is not an array of rows; ${expected}`;
  const widths = [...new Set(v.map((row) => row.length))];
  if (widths.some((w) => w !== 6)) {
    return `returned ${count(v.length)} of ${widths.join(', ')} numbers; expected ${count(v.length)} of 6 numbers`;
  }
  const out = new Float64Array(v.length * 6);
  for (let i = 0; i < v.length; i++) {
    for (let j = 0; j < 6; j++) {
      const x = v[i][j];
      if (typeof x !== 'number') return `returned ${kind(x)} at row ${i}, column ${j}; expected numbers`;
      if (!Number.isFinite(x)) return `returned ${x} at row ${i}, column ${j}; expected finite numbers`;
      out[i * 6 + j] = x;
    }
  }
  return out;
}

/**
 * Calls a student function `fn` (with `self` as `this`) on `gv` and, when given, `fPrime` (a 6-array),
 * and checks its result: `rows` ≥ 0 asks for S (0 to 6 rows of 6 numbers; `rows` is the handout's n′, named
 * in messages), −1 for 6 numbers (Γ0, τ).
 * Returns `{ value }` (a Float64Array, row-major) or `{ error }` (what went wrong, without the function's
 * name), and `ms`, the call's wall-clock duration (student.rs applies the time limit).
 */
export function callStudent(fn, self, gv, fPrime, rows) {
  const start = performance.now();
  let result;
  try {
    result = fPrime === undefined ? fn.call(self, gv) : fn.call(self, gv, Array.from(fPrime));
  } catch (thrown) {
    return { error: `threw ${describeThrown(thrown)}`, ms: performance.now() - start };
  }
  const ms = performance.now() - start;
  let checked;
  try {
    checked = rows >= 0 ? selectionRows(result, rows) : sixNumbers(result);
  } catch (thrown) {
    checked = `returned a value whose reading threw ${describeThrown(thrown)}`;
  }
  return typeof checked === 'string' ? { error: checked, ms } : { value: checked, ms };
}
