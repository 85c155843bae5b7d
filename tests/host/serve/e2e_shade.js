// SPDX-License-Identifier: MIT
// The browser test's shading part (issue 28; e2e.js runs it): which engines
// and cores shade, as /api/info says; the Shade switch changes the picture
// and `vrc render` of its `cli` gives the same accumulators; a light from +x
// makes the sphere's +x side the bright one; Shift+drag moves the light, not
// the camera, and the dial shows where it went; MIP and the gradient-opacity
// preset; a material out of range is refused on the page; the Step field.
'use strict';

const fs = require('fs');
const path = require('path');

// t: {page, server, a (the arguments), root, vrc, check, accum, jobResult}.
async function shadeChecks(t) {
  const { page, a, root, check, accum, jobResult } = t;
  const lastJob = async () => (await page.evaluate(() => window.vrcTest.view())).lastJob;
  // Waits for the next render shown after job `j`.
  const next = async (j) => {
    await page.waitForFunction((j) => {
      const v = window.vrcTest.view();
      return !v.busy && v.lastJob && v.lastJob !== j;
    }, j, { timeout: 60000 });
    return lastJob();
  };
  // The picture of a job, decoded in the page: the mean brightness of its
  // left and right halves.
  const halves = (job) => page.evaluate(async (job) => {
    const blob = await (await fetch('/api/job/image?id=' + job,
                                    { headers: { 'X-Vrc-Client': window.vrcTest.client() } })).blob();
    const im = await new Promise((res, rej) => {
      const i = new Image();
      i.onload = () => res(i);
      i.onerror = rej;
      i.src = URL.createObjectURL(blob);
    });
    const c = document.createElement('canvas');
    c.width = im.naturalWidth; c.height = im.naturalHeight;
    const g = c.getContext('2d');
    g.drawImage(im, 0, 0);
    const d = g.getImageData(0, 0, c.width, c.height).data;
    const sum = [0, 0], n = [0, 0];
    for (let y = 0; y < c.height; ++y) {
      for (let x = 0; x < c.width; ++x) {
        const i = 4 * (y * c.width + x), side = x < c.width / 2 ? 0 : 1;
        sum[side] += d[i] + d[i + 1] + d[i + 2];
        ++n[side];
      }
    }
    return { left: sum[0] / n[0] / 3, right: sum[1] / n[1] / 3 };
  }, job);
  // `vrc render` of a result's cli, in the root: its accumulators.
  const cliAccum = (r, map) => {
    const raw = path.join(a.work, 'shade.raw');
    t.vrc(a.vrc, ['render', path.join(root, 'sphere.vdt'), '--map', path.join(root, map),
                  ...r.cli, '--accum-out', raw]);
    return fs.readFileSync(raw);
  };

  // A fresh open: the 48^3 sphere, the +z view, a map that makes its inside
  // (60000) opaque and red, so that the light shows on its surface (gray is
  // a glow: 8 of 128 at the top).
  const map = 'opaque.vmt';
  t.vrc(a.vrc, ['map', 'edit', path.join(root, 'gray.vmt'), '--component', 'a',
                '--points', '0:0,30000:0,40000:128,65535:128', '-o', path.join(root, map)]);
  t.vrc(a.vrc, ['map', 'edit', path.join(root, map), '--component', 'r', '--points', '0:255']);
  await page.click('.tab[data-tab="render-page"]');
  await page.click('#refresh');
  await page.waitForSelector(`#map-file option[value="file:${map}"]`, { state: 'attached', timeout: 10000 });
  await page.selectOption('#volume', 'sphere.vdt');
  await page.selectOption('#map-file', 'file:' + map);
  let j = await lastJob();
  await page.click('#open');
  j = await next(j);
  await page.click('.dir[data-dir="+z"]');
  j = await next(j);
  const plain = await jobResult(j);
  const accPlain = await accum(j);
  check(plain.shade === false && plain.mode === 'composite', 'an unshaded composite render to start from');

  // What shades, from /api/info's engine table.
  const info = await (await fetch(t.server.url + '/api/info')).json();
  const sw = info.engine_table.find((e) => e.name === 'software');
  const support = await page.textContent('#shade-support');
  check(sw.shading && /shading stage: .*software/.test(support),
        `the page says which engines shade, from /api/info: ${support}`);
  const modes = await page.$$eval('#mode option', (os) => os.map((o) => o.value));
  check(JSON.stringify(modes) === JSON.stringify(info.shading.modes), 'the modes are /api/info\'s: ' + modes.join(', '));

  // The Shade switch: a headlight (the light at the viewer).
  await page.check('#shade');
  j = await next(j);
  const head = await jobResult(j);
  const accHead = await accum(j);
  check(head.shade === true && head.light && head.light.headlight === true && head.cli.includes('--shade'),
        'Shade on: the render is shaded by a headlight: ' + head.cli.join(' '));
  check(!accHead.equals(accPlain), 'the picture changed with the Shade switch');
  check(cliAccum(head, map).equals(accHead),
        `its accumulators equal those of vrc render ${head.cli.join(' ')}`);
  const rtl = info.engine_table.find((e) => e.name === 'rtl');
  if (rtl) {
    await page.selectOption('#engine', 'rtl');
    const labels = await page.$$eval('#core option', (os) => os.map((o) => o.textContent));
    const none = rtl.cores.filter((c) => !c.shading).map((c) => c.name);
    check(none.every((n) => labels.some((l) => l.startsWith(n) && l.endsWith('(no shading)'))) &&
          (none.length === 0 || await page.getAttribute('#shade-support', 'data-here') === '0'),
          `the rtl cores without a shading stage say so: ${labels.join(', ')}`);
    await page.selectOption('#engine', 'software');
  }

  // A light from +x (az -90 about up -y: where a camera looking along -x
  // sits): the sphere's +x side, the picture's right, is the bright one.
  await page.uncheck('#headlight');
  await page.fill('#light-az', '-90');
  await page.fill('#light-el', '0');
  await page.press('#light-el', 'Enter');
  j = await next(j);
  const fromX = await jobResult(j);
  const hx = await halves(j);
  check(fromX.cli.join(' ').includes('--shade --light -90,0') && hx.right > 1.8 * hx.left,
        `lit from +x, the right half is brighter: ${hx.right.toFixed(1)} vs ${hx.left.toFixed(1)} (${fromX.cli.join(' ')})`);
  check(cliAccum(fromX, map).equals(await accum(j)), 'and vrc render of its cli gives its accumulators');
  const dialX = JSON.parse(await page.getAttribute('#light-dial', 'data-light'));
  check(dialX[0] > 0.99 && Math.abs(dialX[1]) < 0.01 && Math.abs(dialX[2]) < 0.01,
        'the dial shows the light at the picture\'s right edge: ' + JSON.stringify(dialX));

  // Shift+drag moves the light, not the camera: from the headlight, 120 px
  // left takes it to az 60 (the picture's left, towards -x, in front).
  await page.check('#headlight');
  j = await next(j);
  const box = await page.locator('#image').boundingBox();
  const cx = box.x + box.width / 2, cy = box.y + box.height / 2;
  await page.keyboard.down('Shift');
  await page.mouse.move(cx, cy);
  await page.mouse.down();
  await page.mouse.move(cx - 60, cy, { steps: 4 });
  await page.mouse.move(cx - 120, cy, { steps: 4 });
  await page.mouse.up();
  await page.keyboard.up('Shift');
  await page.waitForFunction(() => {
    const v = window.vrcTest.view();
    return !v.busy && document.getElementById('light-az').value === '60';
  }, null, { timeout: 30000 });
  j = await next(j).catch(() => lastJob());
  const dragged = await jobResult(await lastJob());
  const view = await page.evaluate(() => window.vrcTest.view());
  check(view.axis === '+z' && JSON.stringify(dragged.basis) === JSON.stringify(plain.basis),
        'Shift+drag left the view where it was (+z)');
  check(dragged.light && dragged.light.az === 60 && dragged.light.el === 0 &&
        !await page.isChecked('#headlight') && dragged.cli.join(' ').includes('--light 60,0'),
        'Shift+drag moved the light to az 60, el 0: ' + JSON.stringify(dragged.light));
  const dial = JSON.parse(await page.getAttribute('#light-dial', 'data-light'));
  check(Math.abs(dial[0] + Math.sin(Math.PI / 3)) < 1e-3 && Math.abs(dial[2] - 0.5) < 1e-3,
        'the dial shows it left and in front: ' + JSON.stringify(dial));
  const hd = await halves(await lastJob());
  check(hd.left > 1.5 * hd.right, `and the left half is now the brighter: ${hd.left.toFixed(1)} vs ${hd.right.toFixed(1)}`);
  check(cliAccum(dragged, map).equals(await accum(await lastJob())),
        'vrc render of the dragged light\'s cli gives its accumulators');

  // A material out of range is refused on the page, naming it.
  await page.fill('#material-p', '0');
  await page.press('#material-p', 'Enter');
  await page.waitForFunction(() => /p '0'/.test(document.getElementById('error').textContent), null,
                             { timeout: 10000 });
  check(true, 'a material exponent of 0 is refused on the page: ' + await page.textContent('#error'));
  await page.fill('#material-p', String(info.shading.material.p));

  // A screenshot of a shaded view at an angle, lit from the upper left (a
  // negative elevation is above: the angles are a camera's, and a camera at
  // el < 0 looks down).
  await page.fill('#view-az', '30');
  await page.fill('#view-el', '-20');
  await page.fill('#light-az', '50');
  await page.fill('#light-el', '-40');
  await page.fill('#scale', '4');
  await page.press('#view-el', 'Enter');
  j = await next(j);
  if (a.shots) await page.screenshot({ path: path.join(a.shots, 'serve_shade.png') });
  await page.fill('#scale', '2');

  // MIP: no shading (the switch is off for it), another picture, --mode mip.
  await page.selectOption('#mode', 'mip');
  j = await next(j);
  const mip = await jobResult(j);
  check(mip.mode === 'mip' && mip.shade === false && await page.isDisabled('#shade') &&
        mip.cli.join(' ').includes('--mode mip') && !mip.cli.includes('--shade'),
        'MIP: not shaded, the Shade switch off for it: ' + mip.cli.join(' '));
  check(cliAccum(mip, map).equals(await accum(j)), 'vrc render --mode mip gives its accumulators');
  await page.selectOption('#mode', 'composite');
  j = await next(j);

  // The gradient-opacity preset.
  await page.uncheck('#shade');
  j = await next(j);
  await page.selectOption('#gradient-opacity', 'edges');
  j = await next(j);
  const go = await jobResult(j);
  check(go.gradient_opacity === 'edges' && go.cli.join(' ').includes('--gradient-opacity edges') &&
        cliAccum(go, map).equals(await accum(j)),
        'gradient opacity edges: vrc render of its cli gives its accumulators');
  await page.selectOption('#gradient-opacity', 'none');
  j = await next(j);

  // A finer step at an angle (docs/DATAPATH.md "A finer step"): the Step
  // field, --step in the cli, and vrc render of it gives its accumulators.
  await page.fill('#view-az', '30');
  await page.fill('#view-el', '-20');
  await page.press('#view-el', 'Enter');
  j = await next(j);
  const unstepped = await accum(j);
  await page.fill('#step', '0.5');
  await page.click('#render');
  j = await next(j);
  const stepped = await jobResult(j);
  const steppedAccum = await accum(j);
  if (a.shots) await page.screenshot({ path: path.join(a.shots, 'serve_step.png') });
  check(stepped.cli.join(' ').includes('--step 0.5') && !steppedAccum.equals(unstepped) &&
        cliAccum(stepped, map).equals(steppedAccum),
        'Step 0.5: another picture, and vrc render of its cli (' + stepped.cli.join(' ') +
        ') gives its accumulators');
  await page.fill('#step', '1');
  await page.click('#render');
  j = await next(j);
  check(!(await jobResult(j)).cli.includes('--step'), 'Step 1: no --step in the cli');
  await page.click('.dir[data-dir="+z"]');
  await next(j);
}

module.exports = { shadeChecks };
