// SPDX-License-Identifier: GPL-3.0-or-later
// Browser test of the HTML report (issue 19), run by ctest (tests/CMakeLists.txt):
// `specsimp compare` and `specsimp simplify --report-html` write reports of the test
// meshes; headless Chromium (Debian's /usr/bin/chromium, driven by playwright-core, WebGL
// by SwiftShader) opens each from disk and checks that
//   - the page raises no console error and reports itself ready;
//   - every mesh view is drawn (pixel statistics of a screenshot), a failed method shows
//     its one-line error instead;
//   - switching the colour field changes the pixels;
//   - the metrics table's best cells are the lowest values of report.json (none marked
//     on the one-run page of simplify, which has nothing to compare), its times filled;
//   - the functional maps have a colour bar, the log axis of the error chart labels
//     every tick with its (positive) value;
//   - without WebGL (chromium --disable-webgl) each 3D view says why it is missing and
//     the charts, maps and table are all there.
// Usage: node report_test.mjs --cli build/specsimp --data tests/data --work DIR
//        [--chromium /usr/bin/chromium] [--images docs/images] [--mesh FILE --target N]
import {chromium} from 'playwright-core';
import {execFileSync} from 'node:child_process';
import {mkdirSync, readFileSync, rmSync, writeFileSync, existsSync} from 'node:fs';
import {join, resolve} from 'node:path';
import {pathToFileURL} from 'node:url';
import assert from 'node:assert/strict';

const opt = {chromium: '/usr/bin/chromium'};
for (let i = 2; i < process.argv.length; i += 2) opt[process.argv[i].replace(/^--/, '')] = process.argv[i + 1];
for (const k of ['cli', 'data', 'work']) if (!opt[k]) throw new Error(`missing --${k}`);
if (!existsSync(opt.chromium)) throw new Error(`no Chromium at ${opt.chromium} (run scripts/install-deps)`);
rmSync(opt.work, {recursive: true, force: true});
mkdirSync(opt.work, {recursive: true});

const runSeconds = {};
function run(args) {
  const t = Date.now();
  try {
    execFileSync(resolve(opt.cli), args, {stdio: ['ignore', 'ignore', 'pipe']});
    runSeconds[`${args[0]} ${args[1].split('/').pop()}`] = (Date.now() - t) / 1000;
    return 0;
  } catch (e) {
    if (e.status === 3) return 3;  // a method failed or missed its target: still reported
    throw new Error(`specsimp ${args.join(' ')} failed (${e.status}): ${e.stderr}`);
  }
}

const browser = await chromium.launch({
  executablePath: opt.chromium,
  // WebGL without a GPU: ANGLE on SwiftShader (--use-angle=swiftshader alone takes ~2 s
  // to make a context here, swiftshader-webgl ~40 ms).
  args: ['--use-gl=angle', '--use-angle=swiftshader-webgl', '--enable-unsafe-swiftshader'],
});

/** Opens a report; returns the page and how long it took to become ready (ms). */
async function open(file, from = browser) {
  const page = await from.newPage({viewport: {width: 1400, height: 1000}});
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(String(e)));
  const t0 = Date.now();
  await page.goto(pathToFileURL(resolve(file)).href);
  await page.waitForFunction(() => document.body.dataset.ready !== undefined, null, {timeout: 30000});
  const ms = Date.now() - t0;
  assert.equal(await page.evaluate(() => document.body.dataset.ready), 'true', `${file}: ${errors}`);
  return {page, errors, ms};
}

/**
 * Pixel statistics of each view in one screenshot of the page, decoded by the browser
 * itself: the fraction of non-white pixels and the number of colours (5 bits a channel).
 * The pixels stay in the page under `tag`; difference() compares two tags.
 */
async function canvasStats(page, tag) {
  const png = (await page.screenshot()).toString('base64');
  return page.evaluate(async ([b64, tag]) => {
    const img = new Image();
    img.src = `data:image/png;base64,${b64}`;
    await img.decode();
    const c = document.createElement('canvas');
    c.width = img.width; c.height = img.height;
    const ctx = c.getContext('2d');
    ctx.drawImage(img, 0, 0);
    const shots = (window.testShots ??= {});
    shots[tag] = [];
    return Array.from(document.querySelectorAll('canvas.view-canvas')).map((view) => {
      const r = view.getBoundingClientRect();
      const d = ctx.getImageData(Math.round(r.left), Math.round(r.top), Math.round(r.width),
                                 Math.round(r.height)).data;
      shots[tag].push(d);
      let drawn = 0;
      const colours = new Set();
      for (let i = 0; i < d.length; i += 4) {
        if (d[i] < 245 || d[i + 1] < 245 || d[i + 2] < 245) ++drawn;
        colours.add((d[i] >> 3) << 10 | (d[i + 1] >> 3) << 5 | d[i + 2] >> 3);
      }
      return {drawn: drawn / (d.length / 4), colours: colours.size};
    });
  }, [png, tag]);
}

/** Mean absolute difference per view between the screenshots of two tags. */
function difference(page, a, b) {
  return page.evaluate(([a, b]) => window.testShots[a].map((x, i) => {
    const y = window.testShots[b][i];
    let s = 0;
    for (let j = 0; j < x.length; ++j) s += Math.abs(x[j] - y[j]);
    return s / x.length;
  }), [a, b]);
}

/** Checks views, field switching and the table of one report against its report.json. */
async function checkReport(file, reportJson, expectFailed = []) {
  const {page, errors, ms} = await open(file);
  const before = await canvasStats(page, 'eig');
  const failed = await page.$$eval('.view-error', (els) => els.map((e) => e.textContent));
  assert.equal(failed.length, expectFailed.length, `${file}: failed views ${failed}`);
  for (const name of expectFailed) assert.ok(failed.some((t) => t.startsWith(`${name} failed:`)), `${file}: ${name}`);
  assert.ok(before.length >= 2, `${file}: ${before.length} views`);
  before.forEach((s, i) => {
    assert.ok(s.drawn > 0.05, `${file}: view ${i} blank (${(100 * s.drawn).toFixed(1)} % drawn)`);
    assert.ok(s.colours > 20, `${file}: view ${i} has ${s.colours} colours`);
  });
  await page.selectOption('#field', 'hks');
  await canvasStats(page, 'hks');
  (await difference(page, 'eig', 'hks')).forEach((d, i) =>
    assert.ok(d > 2, `${file}: view ${i} unchanged by the colour field (${d})`));
  await page.selectOption('#field', 'hksdiag');
  await canvasStats(page, 'hksdiag');
  (await difference(page, 'hks', 'hksdiag')).forEach((d, i) =>
    assert.ok(d > 2, `${file}: view ${i} the same in the diagonal HKS (${d})`));
  await page.selectOption('#field', 'eig');
  await page.check('#wireframe');
  await canvasStats(page, 'wire');
  (await difference(page, 'eig', 'wire')).forEach((d, i) =>
    assert.ok(d > 0.5, `${file}: view ${i} unchanged by the wireframe (${d})`));
  await page.uncheck('#wireframe');
  assert.equal(await page.$$eval('.view-nowebgl', (els) => els.length), 0, `${file}: WebGL views`);
  assert.ok(await page.isVisible('#toolbar'), `${file}: toolbar hidden`);
  if (reportJson) checkTable(await tableBest(page), reportJson, file);
  await checkMapsAndCharts(page, file);
  // Sorting: a click on the ‖C‖_L header orders the rows by it.
  await page.click('#metrics th[data-col="CL"]');
  const cl = await page.$$eval('#metrics tbody td[data-col="CL"]',
                               (tds) => tds.filter((td) => td.dataset.value).map((td) => Number(td.dataset.value)));
  assert.deepEqual(cl, [...cl].sort((x, y) => x - y), `${file}: sorted by ‖C‖_L`);
  assert.deepEqual(errors, [], `${file}: console errors`);
  return {page, ms};
}

/**
 * The parts of a page that need no WebGL: the eigenvalue charts (the error chart's log
 * axis labels every tick it labels with a positive value, never "0"), the functional
 * maps and their colour bar (viridis from its dark end to its light end), the table.
 */
async function checkMapsAndCharts(page, file) {
  for (const id of ['chart-eig', 'chart-err'])
    assert.ok(await page.$(`#${id} canvas`), `${file}: no chart ${id}`);
  const ticks = (await page.$eval('#chart-err', (el) => el.dataset.ticks ?? '')).split(' ').filter((t) => t);
  assert.ok(ticks.length >= 2, `${file}: error axis ticks ${ticks}`);
  for (const t of ticks) assert.ok(Number(t) > 0, `${file}: error axis tick '${t}' (of ${ticks})`);
  const values = ticks.map(Number);
  assert.deepEqual(values, [...values].sort((x, y) => x - y), `${file}: ticks in order`);
  const maps = await page.$$eval('canvas.map', (cs) => cs.map((c) => {
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    const colours = new Set();
    for (let i = 0; i < d.length; i += 4) colours.add(`${d[i]},${d[i + 1]},${d[i + 2]}`);
    return colours.size;
  }));
  assert.ok(maps.length >= 1, `${file}: no functional map`);
  maps.forEach((n, i) => assert.ok(n > 10, `${file}: map ${i} has ${n} colours`));
  const bar = await page.$eval('#map-scale', (box) => {
    const c = box.querySelector('canvas');
    if (!c) return null;
    const d = c.getContext('2d').getImageData(0, 0, c.width, 1).data;
    return {first: Array.from(d.slice(0, 3)), last: Array.from(d.slice(d.length - 4, d.length - 1)),
            text: box.textContent};
  });
  assert.ok(bar, `${file}: no colour bar for the maps`);
  assert.deepEqual(bar.first, [68, 1, 84], `${file}: the colour bar starts at viridis's 0`);
  assert.deepEqual(bar.last, [253, 231, 37], `${file}: the colour bar ends at viridis's 1`);
  assert.match(bar.text, /0.*1/, `${file}: colour bar labels`);
  assert.ok((await page.$$('#metrics tbody tr')).length >= 2, `${file}: table rows`);
}

/** The marked cells: {column: ["method/P", ...]}. */
function tableBest(page) {
  return page.$$eval('#metrics tbody tr', (rows) => {
    const best = {};
    for (const tr of rows) {
      const cells = Object.fromEntries(Array.from(tr.cells).map((td) => [td.dataset.col, td]));
      for (const td of tr.querySelectorAll('td.best'))
        (best[td.dataset.col] ??= []).push(`${cells.method.textContent}/${cells.P.textContent}`);
    }
    return best;
  });
}

/** The lowest value of each column from report.json itself, and the rows holding it. */
function checkTable(best, report, file) {
  const rows = [];
  for (const m of report.methods) {
    if (!m.metrics) continue;
    for (const kind of ['own', 'closest']) {
      rows.push({id: `${m.name}/${kind}`, wall_seconds: m.wall_seconds, cpu_seconds: m.cpu_seconds,
                 peak_mb: m.peak_mb, hks_rel_err: m.hks_rel_err, ...m.metrics[kind]});
    }
  }
  for (const m of report.methods) if (!m.metrics) rows.push({id: `${m.name}/failed`, wall_seconds: m.wall_seconds, cpu_seconds: m.cpu_seconds, peak_mb: m.peak_mb});
  for (const col of ['wall_seconds', 'cpu_seconds', 'peak_mb', 'CL', 'CD', 'levd',
                     'eig_rel_err_first', 'eig_rel_err_all', 'hks_rel_err']) {
    const values = rows.filter((r) => typeof r[col] === 'number');
    const low = Math.min(...values.map((r) => r[col]));
    const want = values.filter((r) => r[col] === low).map((r) => r.id).sort();
    assert.deepEqual((best[col] ?? []).sort(), want, `${file}: best of ${col}`);
  }  // The diagonal HKS errors: one column per time, "hks_diag_err@<t>".
  for (const {t} of rows[0].hks_diag_err ?? []) {
    const err = (r) => r.hks_diag_err?.find((h) => h.t === t)?.err;
    const values = rows.filter((r) => typeof err(r) === 'number');
    const low = Math.min(...values.map(err));
    const want = values.filter((r) => err(r) === low).map((r) => r.id).sort();
    assert.deepEqual((best[`hks_diag_err@${t}`] ?? []).sort(), want, `${file}: best of HKS diag ${t}`);
  }
}

const timings = {};
const t0 = Date.now();
// compare: the thesis bunny with three methods, one of them failing (see below).
const bunny = join(opt.work, 'bunny');
run(['compare', opt.mesh ?? join(opt.data, 'bunny.off'), '--target', opt.target ?? '300',
     '--methods', 'fast,qem,uniform', '--k-eval', '30', '--no-plots', '--quiet', '--out', bunny]);
const bunnyReport = JSON.parse(readFileSync(join(bunny, 'report.json'), 'utf8'));
const {page, ms} = await checkReport(join(bunny, 'report.html'), bunnyReport);
timings.bunny_open_ms = ms;
if (opt.images) {
  mkdirSync(opt.images, {recursive: true});
  await page.reload();
  await page.waitForFunction(() => document.body.dataset.ready === 'true');
  await page.fill('#eig-index', '3');
  await page.dispatchEvent('#eig-index', 'input');
  await page.screenshot({path: join(opt.images, 'report_html.png'), fullPage: true});
}
// simplify --report-html: one run (input vs output).
const sphereHtml = join(opt.work, 'sphere.html');
run(['simplify', join(opt.data, 'sphere.obj'), '-o', join(opt.work, 'sphere_out.off'),
     '--target', '150', '--eval-k', '20', '--quiet', '--report-html', sphereHtml]);
const sphere = await checkReport(sphereHtml, null);
timings.sphere_open_ms = sphere.ms;
// One method: its own and closest P are the same output, so no cell is marked best, and
// the times are filled (cpu s too).
assert.equal(await sphere.page.$$eval('td.best', (tds) => tds.length), 0, 'sphere: cells marked best');
for (const col of ['wall_seconds', 'cpu_seconds', 'peak_mb']) {
  const v = await sphere.page.$$eval(`#metrics tbody td[data-col="${col}"]`, (tds) => tds.map((td) => Number(td.dataset.value)));
  assert.ok(v.length === 2 && v.every((x) => x > 0), `sphere: ${col} ${v}`);
}
assert.match(await sphere.page.$eval('#metrics-note', (e) => e.textContent), /nothing is marked best/);
// An open mesh and a multi-component one.
const camel = join(opt.work, 'camelhead');
run(['compare', join(opt.data, 'camelhead.off'), '--target', '800', '--methods', 'fast,qem',
     '--k-eval', '20', '--no-plots', '--quiet', '--out', camel]);
timings.camelhead_open_ms = (await checkReport(join(camel, 'report.html'),
    JSON.parse(readFileSync(join(camel, 'report.json'), 'utf8')))).ms;
const multi = join(opt.work, 'multi');
run(['compare', join(opt.data, 'multiple_objects.off'), '--target', '30', '--methods', 'fast,qem',
     '--k-eval', '10', '--no-plots', '--quiet', '--out', multi]);
const multiReport = JSON.parse(readFileSync(join(multi, 'report.json'), 'utf8'));
timings.multi_open_ms = (await checkReport(join(multi, 'report.html'), multiReport)).ms;
// A failed method (no test mesh makes one fail: compare's failures are the child's, e.g.
// out of memory) as compare writes it, {ok: false, message}: its error replaces its view.
const page2 = readFileSync(join(multi, 'report.html'), 'utf8');
const marker = '<script type="application/json" id="specsimp-data">';
const at = page2.indexOf(marker) + marker.length, end = page2.indexOf('</script>', at);
const data = JSON.parse(page2.slice(at, end));
data.views[2] = {name: 'qem', label: 'qem', ok: false, message: 'specsimp: out of memory'};
const failedHtml = join(multi, 'report_failed.html');
writeFileSync(failedHtml, page2.slice(0, at) + JSON.stringify(data).replaceAll('<', '\\u003c') + page2.slice(end));
await checkReport(failedHtml, multiReport, ['qem']);
await browser.close();

// Without WebGL: each view says why it is missing, the rest of the page is all there.
const noGL = await chromium.launch({executablePath: opt.chromium, args: ['--disable-webgl']});
for (const [file, views] of [[sphereHtml, 2], [join(bunny, 'report.html'), 4]]) {
  const {page, errors} = await open(file, noGL);
  const notes = await page.$$eval('.view-nowebgl', (els) => els.map((e) => e.textContent));
  assert.equal(notes.length, views, `no WebGL, ${file}: ${notes.length} notes`);
  for (const n of notes) assert.match(n, /No 3D view: .*WebGL/, `no WebGL, ${file}`);
  assert.equal(await page.$$eval('canvas.view-canvas', (cs) => cs.length), 0);
  await checkMapsAndCharts(page, `no WebGL, ${file}`);
  // The colour menu and the orbit help are hidden: there is nothing for them to act on.
  assert.ok(!(await page.isVisible('#toolbar')), `no WebGL, ${file}: toolbar shown`);
  assert.ok(!(await page.isVisible('#views-note')), `no WebGL, ${file}: help shown`);
  assert.deepEqual(errors, [], `no WebGL, ${file}: console errors`);
}
await noGL.close();
timings.total_s = (Date.now() - t0) / 1000;
timings.cli_s = runSeconds;
writeFileSync(join(opt.work, 'timings.json'), JSON.stringify(timings, null, 1));
console.log(`report_test: ok ${JSON.stringify(timings)}`);
