// The reference student with one improvement on the handout, in its own opDynamics: instead of switching
// at the flags it blends the laws of every subset of locks by a smooth weight per lock (1 inside the
// lock's bound, 0 beyond 1.5 × the bound), as the lab's own solution does, so the torque does not jump when
// a flag switches. S and Γ0 are the reference's (tests/api/students/reference.mjs).
import { escapeFor, getEscapeTorque, getNonsingularSelection, plainLaw, selectionFor, singularLaw } from './reference.mjs';

export { getEscapeTorque, getNonsingularSelection };

/** How far beyond each bound the blend reaches, relative to the bound (the lab's default band). */
const BAND = 0.5;

/** A lock's weight: C¹ smoothstep from 0 at (1 + BAND) × bound to 1 at the bound. */
function weight(value, bound) {
  const t = Math.min(1, Math.max(0, ((1 + BAND) * bound - Math.abs(value)) / (BAND * bound)));
  return t * t * (3 - 2 * t);
}

export function opDynamics(gv, fPrime) {
  const { la } = gv;
  const names = ['head', 'elbow', 'wrist'];
  const w = names.map((k) => weight(gv.singularityFunctions[k], gv.singularityBound[k]));
  let tau = la.zeros(6);
  for (let bits = 0; bits < 8; bits++) {
    const inside = names.map((_, k) => (bits & (1 << k)) !== 0);
    const share = inside.reduce((p, on, k) => p * (on ? w[k] : 1 - w[k]), 1);
    if (share === 0) continue;
    const locks = { head: inside[0], elbow: inside[1], wrist: inside[2] };
    const law = bits === 0 ? plainLaw(gv, fPrime) : singularLaw(gv, fPrime, selectionFor(gv, locks), escapeFor(gv, locks));
    tau = la.add(tau, la.scale(law, share));
  }
  return tau;
}
