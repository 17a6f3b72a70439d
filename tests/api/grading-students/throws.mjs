// A student whose getNonsingularSelection throws at every call.
export function getNonsingularSelection(gv) {
  throw new Error(`no S yet at t = ${gv.t}`);
}
