// Loads web/pkg/puma_lab.js in Node exactly as spec/js-api.md shows (initSync on the wasm bytes).
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const pkg = path.resolve(here, '../../web/pkg');
const lab = await import(path.join(pkg, 'puma_lab.js'));
lab.initSync({ module: fs.readFileSync(path.join(pkg, 'puma_lab_bg.wasm')) });

export const { pumaModel } = lab;
export default lab;

/** Asserts |a − b| ≤ tol element-wise, naming the field and index in the message. */
export function assertClose(assert, actual, expected, tol, what) {
  assert.equal(actual.length, expected.length, `${what}: length ${actual.length}, expected ${expected.length}`);
  actual.forEach((a, i) => {
    const err = Math.abs(a - expected[i]);
    assert.ok(err <= tol, `${what}[${i}]: got ${a}, expected ${expected[i]}, error ${err} > ${tol}`);
  });
}
