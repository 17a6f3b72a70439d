// pumaModel from Node: the sanity values of spec/puma560-model.md and the input checks of spec/js-api.md.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { pumaModel, assertClose } from './load.mjs';

const READY = [0, -Math.PI / 2, Math.PI / 2, 0, 0, 0];
const SAMPLE = [0.3, -0.8, 1.2, 0.5, -0.7, 0.2];
const QD = [0.5, -0.4, 0.3, -0.2, 0.6, -0.1];
const TOL = 5.1e-7;

const diag = (m) => [0, 1, 2, 3, 4, 5].map((i) => m[i * 6 + i]);

test('q = 0 matches the sanity table', () => {
  const m = pumaModel([0, 0, 0, 0, 0, 0], QD);
  assertClose(assert, m.wristPosition, [0.4115, 0.1501, 0.4331], 1e-12, 'wristPosition');
  assertClose(assert, m.flangePosition, [0.4115, 0.1501, 0.4331 + 0.05625], 1e-12, 'flangePosition');
  assertClose(assert, m.rotation, [1, 0, 0, 0, 1, 0, 0, 0, 1], 1e-15, 'rotation');
  assertClose(assert, m.gravity, [0, -36.985809, 0.248929, 0, 0, 0], TOL, 'gravity');
  assertClose(assert, diag(m.massMatrix), [3.133208, 2.062442, 0.336242, 0.00164, 0.000642, 0.00004], TOL, 'diag A');
  assertClose(assert, [m.massMatrix[1 * 6 + 2]], [0.32528514], 5.1e-9, 'A[2,3]');
  assertClose(assert, m.coriolis, [0.077415, -0.144604, -0.150411, 0, -0.000495, 0], TOL, 'coriolis');
  assert.equal(m.singularityFunctions.wrist, 0, 'q = 0 is a wrist lock');
});

test('ready and sample poses match the sanity table', () => {
  const ready = pumaModel(READY, QD);
  assertClose(assert, ready.wristPosition, [-0.0203, 0.1501, 0.8649], TOL, 'ready wristPosition');
  assertClose(assert, ready.gravity, [0, -0.775235, 0.248929, 0, 0, 0], TOL, 'ready gravity');
  assertClose(assert, ready.coriolis, [0.006357, 0.00199, 0.000916, 0, 0.000015, 0], TOL, 'ready coriolis');
  const sample = pumaModel(SAMPLE, QD);
  assertClose(assert, sample.wristPosition, [0.386306, 0.276616, 0.716571], TOL, 'sample wristPosition');
  assertClose(assert, sample.gravity, [0, -29.73303, -3.056648, -0.003398, 0.009379, 0], TOL, 'sample gravity');
  assertClose(assert, diag(sample.massMatrix), [2.562523, 2.770783, 0.335679, 0.001724, 0.000642, 0.00004], TOL, 'sample diag A');
  assertClose(assert, sample.coriolis, [-0.312463, -0.331978, -0.109182, 0.000139, -0.000713, 0], TOL, 'sample coriolis');
  assertClose(assert, [sample.jacobianDeterminant], [-0.0220525], 5.1e-8, 'sample det J');
});

test('shapes, row-major layout and defaults', () => {
  const m = pumaModel(SAMPLE);
  for (const [field, n] of [['wristPosition', 3], ['flangePosition', 3], ['rotation', 9], ['jacobian', 36],
    ['flangeJacobian', 36], ['massMatrix', 36], ['rotorInertia', 6], ['gravity', 6], ['coriolis', 6]]) {
    assert.ok(Array.isArray(m[field]), `${field} is an array`);
    assert.equal(m[field].length, n, `${field} has ${n} entries`);
  }
  assert.deepEqual(m.coriolis, [0, 0, 0, 0, 0, 0], 'qd defaults to zeros');
  // The wrist-centre Jacobian's upper-right block (rows v, columns q4..q6) is zero: row-major layout.
  for (let r = 0; r < 3; r++) for (let c = 3; c < 6; c++) assert.equal(m.jacobian[r * 6 + c], 0, `J[${r},${c}]`);
  assertClose(assert, m.rotorInertia, [1.140764, 4.754246, 0.862426, 0.202354, 0.181052, 0.205826], TOL, 'rotorInertia');
  const f = m.singularityFunctions;
  const product = 0.4318 * f.head * f.elbow * f.wrist;
  assert.ok(Math.abs(product - m.jacobianDeterminant) < 1e-12, `det J ${m.jacobianDeterminant} vs a2·head·elbow·s5 ${product}`);
  assert.ok(Float64Array.from(SAMPLE) && pumaModel(Float64Array.from(SAMPLE)).gravity[1] === m.gravity[1], 'Float64Array input');
});

test('bad input throws an Error naming the argument', () => {
  const cases = [
    [() => pumaModel([0, 0, 0, 0, 0]), /pumaModel: q has length 5, expected 6/],
    [() => pumaModel([0, 0, NaN, 0, 0, 0]), /pumaModel: q\[2\] = NaN is not a finite number/],
    [() => pumaModel([0, 0, 0, Infinity, 0, 0]), /pumaModel: q\[3\] = Infinity is not a finite number/],
    [() => pumaModel('000000'), /pumaModel: q must be an array of numbers, got a string/],
    [() => pumaModel([0, '1', 0, 0, 0, 0]), /pumaModel: q\[1\] is a string/],
    [() => pumaModel(), /pumaModel: q must be an array of numbers, got undefined/],
    [() => pumaModel(SAMPLE, [0, 0, 0]), /pumaModel: qd has length 3, expected 6/],
    [() => pumaModel(SAMPLE, [0, 0, 0, 0, 0, -Infinity]), /pumaModel: qd\[5\] = -Infinity is not a finite number/],
  ];
  for (const [call, pattern] of cases) {
    assert.throws(call, (error) => error instanceof Error && pattern.test(error.message),
      `expected an Error matching ${pattern}`);
  }
});
