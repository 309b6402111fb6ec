// The workbench page in Debian's chromium: load each example, solve it, and
// check that what the page shows is what the API answers; trigger validation
// errors and check their message and pointer; screenshot every state.
// Run by run.sh (which starts gaussrxd): node workbench.test.mjs --base URL
//   --chromium PATH --out DIR --root REPO
import {chromium} from 'playwright-core';
import {mkdir, readFile, readdir} from 'node:fs/promises';
import path from 'node:path';

const arg = (name, dflt) => {
  const k = process.argv.indexOf('--' + name);
  return k > 0 ? process.argv[k + 1] : dflt;
};
const BASE = arg('base');
const CHROMIUM = arg('chromium', '/usr/bin/chromium');
const OUT = arg('out', 'tests/out/browser');
const ROOT = arg('root', '.');
const FIXTURES = arg('fixtures', '');   // the shared request fixtures, if given
const TIMEOUT = 20000;

// Numbers on the page carry 7 significant digits: parsed back, each is the
// API's number to 5e-7 of its size. Stated precision of the comparison:
const REL = 1e-6;
// Labels on the drawing carry 3 significant digits.
const REL_LABEL = 6e-3;

const EXAMPLES = [
  {id: 'soyuz', file: 'examples/soyuz.json'},
  {id: 'energiya', file: 'examples/energiya.json'},
  {id: 'rail-store', file: 'examples/rail-store.json'},
  {id: 'rail-release', file: 'server/www/examples/rail-release.json'},
  {id: 'soyuz-separation', file: 'examples/soyuz-separation.json'},
];

let passed = 0, failed = 0;
function check(name, ok, detail) {
  if (ok) {
    passed++;
    console.log('  ok   ' + name);
  } else {
    failed++;
    console.log('  FAIL ' + name + (detail !== undefined ? '\n       ' + detail : ''));
  }
  return ok;
}
const section = (s) => console.log('== ' + s);

const close = (got, want, rel) => Number.isFinite(got) && Math.abs(got - want) <= rel * Math.abs(want);
const norm = (v) => Math.hypot(v[0], v[1], v[2]);

async function solveApi(text) {
  const r = await fetch(BASE + '/v1/solve', {method: 'POST', headers: {'Content-Type': 'application/json'}, body: text});
  return {status: r.status, body: await r.json()};
}

// Every [data-k] cell of a table's rows, keyed by the row's key attribute:
// {rowKey: {k: number}}.
async function readTable(page, selector, rowKey) {
  return page.$$eval(selector + ' tbody tr', (rows, rowKey) => rows.map((tr) => {
    const cells = {};
    for (const td of tr.querySelectorAll('td[data-k]')) cells[td.dataset.k] = td.textContent.trim();
    return {key: rowKey.map((a) => tr.getAttribute(a)).join('|'), cells};
  }), rowKey);
}

// Compare the cells prefix.0..2 and prefix.norm of a row with vector v.
function compareVec(label, cells, prefix, v, bad) {
  for (let c = 0; c < 3; c++) {
    const t = cells[prefix + '.' + c];
    if (t === undefined) { bad.push(`${label} ${prefix}.${c}: no cell`); continue; }
    if (!close(parseFloat(t), v[c], REL)) bad.push(`${label} ${prefix}[${c}]: page ${t}, API ${v[c]}`);
  }
  const t = cells[prefix + '.norm'];
  if (!close(parseFloat(t), norm(v), REL)) bad.push(`${label} |${prefix}|: page ${t}, API ${norm(v)}`);
}

function checkJointRows(name, rows, joints) {
  const bad = [];
  const byKey = new Map(rows.map((r) => [r.key, r.cells]));
  for (const j of joints) {
    for (const [axes, f, m] of [['carrier', j.force, j.moment], ['load', j.force_load_axes, j.moment_load_axes]]) {
      const cells = byKey.get(j.load + '|' + axes);
      if (!cells) { bad.push(`${j.load} (${axes} axes): no row`); continue; }
      compareVec(`${j.load} ${axes}`, cells, 'force', f, bad);
      compareVec(`${j.load} ${axes}`, cells, 'moment', m, bad);
    }
  }
  check(`${name}: ${rows.length} rows, two per joint (${joints.length} joints)`, rows.length === 2 * joints.length,
    `${rows.length} rows`);
  check(`${name}: R and M in carrier and load axes are the API's to ${REL} relative`, bad.length === 0,
    bad.slice(0, 5).join('\n       '));
}

// A drawing label such as "11.0 kN" or "9.66 m/s²" as a number in base units.
function parseLabel(t) {
  const m = /^(-?[0-9.]+(?:e[-+]?\d+)?)\s*([GMkmµ]?)(N|m\/s²)$/.exec(t.replace(/\u2009/g, ' ').trim());
  if (!m) return NaN;
  const f = {G: 1e9, M: 1e6, k: 1e3, '': 1, m: 1e-3, 'µ': 1e-6}[m[2]];
  return parseFloat(m[1]) * f;
}

async function exampleCase(page, ex) {
  section(ex.id);
  const fileText = await readFile(path.join(ROOT, ex.file), 'utf8');
  const served = await (await fetch(BASE + '/examples/' + path.basename(ex.file))).text();
  check(`${ex.id}: the daemon serves ${ex.file} as it is in the repository`, served === fileText);

  await page.selectOption('#example', ex.id);
  await page.waitForFunction((t) => document.getElementById('editor').value === t, fileText, {timeout: TIMEOUT});
  check(`${ex.id}: picking it puts it in the editor`, true);
  await page.waitForSelector('#messages[data-kind="ok"], #messages[data-kind="warn"], #messages[data-kind="error"]', {timeout: TIMEOUT});
  const verdict = await page.$eval('#messages', (m) => ({kind: m.dataset.kind, text: m.textContent}));
  check(`${ex.id}: the daemon's verdict while editing is "valid"`, verdict.kind !== 'error' && /valid/.test(verdict.text), verdict.text);
  await solvedCase(page, ex.id, path.join(OUT, ex.id));
}

// A fixture of the shared contract pasted into the editor, solved, checked.
async function fixtureCase(page, file) {
  const id = path.basename(file, '.request.json');
  section('fixture ' + id);
  const text = await readFile(file, 'utf8');
  await typeAndWait(page, text, 'ok').catch(async () => {
    // a fixture whose solution carries a warning is "warn", not "ok"
    await page.waitForSelector('#messages[data-kind="warn"]', {timeout: 1000});
  });
  await solvedCase(page, 'fixture ' + id, path.join(OUT, 'fixtures', id));
}

// Solve what is in the editor and compare the page with the API; shot: the
// screenshots' path without ".png".
async function solvedCase(page, name, shotBase) {
  const ex = {id: name};
  await page.click('#solve');
  await page.waitForSelector('#results[data-state="done"]', {timeout: TIMEOUT});
  const text = await page.inputValue('#editor');
  const rq = JSON.parse(text);
  const {status, body} = await solveApi(text);
  check(`${ex.id}: the API solves it (200 ok)`, status === 200 && body.status === 'ok', JSON.stringify(body).slice(0, 200));
  if (body.status !== 'ok') return;

  checkJointRows(`${ex.id} joints table`, await readTable(page, '#joints-table', ['data-load', 'data-axes']), body.joints);

  // min ΔZ and its terms by body
  const dz = await readTable(page, '#dz-table', ['data-body']);
  const dzBad = [];
  const byBody = new Map(dz.map((r) => [r.key, r.cells]));
  for (const [name, v] of Object.entries(body.least_constraint.by_body)) {
    const c = byBody.get(name);
    if (!c || !close(parseFloat(c.term), v, REL)) dzBad.push(`${name}: page ${c && c.term}, API ${v}`);
  }
  const tot = byBody.get('');
  if (!tot || !close(parseFloat(tot.min_delta_z), body.least_constraint.min_delta_z, REL))
    dzBad.push(`min ΔZ: page ${tot && tot.min_delta_z}, API ${body.least_constraint.min_delta_z}`);
  check(`${ex.id}: min ΔZ and its ${Object.keys(body.least_constraint.by_body).length} terms by body are the API's`,
    dzBad.length === 0 && dz.length === Object.keys(body.least_constraint.by_body).length + 1, dzBad.join('\n       '));

  // friction in the joints
  const fj = body.joints.filter((j) => j.friction && j.friction.state !== 'none');
  const frHidden = await page.$eval('#friction-box', (e) => e.hidden);
  check(`${ex.id}: the friction table is shown exactly when a joint has friction`, frHidden === (fj.length === 0));
  if (fj.length) {
    const fr = new Map((await readTable(page, '#friction-table', ['data-load'])).map((r) => [r.key, r.cells]));
    const bad = [];
    for (const j of fj) {
      const c = fr.get(j.load);
      if (!c) { bad.push(j.load + ': no row'); continue; }
      compareVec(j.load, c, 'friction_force', j.friction.force, bad);
      compareVec(j.load, c, 'friction_moment', j.friction.moment, bad);
    }
    check(`${ex.id}: friction force and moment of ${fj.length} joint(s) are the API's`, bad.length === 0, bad.join('\n       '));
  }

  // separation
  const sep = body.separation;
  const sepHidden = await page.$eval('#separation-box', (e) => e.hidden);
  check(`${ex.id}: the separation tables are shown exactly when release is set`, sepHidden === !sep);
  if (sep) {
    const cells = Object.assign({}, ...(await readTable(page, '#separation-table', [])).map((r) => r.cells));
    const bad = [];
    for (const k of ['delta_s', 'energy_before', 'energy_after', 'min_delta_z_before', 'min_delta_z_after'])
      if (!(sep[k] === 0 ? parseFloat(cells[k]) === 0 : close(parseFloat(cells[k]), sep[k], REL)))
        bad.push(`${k}: page ${cells[k]}, API ${sep[k]}`);
    check(`${ex.id}: ΔS, S⁻, S⁺ and min ΔZ before/after are the API's`, bad.length === 0, bad.join('\n       '));
    const pr = new Map((await readTable(page, '#parting-table', ['data-load'])).map((r) => [r.key, r.cells]));
    const pbad = [];
    for (const p of sep.relative_pole_accelerations) {
      const c = pr.get(p.load);
      if (!c) { pbad.push(p.load + ': no row'); continue; }
      compareVec(p.load, c, 'linear', p.linear, pbad);
      compareVec(p.load, c, 'angular', p.angular, pbad);
    }
    check(`${ex.id}: the parting accelerations of ${sep.relative_pole_accelerations.length} pole(s) are the API's`,
      pbad.length === 0 && pr.size === sep.relative_pole_accelerations.length, pbad.join('\n       '));
    if (sep.joints_after.length)
      checkJointRows(`${ex.id} joints after release`, await readTable(page, '#after-table', ['data-load', 'data-axes']), sep.joints_after);
  }

  // the drawing: every body in both views, a reaction arrow per joint with
  // its magnitude, the released loads and their parting accelerations
  const views = await page.$$eval('svg.view', (svgs) => svgs.map((s) => ({
    id: s.id,
    bodies: [...s.querySelectorAll('polygon.body')].map((p) => ({name: p.dataset.body, cls: p.getAttribute('class')})),
    poles: s.querySelectorAll('circle.pole').length,
    reaction: [...s.querySelectorAll('text.mag.reaction')].map((t) => t.textContent),
    parting: [...s.querySelectorAll('text.mag.parting')].map((t) => t.textContent),
  })));
  const released = new Set(sep ? sep.released : []);
  for (const v of views) {
    check(`${ex.id} ${v.id}: the carrier and ${rq.loads.length} loads are drawn, with their poles`,
      v.bodies.length === rq.loads.length + 1 && v.poles === rq.loads.length, JSON.stringify(v.bodies.map((b) => b.name)));
    const shown = v.reaction.map(parseLabel).sort((a, b) => a - b);
    const want = body.joints.map((j) => norm(j.force)).filter((x) => x > 0).sort((a, b) => a - b);
    check(`${ex.id} ${v.id}: a reaction arrow per joint, labelled |R| to 3 digits`,
      shown.length === want.length && shown.every((x, k) => close(x, want[k], REL_LABEL)),
      `labels ${v.reaction.join(', ')}; API ${want.join(', ')}`);
    const relDrawn = v.bodies.filter((b) => /released/.test(b.cls)).map((b) => b.name).sort();
    check(`${ex.id} ${v.id}: released loads drawn as released (${released.size})`,
      JSON.stringify(relDrawn) === JSON.stringify([...released].sort()), relDrawn.join(', '));
    if (sep) {
      const ps = v.parting.map(parseLabel).sort((a, b) => a - b);
      const pw = sep.relative_pole_accelerations.map((p) => norm(p.linear)).sort((a, b) => a - b);
      check(`${ex.id} ${v.id}: a parting-acceleration arrow per released pole, labelled`,
        ps.length === pw.length && ps.every((x, k) => close(x, pw[k], REL_LABEL)), `labels ${v.parting.join(', ')}; API ${pw.join(', ')}`);
    }
  }

  // the friction convergence plot: both methods, as the API runs them
  const hasFriction = rq.loads.some((l) => l.joint.friction && l.joint.friction.coefficient > 0);
  const plotHidden = await page.$eval('#plot-box', (e) => e.hidden);
  check(`${ex.id}: the friction plot is shown exactly when there is friction`, plotHidden === !hasFriction);
  if (hasFriction) {
    await page.waitForSelector('#friction-plot[data-ready="1"]', {timeout: TIMEOUT});
    const plot = await page.$$eval('#friction-plot polyline', (ls) => ls.map((l) => ({method: l.dataset.method, n: +l.dataset.points, pts: l.getAttribute('points')})));
    const legend = await page.$$eval('#friction-plot text[data-iterations]', (ts) => ts.map((t) => ({method: t.dataset.method, it: t.dataset.iterations})));
    for (const m of ['fixed_point', 'accelerated']) {
      const r = JSON.parse(text);
      r.options = r.options || {};
      r.options.friction = Object.assign({}, r.options.friction, {method: m});
      const a = (await solveApi(JSON.stringify(r))).body;
      const n = a.friction.history.filter((h) => typeof h.relative_change === 'number').length;
      const line = plot.find((p) => p.method === m);
      const leg = legend.find((l) => l.method === m);
      if (n === 0 && a.friction.iterations === 0) {
        // friction that holds from the ideal solution on: nothing to plot
        const note = await page.textContent('#friction-plot');
        check(`${ex.id}: ${m} needs no friction iteration, and the plot says so`, !line && /no friction iterations/.test(note), note);
        continue;
      }
      check(`${ex.id}: the plot has the ${m} curve, ${n} points and ${a.friction.iterations} iterations as the API's`,
        line && line.n === n && line.pts.split(' ').length === n && leg && +leg.it === a.friction.iterations,
        JSON.stringify({line, leg, n, it: a.friction.iterations}));
    }
  }

  const shot = shotBase + '.png';
  await page.screenshot({path: shot, fullPage: true});
  await page.locator('#drawing').screenshot({path: shotBase + '-system.png'});
  check(`${ex.id}: screenshot ${path.relative(ROOT, shot)}`, true);
}

// Put text into the editor as typing would, and wait for a new verdict of
// that kind (the page numbers its messages in data-seq).
async function typeAndWait(page, text, kind) {
  const seq = await page.$eval('#messages', (m) => +(m.dataset.seq || 0));
  await page.fill('#editor', text);
  await page.waitForFunction(([k, s]) => {
    const m = document.getElementById('messages');
    return m.dataset.kind === k && +m.dataset.seq > s;
  }, [kind, seq], {timeout: TIMEOUT});
  return verdict(page);
}

async function verdict(page) {
  return page.$eval('#messages', (m) => {
    const get = (r) => { const e = m.querySelector(`[data-role="${r}"]`); return e ? {text: e.textContent, line: e.dataset.line, column: e.dataset.column} : null; };
    return {text: m.textContent, code: get('code'), message: get('message'), pointer: get('pointer'), location: get('location'),
      mark: !!document.getElementById('line-mark') && !document.getElementById('line-mark').hidden};
  });
}

const lineOf = (text, pos) => text.slice(0, pos).split('\n').length;
const colOf = (text, pos) => pos - text.lastIndexOf('\n', pos - 1);

async function validationCases(page) {
  section('validation');
  const base = await readFile(path.join(ROOT, 'examples/soyuz.json'), 'utf8');

  // 1. a missing comma: the page's own JSON check gives line and column
  const at = base.indexOf(',', base.indexOf('"mass"'));
  const broken = base.slice(0, at) + base.slice(at + 1);
  let pos = at;
  while (/\s/.test(broken[pos])) pos++;
  const L = lineOf(broken, pos), C = colOf(broken, pos);
  let v = await typeAndWait(page, broken, 'error');
  check('a missing comma is reported by the page as JSON', v.code && v.code.text === 'JSON', v.text);
  check(`... at line ${L}, column ${C}`, v.location && +v.location.line === L && +v.location.column === C &&
    v.location.text === `line ${L}, column ${C}`, JSON.stringify(v.location));
  check('... saying what was expected', v.message && /expected ',' or '}'/.test(v.message.text), v.message && v.message.text);
  await page.click('#messages [data-role="location"]');
  v = await verdict(page);
  const sel = await page.$eval('#editor', (e) => e.selectionStart);
  check('... a click on it marks the line in the editor and puts the cursor there', v.mark && sel === pos, `mark ${v.mark}, cursor ${sel}, want ${pos}`);
  const api = (await solveApi(broken)).body;
  check(`... the daemon calls it malformed_json on the same line (${api.error && api.error.line})`,
    api.error && api.error.code === 'malformed_json' && api.error.line === L, JSON.stringify(api.error));
  await page.screenshot({path: path.join(OUT, 'validation-json.png'), fullPage: false});

  // 2. a misspelt field: the daemon's verdict, with its pointer
  const rq = JSON.parse(base);
  const misspelt = JSON.stringify(Object.assign({}, rq, {gravty: rq.gravity}), null, 1);
  v = await typeAndWait(page, misspelt, 'error');
  const a2 = (await solveApi(misspelt)).body.error;
  check(`a misspelt field: the daemon's code (${a2.code}) and message`, v.code && v.code.text === a2.code &&
    v.message && v.message.text === a2.message, `${v.text} / API ${JSON.stringify(a2)}`);
  check(`... with its pointer ${a2.pointer}`, v.pointer && v.pointer.text === a2.pointer && a2.pointer === '/gravty', JSON.stringify(v.pointer));
  const gp = misspelt.indexOf('"gravty"'), gl = lineOf(misspelt, gp);
  check(`... located on line ${gl} of the editor`, v.location && +v.location.line === gl, JSON.stringify(v.location));
  await page.click('#messages [data-role="pointer"]');
  v = await verdict(page);
  const gsel = await page.$eval('#editor', (e) => e.selectionStart);
  check('... a click on the pointer marks that line and puts the cursor on the member', v.mark && gsel === gp, `mark ${v.mark}, cursor ${gsel}, want ${gp}`);

  // 3. a physically meaningless value deep inside
  const r3 = JSON.parse(base);
  r3.loads[1].mass = 0;
  const massless = JSON.stringify(r3, null, 1);
  v = await typeAndWait(page, massless, 'error');
  const a3 = (await solveApi(massless)).body.error;
  check(`a zero mass: the daemon's code (${a3.code}) and message`, v.code && v.code.text === a3.code &&
    v.message && v.message.text === a3.message && a3.code === 'invalid_physics', `${v.text} / API ${JSON.stringify(a3)}`);
  check(`... with its pointer ${a3.pointer}`, v.pointer && v.pointer.text === a3.pointer && a3.pointer === '/loads/1/mass', JSON.stringify(v.pointer));
  let ml = 0;
  {
    // the line of loads[1].mass in the pretty text: the second "mass" after "loads"
    let k = massless.indexOf('"loads"');
    for (let n = 0; n < 2; n++) k = massless.indexOf('"mass"', k + 1);
    ml = lineOf(massless, k);
  }
  check(`... located on line ${ml} of the editor`, v.location && +v.location.line === ml, JSON.stringify(v.location));
  await page.click('#messages [data-role="pointer"]');
  v = await verdict(page);
  check('... a click on the pointer marks that line', v.mark);
  await page.screenshot({path: path.join(OUT, 'validation-physics.png'), fullPage: false});

  // 4. Solve with the error still there: no results drawn over it
  await page.click('#solve');
  await page.waitForSelector('#results[data-state="error"]', {timeout: TIMEOUT});
  const k4 = await page.$eval('#messages', (m) => m.dataset.kind);
  check('Solve on the invalid request shows the error, not a result', k4 === 'error');

  // 5. fixed: the verdict turns valid again, the mark goes
  v = await typeAndWait(page, base, 'ok');
  check('the example again: the verdict is valid and no line is marked', /valid/.test(v.text) && !v.mark, v.text);
}

async function main() {
  section('assets');
  for (const [p, type] of [['/', 'text/html'], ['/app.js', 'text/javascript'], ['/style.css', 'text/css']]) {
    const r = await fetch(BASE + p);
    check(`GET ${p} is 200 ${type}`, r.status === 200 && (r.headers.get('content-type') || '').startsWith(type),
      `${r.status} ${r.headers.get('content-type')}`);
  }

  const browser = await chromium.launch({
    executablePath: CHROMIUM,
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  });
  try {
    const context = await browser.newContext({viewport: {width: 1600, height: 1000}, deviceScaleFactor: 1});
    const page = await context.newPage();
    const errors = [], foreign = [];
    page.on('pageerror', (e) => errors.push(String(e)));
    // The browser logs every 4xx answer as an error: those of /v1/solve are
    // the validation this test triggers on purpose.
    page.on('console', (m) => {
      if (m.type() !== 'error') return;
      if (/^Failed to load resource: the server responded with a status of 4\d\d/.test(m.text()) &&
          m.location().url === BASE + '/v1/solve') return;
      errors.push(m.text() + ' (' + m.location().url + ')');
    });
    page.on('request', (rq) => { if (!rq.url().startsWith(BASE + '/')) foreign.push(rq.url()); });
    await mkdir(path.join(OUT, 'fixtures'), {recursive: true});
    section('page');
    const resp = await page.goto(BASE + '/', {waitUntil: 'load'});
    check('the page loads', resp && resp.status() === 200);
    await page.waitForFunction(() => document.getElementById('editor').value.length > 0, null, {timeout: TIMEOUT});
    const opts = await page.$$eval('#example option', (os) => os.map((o) => o.value));
    check('the examples are preloaded: ' + opts.join(', '), EXAMPLES.every((e) => opts.includes(e.id)), opts.join(','));
    const daemon = await page.textContent('#daemon');
    check('the page sees the daemon healthy', /ok/.test(daemon), daemon);

    for (const ex of EXAMPLES) await exampleCase(page, ex);
    await validationCases(page);
    if (FIXTURES) {
      const files = (await readdir(FIXTURES).catch(() => [])).filter((f) => f.endsWith('.request.json')).sort();
      check(`the shared fixtures are found in ${FIXTURES}`, files.length > 0);
      for (const f of files) await fixtureCase(page, path.join(FIXTURES, f));
    }

    section('page, all along');
    check('no script errors on the page', errors.length === 0, errors.slice(0, 5).join('\n       '));
    check('every request went to the daemon: nothing from the network', foreign.length === 0, foreign.slice(0, 5).join('\n       '));
    await context.close();
  } finally {
    await browser.close();
  }
}

try {
  await main();
} catch (e) {
  check('the browser test ran to its end', false, (e && e.stack) || String(e));
}
console.log(`${passed} passed, ${failed} failed`);
process.exit(failed ? 1 : 0);
