// Loads the inspector page (GET /) of a running graft-server in headless
// Chromium through puppeteer-core (pinned in package-lock.json) and uses it as
// a person would: pick the scene, render a relative-direction BEV, rank the
// frames for a class, ask a question, and provoke an error; the DOM must show
// the loaded image, the key, every score term, the frame images and the
// answer. Screenshots go to OUT_DIR.
//
//   node inspector_check.mjs BASE_URL CHROMIUM_PATH OUT_DIR
//
// Exit status 1 on any failed check, 2 on bad arguments.
import { mkdirSync } from 'node:fs';
import { join } from 'node:path';
import puppeteer from 'puppeteer-core';

const [base, chromium, outDir] = process.argv.slice(2);
if (!base || !chromium || !outDir) {
  console.error('usage: node inspector_check.mjs BASE_URL CHROMIUM_PATH OUT_DIR');
  process.exit(2);
}
mkdirSync(outDir, { recursive: true });
let failures = 0;
const check = (ok, what) => {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
  if (!ok) failures += 1;
};

const browser = await puppeteer.launch({
  executablePath: chromium,
  headless: true,
  args: ['--no-sandbox', '--disable-gpu', '--disable-dev-shm-usage'],
});
try {
  const page = await browser.newPage();
  await page.setViewport({ width: 1400, height: 1100 });
  const consoleErrors = [];
  page.on('pageerror', (e) => consoleErrors.push(String(e)));
  page.on('console', (m) => { if (m.type() === 'error') consoleErrors.push(m.text()); });
  await page.goto(`${base}/`, { waitUntil: 'networkidle0' });

  await page.waitForFunction(() => document.querySelectorAll('#classes li').length > 0, { timeout: 15000 });
  const scene = await page.$eval('#scene', (s) => s.value);
  check(scene === 'apartment', `scene list loaded, '${scene}' chosen`);
  const classes = await page.$$eval('#classes li', (items) => items.map((li) => li.textContent));
  check(classes.some((c) => c.startsWith('chair x5')), `classes listed with counts (${classes.length})`);

  // A relative-direction BEV: the image decodes and the key lists the marks.
  await page.type('#bev-from', 'sofa');
  await page.type('#bev-facing', 'tv');
  await page.type('#bev-target', 'stove');
  await page.click('#bev-render');
  await page.waitForFunction(() => {
    const img = document.getElementById('bev-image');
    return img.complete && img.naturalWidth > 0 && img.src.startsWith('data:image/png');
  }, { timeout: 15000 });
  const size = await page.$eval('#bev-image', (img) => [img.naturalWidth, img.naturalHeight]);
  check(size[0] === 640 && size[1] === 480, `BEV image loaded (${size.join(' x ')})`);
  const key = await page.$$eval('#bev-key li', (items) => items.map((li) => li.textContent));
  check(key.length >= 3 && key[0].includes('sofa') && key.some((k) => k.includes('stove')), `BEV key listed (${key.length} marks)`);
  const reading = await page.$eval('#bev-reading', (p) => p.textContent);
  check(/front-left/.test(reading), `BEV reading shown: ${reading}`);
  await page.screenshot({ path: join(outDir, 'inspector-bev.png'), fullPage: true });

  // Ranked frames: one row per frame and target with every score term, and the images.
  await page.type('#rank-classes', 'sofa');
  await page.click('#rank-run');
  await page.waitForFunction(() => {
    const images = [...document.querySelectorAll('#frame-images img')];
    return images.length > 0 && images.every((img) => img.complete && img.naturalWidth > 0);
  }, { timeout: 15000 });
  const rows = await page.$$eval('#rank-table tbody tr', (trs) => trs.map((tr) => [...tr.cells].map((td) => td.textContent)));
  check(rows.length === 2 && rows.every((r) => r.length === 11), `ranking table: ${rows.length} rows of 11 terms`);
  const scores = await page.$$eval('#rank-table td.score', (tds) => tds.map((td) => Number(td.textContent)));
  check(scores.length === 2 && scores.every((s) => s > 0) && scores[0] >= scores[1], `scores shown, best first: ${scores}`);
  const frames = await page.$$eval('#frame-images img', (imgs) => imgs.length);
  check(frames === 2, `frame images loaded (${frames})`);
  await page.screenshot({ path: join(outDir, 'inspector-frames.png'), fullPage: true });

  // A question through /v1/answer: module, answer and evidence shown.
  await page.type('#ask-question', 'How many chair(s) are in this room?');
  await page.click('#ask-run');
  await page.waitForFunction(() => document.querySelectorAll('#ask-result dd').length > 0, { timeout: 15000 });
  const answer = await page.$$eval('#ask-result dd', (dds) => dds.map((dd) => dd.textContent));
  check(answer[0] === '5' && answer[2] === 'tools', `answer shown: ${answer.slice(0, 3).join(' / ')}`);
  const evidence = await page.$eval('#ask-evidence', (pre) => pre.textContent);
  check(evidence.includes('"count"'), 'evidence shown');

  // An object the scene lacks: the error's message reaches the status line.
  await page.$eval('#bev-target', (input) => { input.value = 'piano'; });
  await page.click('#bev-render');
  await page.waitForFunction(() => document.getElementById('status').className === 'error', { timeout: 15000 });
  const error = await page.$eval('#status', (s) => s.textContent);
  check(/^404 /.test(error) && /piano/.test(error), `error shown: ${error}`);
  await page.screenshot({ path: join(outDir, 'inspector-answer.png'), fullPage: true });

  // fetch failures of the error checks show up as console errors; nothing else may.
  const unexpected = consoleErrors.filter((e) => !/404/.test(e));
  check(unexpected.length === 0, `no script errors${unexpected.length ? ': ' + unexpected.join(' | ') : ''}`);
} finally {
  await browser.close();
}
console.log(failures === 0 ? 'inspector check passed' : `inspector check: ${failures} failure(s)`);
process.exit(failures === 0 ? 0 : 1);
