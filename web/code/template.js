// PUMA Lab, lab 5: your singularity handling.
//
// This file is an ES module. Press Run and the lab calls the functions you export here instead of its own;
// delete (or rename) one and the lab goes back to its own version of that function, so you can write them
// one at a time. As it stands, the file runs but does nothing useful: the arm is treated as if it never
// lost a direction, and in a singular scenario (try "wrist lock" or "head lock") the torque goes over the
// limits. Your job: in every scenario the status strip stays "within the limits" (peak |τ|/limit at most
// 1 with the torque limit off, the basic test) and the arm reaches its goal; "Check my code" tries them all.
//
// Every function receives `gv`, a fresh read-only snapshot of the lab at this servo tick, named like the
// course's globals. Matrices are arrays of rows (gv.J[i][j]), vectors plain arrays, units SI:
//   gv.q, gv.dq            joint angles [rad] and rates [rad/s] (6 each)
//   gv.x, gv.R             wrist-centre position [m] and R06 (3×3), in the base frame
//   gv.J, gv.A             Jacobian at the wrist (rows [v; ω]) and the mass matrix (6×6 each)
//   gv.G, gv.b             gravity and Coriolis/centrifugal torques [N·m]
//   gv.frames[i]           { R, p }: frame i (0 = base … 6) in the base frame; R's columns are its axes
//   gv.singularities       { head, elbow, wrist }: the locks the lab considers the arm to be in now
//   gv.goal                { position, R }: where the operational-space goal is
//   gv.kp, gv.kv           operational gains (6); gv.kpJoint, gv.kvJoint, gv.dqMax joint-space ones
//   gv.dt, gv.t            servo period and time [s]; gv.jointLimits, gv.torqueLimits
//   gv.la                  small matrix helpers: mul, transpose, inv, solve, eye, zeros, add, sub, scale,
//                          dot, cross, norm (on arrays of rows and plain arrays)
// Return plain numbers. Anything else (a throw, the wrong shape, NaN or Infinity) stops the lab, and the
// banner and this editor say which function did it.

// The selection matrix S: one row per direction the arm can still move in, n′ = 6 − (number of locks)
// rows of 6 numbers, orthonormal and orthogonal to every singular direction (rows act on [v; ω]).
// Called each tick of an operational-space mode while at least one lock is on.
//
// Work it out one lock at a time: write down the singular direction as a 6-vector (where does the arm
// lose its motion? the handout's "Singularities in the PUMA" says which frame axis it lies along), then
// pick n′ unit vectors perpendicular to it. Choosing those vectors along the axes of a joint frame
// (gv.frames[i].R's columns) makes each lock a couple of rows, and the three locks combine without a
// special case for every combination.
export function getNonsingularSelection(gv) {
  // Placeholder: keep all six directions (no treatment), which is exactly what fails at a singularity.
  return gv.la.eye(6);
}

// The escape torque Γ0 [N·m] (6 numbers): a joint torque that moves the arm within its null space, out
// of the lock(s) and toward the goal. The lab projects it into the null space of S·J for you, so it may
// be rough. Called each tick of an operational-space mode while at least one lock is on.
//
// fPrime is f′, the acceleration the mode asks of the wrist, rows [v; ω]; fPrime / kp is a fair guess of
// the displacement Δx still to go. For each lock that is on, choose a joint displacement Δq that leaves
// it in the goal's favour (which joints move the arm without moving the wrist there?), scaled by how much
// of Δx points along the lock's singular direction; add them, and turn the sum into a torque with a
// joint-space PD law through A (damping the joint velocity as well).
export function getEscapeTorque(gv, fPrime) {
  // Placeholder: no escape.
  return [0, 0, 0, 0, 0, 0];
}

// The whole command τ [N·m] (6 numbers), in place of the lab's law; leave it commented out to have the
// lab apply the handout's equations (1)–(3) with your S and Γ0 (the README lists the terms it adds,
// gravity among them). Called every tick of an operational-space mode, in a lock or not.
//
// Outside every lock: the plain operational-space law with the full Jacobian. In a lock: reduce J with S,
// form the reduced Λ, and add Γ0 through the null-space projection. Remember gravity.
//
// export function opDynamics(gv, fPrime) {
//   const { la } = gv;
//   ...
// }
