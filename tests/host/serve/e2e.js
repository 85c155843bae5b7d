// The browser test of `vrc serve`: Debian's headless Chromium, driven by
// playwright-core, opens a volume, drags an opacity point, applies it, and
// checks that the image changed, that it equals `vrc render` of the same
// settings (accumulators byte for byte, decoded pixels value for value), and
// that the badge says the RTL engine agrees. Screenshots go to --shots.
//
//   node e2e.js --vrc build/host/vrc --work DIR --chromium /usr/bin/chromium [--shots DIR]
'use strict';

const { spawn, execFileSync } = require('child_process');
const fs = require('fs');
const os = require('os');
const path = require('path');

function args() {
  const a = { shots: '' };
  for (let i = 2; i < process.argv.length; i += 2) a[process.argv[i].replace(/^--/, '')] = process.argv[i + 1];
  for (const k of ['vrc', 'work', 'chromium']) {
    if (!a[k]) throw new Error(`missing --${k}`);
  }
  return a;
}

let passed = 0, failed = 0;
function check(cond, what) {
  if (cond) { ++passed; console.log('ok   ' + what); } else { ++failed; console.log('FAIL ' + what); }
  return cond;
}

function vrc(bin, argv) {
  return execFileSync(bin, argv, { encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'] });
}

// Starts `vrc serve --port 0` and resolves with its URL once it listens.
function startServer(bin, root) {
  return new Promise((resolve, reject) => {
    const p = spawn(bin, ['serve', '--root', root, '--port', '0', '--quiet'],
                    { stdio: ['ignore', 'pipe', 'inherit'] });
    let out = '';
    const timer = setTimeout(() => reject(new Error('vrc serve did not start in 20 s: ' + out)), 20000);
    p.stdout.on('data', (d) => {
      out += d;
      const m = out.match(/http:\/\/127\.0\.0\.1:(\d+)\//);
      if (m) { clearTimeout(timer); resolve({ proc: p, url: `http://127.0.0.1:${m[1]}` }); }
    });
    p.on('exit', (code) => { clearTimeout(timer); reject(new Error(`vrc serve exited ${code}: ${out}`)); });
  });
}

async function main() {
  const a = args();
  const { chromium } = require('playwright-core');
  fs.mkdirSync(a.work, { recursive: true });
  const root = fs.mkdtempSync(path.join(a.work, 'root-'));
  // The paper's sphere, small, and the gray map of its 16 bits.
  vrc(a.vrc, ['generate', 'sphere', '--size', '48', '-o', path.join(root, 'sphere.vdt')]);
  vrc(a.vrc, ['map', 'preset', 'gray', '--bits', '16', '-o', path.join(root, 'gray.vmt')]);

  const server = await startServer(a.vrc, root);
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'vrc-chromium-'));
  let context;
  try {
    context = await chromium.launchPersistentContext(profile, {
      executablePath: a.chromium,
      headless: true,
      viewport: { width: 1280, height: 900 },
      args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
             '--disable-background-networking', '--disable-component-update', '--disable-sync'],
    });
    const page = context.pages()[0] || await context.newPage();
    const foreign = [];
    page.on('request', (r) => { if (!r.url().startsWith(server.url)) foreign.push(r.url()); });
    const consoleErrors = [];
    // A 4xx answer is logged by Chromium itself as a failed resource; those are
    // expected (the bad bounding box below), script errors are not.
    page.on('console', (m) => {
      if (m.type() === 'error' && !/Failed to load resource/.test(m.text())) consoleErrors.push(m.text());
    });
    page.on('pageerror', (e) => consoleErrors.push(String(e)));

    await page.goto(server.url + '/');
    await page.waitForSelector('body[data-ready="1"]', { timeout: 10000 });
    await page.selectOption('#volume', 'sphere.vdt');
    await page.selectOption('#map-file', 'file:gray.vmt');
    await page.click('#open');
    await page.waitForSelector('#image[data-job]', { timeout: 30000 });
    const job1 = await page.getAttribute('#image', 'data-job');
    await page.waitForSelector('#badge[data-state="ok"], #badge[data-state="bad"], #badge[data-state="none"]',
                               { timeout: 60000 });
    check(await page.getAttribute('#badge', 'data-state') === 'ok',
          'badge: RTL = software for the first view (' + await page.textContent('#badge') + ')');
    if (a.shots) await page.screenshot({ path: path.join(a.shots, 'serve_render.png') });

    // The map page: drag an opacity point of gray up and left.
    await page.click('.tab[data-tab="map-page"]');
    await page.check('input[name=comp][value=a]');
    const before = await page.evaluate(() => window.vrcTest.state());
    // The point nearest the sphere's inside value (60000), so that the drag
    // changes what the sphere's voxels look up.
    let last = 0;
    before.points.a.forEach((pt, i) => {
      if (Math.abs(pt[0] - 60000) < Math.abs(before.points.a[last][0] - 60000)) last = i;
    });
    const p0 = await page.evaluate((i) => window.vrcTest.pointClient('a', i), last);
    await page.mouse.move(p0.x, p0.y);
    await page.mouse.down();
    await page.mouse.move(p0.x - 30, p0.y - 40, { steps: 6 });
    await page.mouse.move(p0.x - 60, p0.y - 90, { steps: 6 });
    await page.mouse.up();
    const after = await page.evaluate(() => window.vrcTest.state());
    check(after.edited.includes('a'), 'dragging marks the opacity component edited');
    check(after.points.a[last][1] > before.points.a[last][1] &&
          after.points.a[last][0] < before.points.a[last][0],
          `the point moved up and left: ${JSON.stringify(before.points.a[last])} -> ` +
          JSON.stringify(after.points.a[last]));
    if (a.shots) await page.screenshot({ path: path.join(a.shots, 'serve_map.png') });

    // Restore discards the drag; drag again, then Apply renders with it.
    await page.click('#restore');
    const restored = await page.evaluate(() => window.vrcTest.state());
    check(JSON.stringify(restored.points.a) === JSON.stringify(before.points.a) && !restored.edited.length,
          'Restore brings the applied curve back');
    await page.mouse.move(p0.x, p0.y);
    await page.mouse.down();
    await page.mouse.move(p0.x - 60, p0.y - 90, { steps: 8 });
    await page.mouse.up();
    await page.click('#apply');
    await page.waitForFunction((j) => {
      const img = document.getElementById('image');
      return img.dataset.job && img.dataset.job !== j;
    }, job1, { timeout: 30000 });
    const job2 = await page.getAttribute('#image', 'data-job');
    await page.waitForSelector('#badge[data-state="ok"], #badge[data-state="bad"], #badge[data-state="none"]',
                               { timeout: 60000 });
    check(await page.getAttribute('#badge', 'data-state') === 'ok',
          'badge: RTL = software after Apply (' + await page.textContent('#badge') + ')');

    const accum = async (job) => Buffer.from(await (await fetch(`${server.url}/api/job/accum?id=${job}`)).arrayBuffer());
    const acc1 = await accum(job1), acc2 = await accum(job2);
    check(acc1.length > 0 && !acc1.equals(acc2), `the image changed with the dragged point (${acc1.length} vs ${acc2.length} bytes, jobs ${job1} ${job2})`);

    // The same settings through `vrc render`.
    const spec = (await page.evaluate(() => window.vrcTest.state())).mapSpec;
    const save = await fetch(server.url + '/api/map/save', {
      method: 'POST', headers: { 'Content-Type': 'application/json' },
      body: JSON.stringify({ path: 'e2e_edited.vmt', bits: 16, map: spec, overwrite: true }),
    });
    check(save.ok, 'the edited map saves under the root');
    const job = await (await fetch(`${server.url}/api/job?id=${job2}`)).json();
    const cliPng = path.join(a.work, 'cli.png'), cliRaw = path.join(a.work, 'cli.raw');
    vrc(a.vrc, ['render', path.join(root, 'sphere.vdt'), '--map', path.join(root, 'e2e_edited.vmt'),
                ...job.result.cli, '-o', cliPng, '--accum-out', cliRaw]);
    check(fs.readFileSync(cliRaw).equals(acc2),
          `accumulators equal those of vrc render ${job.result.cli.join(' ')}`);
    const same = await page.evaluate(async ({ cliData, job }) => {
      const load = (src) => new Promise((res, rej) => {
        const im = new Image();
        im.onload = () => res(im);
        im.onerror = () => rej(new Error('cannot load ' + src.slice(0, 40)));
        im.src = src;
      });
      const pixels = (im) => {
        const c = document.createElement('canvas');
        c.width = im.naturalWidth; c.height = im.naturalHeight;
        const g = c.getContext('2d');
        g.drawImage(im, 0, 0);
        return { w: c.width, h: c.height, d: Array.from(g.getImageData(0, 0, c.width, c.height).data) };
      };
      const x = pixels(await load('/api/job/image?id=' + job));
      const y = pixels(await load(cliData));
      let differ = 0, nonblack = 0;
      for (let i = 0; i < x.d.length; ++i) {
        if (x.d[i] !== y.d[i]) ++differ;
        if (i % 4 !== 3 && x.d[i] > 0) ++nonblack;
      }
      return { w: x.w, h: x.h, w2: y.w, h2: y.h, differ, nonblack };
    }, { cliData: 'data:image/png;base64,' + fs.readFileSync(cliPng).toString('base64'), job: job2 });
    check(same.w === same.w2 && same.h === same.h2 && same.differ === 0 && same.nonblack > 0,
          `decoded pixels equal vrc render's PNG (${same.w}x${same.h}, ${same.differ} values differ, ` +
          `${same.nonblack} non-black)`);

    // The histogram is drawn under the editor.
    const histInk = await page.evaluate(() => {
      const c = document.getElementById('hist-canvas');
      const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
      let n = 0;
      for (let i = 0; i < d.length; i += 4) if (d[i + 3] > 0) ++n;
      return n;
    });
    check(histInk > 50, `the histogram has bars (${histInk} pixels)`);

    // A bad parameter shows its message on the page.
    await page.click('.tab[data-tab="render-page"]');
    await page.fill('#bbox', '0:999,0:48,0:48');
    await page.click('#render');
    await page.waitForFunction(() => document.getElementById('error').textContent.length > 0, null, { timeout: 10000 });
    const err = await page.textContent('#error');
    check(/bbox/.test(err), 'a bounding box outside the volume is refused with a message: ' + err);
    await page.fill('#bbox', '');
    await page.click('.dir[data-dir="-y"]');
    await page.waitForFunction((j) => document.getElementById('image').dataset.job !== j, job2, { timeout: 30000 });
    await page.waitForSelector('#badge[data-state="ok"], #badge[data-state="bad"], #badge[data-state="none"]',
                               { timeout: 60000 });
    if (a.shots) await page.screenshot({ path: path.join(a.shots, 'serve_options.png') });

    // The analysis page.
    await page.click('.tab[data-tab="analysis-page"]');
    await page.fill('#an-from', '8');
    await page.fill('#an-to', '16');
    await page.click('#analyse');
    await page.waitForSelector('#plot:not(.hidden)', { timeout: 120000 });
    await page.waitForFunction(() => document.getElementById('plot').complete &&
                               document.getElementById('plot').naturalWidth > 0, null, { timeout: 20000 });
    const rows = await page.$$eval('#an-table tbody tr', (t) => t.length);
    check(rows === 18, `the analysis shows 18 rows (${rows}) and its plot`);
    if (a.shots) await page.screenshot({ path: path.join(a.shots, 'serve_analysis.png') });

    check(foreign.length === 0, 'the page fetched nothing from elsewhere ' + JSON.stringify(foreign));
    check(consoleErrors.length === 0, 'no script errors ' + JSON.stringify(consoleErrors));
  } finally {
    if (context) await context.close();
    server.proc.kill('SIGTERM');
    fs.rmSync(profile, { recursive: true, force: true });
  }
  console.log(`${passed} passed, ${failed} failed`);
  process.exit(failed ? 1 : 0);
}

main().catch((e) => {
  console.error('web_browser: FAIL: ' + (e && e.stack || e));
  process.exit(1);
});
