// SPDX-License-Identifier: MIT
// The browser test of `vrc serve`: Debian's headless Chromium, driven by
// playwright-core, opens a volume, drags the picture to turn the view and
// an axis button to turn it back, drags an opacity point, applies it, and
// checks that the image changed, that it equals `vrc render` of the same
// settings (accumulators byte for byte, decoded pixels value for value), and
// that the badge says the RTL engine agrees; then shading (e2e_shade.js).
// Last it drags a 128^3 sphere's picture for 3 s and prints the frames a
// second. Screenshots go to --shots.
//
//   node e2e.js --vrc build/host/vrc --work DIR --chromium /usr/bin/chromium [--shots DIR]
'use strict';

const { spawn, execFileSync } = require('child_process');
const fs = require('fs');
const os = require('os');
const path = require('path');
const { shadeChecks } = require('./e2e_shade.js');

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
  vrc(a.vrc, ['map', 'preset', 'gray', '--voxel-bits', '16', '-o', path.join(root, 'gray.vmt')]);
  vrc(a.vrc, ['generate', 'sphere', '--size', '128', '-o', path.join(root, 'sphere128.vdt')]);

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
    // (blob: URLs of its own origin are the job images it fetched itself.)
    page.on('request', (r) => {
      if (!r.url().startsWith(server.url) && !r.url().startsWith('blob:' + server.url + '/')) foreign.push(r.url());
    });
    const consoleErrors = [];
    // A 4xx answer is logged by Chromium itself as a failed resource; those are
    // expected (the bad bounding box below), script errors are not.
    page.on('console', (m) => {
      if (m.type() === 'error' && !/Failed to load resource/.test(m.text())) consoleErrors.push(m.text());
    });
    page.on('pageerror', (e) => consoleErrors.push(String(e)));

    await page.goto(server.url + '/');
    await page.waitForSelector('body[data-ready="1"]', { timeout: 10000 });
    // The engine and core lists are the registry's table from /api/info.
    const info = await (await fetch(server.url + '/api/info')).json();
    const optionValues = (sel) => page.$$eval(sel + ' option', (os) => os.map((o) => o.value));
    const engines = await optionValues('#engine');
    check(JSON.stringify(engines) === JSON.stringify(info.engine_table.map((e) => e.name)),
          'the engine list is /api/info\'s engine_table: ' + engines.join(', '));
    await page.selectOption('#engine', 'rtl');
    const cores = await optionValues('#core');
    const rtl = info.engine_table.find((e) => e.name === 'rtl');
    check(JSON.stringify(cores) === JSON.stringify(rtl.cores.map((k) => k.name)) &&
          !(await page.isDisabled('#core')),
          'the rtl engine offers its cores: ' + cores.join(', '));
    await page.selectOption('#engine', 'software');
    check((await optionValues('#core')).length === 0 && await page.isDisabled('#core'),
          'the software engine has no cores');
    await page.selectOption('#volume', 'sphere.vdt');
    await page.selectOption('#map-file', 'file:gray.vmt');
    await page.click('#open');
    await page.waitForSelector('#image[data-job]', { timeout: 30000 });
    const job1 = await page.getAttribute('#image', 'data-job');
    await page.waitForSelector('#badge[data-state="ok"], #badge[data-state="bad"], #badge[data-state="none"]',
                               { timeout: 60000 });
    check(await page.getAttribute('#badge', 'data-state') === 'ok',
          'badge: RTL = software for the first view (' + await page.textContent('#badge') + ')');

    // The page's jobs answer to its client token only.
    const H = { 'X-Vrc-Client': await page.evaluate(() => window.vrcTest.client()) };
    check(/^[0-9a-f]{32}$/.test(H['X-Vrc-Client']), 'the page holds a client token');
    check((await fetch(`${server.url}/api/job?id=${job1}`)).status === 403, 'a job needs its client token');
    const accum = async (job) => Buffer.from(await (await fetch(`${server.url}/api/job/accum?id=${job}`, { headers: H })).arrayBuffer());
    const jobResult = async (job) => (await (await fetch(`${server.url}/api/job?id=${job}`, { headers: H })).json()).result;
    // A basis as one string, whatever the order of its keys.
    const basisKey = (b) => (b ? [b.u, b.v, b.d].map((x) => x.join(',')).join(' ') : String(b));
    const PLUS_Z = basisKey({ u: [65536, 0, 0], v: [0, 65536, 0], d: [0, 0, 65536] });
    const acc1 = await accum(job1);
    // The reproduce line names the map file the render used.
    const stats1 = await page.textContent('#stats');
    check(stats1.includes('vrc render sphere.vdt --map gray.vmt --engine '),
          'the reproduce line names gray.vmt: ' + stats1.split('\n').pop());
    check(basisKey((await jobResult(job1)).basis) === PLUS_Z, 'the first render reports the +z basis');

    // Drag on the picture: 70 px right and 24 px up turn the view to
    // az 35, el 12 (half a degree a pixel).
    const box = await page.locator('#image').boundingBox();
    const cx = box.x + box.width / 2, cy = box.y + box.height / 2;
    await page.mouse.move(cx, cy);
    await page.mouse.down();
    await page.mouse.move(cx + 40, cy - 10, { steps: 5 });
    await page.mouse.move(cx + 70, cy - 24, { steps: 5 });
    await page.mouse.up();
    await page.waitForFunction(() => {
      const v = window.vrcTest.view();
      return !v.busy && !v.axis && v.az === 35 && v.el === 12;
    }, null, { timeout: 30000 });
    const view = await page.evaluate(() => window.vrcTest.view());
    const jobTurned = view.lastJob;
    const turned = await jobResult(jobTurned);
    check(turned.view && turned.view.az === 35 && turned.view.el === 12 && turned.dir === null,
          'the last frame of the drag is the view az 35, el 12: ' + JSON.stringify(turned.view));
    const cliView = JSON.parse(vrc(a.vrc, ['render', path.join(root, 'sphere.vdt'), '--map',
                                           path.join(root, 'gray.vmt'), '--view', '35,12', '--json']));
    check(basisKey(turned.basis) === basisKey(cliView.basis) && basisKey(turned.basis) !== PLUS_Z,
          'its basis is vrc render --view 35,12\'s, not +z\'s: ' + JSON.stringify(turned.basis));
    check(turned.width === cliView.width && turned.height === cliView.height && turned.image_width > 0,
          `its size is vrc render's (${turned.width} x ${turned.height}, shown ${turned.image_width} x ${turned.image_height})`);
    const accTurned = await accum(jobTurned);
    check(accTurned.length > 0 && !accTurned.equals(acc1),
          `the picture changed with the drag (${acc1.length} vs ${accTurned.length} bytes of accumulators)`);
    const turnedRaw = path.join(a.work, 'turned.raw');
    vrc(a.vrc, ['render', path.join(root, 'sphere.vdt'), '--map', path.join(root, 'gray.vmt'),
                ...turned.cli, '--accum-out', turnedRaw]);
    check(fs.readFileSync(turnedRaw).equals(accTurned),
          `its accumulators equal those of vrc render ${turned.cli.join(' ')}`);
    const shownBasis = await page.getAttribute('#view-basis', 'data-basis');
    const shownAngles = await page.textContent('#view-angles');
    check(basisKey(JSON.parse(shownBasis)) === basisKey(turned.basis) && /az 35\.0\u00b0, el 12\.0\u00b0/.test(shownAngles),
          `the page shows the angles and the basis: ${shownAngles} / ${await page.textContent('#view-basis')}`);
    await page.waitForSelector('#badge[data-state="ok"], #badge[data-state="bad"], #badge[data-state="none"]',
                               { timeout: 60000 });
    const badgeJob = await page.getAttribute('#badge', 'data-job');
    const badge = await jobResult(badgeJob);
    check(await page.getAttribute('#badge', 'data-state') === 'ok' && badge.equal === true &&
          basisKey(badge.basis) === basisKey(turned.basis) &&
          basisKey(badge.rtl.basis) === basisKey(turned.basis),
          'badge: RTL = software at az 35, el 12, both engines at its basis (' + await page.textContent('#badge') + ')');
    if (a.shots) await page.screenshot({ path: path.join(a.shots, 'serve_render.png') });

    // The +z button turns the view back: the +z basis and the first picture.
    await page.click('.dir[data-dir="+z"]');
    await page.waitForFunction((j) => {
      const v = window.vrcTest.view();
      return !v.busy && v.axis === '+z' && v.lastJob !== j;
    }, jobTurned, { timeout: 30000 });
    const jobBack = (await page.evaluate(() => window.vrcTest.view())).lastJob;
    const back = await jobResult(jobBack);
    check(basisKey(back.basis) === PLUS_Z && back.dir === '+z' && back.view === null,
          'the +z button brings back the +z basis: ' + JSON.stringify(back.basis));
    check((await accum(jobBack)).equals(acc1), 'and the first picture, accumulator for accumulator');
    await page.waitForSelector('#badge[data-state="ok"], #badge[data-state="bad"], #badge[data-state="none"]',
                               { timeout: 60000 });

    // From an axis view a drag continues without a jump (docs/DATAPATH.md "World-space views"):
    // +x's picture is turned to the up (-y here), so its frame is az 90's and
    // the first dragged frame (2 px: az 91) lies next to it.
    await page.click('.dir[data-dir="+x"]');
    await page.waitForFunction((j) => {
      const v = window.vrcTest.view();
      return !v.busy && v.axis === '+x' && v.lastJob !== j;
    }, jobBack, { timeout: 30000 });
    const jobX = (await page.evaluate(() => window.vrcTest.view())).lastJob;
    const axisX = await jobResult(jobX);
    const near = (p, q) => p.every((x, i) => Math.abs(x - q[i]) < 0.05);
    check(near(axisX.frame.u, [0, 0, -1]) && near(axisX.frame.v, [0, 1, 0]) && near(axisX.frame.d, [1, 0, 0]),
          '+x is shown as az 90 about up -y: ' + JSON.stringify(axisX.frame));
    await page.mouse.move(cx, cy);
    await page.mouse.down();
    await page.mouse.move(cx + 2, cy, { steps: 2 });
    await page.mouse.up();
    await page.waitForFunction(() => {
      const v = window.vrcTest.view();
      return !v.busy && !v.axis && v.az === 91 && v.el === 0;
    }, null, { timeout: 30000 });
    const dragX = await jobResult((await page.evaluate(() => window.vrcTest.view())).lastJob);
    check(near(dragX.frame.u, axisX.frame.u) && near(dragX.frame.v, axisX.frame.v) &&
          near(dragX.frame.d, axisX.frame.d),
          'a drag from +x starts where +x is: ' + JSON.stringify(dragX.frame));
    check(await page.isDisabled('.named[data-name="anterior"]'),
          'named views are off for a volume with no orientation');
    await page.waitForSelector('#badge[data-state="ok"], #badge[data-state="bad"], #badge[data-state="none"]',
                               { timeout: 60000 });
    // Back to +z for the map page's checks.
    const jobDragX = (await page.evaluate(() => window.vrcTest.view())).lastJob;
    await page.click('.dir[data-dir="+z"]');
    await page.waitForFunction((j) => {
      const v = window.vrcTest.view();
      return !v.busy && v.axis === '+z' && v.lastJob !== j;
    }, jobDragX, { timeout: 30000 });
    const jobZ = (await page.evaluate(() => window.vrcTest.view())).lastJob;
    await page.waitForSelector('#badge[data-state="ok"], #badge[data-state="bad"], #badge[data-state="none"]',
                               { timeout: 60000 });

    // Typed angles render that view (Enter in a field), and show in the line.
    await page.fill('#view-az', '200');
    await page.fill('#view-el', '-30');
    await page.press('#view-el', 'Enter');
    await page.waitForFunction((j) => {
      const v = window.vrcTest.view();
      return !v.busy && !v.axis && v.az === -160 && v.el === -30 && v.lastJob !== j;
    }, jobZ, { timeout: 30000 });
    const typed = await jobResult((await page.evaluate(() => window.vrcTest.view())).lastJob);
    const cliTyped = JSON.parse(vrc(a.vrc, ['render', path.join(root, 'sphere.vdt'), '--map',
                                            path.join(root, 'gray.vmt'), '--view', '-160,-30', '--json']));
    check(typed.view && typed.view.az === -160 && typed.view.el === -30 &&
          basisKey(typed.basis) === basisKey(cliTyped.basis) && typed.cli.join(' ').includes('--view -160,-30'),
          'typed az 200, el -30 render the view az -160, el -30: ' + JSON.stringify(typed.view));
    await page.fill('#view-el', '95');
    await page.click('#view-go');
    await page.waitForFunction(() => /el '95'/.test(document.getElementById('error').textContent), null,
                               { timeout: 10000 });
    check(true, 'an elevation outside -90 .. 90 is refused on the page');
    await page.click('.dir[data-dir="+z"]');
    await page.waitForFunction(() => { const v = window.vrcTest.view(); return !v.busy && v.axis === '+z'; },
                               null, { timeout: 30000 });
    check(await page.inputValue('#view-el') === '0', 'the fields follow the +z button');
    const jobPlusZ = await page.getAttribute('#image', 'data-job');
    await page.waitForSelector('#badge[data-state="ok"], #badge[data-state="bad"], #badge[data-state="none"]',
                               { timeout: 60000 });

    // The map page has a button for every preset the server has.
    await page.click('.tab[data-tab="map-page"]');
    const presets = (await (await fetch(server.url + '/api/info')).json()).presets;
    const buttons = await page.$$eval('#presets button', (b) => b.map((x) => x.id));
    check(presets.includes('bone') && presets.includes('tissue') &&
          JSON.stringify(buttons) === JSON.stringify(presets.map((p) => 'preset-' + p)),
          `a preset button each: ${buttons.join(' ')}`);
    // The map page: drag an opacity point of gray up and left.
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
    }, jobPlusZ, { timeout: 30000 });
    const job2 = await page.getAttribute('#image', 'data-job');
    await page.waitForSelector('#badge[data-state="ok"], #badge[data-state="bad"], #badge[data-state="none"]',
                               { timeout: 60000 });
    check(await page.getAttribute('#badge', 'data-state') === 'ok',
          'badge: RTL = software after Apply (' + await page.textContent('#badge') + ')');

    const acc2 = await accum(job2);
    check(acc1.length > 0 && !acc1.equals(acc2), `the image changed with the dragged point (${acc1.length} vs ${acc2.length} bytes, jobs ${job1} ${job2})`);

    // The same settings through `vrc render`.
    const spec = (await page.evaluate(() => window.vrcTest.state())).mapSpec;
    const save = await fetch(server.url + '/api/map/save', {
      method: 'POST', headers: { 'Content-Type': 'application/json' },
      body: JSON.stringify({ path: 'e2e_edited.vmt', bits: 16, map: spec, overwrite: true }),
    });
    check(save.ok, 'the edited map saves under the root');
    const job = await (await fetch(`${server.url}/api/job?id=${job2}`, { headers: H })).json();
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
      const blob = await (await fetch('/api/job/image?id=' + job,
                                      { headers: { 'X-Vrc-Client': window.vrcTest.client() } })).blob();
      const x = pixels(await load(URL.createObjectURL(blob)));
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
    const statsEdited = await page.textContent('#stats');
    check(/--map MAP\.vmt .*\n\(the map was edited here and not saved/.test(statsEdited),
          'an edited map not saved: the reproduce line says so: ' + statsEdited.split('\n').slice(-2).join(' / '));
    // Saved from the page, the line names the file.
    await page.fill('#save-name', 'page_saved.vmt');
    await page.click('#save');
    await page.waitForFunction(() => /saved page_saved/.test(document.getElementById('save-state').textContent),
                               null, { timeout: 10000 });
    await page.click('#apply');
    await page.waitForFunction((j) => !window.vrcTest.view().busy && window.vrcTest.view().lastJob !== j,
                               job2, { timeout: 30000 });
    const jobSaved = String((await page.evaluate(() => window.vrcTest.view())).lastJob);
    const statsSaved = await page.textContent('#stats');
    check(statsSaved.includes('vrc render sphere.vdt --map page_saved.vmt --engine ') && !/not saved/.test(statsSaved),
          'once saved, the reproduce line names it: ' + statsSaved.split('\n').pop());
    await page.waitForSelector('#badge[data-state="ok"], #badge[data-state="bad"], #badge[data-state="none"]',
                               { timeout: 60000 });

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
    await page.waitForFunction((j) => document.getElementById('image').dataset.job !== j, jobSaved, { timeout: 30000 });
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

    // Shading (e2e_shade.js): the Shade switch, the light, MIP, gradient opacity.
    await shadeChecks({ page, server, a, root, vrc, check, accum, jobResult });

    // Frames a second while dragging a 128^3 sphere (the software engine, the
    // page's settings): the renders shown during 3 s of pointer moves.
    await page.click('.tab[data-tab="render-page"]');
    await page.selectOption('#volume', 'sphere128.vdt');
    await page.selectOption('#map-file', 'file:gray.vmt');
    const before128 = (await page.evaluate(() => window.vrcTest.view())).lastJob;
    await page.click('#open');
    await page.waitForFunction((j) => {
      const v = window.vrcTest.view();
      return !v.busy && v.lastJob !== j && window.vrcTest.state().volume === 'sphere128.vdt';
    }, before128, { timeout: 60000 });
    // Pressed with the mouse; the moves come from the page itself at 60 Hz
    // (page.mouse.move is one round trip to the browser each, too slow on a
    // loaded machine to measure the viewer by).
    const box128 = await page.locator('#image').boundingBox();
    const x0 = box128.x + box128.width / 2, y0 = box128.y + box128.height / 2;
    await page.mouse.move(x0, y0);
    await page.mouse.down();
    const fps = await page.evaluate(async ({ x0, y0 }) => {
      const img = document.getElementById('image');
      const r0 = window.vrcTest.view().renders;
      const t0 = performance.now();
      let moves = 0;
      while (performance.now() - t0 < 3000) {
        ++moves;
        img.dispatchEvent(new PointerEvent('pointermove', {
          bubbles: true, pointerId: 1, pointerType: 'mouse', buttons: 1,
          clientX: x0 + 120 * Math.sin(moves / 20), clientY: y0 + 50 * Math.sin(moves / 29) }));
        await new Promise((r) => setTimeout(r, 16));
      }
      return { frames: window.vrcTest.view().renders - r0, seconds: (performance.now() - t0) / 1000, moves };
    }, { x0, y0 });
    await page.mouse.up();
    await page.waitForFunction(() => !window.vrcTest.view().busy, null, { timeout: 30000 });
    const last128 = await jobResult((await page.evaluate(() => window.vrcTest.view())).lastJob);
    console.log(`drag: ${fps.frames} renders shown in ${fps.seconds.toFixed(2)} s = ` +
                `${(fps.frames / fps.seconds).toFixed(1)} frames/s (128^3 sphere, ${last128.engine} engine, ` +
                `${last128.width} x ${last128.height} shown ${last128.image_width} x ${last128.image_height}, ` +
                `${fps.moves} pointer moves)`);
    check(fps.frames >= 3 && last128.view !== null, `the 128^3 picture turned while dragged (${fps.frames} frames)`);

    // The auto map: the reproduce line has no --map (vrc render fits the
    // same gray over the same window), and that command gives the picture.
    const beforeAuto = (await page.evaluate(() => window.vrcTest.view())).lastJob;
    await page.selectOption('#map-file', 'auto');
    await page.click('#open');
    await page.waitForFunction((j) => !window.vrcTest.view().busy && window.vrcTest.view().lastJob !== j,
                               beforeAuto, { timeout: 60000 });
    const jobAuto = (await page.evaluate(() => window.vrcTest.view())).lastJob;
    const auto = await jobResult(jobAuto);
    const statsAuto = await page.textContent('#stats');
    check(statsAuto.includes(`vrc render sphere128.vdt ${auto.cli.join(' ')}\n(no --map: the auto map, gray over the volume's window `),
          'the auto map\'s reproduce line has no --map: ' + statsAuto.split('\n').slice(-2).join(' / '));
    const autoRaw = path.join(a.work, 'auto.raw');
    vrc(a.vrc, ['render', path.join(root, 'sphere128.vdt'), ...auto.cli, '--accum-out', autoRaw]);
    check(fs.readFileSync(autoRaw).equals(await accum(jobAuto)),
          'and vrc render without --map gives its accumulators');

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
