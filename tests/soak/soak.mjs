// The soak for `cargo xtask soak`: one Lab in the wasm build, driven for a wall-clock duration through
// seeded episodes (a preset, or a random goal in a random mode, with now and then a valid settings change),
// each up to 8 simulated seconds. Prints a progress line every minute and, last, one JSON line: real-time
// factor, wasm memory at the start and the end, episodes, goals reached, divergences (and those with
// singularity handling on, with a few of their messages: the plain law is expected to diverge).
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
const pkg = process.env.PUMA_LAB_PKG || path.join(root, 'web/pkg');
const lab = await import(path.join(pkg, 'puma_lab.js'));
const { memory } = lab.initSync({ module: fs.readFileSync(path.join(pkg, 'puma_lab_bg.wasm')) });
const { Lab } = lab;

const seconds = Number(process.env.PUMA_LAB_SOAK_SECONDS || 3600);
let seed = Number(process.env.PUMA_LAB_SOAK_SEED || 1) >>> 0;
const random = () => {
  seed = (seed + 0x6d2b79f5) >>> 0;
  let t = seed;
  t = Math.imul(t ^ (t >>> 15), t | 1);
  t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
  return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
};
const pick = (list) => list[Math.floor(random() * list.length)];
const between = (lo, hi) => lo + (hi - lo) * random();

const PRESETS = Lab.presets().map((p) => p.name);
const MODES = ['njgoto', 'jgoto', 'ngoto', 'goto', 'track'];
const LOWER = [-2.79, -3.93, -0.79, -1.92, -1.75, -4.64];
const UPPER = [2.79, 0.79, 3.93, 2.97, 1.75, 4.64];
const insideLimits = () => LOWER.map((lo, i) => between(lo + 0.2 * (UPPER[i] - lo), UPPER[i] - 0.2 * (UPPER[i] - lo)));

const memoryStart = memory.buffer.byteLength;
const l = new Lab();
const totals = { episodes: 0, reached: 0, diverged: 0, divergedHandlingOn: 0, ticks: 0, simulated: 0, settingsChanges: 0 };
/** The first few divergences with singularity handling on (the plain law is expected to diverge). */
const samples = [];
const started = process.hrtime.bigint();
const wall = () => Number(process.hrtime.bigint() - started) / 1e9;
let nextReport = 60;

/** Whether the lab is at its goal: joints within 2e-3 rad, or the wrist within 5 mm and 2°. */
function atGoal(s, joint) {
  if (joint) return s.q.every((q, i) => Math.abs(q - s.jointGoal[i]) < 2e-3);
  const dp = Math.hypot(...s.position.map((x, i) => x - s.goal.position[i]));
  const dot = Math.abs(s.orientation.reduce((sum, x, i) => sum + x * s.goal.orientation[i], 0));
  return dp < 5e-3 && 2 * Math.acos(Math.min(1, dot)) < (2 * Math.PI) / 180;
}

while (wall() < seconds) {
  if (random() < 0.2) {
    l.setSettings({
      rotorInertia: random() < 0.8,
      singularityHandling: random() < 0.9,
      singularityBlend: random() < 0.8,
      torqueLimit: random() < 0.3,
      servoRate: pick([500, 1000, 1000, 2000]),
    });
    totals.settingsChanges++;
  }
  let joint = false;
  if (random() < 0.4) {
    l.loadPreset(pick(PRESETS));
  } else {
    l.reset(insideLimits());
    const mode = pick(MODES);
    joint = mode.includes('j');
    l.setMode(mode);
    if (joint) l.setJointGoal(insideLimits());
    else l.setGoal({ position: [between(0.2, 0.6), between(-0.4, 0.4), between(0.0, 0.8)] });
  }
  const rate = l.settings().servoRate;
  let reached = false;
  for (let t = 0; t < 8 && !reached; t += 0.5) {
    const ran = l.step(Math.round(0.5 * rate));
    totals.ticks += ran;
    const s = l.state();
    if (s.diverged) break;
    reached = atGoal(s, joint);
  }
  const s = l.state();
  totals.simulated += s.time;
  totals.episodes++;
  if (s.diverged) {
    totals.diverged++;
    const settings = l.settings();
    if (settings.singularityHandling) {
      totals.divergedHandlingOn++;
      if (samples.length < 5) samples.push({ mode: s.mode, settings: JSON.stringify(settings).slice(0, 300), message: s.message });
    }
  } else if (reached) totals.reached++;
  if (wall() >= nextReport) {
    nextReport += 60;
    console.log(`soak: ${wall().toFixed(0)} s: ${totals.episodes} episodes, ${totals.reached} reached, ` +
      `${totals.diverged} diverged, real-time factor ${(totals.simulated / wall()).toFixed(0)}×, ` +
      `wasm memory ${(memory.buffer.byteLength / 2 ** 20).toFixed(1)} MiB`);
  }
}
const elapsed = wall();
console.log(JSON.stringify({
  wallSeconds: elapsed,
  simulatedSeconds: totals.simulated,
  realTimeFactor: totals.simulated / elapsed,
  ticks: totals.ticks,
  episodes: totals.episodes,
  goalsReached: totals.reached,
  divergences: totals.diverged,
  divergencesWithHandlingOn: totals.divergedHandlingOn,
  divergenceSamples: samples,
  settingsChanges: totals.settingsChanges,
  memoryStartBytes: memoryStart,
  memoryEndBytes: memory.buffer.byteLength,
}));
