// cuff's report and studio page. It reads the JSON in #cuff-data and draws everything from it:
// the summary, the pressure maps, the limb in 3-D (three.js, inlined beside this script and
// imported through a blob URL, so the page opens from disk with no server and no network),
// the load cases, spring curves and gait plots; side by side for optimise's before/after and
// the studio's previous/current state. Nothing is fetched except, in the studio, its own API.

const DATA = JSON.parse(document.getElementById('cuff-data').textContent);
const source = (id) => document.getElementById(id).textContent;
const moduleUrl = (text) => URL.createObjectURL(new Blob([text], { type: 'text/javascript' }));
const threeUrl = moduleUrl(source('three-src'));
const THREE = await import(threeUrl);
const { OrbitControls } = await import(
  moduleUrl(source('orbit-src').replace("from 'three'", `from '${threeUrl}'`))
);

const MMHG_PER_KPA = 7.500615758;
const fmt = (x, d = 1) => (x == null || !Number.isFinite(x) ? '–' : x.toFixed(d));
const kpaText = (x) => `${fmt(x, 1)} kPa (${fmt(x * MMHG_PER_KPA, 0)} mmHg)`;
const pct = (f) => `${fmt(100 * f, 0)} %`;
// The least and greatest of an array of any length (spreading a long one into Math.min
// overflows the call stack).
const minOf = (a, start = Infinity) => a.reduce((m, x) => (x < m ? x : m), start);
const maxOf = (a, start = -Infinity) => a.reduce((m, x) => (x > m ? x : m), start);

function el(tag, attrs = {}, ...kids) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === 'class') e.className = v;
    else if (k === 'text') e.textContent = v;
    else e.setAttribute(k, v);
  }
  for (const k of kids) if (k != null) e.append(k);
  return e;
}

function table(head, rows) {
  const t = el('table');
  t.append(el('tr', {}, ...head.map((h) => el('th', { text: h }))));
  for (const r of rows) {
    t.append(el('tr', {}, ...r.map((c) => (c instanceof Node ? el('td', {}, c) : el('td', { text: String(c) })))));
  }
  return t;
}

const verdict = (ok, yes = 'pass', no = 'fail') => el('span', { class: ok ? 'ok' : 'bad', text: ok ? yes : no });

// --- colours: light grey where nothing presses, else the turbo map over [0, scale] ---
const TURBO = [[48, 18, 59], [70, 134, 251], [26, 228, 182], [162, 252, 60], [250, 186, 57], [228, 70, 10], [122, 4, 3]];
function colour(p, scale) {
  if (!(p > 0)) return [215, 215, 215];
  const t = Math.min(1, p / Math.max(scale, 1e-9)) * (TURBO.length - 1);
  const i = Math.min(TURBO.length - 2, Math.floor(t));
  const f = t - i;
  return TURBO[i].map((a, k) => Math.round(a + f * (TURBO[i + 1][k] - a)));
}
const css = ([r, g, b]) => `rgb(${r},${g},${b})`;

function legend(scale) {
  const c = el('canvas', { width: 160, height: 12 });
  const g = c.getContext('2d');
  for (let x = 0; x < 160; x++) {
    g.fillStyle = css(colour(((x + 0.5) / 160) * scale, scale));
    g.fillRect(x, 0, 1, 12);
  }
  return el('div', { class: 'legend' }, el('span', { text: 'no contact' }),
    (() => { const s = el('canvas', { width: 12, height: 12 }); const q = s.getContext('2d'); q.fillStyle = css(colour(0, 1)); q.fillRect(0, 0, 12, 12); return s; })(),
    el('span', { text: '0' }), c, el('span', { text: kpaText(scale) }));
}

const viewScale = (view) => maxOf(view.cuffs.map((c) => maxOf(c.pressure_kpa, 0)), 1e-9);

// --- the summary ---
function summaryBlock(view) {
  const s = view.summary;
  const th = view.thresholds;
  const box = el('div');
  box.append(el('div', {},
    el('span', { class: `badge ${s.held ? 'ok' : 'bad'}`, text: s.held ? 'held' : 'not held' }),
    el('span', { class: `badge ${s.converged ? 'ok' : 'bad'}`, text: s.status })));
  box.append(table(
    ['cuff', 'model', 'peak', 'P95', 'mean (active)', 'active area', 'CoP arc, axial (mm)', `peak ≤ ${th.max_peak_kpa} kPa`, `area > ${th.capillary_kpa} kPa`],
    s.cuffs.map((c) => [c.name, c.model, kpaText(c.peak_pressure_kpa), kpaText(c.p95_pressure_kpa), kpaText(c.mean_active_pressure_kpa),
      `${fmt(c.active_area_mm2, 0)} mm² (${pct(c.active_area_fraction)})`,
      c.cop_mm ? `${fmt(c.cop_mm[0])}, ${fmt(c.cop_mm[1])}` : '–',
      verdict(c.peak_pressure_kpa <= th.max_peak_kpa), pct(c.area_fraction_above_4_3_kpa)])));
  box.lastChild.dataset.role = 'cuff-summary';
  if (s.straps.length) {
    box.append(table(['strap', 'tension', 'skin pressure', `skin ≤ ${th.max_strap_skin_kpa} kPa`],
      s.straps.map((t) => [t.name, `${fmt(t.tension_n)} N`, kpaText(t.skin_pressure_kpa), verdict(t.skin_pressure_kpa <= th.max_strap_skin_kpa)])));
  }
  return box;
}

function loadCaseBlock(view) {
  const lc = view.summary.load_cases;
  if (!lc.length) return null;
  const rows = [];
  for (const c of lc) for (const k of c.cuffs) {
    rows.push([c.name, k.name, kpaText(k.peak_pressure_kpa), verdict(k.peak_pressure_kpa <= view.thresholds.max_peak_kpa), pct(k.active_area_fraction),
      k.cop_shift_mm ? `${fmt(k.cop_shift_mm[0])}, ${fmt(k.cop_shift_mm[1])}` : '–',
      verdict(!k.separated && !k.slipped, 'holds', k.separated ? 'separates' : 'slips')]);
  }
  return el('div', {}, el('h3', { text: 'Load cases (from the secured state)' }),
    table(['load case', 'cuff', 'peak', `peak ≤ ${view.thresholds.max_peak_kpa} kPa`, 'active', 'CoP shift (mm)', 'cuff'], rows));
}

// --- line plots (SVG) ---
const SVGNS = 'http://www.w3.org/2000/svg';
function svg(tag, attrs) { const e = document.createElementNS(SVGNS, tag); for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v); return e; }
function ticks(lo, hi, n = 5) {
  const step0 = (hi - lo) / n || 1; const mag = 10 ** Math.floor(Math.log10(step0));
  const step = [1, 2, 5, 10].map((m) => m * mag).find((s) => s >= step0) || step0;
  const out = []; for (let v = Math.ceil(lo / step) * step; v <= hi + 1e-9 * step; v += step) out.push(v); return out;
}
const SERIES = ['#1565c0', '#c62828', '#2e7d32', '#6a1b9a', '#ef6c00', '#00838f'];
function linePlot(title, xLabel, yLabel, series, hline) {
  const W = 420, H = 260, L = 56, R = 10, T = 24, B = 40;
  const xs = series.flatMap((s) => s.x), ys = series.flatMap((s) => s.y).concat(hline ? [hline.y] : []);
  let [x0, x1, y0, y1] = [minOf(xs), maxOf(xs), minOf(ys, 0), maxOf(ys)];
  if (x1 === x0) x1 = x0 + 1; if (y1 === y0) y1 = y0 + 1;
  const px = (x) => L + ((x - x0) / (x1 - x0)) * (W - L - R), py = (y) => H - B - ((y - y0) / (y1 - y0)) * (H - T - B);
  const s = svg('svg', { class: 'plot', width: W, height: H, viewBox: `0 0 ${W} ${H}` });
  const text = (x, y, t, a = {}) => { const e = svg('text', { x, y, ...a }); e.textContent = t; s.append(e); };
  text(W / 2, 15, title, { 'text-anchor': 'middle', 'font-weight': 'bold' });
  for (const v of ticks(x0, x1)) { s.append(svg('line', { x1: px(v), x2: px(v), y1: T, y2: H - B, stroke: '#eee' })); text(px(v), H - B + 14, +v.toPrecision(4), { 'text-anchor': 'middle' }); }
  for (const v of ticks(y0, y1)) { s.append(svg('line', { x1: L, x2: W - R, y1: py(v), y2: py(v), stroke: '#eee' })); text(L - 4, py(v) + 4, +v.toPrecision(4), { 'text-anchor': 'end' }); }
  s.append(svg('rect', { x: L, y: T, width: W - L - R, height: H - T - B, fill: 'none', stroke: '#999' }));
  text(W / 2, H - 6, xLabel, { 'text-anchor': 'middle' });
  text(12, H / 2, yLabel, { 'text-anchor': 'middle', transform: `rotate(-90 12 ${H / 2})` });
  if (hline) { s.append(svg('line', { x1: L, x2: W - R, y1: py(hline.y), y2: py(hline.y), stroke: '#b3261e', 'stroke-dasharray': '4 3' })); text(W - R - 4, py(hline.y) - 4, hline.label, { 'text-anchor': 'end', fill: '#b3261e' }); }
  series.forEach((ser, k) => {
    s.append(svg('polyline', { fill: 'none', stroke: SERIES[k % SERIES.length], 'stroke-width': 1.6, points: ser.x.map((x, i) => `${px(x).toFixed(1)},${py(ser.y[i]).toFixed(1)}`).join(' ') }));
    text(L + 8, T + 14 + 13 * k, ser.name, { fill: SERIES[k % SERIES.length] });
  });
  return s;
}

function curvesBlock(view) {
  const out = [];
  if (view.spring_curves.length) {
    out.push(el('h3', { text: 'Spring curves from the secured state' }),
      el('div', { class: 'plots' }, ...view.spring_curves.map((c) =>
        linePlot(`spring curve ${c.axis}`, `displacement (${c.displacement_unit})`, `restoring force (${c.force_unit})`, [{ name: c.axis, x: c.displacement, y: c.force }]))));
  }
  const g = view.gait;
  if (g && g.time_s.length) {
    out.push(el('h3', { text: 'Gait sequence' }), el('div', { class: 'plots' },
      linePlot('peak pressure per step', 'time (s)', 'peak (kPa)', g.peak_kpa.map((y, k) => ({ name: view.cuffs[k]?.name ?? `cuff ${k}`, x: g.time_s, y })), { y: view.thresholds.max_peak_kpa, label: 'pain onset' }),
      g.strap_tension_n.length ? linePlot('strap tension per step', 'time (s)', 'tension (N)', g.strap_tension_n.map((y, k) => ({ name: view.summary.straps[k]?.name ?? `strap ${k}`, x: g.time_s, y }))) : null));
  }
  return out.length ? el('div', {}, ...out) : null;
}

// --- pressure maps (one canvas per cuff, value under the pointer) ---
function pressureMaps(view, scale) {
  const box = el('div', { class: 'maps' });
  view.cuffs.forEach((c) => {
    const cw = Math.max(3, Math.min(14, Math.floor(420 / c.n_arc))), ch = Math.max(3, Math.min(14, Math.floor(260 / c.n_axial)));
    const cv = el('canvas', { width: cw * c.n_arc, height: ch * c.n_axial });
    const g = cv.getContext('2d');
    for (let j = 0; j < c.n_axial; j++) for (let i = 0; i < c.n_arc; i++) {
      g.fillStyle = css(colour(c.pressure_kpa[j * c.n_arc + i], scale));
      g.fillRect(i * cw, (c.n_axial - 1 - j) * ch, cw, ch);
    }
    const readout = el('div', { class: 'readout', text: 'point at a cell' });
    cv.addEventListener('mousemove', (e) => {
      const r = cv.getBoundingClientRect();
      const i = Math.floor((e.clientX - r.left) / cw), j = c.n_axial - 1 - Math.floor((e.clientY - r.top) / ch);
      if (i < 0 || j < 0 || i >= c.n_arc || j >= c.n_axial) return;
      const k = j * c.n_arc + i;
      readout.textContent = `arc ${fmt(c.arc_mm[k])} mm, axial ${fmt(c.axial_mm[k])} mm: ${kpaText(c.pressure_kpa[k])}` +
        (c.tissue_mm ? `, tissue ${fmt(c.tissue_mm[k])} mm` : '');
    });
    box.append(el('div', { class: 'map' }, el('div', { text: `${c.name} (${c.n_arc} × ${c.n_axial} cells; arc →, proximal ↑)` }), cv, readout));
  });
  return box;
}

// --- the limb in 3-D ---
const viewers = [];
function viewer3d(view, scale) {
  const W = 520, H = 440;
  const box = el('div', { class: 'viewer' });
  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(1);
  renderer.setSize(W, H);
  renderer.setClearColor(0xffffff, 1);
  const scene = new THREE.Scene();
  const L = view.limb;
  const geom = new THREE.BufferGeometry();
  geom.setAttribute('position', new THREE.Float32BufferAttribute(L.positions_mm, 3));
  geom.setIndex(L.triangles);
  const cellPressure = (v) => (L.cuff[v] >= 0 ? view.cuffs[L.cuff[v]].pressure_kpa[L.cell[v]] : 0);
  const cols = new Float32Array(L.cuff.length * 3);
  const c3 = new THREE.Color();
  for (let v = 0; v < L.cuff.length; v++) {
    const [r, g, b] = colour(cellPressure(v), scale);
    c3.setRGB(r / 255, g / 255, b / 255, THREE.SRGBColorSpace);
    cols.set([c3.r, c3.g, c3.b], 3 * v);
  }
  geom.setAttribute('color', new THREE.BufferAttribute(cols, 3));
  geom.computeVertexNormals();
  geom.computeBoundingSphere();
  const mesh = new THREE.Mesh(geom, new THREE.MeshLambertMaterial({ vertexColors: true }));
  scene.add(mesh);
  scene.add(new THREE.AmbientLight(0xffffff, 1.4));
  const camera = new THREE.PerspectiveCamera(30, W / H, 1, 1e5);
  const light = new THREE.DirectionalLight(0xffffff, 1.6);
  light.position.set(0.3, 0.3, 1);
  camera.add(light);
  scene.add(camera);
  const { center, radius } = geom.boundingSphere;
  camera.up.set(0, 0, 1);
  const dist = radius / Math.sin((15 * Math.PI) / 180);
  // first seen from the side where the cuffs press hardest (the pressure-weighted direction)
  let [ax, ay] = [0, 0];
  for (let v = 0; v < L.cuff.length; v++) {
    const p = cellPressure(v);
    if (p > 0) { ax += p * (L.positions_mm[3 * v] - center.x); ay += p * (L.positions_mm[3 * v + 1] - center.y); }
  }
  const an = Math.hypot(ax, ay) || 1;
  if (ax === 0 && ay === 0) ax = 1;
  camera.position.set(center.x + (dist * ax) / an, center.y + (dist * ay) / an, center.z);
  const controls = new OrbitControls(camera, renderer.domElement);
  controls.target.copy(center);
  const render = () => renderer.render(scene, camera);
  controls.addEventListener('change', render);
  controls.update();
  const marker = new THREE.Mesh(new THREE.SphereGeometry(radius * 0.012), new THREE.MeshBasicMaterial({ color: 0x000000 }));
  marker.visible = false;
  scene.add(marker);
  const pick = el('div', { class: 'pick', text: 'Drag to rotate, scroll to zoom, click the limb to read a cell.' });
  const pickVertex = (v) => {
    const p = new THREE.Vector3().fromArray(L.positions_mm, 3 * v);
    marker.position.copy(p); marker.visible = true; render();
    const pos = `limb frame (${fmt(p.x)}, ${fmt(p.y)}, ${fmt(p.z)}) mm`;
    if (L.cuff[v] < 0) { pick.textContent = `no cuff here; ${pos}`; delete pick.dataset.cuff; delete pick.dataset.cell; return; }
    const c = view.cuffs[L.cuff[v]], k = L.cell[v];
    pick.dataset.cuff = L.cuff[v]; pick.dataset.cell = k; pick.dataset.pressureKpa = c.pressure_kpa[k];
    const t = c.tissue_mm ? `; tissue to bone ${c.tissue_mm[k] == null ? 'none under it' : `${fmt(c.tissue_mm[k])} mm`}` : '';
    const [x, y, z] = c.centre_mm[k];
    pick.textContent = `${c.name}, cell ${k} (arc ${k % c.n_arc}, axial ${Math.floor(k / c.n_arc)}): ${kpaText(c.pressure_kpa[k])}${t}; ` +
      `arc ${fmt(c.arc_mm[k])} mm, axial ${fmt(c.axial_mm[k])} mm, centre (${fmt(x)}, ${fmt(y)}, ${fmt(z)}) mm; skin at ${pos}`;
  };
  const ray = new THREE.Raycaster();
  const pickAt = (clientX, clientY) => {
    const r = renderer.domElement.getBoundingClientRect();
    ray.setFromCamera(new THREE.Vector2(((clientX - r.left) / r.width) * 2 - 1, -((clientY - r.top) / r.height) * 2 + 1), camera);
    const hit = ray.intersectObject(mesh)[0];
    if (!hit) return null;
    const f = hit.face;
    const v = [f.a, f.b, f.c].map((i) => [i, new THREE.Vector3().fromArray(L.positions_mm, 3 * i).distanceToSquared(hit.point)]).sort((a, b) => a[1] - b[1])[0][0];
    pickVertex(v);
    return v;
  };
  let down = null;
  renderer.domElement.addEventListener('pointerdown', (e) => { down = [e.clientX, e.clientY]; });
  renderer.domElement.addEventListener('pointerup', (e) => {
    if (down && Math.hypot(e.clientX - down[0], e.clientY - down[1]) < 4) pickAt(e.clientX, e.clientY);
    down = null;
  });
  // Turn the camera to look at vertex v from outside the skin; return v's point on the page.
  const aimAt = (v) => {
    const p = new THREE.Vector3().fromArray(L.positions_mm, 3 * v);
    const out = new THREE.Vector3(p.x - center.x, p.y - center.y, 0).normalize();
    camera.position.set(p.x + out.x * dist, p.y + out.y * dist, p.z);
    controls.target.set(center.x, center.y, p.z);
    controls.update(); render();
    const s = p.clone().project(camera), r = renderer.domElement.getBoundingClientRect();
    return [r.left + ((s.x + 1) / 2) * r.width, r.top + ((1 - s.y) / 2) * r.height];
  };
  const peakVertex = () => { let best = -1, bp = -1; for (let v = 0; v < L.cuff.length; v++) { const p = cellPressure(v); if (p > bp) { bp = p; best = v; } } return best; };
  box.append(renderer.domElement, pick);
  const handle = { view, renderer, render, pickAt, aimAt, peakVertex, pick, canvas: renderer.domElement,
    dispose: () => { controls.dispose(); geom.dispose(); renderer.dispose(); renderer.forceContextLoss(); } };
  viewers.push(handle);
  requestAnimationFrame(render);
  return { box, handle };
}

// One solved design: the summary, the limb, the maps, load cases and curves.
function designBlock(view, label) {
  const scale = viewScale(view);
  const peak = maxOf(view.summary.cuffs.map((c) => c.peak_pressure_kpa), 0);
  const d = el('section', { class: 'design' });
  d.dataset.peakKpa = peak;
  d.append(el('h2', { text: `${label}${view.summary.scene}` }), summaryBlock(view));
  const v = viewer3d(view, scale);
  d.append(el('h3', { text: 'The limb, secured, with the pressure it feels; the foam surfaces unrolled' }), legend(scale),
    el('div', { class: 'row' }, v.box, pressureMaps(view, scale)));
  d.append(loadCaseBlock(view) ?? '', curvesBlock(view) ?? '');
  d.viewer = v.handle;
  return d;
}

function disposeIn(node) {
  for (const h of viewers.filter((h) => node.contains(h.canvas))) { h.dispose(); viewers.splice(viewers.indexOf(h), 1); }
}

// --- population: distributions and the worst-served limbs ---
function histogram(title, xLabel, values, limit) {
  const n = 12, lo = minOf(values), hi = maxOf(values, lo + 1e-9);
  const counts = new Array(n).fill(0);
  for (const v of values) counts[Math.min(n - 1, Math.floor(((v - lo) / (hi - lo)) * n))]++;
  const x = [], y = [];
  counts.forEach((c, k) => { const a = lo + ((hi - lo) * k) / n, b = lo + ((hi - lo) * (k + 1)) / n; x.push(a, a, b, b); y.push(0, c, c, 0); });
  return linePlot(title, xLabel, 'limbs', [{ name: `${values.length} limbs`, x, y }], limit);
}

function populationPage(root, p) {
  const s = p.summary;
  root.append(el('section', { class: 'design' },
    el('h2', { text: `${s.run.population}: ${s.evaluated} limbs` }),
    table(['fits', 'fitted (fits and holds)', ...Object.keys(s.outcomes)], [[pct(s.fits_fraction), pct(s.fitted_fraction), ...Object.values(s.outcomes)]]),
    el('h3', { text: 'Distributions over the limbs' }),
    el('div', { class: 'plots' }, ...[['worst_peak_kpa', `worst peak over the load cases (kPa; pain onset ${p.limit_kpa})`], ['secured_peak_kpa', 'secured peak (kPa)'], ['displacement_mm', 'limb displacement under load (mm)'], ['strap_skin_kpa', 'skin pressure under the straps (kPa)']]
      .map(([key, label]) => { const v = p.limbs.map((l) => l[key]).filter((x) => x != null); return v.length ? histogram(label, label, v, null) : null; })),
    el('h3', { text: 'Worst-served limbs' }), jsonTable(s.worst_served),
    s.not_fitted.length ? el('h3', { text: 'Limbs not fitted' }) : null, s.not_fitted.length ? jsonTable(s.not_fitted) : null));
}

// A value as a table shows it: numbers to 4 significant digits, strings bare.
const shown = (v) => (typeof v === 'number' ? (Number.isInteger(v) ? String(v) : String(+v.toPrecision(4)))
  : v == null ? '–' : typeof v === 'string' ? v : JSON.stringify(v));

function jsonTable(rows) {
  if (!rows.length) return el('p', { text: 'none' });
  const keys = Object.keys(rows[0]);
  const cell = (v) => (typeof v === 'object' && v != null
    ? Object.entries(v).map(([k, x]) => `${k} ${shown(x)}`).join(', ')
    : shown(v));
  return table(keys.map((k) => k.replaceAll('_', ' ')), rows.map((r) => keys.map((k) => cell(r[k]))));
}

// --- optimise: before and after ---
function optimisePage(root, o) {
  const params = o.summary.parameters ?? [];
  if (params.length) root.append(el('section', { class: 'design' }, el('h2', { text: 'What the search changed' }),
    table(['parameter', 'before', 'after'], params.map((q) => [q.name, shown(q.before), shown(q.after)]))));
  root.append(el('div', { class: 'columns' }, designBlock(o.before, 'before: '), designBlock(o.after, 'after: ')));
}

// --- the studio: controls, re-solve, previous state beside the current one ---
async function studioPage(root, st) {
  const controls = el('section', { class: 'controls' }, el('h2', { text: `Design: ${st.design_file}` }));
  const status = el('div', { class: 'status', id: 'studio-status', text: 'solving…' });
  const error = el('div', { class: 'error', id: 'studio-error' });
  const inputs = [];
  for (const group of st.groups) {
    const fs = el('fieldset', {}, el('legend', { text: group.title }));
    for (const c of group.controls) {
      const input = el('input', { type: 'number', step: c.step, value: c.value, 'data-key': c.key, id: `ctl-${c.key}` });
      input.addEventListener('change', () => solve());
      inputs.push(input);
      fs.append(el('label', {}, el('span', { text: c.label }), input, el('span', { text: c.unit })));
    }
    controls.append(fs);
  }
  const save = el('button', { id: 'studio-save', text: 'save' });
  const saved = el('span', { id: 'studio-saved' });
  controls.append(el('div', {}, save, ' ', saved), status, error);
  const cols = el('div', { class: 'columns' });
  const prevCol = el('div', { class: 'design', id: 'studio-previous', text: 'the previous state appears here after a change' });
  const curCol = el('div', { id: 'studio-current' });
  cols.append(curCol, prevCol);
  root.append(controls, cols);
  let have = -1, generation = 0;
  const api = (path, body) => fetch(`${path}${path.includes('?') ? '&' : '?'}s=${st.session}`, { method: body === undefined ? 'GET' : 'POST', body: body === undefined ? undefined : JSON.stringify(body) });
  async function solve() {
    const values = Object.fromEntries(inputs.map((i) => [i.dataset.key, Number(i.value)]));
    for (const i of inputs) i.classList.remove('invalid');
    const r = await api('/api/solve', { values });
    const j = await r.json();
    if (!r.ok) {
      error.textContent = j.error;
      if (j.key) document.getElementById(`ctl-${j.key}`)?.classList.add('invalid');
      return;
    }
    error.textContent = '';
    generation = j.generation;
    poll();
  }
  const show = (col, view, label) => {
    disposeIn(col);
    col.replaceChildren();
    if (view) { const d = designBlock(view, label); col.replaceWith(d); d.id = col.id; return d; }
    return col;
  };
  let polling = false;
  async function poll() {
    if (polling) return; polling = true;
    try {
      for (;;) {
        const j = await (await api(`/api/state?have=${have}`)).json();
        status.textContent = j.progress;
        status.dataset.stage = j.stage;
        status.dataset.generation = j.generation;
        if (j.version > have) {
          have = j.version;
          if (j.current) show(document.getElementById('studio-current'), j.current, `now (${j.current_fidelity}): `);
          if (j.previous) show(document.getElementById('studio-previous'), j.previous, 'before the last change: ');
        }
        if (j.stage === 'done' || j.stage === 'failed') { if (j.stage === 'failed') error.textContent = j.progress; break; }
        await new Promise((r) => setTimeout(r, 250));
      }
    } finally { polling = false; }
  }
  save.addEventListener('click', async () => {
    let r = await api('/api/save', { overwrite: false });
    let j = await r.json();
    if (r.status === 409 && window.confirm(`${j.path} exists. Replace it?`)) { r = await api('/api/save', { overwrite: true }); j = await r.json(); }
    saved.textContent = r.ok ? `saved ${j.path}` : j.error;
    saved.dataset.path = r.ok ? j.path : '';
  });
  window.addEventListener('pagehide', () => navigator.sendBeacon(`/api/close?s=${st.session}`));
  await solve();
}

// --- the page ---
const root = document.getElementById('app');
if (DATA.kind === 'run') root.append(designBlock(DATA.design, ''));
else if (DATA.kind === 'optimise') optimisePage(root, DATA);
else if (DATA.kind === 'population') populationPage(root, DATA);
else if (DATA.kind === 'studio') await studioPage(root, DATA);
// for the browser tests and anyone scripting the page
window.cuffReport = { viewers, ready: true };
document.body.dataset.ready = 'true';
