// A student whose getEscapeTorque never returns once a lock is set (the per-scenario timeout must catch it).
export function getEscapeTorque() {
  for (;;) { /* never returns */ }
}
