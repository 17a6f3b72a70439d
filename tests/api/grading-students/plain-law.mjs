// No singularity treatment at all: opDynamics is the plain law τ = A J⁻¹ f′ + b + G everywhere (it
// solves J x = f′ even in a lock, where J is nearly singular and the torque grows without bound).
export function opDynamics(gv, fPrime) {
  const { la } = gv;
  return la.add(la.add(la.mul(gv.A, la.solve(gv.J, fPrime)), gv.b), gv.G);
}
