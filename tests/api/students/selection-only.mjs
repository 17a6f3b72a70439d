// A student who has written only the selection matrix (the handout's step 1) and no escape yet: Γ0 = 0,
// so the arm moves in the n′ directions it can still move in, and nothing moves it out of a lock.
import { getNonsingularSelection } from './reference.mjs';

export { getNonsingularSelection };

export function getEscapeTorque(gv) {
  return gv.la.zeros(6);
}
