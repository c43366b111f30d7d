// The page of `fbm view` in a real browser: Debian's chromium, headless, driven by playwright-core
// (npm, experiments/fbm/view; it uses the system browser and downloads nothing).
//   node view_browser_test.cjs PAGE SCREENSHOT.png [GROUPS]
// Opens PAGE from disk, waits for the first render, checks that the canvas is not blank and that
// the legend has one entry per group (GROUPS, when given, must match too), plays for a second and
// checks that the frame advanced, drags the slider, clicks a legend entry, hovers a marker, saves
// a screenshot. Any console error or page error fails it. Exit 0 pass, 1 fail, 77 skip.
'use strict';
const fs = require('fs');
const path = require('path');

const SKIP = 77;
const [page_file, screenshot, expected_groups] = process.argv.slice(2);
const browser_path = process.env.FBM_CHROMIUM || '/usr/bin/chromium';
if (!page_file || !screenshot) {
  console.error('usage: node view_browser_test.cjs PAGE SCREENSHOT.png [GROUPS]');
  process.exit(2);
}
let playwright;
try {
  playwright = require('playwright-core');
} catch (e) {
  console.log('SKIP: playwright-core not installed (npm ci --prefix experiments/fbm/view)');
  process.exit(SKIP);
}
if (!fs.existsSync(browser_path)) {
  console.log('SKIP: no browser at ' + browser_path + ' (apt install chromium)');
  process.exit(SKIP);
}

function check(condition, what) {
  if (!condition) throw new Error('check failed: ' + what);
  console.log('ok: ' + what);
}

(async () => {
  const browser = await playwright.chromium.launch({
    executablePath: browser_path,
    headless: true,
    // playwright gives the browser a new empty profile of its own. The machine's network is closed: no background connections; WebGL on the CPU (SwiftShader).
    args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
           '--disable-component-update', '--disable-sync', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
  });
  const errors = [];
  const requests = [];
  let failed = false;
  try {
    const context = await browser.newContext({ viewport: { width: 1280, height: 800 } });
    const page = await context.newPage();
    page.on('console', (m) => { if (m.type() === 'error') errors.push('console: ' + m.text()); });
    page.on('pageerror', (e) => errors.push('page error: ' + e.message));
    page.on('request', (r) => { if (!/^(file|blob|data):/.test(r.url())) requests.push(r.url()); });
    await page.goto('file://' + path.resolve(page_file));
    await page.waitForFunction(() => window.fbmView && window.fbmView.ready && window.fbmView.state.renders > 0, null,
                               { timeout: 60000 });
    check(true, 'first render');
    // Not blank: pixels that differ from the background.
    const drawn = await page.evaluate(() => {
      const c = document.getElementById('scene');
      const probe = document.createElement('canvas');
      probe.width = c.width;
      probe.height = c.height;
      const g = probe.getContext('2d');
      g.drawImage(c, 0, 0);
      const d = g.getImageData(0, 0, probe.width, probe.height).data;
      let n = 0;
      for (let i = 0; i < d.length; i += 4) {
        if (Math.abs(d[i] - 0xf4) + Math.abs(d[i + 1] - 0xf4) + Math.abs(d[i + 2] - 0xf2) > 30) ++n;
      }
      return { n, total: d.length / 4 };
    });
    check(drawn.n > 200, 'canvas not blank (' + drawn.n + ' of ' + drawn.total + ' pixels drawn)');
    const groups = await page.evaluate(() => window.fbmView.groups);
    const entries = await page.locator('#legend .entry').count();
    check(entries === groups, 'legend entries ' + entries + ' = groups ' + groups);
    if (expected_groups !== undefined) check(groups === Number(expected_groups), 'groups ' + groups + ' = model groups ' + expected_groups);

    const frame = async () => Number(await page.locator('#frame-label').getAttribute('data-frame'));
    const before = await frame();
    await page.click('#play');
    await page.waitForTimeout(1000);
    await page.click('#play');
    const after = await frame();
    check(after !== before, 'playing for a second advanced the frame (' + before + ' -> ' + after + ')');

    // Drag the slider to three quarters.
    const box = await page.locator('#slider').boundingBox();
    await page.mouse.move(box.x + 4, box.y + box.height / 2);
    await page.mouse.down();
    await page.mouse.move(box.x + box.width * 0.75, box.y + box.height / 2, { steps: 8 });
    await page.mouse.up();
    const frames = await page.evaluate(() => window.fbmView.frames);
    const dragged = await frame();
    check(Math.abs(dragged - 0.75 * (frames - 1)) < 0.05 * frames, 'slider dragged to frame ' + dragged + ' of ' + frames);

    // A legend entry highlights its group.
    await page.locator('#legend .entry').nth(Math.min(1, entries - 1)).click();
    const highlighted = await page.evaluate(() => window.fbmView.state.highlight);
    const selected = await page.locator('#legend .entry.selected').count();
    check(highlighted >= 0 && selected === 1, 'legend click highlights G' + highlighted);

    // The most static frame again, and a hover over the canvas centre region shows a tooltip for
    // some marker (searched on a grid, the body being in the middle of the view).
    await page.click('#reset');
    const canvas = await page.locator('#scene').boundingBox();
    let tooltip = '';
    for (let gy = 0.2; gy <= 0.8 && !tooltip; gy += 0.02) {
      for (let gx = 0.3; gx <= 0.7 && !tooltip; gx += 0.01) {
        await page.mouse.move(canvas.x + gx * canvas.width, canvas.y + gy * canvas.height);
        if (await page.locator('#tooltip').isVisible()) tooltip = await page.locator('#tooltip').textContent();
      }
    }
    check(tooltip.includes('group G') || tooltip.includes('no group'), 'hover shows a marker: ' + JSON.stringify(tooltip.split('\n')[0]));
    await page.mouse.move(canvas.x + 2, canvas.y + 2);
    await page.locator('#legend .entry.selected').click();  // back to all groups for the picture
    await page.mouse.move(canvas.x + 2, canvas.y + 2);
    await page.screenshot({ path: screenshot });
    check(fs.statSync(screenshot).size > 10000, 'screenshot ' + screenshot);
    check(requests.length === 0, 'nothing loaded from the network' + (requests.length ? ': ' + requests.join(' ') : ''));
  } catch (e) {
    console.error(e && e.message ? e.message : e);
    failed = true;
  } finally {
    await browser.close();
  }
  for (const e of errors) console.error(e);
  if (errors.length) console.error(errors.length + ' console/page error(s)');
  process.exit(failed || errors.length ? 1 : 0);
})();
