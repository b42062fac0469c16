// Opens a run's animation.html in headless Chromium and checks it against the run's
// trajectory.csv (the rows at the page's frame times):
//   node check.mjs RUN_DIR [--screenshot FILE --at T --zoom STEPS]
// Fails (exit 1) on any request that is not a file, any console error or page error, a blank
// canvas, or an endEffector()/platformPose() that differs from the CSV's x_ee, y_ee, z_ee /
// x, y, theta by more than 1e-9 at the sample times checked; and, for an arm drawn with its
// URDF visuals, unless the arm is drawn where the tool point projects (a third of the pixels
// around it neither the background, the trails' colours nor the sticks' red). --zoom turns the mouse wheel STEPS times
// towards the robot before the canvas is read. Chromium: $CHROMIUM, else /usr/bin/chromium.

import { readFileSync } from 'node:fs';
import { join, resolve } from 'node:path';
import { pathToFileURL } from 'node:url';
import { chromium } from 'playwright-core';

const args = process.argv.slice(2);
const dir = args[0];
const option = (name) => {
  const k = args.indexOf(name);
  return k >= 0 ? args[k + 1] : undefined;
};
if (!dir) {
  console.error('usage: node check.mjs RUN_DIR [--screenshot FILE --at T]');
  process.exit(2);
}

// trajectory.csv: a header and rows of numbers.
const lines = readFileSync(join(dir, 'trajectory.csv'), 'utf8').trim().split('\n');
const header = lines[0].split(',');
const allRows = lines.slice(1).map((l) => l.split(',').map(Number));

// The page draws at most `[output] animation_frames` of the samples: its frames are rows of the
// CSV, picked by their times (exact: the times are the same doubles).
const html = readFileSync(join(dir, 'animation.html'), 'utf8');
const open = '<script id="mobman-data" type="application/json">';
const start = html.indexOf(open) + open.length;
const frameTimes = JSON.parse(html.slice(start, html.indexOf('</script>', start))).t;
const byTime = new Map(allRows.map((r) => [r[0], r]));
const rows = frameTimes.map((time) => byTime.get(time));
if (rows.some((r) => r === undefined)) {
  console.error('FAIL a frame of the page is at no sample time of trajectory.csv');
  process.exit(1);
}
const col = (name) => {
  const k = header.indexOf(name);
  if (k < 0) throw new Error(`trajectory.csv has no column ${name}`);
  return rows.map((r) => r[k]);
};
const t = col('t');
const expected = {
  ee: [col('x_ee'), col('y_ee'), col('z_ee')],
  pose: [col('x'), col('y'), col('theta')],
};

const failures = [];
const fail = (message) => failures.push(message);

const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
  args: ['--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
});
try {
  const page = await browser.newPage({ viewport: { width: 1000, height: 700 } });
  await page.route('**/*', (route) => {
    const url = route.request().url();
    if (url.startsWith('file:')) return route.continue();
    fail(`request blocked: ${url}`);
    return route.abort();
  });
  page.on('console', (m) => {
    if (m.type() === 'error') fail(`console error: ${m.text()}`);
  });
  page.on('pageerror', (e) => fail(`page error: ${e.message}`));

  const url = pathToFileURL(resolve(join(dir, 'animation.html'))).href + '#paused';
  await page.goto(url);
  await page.waitForFunction(() => window.mobman && window.mobman.ready === true, null, {
    timeout: 60000,
  });

  const duration = await page.evaluate(() => window.mobman.duration);
  if (Math.abs(duration - (t[t.length - 1] - t[0])) > 1e-12) {
    fail(`duration ${duration}, expected ${t[t.length - 1] - t[0]}`);
  }

  // The first, the last and evenly spaced samples between.
  const picks = [...new Set([0, 1, ...[1, 2, 3, 4, 5, 6, 7].map((k) => Math.floor((k * (t.length - 1)) / 8)), t.length - 1])];
  let worst = 0;
  for (const i of picks) {
    const got = await page.evaluate(async (time) => {
      await window.mobman.seek(time);
      return { ee: window.mobman.endEffector(), pose: window.mobman.platformPose() };
    }, t[i] - t[0]);
    for (const what of ['ee', 'pose']) {
      for (let a = 0; a < 3; a++) {
        const e = Math.abs(got[what][a] - expected[what][a][i]);
        worst = Math.max(worst, e);
        if (!(e <= 1e-9)) {
          fail(`${what}[${a}] at t = ${t[i]}: ${got[what][a]}, expected ${expected[what][a][i]}`);
        }
      }
    }
  }
  // Between two samples the earlier one is shown.
  if (t.length > 2) {
    const mid = (t[1] + t[2]) / 2 - t[0];
    const got = await page.evaluate(async (time) => {
      await window.mobman.seek(time);
      return window.mobman.platformPose();
    }, mid);
    if (got[0] !== expected.pose[0][1]) fail(`seek(${mid}) shows x = ${got[0]}, not sample 1's`);
  }

  // Not blank: the drawn canvas has many colours, and not only the background.
  const at = option('--at');
  await page.evaluate(async (time) => window.mobman.seek(time), at === undefined ? t[Math.floor(t.length / 2)] - t[0] : Number(at));
  const zoom = Number(option('--zoom') || 0);
  if (zoom > 0) {
    await page.mouse.move(500, 330);
    for (let k = 0; k < zoom; k++) await page.mouse.wheel(0, -120);
    // The follow camera's next frames take the zoom in.
    await page.evaluate(() => new Promise((done) => requestAnimationFrame(() => requestAnimationFrame(done))));
  }
  const pixels = await page.evaluate(() => {
    const gl = document.querySelector('#view canvas');
    const c = document.createElement('canvas');
    c.width = gl.width;
    c.height = gl.height;
    const ctx = c.getContext('2d');
    ctx.drawImage(gl, 0, 0);
    const d = ctx.getImageData(0, 0, c.width, c.height).data;
    const colours = new Set();
    const background = (d[0] << 16) | (d[1] << 8) | d[2]; // a corner pixel
    let other = 0;
    for (let k = 0; k < d.length; k += 4) {
      const rgb = (d[k] << 16) | (d[k + 1] << 8) | d[k + 2];
      colours.add(rgb);
      if (rgb !== background) other += 1;
    }
    return { colours: colours.size, other, total: d.length / 4 };
  });
  if (pixels.colours < 20 || pixels.other < 0.02 * pixels.total) {
    fail(`canvas looks blank: ${pixels.colours} colours, ${pixels.other} of ${pixels.total} pixels not background`);
  }

  // With URDF visuals, the arm is drawn at its tool point: of the 9 × 9 pixels around where the
  // tool point projects, at least a third are neither the background, a trail's colour nor the
  // sticks' red (the tool marker is hidden then, the robot's own geometry shows the tool). A
  // third, not all: the UR5's tool0 is on its flange's face, on the arm's outline from some
  // views.
  const arm = await page.evaluate(() => {
    const data = JSON.parse(document.getElementById('mobman-data').textContent);
    if (!data.visuals) return null;
    const [x, y] = window.mobman.project(window.mobman.endEffector());
    const gl = document.querySelector('#view canvas');
    const box = gl.getBoundingClientRect();
    const c = document.createElement('canvas');
    c.width = gl.width;
    c.height = gl.height;
    const ctx = c.getContext('2d');
    ctx.drawImage(gl, 0, 0);
    const scale = gl.width / box.width;
    const px = Math.round((x - box.left) * scale), py = Math.round((y - box.top) * scale);
    const d = ctx.getImageData(px - 4, py - 4, 9, 9).data;
    const background = [0xf4, 0xf5, 0xf7];
    const trails = [[0x2c, 0x7b, 0xe5], [0xe8, 0x59, 0x0c], [0x2f, 0x9e, 0x44]];
    const near = (k, rgb, by) => Math.abs(d[k] - rgb[0]) + Math.abs(d[k + 1] - rgb[1]) + Math.abs(d[k + 2] - rgb[2]) < by;
    let drawn = 0;
    for (let k = 0; k < d.length; k += 4) {
      // The sticks' red (lit, any shade) is not the visuals'.
      const red = d[k] > d[k + 1] + 60 && d[k] > d[k + 2] + 60;
      if (!near(k, background, 40) && !trails.some((c) => near(k, c, 60)) && !red) drawn += 1;
    }
    return { x: px, y: py, drawn, of: d.length / 4, centre: Array.from(d.slice(160, 163)) };
  });
  if (arm && !(3 * arm.drawn >= arm.of)) {
    fail(`the arm is not drawn at the tool point (pixel ${arm.x}, ${arm.y}): ${arm.drawn} of ${arm.of} pixels around it are`);
  }

  const marks = await page.evaluate(() => document.querySelectorAll('#marks .mark').length);
  const shot = option('--screenshot');
  if (shot) await page.screenshot({ path: shot });
  console.log(
    JSON.stringify({ marks, frames: t.length, samples: allRows.length, samples_checked: picks.length, worst_difference: worst, colours: pixels.colours, arm, failures: failures.length }),
  );
} finally {
  await browser.close();
}
if (failures.length) {
  for (const f of failures) console.error('FAIL ' + f);
  process.exit(1);
}
