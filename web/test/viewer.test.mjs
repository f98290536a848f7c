// Browser test of the replay viewer: `airhunt view` serves a replay written by the C++ writer;
// headless Debian chromium (playwright-core, no browser download) loads it, renders without
// console errors, the screenshot shows the scene, and damaged replays give clear errors in the
// page and on the command line. Needs AIRHUNT_BIN and AIRHUNT_REPLAY_FIXTURE (set by ctest).
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { spawn, spawnSync } from 'node:child_process';
import { mkdirSync, writeFileSync, existsSync } from 'node:fs';
import { join } from 'node:path';
import { tmpdir } from 'node:os';
import { chromium } from 'playwright-core';
import { decodePng } from '../test-support/png.mjs';

const BIN = process.env.AIRHUNT_BIN;
const FIXTURE = process.env.AIRHUNT_REPLAY_FIXTURE;
const TMP = process.env.AIRHUNT_TEST_TMP || join(tmpdir(), 'airhunt-viewer-test');
const CHROMIUM = process.env.CHROMIUM || '/usr/bin/chromium';
const LAUNCH_ARGS = ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync',
  '--use-angle=swiftshader', '--enable-unsafe-swiftshader'];

let browser;
const servers = [];

function serve(replay, extra = []) {
  return new Promise((resolve, reject) => {
    const p = spawn(BIN, ['view', replay, '--port', '0', '--json', ...extra], { stdio: ['ignore', 'pipe', 'pipe'] });
    servers.push(p);
    let out = '', err = '';
    const timer = setTimeout(() => reject(new Error(`airhunt view did not start: ${err}`)), 60000);
    p.stdout.on('data', (d) => {
      out += d;
      const nl = out.indexOf('\n');
      if (nl >= 0) { clearTimeout(timer); resolve(JSON.parse(out.slice(0, nl)).url); }
    });
    p.stderr.on('data', (d) => { err += d; });
    p.on('exit', (code) => { clearTimeout(timer); reject(new Error(`airhunt view exited ${code}: ${err}`)); });
  });
}

async function openPage(url) {
  const page = await browser.newPage({ viewport: { width: 1200, height: 700 } });
  const problems = [];
  page.on('console', (m) => { if (m.type() === 'error') problems.push(`console: ${m.text()}`); });
  page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  await page.goto(url);
  await page.waitForFunction(() => window.__airhunt && window.__airhunt.ready, null, { timeout: 60000 });
  return { page, problems };
}

function countPixels(png, pred) {
  let n = 0;
  for (let i = 0; i < png.width * png.height; ++i) {
    if (pred(png.rgba[4 * i], png.rgba[4 * i + 1], png.rgba[4 * i + 2])) n += 1;
  }
  return n;
}
const isMagenta = (r, g, b) => r > 200 && g < 60 && b > 200;
const isBackground = (r, g, b) => Math.abs(r - 0x1c) < 4 && Math.abs(g - 0x1c) < 4 && Math.abs(b - 0x1c) < 4;

before(async () => {
  assert.ok(BIN && existsSync(BIN), `AIRHUNT_BIN=${BIN} must name the built airhunt`);
  assert.ok(FIXTURE && existsSync(FIXTURE), `AIRHUNT_REPLAY_FIXTURE=${FIXTURE} must name replay_fixture`);
  mkdirSync(TMP, { recursive: true });
  const r = spawnSync(FIXTURE, [TMP], { encoding: 'utf8' });
  assert.equal(r.status, 0, r.stderr);
  browser = await chromium.launch({ executablePath: CHROMIUM, args: LAUNCH_ARGS, headless: true });
});

after(async () => {
  if (browser) await browser.close();
  for (const p of servers) p.kill('SIGTERM');
});

test('the page loads a replay, renders without console errors, and the screenshot shows the scene', async () => {
  const url = await serve(join(TMP, 'good.replay.gz'));
  const { page, problems } = await openPage(url);
  const st = await page.evaluate(() => ({ ...window.__airhunt }));
  assert.equal(st.error, null, `page error: ${st.error}`);
  assert.ok(st.records > 100, `records ${st.records}`);
  assert.equal(st.world, true, 'world raster loaded');
  assert.ok(st.voxels > 1000, `value voxels shown: ${st.voxels}`);
  assert.equal(await page.locator('#frame').isVisible(), true, 'keyframe image shown');
  const shot = await page.locator('#scene canvas').screenshot({ path: join(TMP, 'viewer-end.png') });
  const png = decodePng(shot);
  const total = png.width * png.height;
  const magentaEnd = countPixels(png, isMagenta);
  const background = countPixels(png, isBackground);
  assert.ok(magentaEnd > 200, `trajectory pixels at the end: ${magentaEnd}`);
  assert.ok(background < 0.8 * total, `the world and map cover the view: ${background} of ${total} background`);

  // Early in the episode the flown part of the trajectory is shorter.
  await page.evaluate(() => window.__airhunt.setTime(5));
  const early = decodePng(await page.locator('#scene canvas').screenshot({ path: join(TMP, 'viewer-5s.png') }));
  const magentaEarly = countPixels(early, isMagenta);
  assert.ok(magentaEarly < 0.6 * magentaEnd, `trajectory pixels at 5 s (${magentaEarly}) vs end (${magentaEnd})`);

  // Play advances the time.
  await page.evaluate(() => window.__airhunt.setTime(0));
  await page.click('#play');
  await page.waitForFunction(() => window.__airhunt.time > 0.5, null, { timeout: 20000 });
  await page.click('#play');

  // The VLM timeline is drawn (blue bars).
  const bars = await page.evaluate(() => {
    const c = document.getElementById('timeline');
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let n = 0;
    for (let i = 0; i < d.length; i += 4) if (d[i] === 0x3f && d[i + 1] === 0xa7 && d[i + 2] === 0xff) n += 1;
    return n;
  });
  assert.ok(bars > 50, `VLM bars: ${bars} px`);
  assert.deepEqual(problems, []);

  // Damaged files opened in the page give a clear error, not a blank page.
  for (const [file, expected] of [['killed.replay.gz', /truncated/], ['cut.replay.gz', /truncated|broken/],
    ['garbage.replay.gz', /not a JSON object/]]) {
    await page.setInputFiles('#file', join(TMP, file));
    await page.waitForFunction(() => window.__airhunt.ready && window.__airhunt.error, null, { timeout: 20000 });
    const text = await page.locator('#error').innerText();
    assert.match(text, expected, `${file}: ${text}`);
    assert.match(text, /record/, `${file}: the error names the record: ${text}`);
  }
  assert.deepEqual(problems, []);
  await page.close();
});

test('a replay recorded by `airhunt run --out` shows its own world (primitives) and the episode', async () => {
  // A real episode on a small world (tests/apps/data/mission_small.yaml: 150 m, 60 s limit).
  const out = join(TMP, 'recorded');
  const config = join(import.meta.dirname ?? new URL('.', import.meta.url).pathname, '..', '..', 'tests', 'apps', 'data', 'mission_small.yaml');
  const run = spawnSync(BIN, ['run', '--world', 'neighborhood', '--seed', '3', '--config', config, '--out', out, '--json'],
    { encoding: 'utf8', timeout: 240000 });
  assert.equal(run.status, 0, `airhunt run: ${run.stderr}`);
  const url = await serve(join(out, 'episode.replay.gz'));
  const { page, problems } = await openPage(url);
  const st = await page.evaluate(() => ({ ...window.__airhunt }));
  assert.equal(st.error, null, `page error: ${st.error}`);
  assert.equal(st.world, true, 'world drawn');
  assert.ok(st.worldPrimitives > 20, `world primitives from the replay: ${st.worldPrimitives}`);
  assert.ok(st.records > 100, `records ${st.records}`);
  assert.ok(st.voxels > 0, `value voxels shown: ${st.voxels}`);
  const png = decodePng(await page.locator('#scene canvas').screenshot({ path: join(TMP, 'viewer-recorded.png') }));
  const total = png.width * png.height;
  const magenta = countPixels(png, isMagenta);
  const background = countPixels(png, isBackground);
  assert.ok(magenta > 100, `trajectory pixels: ${magenta}`);
  assert.ok(background < 0.8 * total, `the world covers the view: ${background} of ${total} background`);
  // More than two colours of world: ground classes and structures, not one flat plane.
  const buckets = new Set();
  for (let i = 0; i < total; i += 7) buckets.add(((png.rgba[4 * i] >> 5) << 6) | ((png.rgba[4 * i + 1] >> 5) << 3) | (png.rgba[4 * i + 2] >> 5));
  assert.ok(buckets.size > 12, `distinct colours in the view: ${buckets.size}`);
  assert.deepEqual(problems, []);
  await page.close();
});

test('a killed run served with --allow-truncated shows its truncation in the page', async () => {
  const url = await serve(join(TMP, 'killed.replay.gz'), ['--allow-truncated']);
  const { page, problems } = await openPage(url);
  const text = await page.locator('#error').innerText();
  assert.match(text, /truncated/);
  assert.match(text, /after record \d+/);
  assert.deepEqual(problems, []);
  await page.close();
});

test('the command line refuses damaged replays with a message naming the record', () => {
  for (const [file, expected] of [['killed.replay.gz', /truncated/], ['cut.replay.gz', /record \d+/],
    ['garbage.replay.gz', /record 1 \(line 1, byte 0\)/]]) {
    const r = spawnSync(BIN, ['view', join(TMP, file), '--port', '0'], { encoding: 'utf8', timeout: 30000 });
    assert.equal(r.status, 2, `${file}: exit ${r.status}, stderr ${r.stderr}`);
    assert.match(r.stderr, expected, `${file}: ${r.stderr}`);
    assert.match(r.stderr, new RegExp(file.replace('.', '\\.')));
  }
  const missing = spawnSync(BIN, ['view', join(TMP, 'nope.replay.gz')], { encoding: 'utf8' });
  assert.equal(missing.status, 2);
  assert.match(missing.stderr, /does not exist/);
});
