// A student who does nothing about the singularities: S = I (every direction kept, six rows whatever
// the locks) and Γ0 = 0; the lab's switching law then runs the plain law's equations at the locks. It
// must fail the handout's basic test in the singular presets (tests/api/student-code.test.mjs).

export function getNonsingularSelection(gv) {
  return gv.la.eye(6);
}

export function getEscapeTorque(gv) {
  return gv.la.zeros(6);
}
