// CTest's Clients.ReportInChromium: `keyfit reduce --report` opened in headless Chromium
// (Debian's /usr/bin/chromium driven by playwright-core). For the built-in sample and, when the
// shared captures are there, a C3D of markers:
//  - the page loads with no console error, no page error and no request but its own file;
//  - the player, the error plot and the channel plot are drawn (many non-background pixels);
//  - the scrubber moves the figure (the player's pixels change), Play moves and Pause stops it,
//    and the wheel zooms the plot;
//  - the page's curve evaluation (window.keyfitReport) equals keyfit's own at every frame, as
//    the CSV of the same run holds it;
//  - a full-page screenshot is saved into ARTIFACTS (report.png, report-markers.png).
//
//   node report_check.mjs KEYFIT CLIENTS_DIR ARTIFACTS [MOCAP_DIR]
import { execFileSync } from 'node:child_process';
import { mkdtempSync, mkdirSync, readFileSync, rmSync, existsSync } from 'node:fs';
import { createRequire } from 'node:module';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { pathToFileURL } from 'node:url';

const [keyfit, clients, artifacts, mocap] = process.argv.slice(2);
if (!keyfit || !clients || !artifacts) {
  console.error('usage: node report_check.mjs KEYFIT CLIENTS_DIR ARTIFACTS [MOCAP_DIR]');
  process.exit(2);
}
const require = createRequire(path.join(path.resolve(clients), 'package.json'));
const { chromium } = require('playwright-core');

const failures = [];
function check(condition, message) {
  if (!condition) failures.push(message);
  return condition;
}

// The CSV of keyfit's curves: columns by label, empty cells (marker gaps) as NaN.
function readCsv(file) {
  const lines = readFileSync(file, 'utf8').trimEnd().split('\n');
  const labels = lines[0].split(',');
  const columns = Object.fromEntries(labels.map((label) => [label, []]));
  for (const line of lines.slice(1)) {
    line.split(',').forEach((cell, i) => columns[labels[i]].push(cell === '' ? NaN : Number(cell)));
  }
  return columns;
}

// Non-background pixels of a canvas (the background is its top-left pixel's colour).
async function inkOf(page, id) {
  return page.evaluate((canvasId) => {
    const canvas = document.getElementById(canvasId);
    const pixels = canvas.getContext('2d').getImageData(0, 0, canvas.width, canvas.height).data;
    let ink = 0;
    for (let i = 0; i < pixels.length; i += 4) {
      if (Math.abs(pixels[i] - pixels[0]) + Math.abs(pixels[i + 1] - pixels[1]) +
          Math.abs(pixels[i + 2] - pixels[2]) > 24) ++ink;
    }
    return { ink: ink, total: canvas.width * canvas.height };
  }, id);
}

async function pixelsOf(page, id) {
  return page.evaluate((canvasId) => {
    const canvas = document.getElementById(canvasId);
    return Array.from(canvas.getContext('2d').getImageData(0, 0, canvas.width, canvas.height).data);
  }, id);
}

function changedPixels(a, b) {
  let changed = 0;
  for (let i = 0; i < a.length; i += 4) {
    if (a[i] !== b[i] || a[i + 1] !== b[i + 1] || a[i + 2] !== b[i + 2]) ++changed;
  }
  return changed;
}

// The page's curves against keyfit's at every frame: channels by label, markers by NAME.x/y/z.
async function compareCurves(page, csv, name) {
  const result = await page.evaluate((columns) => {
    const report = window.keyfitReport;
    let worst = 0, where = '', compared = 0, gapMismatch = 0;
    report.data.channels.forEach((channel, c) => {
      const expected = columns[channel.label];
      if (!expected) { where = 'no CSV column ' + channel.label; worst = Infinity; return; }
      expected.forEach((value, f) => {
        let difference = Math.abs(report.channelValue(c, f) - value);
        if (channel.kind === 'rotation') difference = Math.abs(difference - 360 * Math.round(difference / 360));
        const relative = difference / Math.max(1, Math.abs(value));
        ++compared;
        if (relative > worst) { worst = relative; where = channel.label + ' frame ' + f; }
      });
    });
    report.data.markers.forEach((marker, m) => {
      for (let axis = 0; axis < 3; ++axis) {
        const expected = columns[marker.name + '.' + 'xyz'[axis]];
        if (!expected) { where = 'no CSV column for ' + marker.name; worst = Infinity; return; }
        expected.forEach((value, f) => {
          const mine = report.markerValue(m, axis, f);
          if (Number.isNaN(value) || Number.isNaN(mine)) {
            if (Number.isNaN(value) !== Number.isNaN(mine)) ++gapMismatch;
            return;
          }
          const relative = Math.abs(mine - value) / Math.max(1, Math.abs(value));
          ++compared;
          if (relative > worst) { worst = relative; where = marker.name + ' axis ' + axis + ' frame ' + f; }
        });
      }
    });
    return { worst, where, compared, gapMismatch };
  }, csv);
  check(result.compared > 0, `${name}: no curve values compared`);
  check(result.worst < 1e-9, `${name}: the page's curve differs from keyfit's by ${result.worst} (relative) at ${result.where}`);
  check(result.gapMismatch === 0, `${name}: ${result.gapMismatch} frames where the page and keyfit disagree on a gap`);
  return result;
}

async function checkReport(browser, report, csvFile, name, screenshot) {
  const page = await browser.newPage({ viewport: { width: 1280, height: 900 } });
  const url = pathToFileURL(report).href;
  const errors = [];
  const requests = [];
  page.on('console', (message) => { if (message.type() === 'error') errors.push(message.text()); });
  page.on('pageerror', (error) => errors.push(String(error)));
  await page.route('**/*', (route) => {
    const requested = route.request().url();
    if (requested === url) return route.continue();
    requests.push(requested);
    return route.abort();
  });
  await page.goto(url, { waitUntil: 'load' });
  await page.waitForFunction(() => window.keyfitReport && window.keyfitReport.ready, null, { timeout: 20000 })
    .catch(() => errors.push('window.keyfitReport never became ready'));
  check(errors.length === 0, `${name}: errors on the page: ${errors.join(' | ')}`);
  check(requests.length === 0, `${name}: requests other than the report itself: ${requests.join(' ')}`);
  if (errors.length) { await page.close(); return; }

  for (const [id, least] of [['player', 0.02], ['error-plot', 0.02], ['channel-plot', 0.03]]) {
    const { ink, total } = await inkOf(page, id);
    check(ink > least * total, `${name}: canvas #${id} looks blank: ${ink} of ${total} pixels drawn`);
  }
  // The summary table is filled in from the data.
  const summary = await page.evaluate(() => document.getElementById('summary').textContent);
  check(summary.includes('keys after') && summary.includes('RMS error'), `${name}: the summary table is missing`);

  // The scrubber moves the figure.
  const frames = await page.evaluate(() => window.keyfitReport.data.frames);
  const before = await pixelsOf(page, 'player');
  const from = await page.evaluate(() => window.keyfitReport.frame());
  const to = (from + Math.floor(frames / 2)) % frames;
  await page.evaluate((frame) => {
    const scrubber = document.getElementById('scrubber');
    scrubber.value = String(frame);
    scrubber.dispatchEvent(new Event('input', { bubbles: true }));
  }, to);
  const after = await pixelsOf(page, 'player');
  check(await page.evaluate(() => window.keyfitReport.frame()) === to, `${name}: the scrubber did not set frame ${to}`);
  const moved = changedPixels(before, after);
  check(moved > 500, `${name}: the player barely changed when scrubbed from frame ${from} to ${to} (${moved} pixels)`);

  // Play advances the frame, Pause stops it.
  await page.selectOption('#speed', '0.5');
  await page.click('#play');
  await page.waitForTimeout(400);
  await page.click('#play');
  const played = await page.evaluate(() => window.keyfitReport.frame());
  await page.waitForTimeout(200);
  check(played !== to, `${name}: Play did not move the frame from ${to}`);
  check(await page.evaluate(() => window.keyfitReport.frame()) === played, `${name}: Pause did not stop the player`);

  // The wheel zooms the channel plot in time.
  const plotBefore = await pixelsOf(page, 'channel-plot');
  await page.locator('#channel-plot').scrollIntoViewIfNeeded();
  const box = await page.locator('#channel-plot').boundingBox();
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 3);
  await page.mouse.wheel(0, -600);
  const plotAfter = await pixelsOf(page, 'channel-plot');
  check(changedPixels(plotBefore, plotAfter) > 500, `${name}: the wheel did not zoom the channel plot`);

  const curves = await compareCurves(page, readCsv(csvFile), name);
  // The page's forward kinematics against keyfit's at the frames the report holds for it: the
  // data's from float32 samples (so to 1e-5 of the figure's size), the curves' exactly.
  const fk = await page.evaluate(() => {
    const report = window.keyfitReport, check = report.data.check_positions;
    if (!check) return null;
    const worst = { data: 0, fitted: 0 };
    let size = 1;
    for (const v of check.data) size = Math.max(size, Math.abs(v));
    check.frames.forEach((frame, k) => {
      for (const which of ['data', 'fitted']) {
        const mine = report.positions(which, frame);
        const theirs = check[which].slice(k * mine.length, (k + 1) * mine.length);
        mine.forEach((v, i) => { worst[which] = Math.max(worst[which], Math.abs(v - theirs[i]) / size); });
      }
    });
    return worst;
  });
  if (fk) {
    check(fk.data < 1e-5, `${name}: the page's world positions of the data differ from keyfit's by ${fk.data} of the figure's size`);
    check(fk.fitted < 1e-12, `${name}: the page's world positions of the curves differ from keyfit's by ${fk.fitted} of the figure's size`);
  }
  // Back to the opening view for the picture.
  await page.evaluate(() => document.getElementById('reset-zoom').click());
  await page.screenshot({ path: screenshot, fullPage: true });
  console.log(`${name}: drawn, scrubbed, zoomed; ${curves.compared} curve values equal keyfit's (worst relative difference ${curves.worst.toExponential(2)})` +
    (fk ? `; world positions within ${fk.data.toExponential(2)} (data) and ${fk.fitted.toExponential(2)} (curves) of the figure's size` : '') +
    `; screenshot ${screenshot}`);
  await page.close();
}

function run(args) {
  execFileSync(keyfit, args, { stdio: ['ignore', 'ignore', 'inherit'] });
}

const work = mkdtempSync(path.join(tmpdir(), 'keyfit-report-check.'));
mkdirSync(artifacts, { recursive: true });
const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', args: ['--headless', '--no-sandbox'] });
try {
  const walk = path.join(work, 'walk.bvh');
  run(['sample', '--duration', '4', walk]);
  run(['reduce', walk, '-o', path.join(work, 'walk.csv'), '--report', path.join(work, 'walk.html'), '-q']);
  await checkReport(browser, path.join(work, 'walk.html'), path.join(work, 'walk.csv'), 'sample walk',
    path.join(artifacts, 'report.png'));
  const c3d = mocap ? path.join(mocap, 'c3d', 'ezc3d_Optotrak_truncated.c3d') : '';
  if (c3d && existsSync(c3d)) {
    run(['reduce', c3d, '-o', path.join(work, 'markers.csv'), '--report', path.join(work, 'markers.html'), '-q']);
    await checkReport(browser, path.join(work, 'markers.html'), path.join(work, 'markers.csv'), 'C3D markers',
      path.join(artifacts, 'report-markers.png'));
  } else {
    console.log('shared captures absent: the C3D report is not checked');
  }
} finally {
  await browser.close();
  rmSync(work, { recursive: true, force: true });
}
if (failures.length) {
  for (const failure of failures) console.error('FAIL: ' + failure);
  process.exit(1);
}
console.log('report_check: all checks passed');
