// The 3D view in headless Chromium (WebGL2), driven with the mouse as a person would: dragging the goal
// gizmo's x arrow moves the goal along x and the arm follows; dragging a rotate ring turns the goal
// without moving it; a plane handle moves it in its plane; a hovered handle is highlighted; dragging empty
// space orbits the camera and leaves the goal alone; grabbing a link pushes the arm with a spring; touch
// orbits and pinches; the wrist-lock overlay is drawn at the ready pose; a paused view is not drawn again
// until something in it changes, and stays on screen meanwhile.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { labSuite, withLab, frames, screenshot, pixel } from './harness.mjs';

const suite = labSuite();


/** Presses at `from`, moves to `to` in steps (as a hand does), releases. */
async function drag(page, from, to, steps = 12) {
  await page.mouse.move(from[0], from[1]);
  await page.mouse.down();
  for (let k = 1; k <= steps; k++) {
    await page.mouse.move(from[0] + ((to[0] - from[0]) * k) / steps, from[1] + ((to[1] - from[1]) * k) / steps);
    await frames(page);
  }
  await page.mouse.up();
  await frames(page);
}

/** Puts the lab far from singularities in goto mode (the gizmo shows) and waits for it to be drawn. */
async function gotoPose(page) {
  await page.evaluate(() => {
    window.lab.reset([0.3, -0.8, 0.9, 0.5, -0.7, 0.2]);
    window.lab.setMode('goto');
  });
  await frames(page);
}

test('dragging the x arrow moves the goal along x only, and the arm follows', async () => {
  await withLab(suite.browser, suite.server.url, {}, async ({ page, errors }) => {
    await gotoPose(page);
    const before = await page.evaluate(() => window.lab.state());
    const h = await page.evaluate(() => window.labView.gizmoHandles());
    // Drag 25 px along the arrow’s direction on screen (60 px would take the goal beyond reach).
    const [ux, uy] = [h.x[0] - h.center[0], h.x[1] - h.center[1]];
    const n = Math.hypot(ux, uy);
    assert.ok(n > 10, `the x arrow is ${n.toFixed(1)} px long on screen`);
    await drag(page, h.x, [h.x[0] + (25 * ux) / n, h.x[1] + (25 * uy) / n]);
    const after = await page.evaluate(() => window.lab.state());
    const d = after.goal.position.map((x, i) => x - before.goal.position[i]);
    assert.ok(d[0] > 0.02, `the goal moved ${d[0].toFixed(4)} m along x`);
    assert.ok(Math.abs(d[1]) < 1e-12 && Math.abs(d[2]) < 1e-12, `the goal also moved along y/z: ${d}`);
    const turned = Math.max(...after.goal.orientation.map((x, i) => Math.abs(x - before.goal.orientation[i])));
    assert.ok(turned < 1e-12, `a translate drag turned the goal (quaternion changed by ${turned})`);
    // In goto mode the arm follows: step the page's lab and look.
    const s = await page.evaluate(() => { window.lab.step(4000); return window.lab.state(); });
    await frames(page);
    await screenshot(page, 'view-after-x-drag');
    const err = Math.hypot(...s.position.map((x, i) => x - after.goal.position[i]));
    assert.ok(err < 0.005, `the wrist is ${(err * 1000).toFixed(1)} mm from the goal dragged by ${d[0].toFixed(3)} m after 4 s (${JSON.stringify(s.goal.position)} vs ${JSON.stringify(s.position)}, mode ${s.mode}, locks ${JSON.stringify(s.singularities)})`);
    assert.deepEqual(errors, [], `page errors: ${errors.join('\n')}`);
  });
});

test('dragging a rotate ring turns the goal without moving it', async () => {
  await withLab(suite.browser, suite.server.url, {}, async ({ page, errors }) => {
    await gotoPose(page);
    const before = await page.evaluate(() => window.lab.state().goal);
    const h = await page.evaluate(() => window.labView.gizmoHandles());
    // Move along the ring's tangent on screen: perpendicular to the line from the centre.
    const [rx, ry] = [h.rz[0] - h.center[0], h.rz[1] - h.center[1]];
    const n = Math.hypot(rx, ry);
    await drag(page, h.rz, [h.rz[0] - (40 * ry) / n, h.rz[1] + (40 * rx) / n]);
    const after = await page.evaluate(() => window.lab.state().goal);
    assert.deepEqual(after.position, before.position, 'a ring drag moved the goal');
    const dot = Math.abs(after.orientation.reduce((s, x, i) => s + x * before.orientation[i], 0));
    const angle = 2 * Math.acos(Math.min(1, dot));
    assert.ok(angle > 0.1, `the goal turned ${angle.toFixed(3)} rad`);
    assert.deepEqual(errors, [], `page errors: ${errors.join('\n')}`);
  });
});

test('dragging empty space orbits the camera and leaves the goal alone', async () => {
  await withLab(suite.browser, suite.server.url, {}, async ({ page, errors }) => {
    await gotoPose(page);
    const goal = await page.evaluate(() => window.lab.state().goal);
    const before = await page.evaluate(() => window.labView.view.linkPoints());
    await drag(page, [150, 650], [330, 600]);
    const after = await page.evaluate(() => window.labView.view.linkPoints());
    const moved = Math.hypot(after[5][0] - before[5][0], after[5][1] - before[5][1]);
    assert.ok(moved > 20, `the forearm moved ${moved.toFixed(0)} px on screen after an orbit`);
    assert.deepEqual(await page.evaluate(() => window.lab.state().goal), goal, 'orbiting changed the goal');
    await screenshot(page, 'view-orbited');
    // Reset view brings the camera back.
    await page.click('#reset-view');
    await frames(page);
    const reset = await page.evaluate(() => window.labView.view.linkPoints());
    assert.ok(Math.hypot(reset[5][0] - before[5][0], reset[5][1] - before[5][1]) < 1, 'reset view restores the camera');
    assert.deepEqual(errors, [], `page errors: ${errors.join('\n')}`);
  });
});

test('the wrist-lock overlay is drawn at the ready pose and gone after a goto away', async () => {
  await withLab(suite.browser, suite.server.url, {}, async ({ page, errors }) => {
    const cyanNearWrist = async (name) => {
      const png = await screenshot(page, name);
      const box = await page.locator('#view').boundingBox();
      const [x, y] = await page.evaluate(() => window.labView.view.project(window.lab.state().position));
      let cyan = 0;
      for (let dy = -45; dy <= 45; dy++) {
        for (let dx = -45; dx <= 45; dx++) {
          const [r, g, b] = pixel(png, x + box.x + dx, y + box.y + dy);
          if (r < 120 && g > 150 && b > 190) cyan++;
        }
      }
      return cyan;
    };
    const atReady = await cyanNearWrist('view-ready-overlays');
    assert.ok(atReady > 40, `${atReady} wrist-lock (cyan) pixels near the wrist at the ready pose`);
    await page.evaluate(() => {
      window.lab.reset([0.3, -0.8, 0.9, 0.5, -0.7, 0.2]);
    });
    await frames(page);
    const away = await cyanNearWrist('view-no-overlays');
    assert.ok(away < 5, `${away} cyan pixels near the wrist far from every singularity`);
    assert.deepEqual(errors, [], `page errors: ${errors.join('\n')}`);
  });
});

test('dragging a plane handle moves the goal in that plane only', async () => {
  await withLab(suite.browser, suite.server.url, {}, async ({ page, errors }) => {
    await gotoPose(page);
    const before = await page.evaluate(() => window.lab.state().goal);
    const h = await page.evaluate(() => window.labView.gizmoHandles());
    assert.ok(h.xy.every(Number.isFinite), `the xy handle is on screen: ${h.xy}`);
    // Drag the xy handle diagonally on screen: the goal moves in x and y, never in z.
    await drag(page, h.xy, [h.xy[0] + 18, h.xy[1] + 12]);
    const after = await page.evaluate(() => window.lab.state().goal);
    const d = after.position.map((x, i) => x - before.position[i]);
    assert.ok(Math.hypot(d[0], d[1]) > 0.01, `the goal moved ${Math.hypot(d[0], d[1]).toFixed(4)} m in the xy plane`);
    assert.ok(Math.abs(d[2]) < 1e-12, `the goal moved along z by ${d[2]}`);
    assert.deepEqual(after.orientation, before.orientation, 'a plane drag turned the goal');
    assert.deepEqual(errors, [], `page errors: ${errors.join('\n')}`);
  });
});

test('hovering a gizmo handle highlights it, and leaving it restores its colour', async () => {
  await withLab(suite.browser, suite.server.url, {}, async ({ page, errors }) => {
    await gotoPose(page);
    const h = await page.evaluate(() => window.labView.gizmoHandles());
    // The x arrow's shaft, a little towards the centre from its grab point.
    const at = [h.x[0] * 0.8 + h.center[0] * 0.2, h.x[1] * 0.8 + h.center[1] * 0.2];
    const colour = async (name) => pixel(await screenshot(page, name), at[0], at[1]);
    await page.mouse.move(20, 700);
    await frames(page);
    const plain = await colour('view-gizmo-plain');
    await page.mouse.move(h.x[0], h.x[1]);
    await frames(page);
    assert.equal(await page.evaluate(() => window.labView.view.hovered), 'x');
    const lit = await colour('view-gizmo-hover-x');
    await page.mouse.move(20, 700);
    await frames(page);
    assert.equal(await page.evaluate(() => window.labView.view.hovered), '');
    const back = await colour('view-gizmo-unhovered');
    // Red (the x axis) at rest, yellow under the pointer.
    assert.ok(plain[0] > 150 && plain[1] < 120, `the x arrow is red at rest: ${plain}`);
    // (Lit and shaded: yellow is red and green well above blue.)
    assert.ok(lit[0] > 140 && lit[1] > plain[1] + 60 && lit[2] < lit[1] - 40, `the hovered x arrow is yellow: ${lit} (at rest ${plain})`);
    assert.deepEqual(back, plain, 'the colour comes back');
    assert.deepEqual(errors, [], `page errors: ${errors.join('\n')}`);
  });
});

test('grabbing a link pushes the arm with a spring, drawn while held, released on letting go', async () => {
  await withLab(suite.browser, suite.server.url, {}, async ({ page, errors }) => {
    await page.evaluate(() => window.lab.setMode('float'));
    await frames(page);
    const box = await page.locator('#view').boundingBox();
    const points = await page.evaluate(() => window.labView.view.linkPoints());
    const forearm = [points[5][0] + box.x, points[5][1] + box.y];
    const q0 = await page.evaluate(() => window.lab.state().q);
    const goal = await page.evaluate(() => window.lab.state().goal);
    await page.mouse.move(forearm[0], forearm[1]);
    await frames(page);
    assert.equal(await page.evaluate(() => document.getElementById('view').style.cursor), 'grab', 'a hand over the link');
    await page.mouse.down();
    for (let k = 1; k <= 10; k++) {
      await page.mouse.move(forearm[0] + 8 * k, forearm[1] + 2 * k);
      await frames(page);
    }
    const held = await page.evaluate(() => window.lab.state());
    assert.ok(held.push, 'state().push while a link is held');
    assert.equal(held.push.link, 3, 'the forearm is link 3');
    assert.ok(Math.hypot(...held.push.force) > 1, `the spring pulls: ${held.push.force} N`);
    await page.waitForTimeout(600);
    await frames(page);
    const png = await screenshot(page, 'view-push-spring');
    const moved = await page.evaluate(() => window.lab.state().q);
    const dq = Math.max(...moved.map((x, i) => Math.abs(x - q0[i])));
    assert.ok(dq > 0.02, `the floating arm moved under the spring: ${dq.toFixed(3)} rad`);
    // The spring is drawn (pale yellow) near where the pointer is.
    let spring = 0;
    for (let y = forearm[1] - 40; y < forearm[1] + 60; y++) {
      for (let x = forearm[0]; x < forearm[0] + 100; x++) {
        const [r, g, b] = pixel(png, x, y);
        if (r > 200 && g > 190 && b < 150) spring++;
      }
    }
    assert.ok(spring > 10, `spring pixels: ${spring}`);
    await page.mouse.up();
    await frames(page);
    assert.equal(await page.evaluate(() => window.lab.state().push), null, 'released');
    assert.deepEqual(await page.evaluate(() => window.lab.state().goal), goal, 'a push does not move the goal');
    assert.deepEqual(errors, [], `page errors: ${errors.join('\n')}`);
  });
});

test('touch: one finger orbits, two fingers pinch to zoom', async () => {
  await withLab(suite.browser, suite.server.url, { hasTouch: true }, async ({ page, errors }) => {
    const cdp = await page.context().newCDPSession(page);
    const touch = (type, points) => cdp.send('Input.dispatchTouchEvent', {
      type, touchPoints: points.map(([x, y], id) => ({ x, y, id, radiusX: 4, radiusY: 4, force: 1 })) });
    const before = await page.evaluate(() => window.labView.view.linkPoints());
    // One finger on empty space, dragged sideways: an orbit.
    await touch('touchStart', [[150, 650]]);
    for (let k = 1; k <= 8; k++) {
      await touch('touchMove', [[150 + 20 * k, 650]]);
      await frames(page);
    }
    await touch('touchEnd', []);
    await frames(page);
    const orbited = await page.evaluate(() => window.labView.view.linkPoints());
    const moved = Math.hypot(orbited[7][0] - before[7][0], orbited[7][1] - before[7][1]);
    assert.ok(moved > 15, `the flange moved ${moved.toFixed(0)} px on screen after a one-finger drag`);
    // Two fingers moving apart: zoom in.
    const d0 = await page.evaluate(() => window.labView.view.cameraDistance);
    await touch('touchStart', [[300, 600], [360, 600]]);
    for (let k = 1; k <= 8; k++) {
      await touch('touchMove', [[300 - 15 * k, 600], [360 + 15 * k, 600]]);
      await frames(page);
    }
    await touch('touchEnd', []);
    await frames(page);
    const d1 = await page.evaluate(() => window.labView.view.cameraDistance);
    assert.ok(d1 < d0 * 0.6, `pinching out zoomed in: camera distance ${d0.toFixed(2)} → ${d1.toFixed(2)} m`);
    assert.deepEqual(errors, [], `page errors: ${errors.join('\n')}`);
  });
});

test('a paused view is not drawn again while nothing in it changes, stays on screen, and is drawn again when the camera moves', async () => {
  await withLab(suite.browser, suite.server.url, {}, async ({ page, errors }) => {
    await gotoPose(page);
    await page.click('[data-action="pause"]');
    await frames(page);
    await frames(page);
    const counts = () => page.evaluate(() => window.labView.view.renderCounts());
    const before = await counts();
    await page.waitForTimeout(1000);
    const still = await counts();
    assert.ok(still.unchanged - before.unchanged >= 10, `frames not drawn again while paused: ${JSON.stringify([before, still])}`);
    assert.ok(still.presented - before.presented <= 1, `frames drawn while paused: ${JSON.stringify([before, still])}`);
    // The canvas keeps showing the last frame: the arm's links are drawn, over the background.
    const png = await screenshot(page, 'view-paused-not-redrawn');
    const box = await page.locator('#view').boundingBox();
    const points = await page.evaluate(() => window.labView.view.linkPoints());
    const [br, bg, bb] = pixel(png, box.x + 8, box.y + 8);
    for (const i of [0, 3, 5]) {
      const [r, g, b] = pixel(png, points[i][0] + box.x, points[i][1] + box.y);
      assert.ok(Math.abs(r - br) + Math.abs(g - bg) + Math.abs(b - bb) > 60, `link ${i} drawn (${[r, g, b]}) over the background (${[br, bg, bb]})`);
    }
    // Zooming changes the view: it is drawn again.
    const distance = await page.evaluate(() => window.labView.view.cameraDistance);
    await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
    await page.mouse.wheel(0, -200);
    await frames(page);
    const zoomed = await counts();
    assert.notEqual(await page.evaluate(() => window.labView.view.cameraDistance), distance, 'the wheel zoomed');
    assert.ok(zoomed.presented > still.presented, `drawn again after zooming: ${JSON.stringify([still, zoomed])}`);
    assert.deepEqual(errors, [], errors.join('\n'));
  });
});

test('on a software rasteriser a moving arm is drawn at most 30 times a second while the lab steps in real time; setMaxDrawRate lifts the cap, a bad rate is refused', async () => {
  await withLab(suite.browser, suite.server.url, {}, async ({ page, errors }) => {
    const view = () => page.evaluate(() => ({ rate: window.labView.view.maxDrawRate, software: window.labView.view.renderScale < 1 }));
    const { software } = await view();
    // The browser tests run on SwiftShader (a software rasteriser); on a GPU the view is not capped.
    if (!software) {
      assert.equal((await view()).rate, 1000, 'a GPU draws every animation frame');
      return;
    }
    assert.equal((await view()).rate, 30, 'a software rasteriser draws at most 30 frames/s');
    // One second of animation frames with the arm moving: what was drawn, what the cap left, simulated time.
    const second = () => page.evaluate(() => new Promise((done) => {
      window.lab.loadPreset('ready-all-three');
      const v = window.labView.view;
      const c0 = v.renderCounts();
      const start = performance.now();
      let frames = 0;
      const tick = () => {
        frames++;
        if (performance.now() - start < 1000) return requestAnimationFrame(tick);
        const c1 = v.renderCounts();
        done({ frames, presented: c1.presented - c0.presented, paced: c1.paced - c0.paced,
          simulated: window.lab.state().time, seconds: (performance.now() - start) / 1000 });
      };
      requestAnimationFrame(tick);
    }));
    const capped = await second();
    const seen = JSON.stringify(capped);
    assert.ok(capped.presented <= 30 * capped.seconds * 1.1 + 2, `at most 30 draws a second: ${seen}`);
    assert.ok(capped.presented >= 5, `the moving arm is still drawn: ${seen}`);
    assert.ok(capped.simulated >= 0.8 * capped.seconds, `the lab steps in real time whatever is drawn: ${seen}`);
    // Uncapped, no frame is left undrawn.
    await page.evaluate(() => window.labView.view.setMaxDrawRate(1000));
    const uncapped = await second();
    assert.equal(uncapped.paced, 0, `no frame left undrawn at 1000: ${JSON.stringify(uncapped)}`);
    for (const [bad, reason] of [[0, /rate = 0 is out of range \[1, 1000\]/], [1001, /rate = 1001 is out of range \[1, 1000\]/], [Number.NaN, /rate = NaN is not a finite number/]]) {
      const refused = await page.evaluate((r) => { try { window.labView.view.setMaxDrawRate(r); return ''; } catch (e) { return e.message; } }, bad);
      assert.match(refused, reason, `setMaxDrawRate(${bad}) is refused with the reason: '${refused}'`);
    }
    assert.equal((await view()).rate, 1000, 'a refused rate changes nothing');
    assert.deepEqual(errors, [], errors.join('\n'));
  });
});
