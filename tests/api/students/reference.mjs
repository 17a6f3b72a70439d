// A reference solution of the assignment, written as a student would, against `gv` and `gv.la` only (the
// lab's student-code API). Not shipped to students: tests/api/student-code.test.mjs runs it on every
// preset and compares it with the lab's own (Rust) solution.
//
// - getNonsingularSelection: S from frame axes, n′ = 6 − (number of locks) orthonormal rows orthogonal to
//   the singular directions (head: y1; elbow: the radial direction x/|x|; wrist: rotation about x4).
// - getEscapeTorque: the handout's per-lock null-space displacements Δq, summed, through a
//   velocity-saturated joint PD: Γ0 = A(−kv(q̇ − q̇d)), q̇d = (kp/kv) Δq clipped to dqMax.
// - opDynamics: outside every lock the plain law τ = A J⁻¹(f′ − J̇q̇) + b + G; inside, equations (1)–(3):
//   J_r = S J, Λ_r = (J_r A⁻¹ J_rᵀ)⁻¹, τ = J_rᵀ Λ_r S (f′ − J̇q̇) + (I − J_rᵀ Λ_r J_r A⁻¹) Γ0 + b + G.

/** Elbow offset a3 and forearm length d4 [m], from the model document (AKB 1986). */
const A3 = -0.0203;
const D4 = 0.4331;
/** q3 at which the elbow is straight (d4 c3 − a3 s3 = 0) [rad]. */
const STRAIGHT_ELBOW = Math.atan2(D4, A3);
/** A displacement beyond which an escape runs at full strength: 5 cm, and 0.2 rad for rotations. */
const LINEAR_SCALE = 0.05;
const ANGULAR_SCALE = 0.2;
/** Joint rates above this count as "already moving" when a direction is chosen [rad/s]. */
const TURNING = 0.05;
const DEG = Math.PI / 180;

const column = (m, j) => m.map((row) => row[j]);
const normalize = (la, v) => la.scale(v, 1 / la.norm(v));
const count = (gv) => Object.values(gv.singularities).filter(Boolean).length;

/** The rotation vector that turns R into Rgoal (base frame), from the quaternion of Rgoal Rᵀ, short way. */
function rotationVector(la, rGoal, r) {
  const e = la.mul(rGoal, la.transpose(r));
  const trace = e[0][0] + e[1][1] + e[2][2];
  // Shepperd: pick the largest of w², x², y², z² to divide by.
  let w, x, y, z;
  if (trace > Math.max(e[0][0], e[1][1], e[2][2])) {
    w = Math.sqrt(1 + trace) / 2;
    [x, y, z] = [(e[2][1] - e[1][2]) / (4 * w), (e[0][2] - e[2][0]) / (4 * w), (e[1][0] - e[0][1]) / (4 * w)];
  } else if (e[0][0] >= e[1][1] && e[0][0] >= e[2][2]) {
    x = Math.sqrt(1 + e[0][0] - e[1][1] - e[2][2]) / 2;
    [w, y, z] = [(e[2][1] - e[1][2]) / (4 * x), (e[0][1] + e[1][0]) / (4 * x), (e[0][2] + e[2][0]) / (4 * x)];
  } else if (e[1][1] >= e[2][2]) {
    y = Math.sqrt(1 - e[0][0] + e[1][1] - e[2][2]) / 2;
    [w, x, z] = [(e[0][2] - e[2][0]) / (4 * y), (e[0][1] + e[1][0]) / (4 * y), (e[1][2] + e[2][1]) / (4 * y)];
  } else {
    z = Math.sqrt(1 - e[0][0] - e[1][1] + e[2][2]) / 2;
    [w, x, y] = [(e[1][0] - e[0][1]) / (4 * z), (e[0][2] + e[2][0]) / (4 * z), (e[1][2] + e[2][1]) / (4 * z)];
  }
  const sign = w < 0 ? -1 : 1;
  const v = [x * sign, y * sign, z * sign];
  const s = la.norm(v);
  if (s < 1e-12) return la.scale(v, 2);
  return la.scale(v, (2 * Math.atan2(s, w * sign)) / s);
}

/**
 * Δx, the displacement still to go [m; rad]. The handout suggests f′/kp; under the goto's velocity
 * saturation f′ is about zero once the arm moves, so this uses the pose error to the goal itself.
 */
function poseError(gv) {
  const { la } = gv;
  return [...la.sub(gv.goal.position, gv.x), ...rotationVector(la, gv.goal.R, gv.R)];
}

/** The turn φ0 + kπ of joint i that is shortest and keeps the joint 5° inside its limits. */
function turnWithinLimits(gv, i, phi0) {
  const base = phi0 - Math.PI * Math.round(phi0 / Math.PI);
  const turns = [base, base - Math.PI, base + Math.PI, base - 2 * Math.PI, base + 2 * Math.PI]
    .sort((a, b) => Math.abs(a) - Math.abs(b));
  const q = gv.q[i];
  const within = (t) => q + t >= gv.jointLimits.lower[i] + 5 * DEG && q + t <= gv.jointLimits.upper[i] - 5 * DEG;
  // A joint already turning keeps its direction (else a goal near ±90° flips the choice each tick).
  const keeps = (t) => Math.abs(gv.dq[i]) <= TURNING || Math.abs(t) < 1e-9 || Math.sign(t) === Math.sign(gv.dq[i]);
  return turns.find((t) => within(t) && keeps(t) && Math.abs(t) <= Math.PI) ?? turns.find(within) ?? 0;
}

export function getNonsingularSelection(gv) {
  return selectionFor(gv, gv.singularities);
}

/** S for the locks `{ head, elbow, wrist }` (which need not be the flags set now). */
export function selectionFor(gv, { head, elbow, wrist }) {
  const { la } = gv;
  const e = la.eye(3);
  const x1 = column(gv.frames[1].R, 0);
  const y1 = column(gv.frames[1].R, 1);
  const radial = normalize(la, gv.x);
  let linear;
  if (head && elbow) {
    linear = [normalize(la, la.cross(y1, radial))]; // the one direction orthogonal to both
  } else if (head) {
    linear = [x1, e[2]]; // the handout's example: (c1, s1, 0) and z0
  } else if (elbow) {
    const a = normalize(la, la.sub(e[2], la.scale(radial, la.dot(radial, e[2])))); // z0 off the radial
    linear = [a, la.cross(radial, a)];
  } else {
    linear = e;
  }
  const angular = wrist ? [column(gv.frames[4].R, 1), column(gv.frames[4].R, 2)] : e;
  return [...linear.map((v) => [...v, 0, 0, 0]), ...angular.map((w) => [0, 0, 0, ...w])];
}

export function getEscapeTorque(gv, fPrime) {
  return escapeFor(gv, gv.singularities);
}

/** Γ0 for the locks `locks` (which need not be the flags set now). */
export function escapeFor(gv, locks) {
  const { la } = gv;
  const dx = poseError(gv);
  const [dp, dphi] = [dx.slice(0, 3), dx.slice(3)];
  const dq = la.zeros(6);
  if (locks.elbow) {
    // Straighten when the goal is farther from the base than the wrist, else bend.
    const radial = la.dot(dp, normalize(la, gv.x));
    const strength = Math.min(Math.abs(radial) / LINEAR_SCALE, 1);
    const bend = gv.q[2] - STRAIGHT_ELBOW;
    let dq3;
    if (radial > 0) {
      dq3 = -bend * strength;
    } else {
      // Keep an existing bend's side; from a straight elbow bend so that q2 moves away from its nearest
      // limit (q2 turns opposite to q3).
      const toUpper = gv.jointLimits.upper[1] - gv.q[1];
      const toLower = gv.q[1] - gv.jointLimits.lower[1];
      let side;
      if (Math.abs(bend) > 0.5 * DEG) side = Math.sign(bend);
      else if (Math.abs(gv.dq[2]) > TURNING) side = Math.sign(gv.dq[2]);
      else side = Math.abs(toUpper - toLower) < 10 * DEG || toUpper < toLower ? 1 : -1;
      dq3 = side * 0.5 * strength;
    }
    dq[2] += dq3;
    dq[1] -= dq3; // the handout's Δq2 = −Δq3
  }
  if (locks.head) {
    // Turn q1 until the horizontal part of Δx lies along ±x1 (across y1, the singular direction).
    const x1 = column(gv.frames[1].R, 0);
    const y1 = column(gv.frames[1].R, 1);
    const [along, across] = [la.dot(dp, x1), la.dot(dp, y1)];
    if (Math.hypot(along, across) > 1e-9) {
      dq[0] += turnWithinLimits(gv, 0, Math.atan2(across, along)) * Math.min(Math.abs(across) / LINEAR_SCALE, 1);
    }
  }
  if (locks.wrist) {
    // Turn q4 (and q6 back) until the rotation axis of Δx, projected on (x4, y4), lies along ±y4.
    const [x4, y4] = [column(gv.frames[4].R, 0), column(gv.frames[4].R, 1)];
    const [a, b] = [la.dot(dphi, x4), la.dot(dphi, y4)];
    if (Math.hypot(a, b) > 1e-9) {
      const dq4 = turnWithinLimits(gv, 3, Math.atan2(-a, b)) * Math.min(Math.abs(a) / ANGULAR_SCALE, 1);
      dq[3] += dq4;
      dq[5] -= dq4;
    }
  }
  // Velocity-saturated joint PD toward q + Δq, decoupled by A ("don't worry about b or G").
  const acceleration = dq.map((d, i) => {
    const [kp, kv, limit] = [gv.kpJoint[i], gv.kvJoint[i], gv.dqMax[i]];
    if (!(kv > 0)) return 0;
    const desired = Math.max(-limit, Math.min(limit, (kp / kv) * d));
    return -kv * (gv.dq[i] - desired);
  });
  return la.mul(gv.A, acceleration);
}

export function opDynamics(gv, fPrime) {
  if (count(gv) === 0) return plainLaw(gv, fPrime);
  return singularLaw(gv, fPrime, getNonsingularSelection(gv), getEscapeTorque(gv, fPrime));
}

/** The plain law τ = A J⁻¹(f′ − J̇q̇) + b + G. */
export function plainLaw(gv, fPrime) {
  const { la } = gv;
  return la.add(la.mul(gv.A, la.solve(gv.J, la.sub(fPrime, gv.dJdq))), la.add(gv.b, gv.G));
}

/** Equations (1)–(3) for the selection S and escape torque Γ0, keeping b and J̇q̇. */
export function singularLaw(gv, fPrime, S, gamma0) {
  const { la } = gv;
  const f = la.sub(fPrime, gv.dJdq); // the Coriolis part of ẍ = J q̈ + J̇ q̇
  const Jr = la.mul(S, gv.J); // (1)
  const AinvJrT = la.solve(gv.A, la.transpose(Jr));
  const lambdaR = la.inv(la.mul(Jr, AinvJrT)); // (2)
  const task = la.mul(la.transpose(Jr), la.mul(lambdaR, la.mul(S, f)));
  // (I − J_rᵀ Λ_r J_r A⁻¹) Γ0, with J_r A⁻¹ = (A⁻¹ J_rᵀ)ᵀ (A is symmetric).
  const nullSpace = la.sub(gamma0, la.mul(la.transpose(Jr), la.mul(lambdaR, la.mul(la.transpose(AinvJrT), gamma0))));
  return la.add(la.add(task, nullSpace), la.add(gv.b, gv.G)); // (3), with b and J̇q̇ kept
}
