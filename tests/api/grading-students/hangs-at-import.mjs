// A student module whose top level never finishes (the grader's import timeout must catch it).
export function getEscapeTorque() {
  return [0, 0, 0, 0, 0, 0];
}
for (;;) { /* never returns */ }
