// Runs one preset the way `cargo xtask scenarios` does (8 s at the servo rate, torque limit off) and
// reports what the README's table reports: time to goal (within 5 mm and 2° for good), final errors and
// the peak torque ratio. Shared by tests/api/student-code.test.mjs and tests/bench/tick.mjs.

export const SECONDS = 8;
const POSITION_TOL = 0.005;
const ANGLE_TOL = (2 * Math.PI) / 180;

/** The angle [rad] between two unit quaternions [w, x, y, z] (the short way). */
export function angleBetween(a, b) {
  const dot = Math.abs(a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]);
  return 2 * Math.acos(Math.min(1, dot));
}

/**
 * Loads `preset` in a fresh `Lab(settings)` running `code` (student code, or null for the lab's own) and
 * runs it, `every` ticks between looks (1 = exactly as the README's table). Returns { timeToGoal,
 * positionError [m], angleError [rad], peak, diverged, message }.
 */
export function runPreset(Lab, preset, { settings = {}, code = null, every = 1 } = {}) {
  const lab = new Lab(settings);
  lab.setStudentCode(code);
  lab.loadPreset(preset);
  const ticks = Math.round(SECONDS * lab.settings().servoRate);
  let timeToGoal = null;
  let s = lab.state();
  for (let k = 0; k < ticks; k += every) {
    if (lab.step(every) < every) break;
    s = lab.state();
    const ep = Math.hypot(...s.goal.position.map((g, i) => g - s.position[i]));
    const er = angleBetween(s.goal.orientation, s.orientation);
    if (ep < POSITION_TOL && er < ANGLE_TOL) timeToGoal ??= s.time;
    else timeToGoal = null;
  }
  const last = lab.state();
  const out = {
    timeToGoal: last.diverged ? null : timeToGoal,
    positionError: Math.hypot(...last.goal.position.map((g, i) => g - last.position[i])),
    angleError: angleBetween(last.goal.orientation, last.orientation),
    peak: last.torqueRatioPeak,
    diverged: last.diverged,
    message: last.message,
  };
  lab.free();
  return out;
}
