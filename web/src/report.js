// SPDX-License-Identifier: GPL-3.0-or-later
// specsimp's HTML report (issue 19): the meshes in linked three.js views coloured by one
// field on one shared scale, the spectra in uPlot charts, the functional maps as heat
// maps and the sortable metrics table. The data is the JSON in <script id="specsimp-data">
// written by apps/report_html.cpp; this file is bundled with its libraries by web/build.mjs.
import * as THREE from 'three';
import {OrbitControls} from 'three/examples/jsm/controls/OrbitControls.js';
import uPlot from 'uplot';
import 'uplot/dist/uPlot.min.css';
import './report.css';

const data = JSON.parse(document.getElementById('specsimp-data').textContent);

/** Decodes base64 little-endian float32 or uint32 data. */
function decode(b64, Type) {
  const bin = atob(b64);
  const bytes = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; ++i) bytes[i] = bin.charCodeAt(i);
  return new Type(bytes.buffer);
}

// ---- colour maps (matplotlib's viridis and a blue-white-red diverging map) --------------
const VIRIDIS = [[68, 1, 84], [72, 40, 120], [62, 74, 137], [49, 104, 142], [38, 130, 142],
                 [31, 158, 137], [53, 183, 121], [109, 205, 89], [180, 222, 44], [253, 231, 37]];
const DIVERGING = [[59, 76, 192], [124, 159, 249], [192, 212, 245], [242, 242, 242],
                   [242, 203, 183], [238, 132, 104], [180, 4, 38]];
/** sRGB colour of s in [0, 1] into out[o..o+2] (0-1); linear: for three.js vertex colours. */
function colormap(table, s, out, o, linear = false) {
  const x = Math.min(Math.max(s, 0), 1) * (table.length - 1);
  const i = Math.min(Math.floor(x), table.length - 2), f = x - i;
  for (let c = 0; c < 3; ++c) {
    const v = (table[i][c] * (1 - f) + table[i + 1][c] * f) / 255;
    out[o + c] = !linear ? v : v <= 0.04045 ? v / 12.92 : ((v + 0.055) / 1.055) ** 2.4;
  }
}
function cssColor(table, s) {
  const c = [0, 0, 0];
  colormap(table, s, c, 0);
  return `rgb(${c.map((v) => Math.round(v * 255)).join(',')})`;
}

// ---- the fields of the menu ------------------------------------------------------------
// The fields at one of the heat kernel times (the slider).
const HKS_KINDS = new Set(['hks', 'hkserr', 'hksdiag', 'hksdiagerr']);
/** Field key for the menu state; eigenfunction and HKS fields take an index. */
function fieldKey(kind, index) {
  if (kind === 'eig') return `eig${index}`;
  if (HKS_KINDS.has(kind)) return `${kind}${index}`;
  return kind;
}
const DIVERGING_KINDS = new Set(['eig', 'curv']);
// Fields spanning orders of magnitude (the heat kernel decays away from its source):
// coloured by log10, clamped at 1e-2 of the largest value over all views (below, the
// truncated eigenbasis rings).
const LOG_KINDS = new Set(['hks', 'hkserr', 'hksdiagerr']);

/** The largest finite value of a field over all views. */
function sharedMax(key) {
  let m = -Infinity;
  for (const v of views) {
    const f = v.scene && fieldValues(v, key);
    if (f) for (const x of f) if (x > m) m = x;
  }
  return m;
}

// ---- views -----------------------------------------------------------------------------
const views = [];
const camera = new THREE.PerspectiveCamera(35, 1, 0.01, 100);
const target = new THREE.Vector3(0, 0, 0);
camera.position.set(0, 0, 3.2);
let wireframe = false;
// One WebGL context for all views (browsers limit their number and each costs start-up
// time): each view is drawn off screen, then copied into its own 2D canvas.
let renderer = null;
// Why the 3D views cannot be drawn (no WebGL: disabled, blocked or without a GPU
// driver); null while they can. The rest of the page does not need WebGL.
let noWebGL = null;

/**
 * Creates the shared renderer on a WebGL2 context (what three.js needs) asked for first,
 * as three.js throws without one; when there is none, records why in noWebGL.
 */
function makeRenderer() {
  try {
    const canvas = document.createElement('canvas');
    // The attributes three.js would ask for itself, the drawing buffer kept.
    const context = canvas.getContext('webgl2', {
      alpha: false, depth: true, stencil: false, antialias: false, premultipliedAlpha: true,
      preserveDrawingBuffer: true});
    if (!context) {
      noWebGL = 'this browser gives the page no WebGL 2 context (WebGL disabled or blocked, ' +
                'or no graphics driver)';
      return;
    }
    renderer = new THREE.WebGLRenderer({canvas, context});
    renderer.setPixelRatio(1);
    renderer.setClearColor(0xffffff, 1);
  } catch (e) {
    noWebGL = `WebGL failed: ${e.message}`;
  }
}

/** Renders every view with the shared camera (nothing without WebGL). */
function renderAll() {
  if (!renderer) return;
  for (const v of views) {
    if (!v.scene) continue;
    const w = v.canvas.width, h = v.canvas.height;
    renderer.setSize(w, h, false);
    v.light.position.copy(camera.position);
    renderer.render(v.scene, camera);
    v.ctx.clearRect(0, 0, w, h);
    v.ctx.drawImage(renderer.domElement, 0, 0, w, h);
  }
}

function buildView(view, container, centre, scale) {
  const box = document.createElement('div');
  box.className = 'view';
  const title = document.createElement('div');
  title.className = 'view-title';
  title.textContent = view.label;
  box.appendChild(title);
  container.appendChild(box);
  if (!view.ok) {
    const err = document.createElement('div');
    err.className = 'view-error';
    err.textContent = `${view.name} failed: ${view.message}`;
    box.appendChild(err);
    views.push({view});
    return;
  }
  if (!renderer && !noWebGL) makeRenderer();
  if (noWebGL) {
    const note = document.createElement('div');
    note.className = 'view-nowebgl';
    note.textContent = `No 3D view: ${noWebGL}. The spectra, functional maps and metrics ` +
        'below do not need it; a browser with WebGL enabled shows this mesh.';
    box.appendChild(note);
    views.push({view});
    return;
  }
  const canvas = document.createElement('canvas');
  canvas.className = 'view-canvas';
  box.appendChild(canvas);
  const ctx = canvas.getContext('2d');
  const positions = decode(view.positions, Float32Array);
  for (let i = 0; i < positions.length; i += 3)
    for (let c = 0; c < 3; ++c) positions[i + c] = (positions[i + c] - centre[c]) * scale;
  const index = decode(view.faces, view.index_bytes === 2 ? Uint16Array : Uint32Array);
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(positions, 3));
  geometry.setIndex(new THREE.BufferAttribute(index, 1));
  geometry.computeVertexNormals();
  const colors = new Float32Array(positions.length);
  geometry.setAttribute('color', new THREE.BufferAttribute(colors, 3));
  const material = new THREE.MeshLambertMaterial({
    vertexColors: true, side: THREE.DoubleSide, polygonOffset: true, polygonOffsetFactor: 1,
    polygonOffsetUnits: 1});
  const scene = new THREE.Scene();
  scene.add(new THREE.Mesh(geometry, material));
  const wire = new THREE.Mesh(geometry, new THREE.MeshBasicMaterial(
      {color: 0x000000, wireframe: true, transparent: true, opacity: 0.35}));
  wire.visible = wireframe;
  scene.add(wire);
  scene.add(new THREE.AmbientLight(0xffffff, 1.0));
  const light = new THREE.DirectionalLight(0xffffff, 1.8);  // a head light, see renderAll
  scene.add(light);
  const controls = new OrbitControls(camera, canvas);
  controls.target = target;
  // One camera for every view: moving any view moves them all.
  controls.addEventListener('change', renderAll);
  const fields = {};
  for (const [k, b64] of Object.entries(view.fields)) fields[k] = b64;
  views.push({view, ctx, scene, light, geometry, colors, wire, controls, canvas, fields, cache: {}});
}

function fieldValues(v, key) {
  if (!(key in v.fields)) return null;
  if (!(key in v.cache)) {  // 16-bit quantized (report_html.cpp): lo + q (hi - lo) / 65534
    const {lo, hi, q} = v.fields[key];
    const raw = decode(q, Uint16Array), f = new Float32Array(raw.length);
    const step = hi > lo ? (hi - lo) / 65534 : 0;
    for (let i = 0; i < raw.length; ++i) f[i] = raw[i] === 65535 ? NaN : lo + raw[i] * step;
    v.cache[key] = f;
  }
  return v.cache[key];
}

/** Shared colour scale over every view: [lo, hi] from the 1st and 99th percentiles. */
function sharedRange(key, diverging) {
  const all = [];
  for (const v of views) {
    if (!v.scene) continue;
    const f = fieldValues(v, key);
    if (!f) continue;
    const step = Math.max(1, Math.floor(f.length / 20000));
    for (let i = 0; i < f.length; i += step) if (Number.isFinite(f[i])) all.push(f[i]);
  }
  if (all.length === 0) return [0, 1];
  all.sort((a, b) => a - b);
  let lo = all[Math.floor(0.01 * (all.length - 1))], hi = all[Math.ceil(0.99 * (all.length - 1))];
  if (diverging) { const m = Math.max(Math.abs(lo), Math.abs(hi)); lo = -m; hi = m; }
  if (!(hi > lo)) hi = lo + 1e-12;
  return [lo, hi];
}

let currentRange = [0, 1];
function applyField(kind, index) {
  const key = fieldKey(kind, index);
  const diverging = DIVERGING_KINDS.has(kind);
  const table = diverging ? DIVERGING : VIRIDIS;
  const log = LOG_KINDS.has(kind);
  const floor = log ? Math.max(sharedMax(key), 1e-300) * 1e-2 : 0;
  const value = log ? (x) => Math.log10(Math.max(x, floor)) : (x) => x;
  let [lo, hi] = sharedRange(key, diverging);
  if (log) [lo, hi] = [value(Math.max(lo, floor)), value(Math.max(hi, floor))];
  if (!(hi > lo)) hi = lo + 1e-12;
  currentRange = [lo, hi];
  for (const v of views) {
    if (!v.scene) continue;
    const f = fieldValues(v, key);
    for (let i = 0; i < v.colors.length / 3; ++i) {
      if (f && Number.isFinite(f[i])) colormap(table, (value(f[i]) - lo) / (hi - lo), v.colors, 3 * i, true);
      else v.colors.fill(0.3, 3 * i, 3 * i + 3);
    }
    v.geometry.attributes.color.needsUpdate = true;
  }
  const bar = document.getElementById('colorbar');
  const stops = [];
  for (let s = 0; s <= 10; ++s) stops.push(`${cssColor(table, s / 10)} ${s * 10}%`);
  bar.style.background = `linear-gradient(to right, ${stops.join(',')})`;
  const label = (x) => (log ? `${(10 ** x).toPrecision(3)}` : x.toPrecision(3));
  document.getElementById('colorbar-lo').textContent = label(lo);
  document.getElementById('colorbar-hi').textContent = label(hi) + (log ? ' (log scale)' : '');
  document.body.dataset.field = key;
  renderAll();
}

/** Fits each canvas's pixels to its displayed size; renders unless told not to. */
function resize(render = true) {
  for (const v of views) {
    if (!v.scene) continue;
    v.canvas.width = v.canvas.clientWidth;
    v.canvas.height = v.canvas.clientHeight;
  }
  camera.aspect = 1;
  camera.updateProjectionMatrix();
  if (render) renderAll();
}

// ---- controls: field menu, eigenfunction index, HKS time, wireframe -------------------
function buildControls() {
  const kind = document.getElementById('field');
  const eig = document.getElementById('eig-index');
  const hks = document.getElementById('hks-t');
  const hksLabel = document.getElementById('hks-t-label');
  eig.max = data.eigenfunctions - 1;
  hks.max = data.hks.t.length - 1;
  hks.value = data.hks.default_index;
  const update = () => {
    const k = kind.value;
    document.getElementById('eig-box').style.display = k === 'eig' ? '' : 'none';
    document.getElementById('hks-box').style.display = HKS_KINDS.has(k) ? '' : 'none';
    hksLabel.textContent = `t = ${Number(data.hks.t[hks.value]).toPrecision(3)}`;
    document.getElementById('eig-label').textContent = `i = ${eig.value}`;
    applyField(k, k === 'eig' ? Number(eig.value) : Number(hks.value));
  };
  kind.addEventListener('change', update);
  eig.addEventListener('input', update);
  hks.addEventListener('input', update);
  document.getElementById('wireframe').addEventListener('change', (e) => {
    wireframe = e.target.checked;
    for (const v of views) if (v.wire) v.wire.visible = wireframe;
    renderAll();
  });
  update();
}

// ---- charts ------------------------------------------------------------------------------
/** A tick label of a log axis: 1e-5, 0.002, 0.5, 20 (never rounded to 0). */
function logTick(v) {
  if (v == null) return '';
  return v >= 1e-3 && v < 1e4 ? String(Number(v.toPrecision(2))) : v.toExponential(0).replace('e+', 'e');
}
/**
 * uPlot `values` of a log axis: the labels of the decades and of the first few steps
 * above one when they have room; each axis's labels stay readable in `el.dataset.ticks`.
 */
function logAxisValues(el) {
  return (u, splits) => {
    const labels = splits.map((v) => {
      if (v == null || !(v > 0)) return '';
      const m = v / 10 ** Math.floor(Math.log10(v) + 1e-9);
      return Math.abs(m - 1) < 1e-6 || Math.abs(m - 2) < 1e-6 || Math.abs(m - 5) < 1e-6 ? logTick(v) : '';
    });
    el.dataset.ticks = labels.filter((t) => t !== '').join(' ');
    return labels;
  };
}
const SERIES_COLOURS = ['#000000', '#1f77b4', '#ff7f0e', '#2ca02c', '#d62728', '#9467bd',
                        '#8c564b', '#e377c2'];
function buildCharts() {
  const spectra = data.spectra.filter((s) => s.values.length > 0);
  const n = Math.max(...spectra.map((s) => s.values.length));
  const xs = Array.from({length: n}, (_, i) => i);
  const pad = (a) => xs.map((i) => (i < a.length ? a[i] : null));
  const width = Math.min(620, document.getElementById('charts').clientWidth / 2 - 20);
  const series = (names) => [{label: 'i'}, ...names.map((name, j) => ({
    label: name, stroke: SERIES_COLOURS[j % SERIES_COLOURS.length], width: 1.5,
    points: {show: false}, value: (u, v) => (v == null ? '-' : v.toPrecision(4))}))];
  new uPlot({title: 'Eigenvalues (unit area)', width, height: 280,
             series: series(spectra.map((s) => s.name)),
             scales: {x: {time: false}}, axes: [{label: 'index i'}, {label: 'λ_i'}]},
            [xs, ...spectra.map((s) => pad(s.values))], document.getElementById('chart-eig'));
  const input = spectra[0].values;
  const methods = spectra.slice(1);
  // An error of exactly 0 has no place on the log axis: left out (a gap).
  const rel = (a) => pad(a.map((v, i) => {
    if (!(i < input.length && Math.abs(input[i]) > 1e-8 * Math.abs(input[input.length - 1]))) return null;
    const e = Math.abs(v - input[i]) / Math.abs(input[i]);
    return e > 0 ? e : null;
  }));
  const errEl = document.getElementById('chart-err');
  new uPlot({title: 'Relative eigenvalue error |λ̃_i − λ_i| / λ_i (log scale)', width, height: 280,
             series: series(methods.map((s) => s.name)).map((s, j) => (j === 0 ? s : {...s, stroke: SERIES_COLOURS[j]})),
             scales: {x: {time: false}, y: {distr: 3, log: 10}},
             axes: [{label: 'index i'}, {label: 'relative error', values: logAxisValues(errEl), size: 60}]},
            [xs, ...methods.map((s) => rel(s.values))], errEl);
}

// ---- functional maps ---------------------------------------------------------------------
function buildMaps() {
  const box = document.getElementById('maps');
  const tip = document.getElementById('map-tip');
  for (const map of data.maps) {
    const fig = document.createElement('figure');
    const k = map.k, C = decode(map.C, Float32Array);
    const canvas = document.createElement('canvas');
    canvas.width = k; canvas.height = k;
    canvas.className = 'map';
    const ctx = canvas.getContext('2d');
    const img = ctx.createImageData(k, k);
    const rgb = [0, 0, 0];
    for (let i = 0; i < k * k; ++i) {
      colormap(VIRIDIS, Math.min(Math.abs(C[i]), 1), rgb, 0);
      img.data.set([rgb[0] * 255, rgb[1] * 255, rgb[2] * 255, 255], 4 * i);
    }
    ctx.putImageData(img, 0, 0);
    canvas.addEventListener('mousemove', (e) => {
      const r = canvas.getBoundingClientRect();
      const j = Math.floor((e.clientX - r.left) / r.width * k), i = Math.floor((e.clientY - r.top) / r.height * k);
      if (i < 0 || j < 0 || i >= k || j >= k) return;
      tip.textContent = `${map.name}: C[${i}][${j}] = ${C[i * k + j].toPrecision(4)}`;
    });
    const cap = document.createElement('figcaption');
    cap.textContent = `${map.name}: |C| (${k}×${k}; rows: output basis, columns: input basis)`;
    fig.appendChild(canvas);
    fig.appendChild(cap);
    box.appendChild(fig);
  }
  if (data.maps.length === 0) box.textContent = 'No functional map (no method succeeded).';
  else buildMapScale();
}

/** The maps' colour bar: viridis over |C| from 0 to 1 (entries above 1 take its top). */
function buildMapScale() {
  const box = document.getElementById('map-scale');
  const bar = document.createElement('canvas');
  bar.className = 'map-scale-bar';
  bar.width = 200; bar.height = 1;
  const ctx = bar.getContext('2d');
  const img = ctx.createImageData(bar.width, 1);
  const rgb = [0, 0, 0];
  for (let x = 0; x < bar.width; ++x) {
    colormap(VIRIDIS, x / (bar.width - 1), rgb, 0);
    img.data.set([rgb[0] * 255, rgb[1] * 255, rgb[2] * 255, 255], 4 * x);
  }
  ctx.putImageData(img, 0, 0);
  const label = (text) => { const s = document.createElement('span'); s.textContent = text; return s; };
  box.append(label('|C|: 0'), bar, label('1 and above'));
}

// ---- metrics table -----------------------------------------------------------------------
function buildTable() {
  const table = document.getElementById('metrics');
  const cols = data.table.columns;
  const head = table.createTHead().insertRow();
  const body = table.createTBody();
  cols.forEach((c, ci) => {
    const th = document.createElement('th');
    th.textContent = c.label;
    th.title = c.lower_is_better ? 'lower is better; click to sort' : 'click to sort';
    th.dataset.col = c.key;
    th.addEventListener('click', () => sortBy(ci));
    head.appendChild(th);
  });
  // The best (lowest) value per "lower is better" column among the rows that have it;
  // with one method there is nothing to compare (its own and closest P are two rows of
  // the same output), so nothing is marked.
  const methods = new Set(data.table.rows.map((r) => r.method));
  const compared = methods.size > 1;
  document.getElementById('metrics-note').textContent = compared
    ? 'Lower is better in every numeric column; the best value of each is marked green. Click a header to sort.'
    : 'Lower is better in every numeric column (one method: nothing is marked best). Click a header to sort.';
  const best = cols.map((c) => (compared && c.lower_is_better
      ? Math.min(...data.table.rows.map((r) => r[c.key]).filter((v) => typeof v === 'number'))
      : null));
  for (const r of data.table.rows) {
    const tr = body.insertRow();
    cols.forEach((c, ci) => {
      const td = tr.insertCell();
      const v = r[c.key];
      td.dataset.col = c.key;
      if (typeof v === 'number') {
        td.dataset.value = v;
        td.textContent = c.format === 'int' ? String(v) : v.toPrecision(4);
        if (best[ci] !== null && v === best[ci]) td.classList.add('best');
      } else {
        td.textContent = v == null ? '' : String(v);
      }
    });
  }
  let sortCol = -1, ascending = true;
  function sortBy(ci) {
    ascending = sortCol === ci ? !ascending : true;
    sortCol = ci;
    const rows = Array.from(body.rows);
    const key = (tr) => { const td = tr.cells[ci]; return td.dataset.value !== undefined ? Number(td.dataset.value) : td.textContent; };
    rows.sort((a, b) => { const x = key(a), y = key(b); const s = x < y ? -1 : x > y ? 1 : 0; return ascending ? s : -s; });
    for (const tr of rows) body.appendChild(tr);
  }
}

// ---- page --------------------------------------------------------------------------------
function main() {
  const t0 = performance.now();
  document.getElementById('title').textContent = data.title;
  document.getElementById('subtitle').textContent = data.subtitle;
  document.getElementById('display-note').textContent = data.display_note;
  document.getElementById('table-note').textContent = data.table_note;
  const input = data.views[0];
  const container = document.getElementById('views');
  // Look along the axis in which the input is thinnest (its broadest side faces the
  // camera), with y up unless that is the viewing axis.
  const ext = input.extent, axis = ext.indexOf(Math.min(...ext));
  const dir = [0, 0, 0];
  dir[axis] = 3.2;
  camera.position.set(...dir);
  if (axis === 1) camera.up.set(0, 0, 1);
  camera.lookAt(target);
  const stage = (name, f) => { const t = performance.now(); f(); timings[name] = Math.round(performance.now() - t); };
  const timings = {};
  stage('views', () => { for (const view of data.views) buildView(view, container, input.centre, 1 / input.radius); });
  resize(false);
  // Without WebGL the colour controls and the orbit help have nothing to act on.
  if (noWebGL) for (const id of ['toolbar', 'views-note']) document.getElementById(id).hidden = true;
  stage('controls', buildControls);  // colours the views and draws them
  stage('charts', buildCharts);
  stage('maps', buildMaps);
  stage('table', buildTable);
  window.addEventListener('resize', () => resize());
  document.body.dataset.timings = JSON.stringify(timings);
  document.body.dataset.setupMs = String(Math.round(performance.now() - t0));
  document.body.dataset.ready = 'true';
}

try {
  main();
} catch (e) {
  console.error(e);
  document.body.dataset.ready = 'error';
  throw e;
}
