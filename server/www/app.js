/* gaussrx workbench: edit a request, let the daemon check it, solve it, draw it.
   Plain browser JavaScript, no build step and no network beyond this daemon.

   Validation: the text is first checked here as JSON (a small strict scanner
   gives the line and column of a syntax error, and duplicate names, which the
   daemon refuses too); when it is JSON, the daemon itself gives its verdict
   (POST /v1/solve after a pause in typing): it alone knows every rule of the
   contract, the physical ones included (rotations, inertia, velocities that
   break a joint), so the page never holds a second, drifting copy of them. */
'use strict';

(function () {
  const EXAMPLES = [
    {id: 'soyuz', url: '/examples/soyuz.json', title: 'Soyuz-like: core + 4 boosters on ball joints'},
    {id: 'energiya', url: '/examples/energiya.json', title: 'Energiya-like: core + 4 fixed boosters'},
    {id: 'rail-store', url: '/examples/rail-store.json', title: 'Store sliding on a rail, with friction'},
    {id: 'rail-release', url: '/examples/rail-release.json', title: 'Two stores on rails with friction, one released'},
    {id: 'soyuz-separation', url: '/examples/soyuz-separation.json', title: 'Soyuz-like separation: release all'},
  ];
  const AUTO_CHECK_MS = 600;          /* pause in typing before the daemon is asked */
  const AUTO_CHECK_MAX = 1 << 20;     /* larger texts are checked on Solve only */
  const DRAW_MAX = 2000;              /* loads drawn */
  const ROWS_MAX = 500;               /* joints listed */
  const LABELS_MAX = 60;              /* loads named and their arrows labelled */
  const LINE_PX = 18;                 /* editor line height: style.css */
  const SVGNS = 'http://www.w3.org/2000/svg';

  const $ = (id) => document.getElementById(id);
  const editor = $('editor'), gutter = $('gutter'), messages = $('messages');
  const results = $('results');

  /* ------------------------------------------------------------ small helpers */

  function el(tag, attrs, ...kids) {
    const e = document.createElement(tag);
    for (const [k, v] of Object.entries(attrs || {})) {
      if (v === undefined || v === null || v === false) continue;
      if (k === 'class') e.className = v;
      else if (k === 'text') e.textContent = v;
      else if (k.startsWith('data-')) e.setAttribute(k, v);
      else e.setAttribute(k, v);
    }
    for (const k of kids.flat()) if (k !== null && k !== undefined) e.append(k);
    return e;
  }

  function sv(tag, attrs, ...kids) {
    const e = document.createElementNS(SVGNS, tag);
    for (const [k, v] of Object.entries(attrs || {}))
      if (v !== undefined && v !== null) e.setAttribute(k, v);
    for (const k of kids.flat()) if (k !== null && k !== undefined)
      e.append(typeof k === 'string' ? document.createTextNode(k) : k);
    return e;
  }

  /* Seven significant digits, plain ASCII: what a reader (and the browser test)
     parses back. Zero (either sign) is "0". */
  function fmt(v) {
    if (typeof v !== 'number' || !isFinite(v)) return String(v);
    if (v === 0) return '0';
    const a = Math.abs(v);
    let s = a >= 1e-3 && a < 1e7 ? v.toPrecision(7) : v.toExponential(6);
    /* strip trailing zeros of the fraction, keep the exponent */
    s = s.replace(/(\.\d*?)0+(e|$)/, '$1$2').replace(/\.(e|$)/, '$1');
    return s;
  }

  /* A short magnitude with an SI prefix, for labels on the drawing. */
  function fmtSI(v, unit) {
    const a = Math.abs(v);
    const P = [[1e9, 'G'], [1e6, 'M'], [1e3, 'k'], [1, ''], [1e-3, 'm'], [1e-6, 'µ']];
    for (const [f, p] of P)
      if (a >= f) return (v / f).toPrecision(3) + '\u2009' + p + unit;
    return v === 0 ? '0\u2009' + unit : v.toExponential(2) + '\u2009' + unit;
  }

  const norm = (v) => Math.hypot(v[0], v[1], v[2]);
  const add = (a, b) => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
  const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
  const scale = (a, s) => [a[0] * s, a[1] * s, a[2] * s];
  const mulv = (M, v) => [0, 1, 2].map((r) => M[r][0] * v[0] + M[r][1] * v[1] + M[r][2] * v[2]);
  const transpose = (M) => [0, 1, 2].map((r) => [0, 1, 2].map((c) => M[c][r]));
  const IDENTITY = [[1, 0, 0], [0, 1, 0], [0, 0, 1]];
  const isVec = (v) => Array.isArray(v) && v.length === 3 && v.every((x) => typeof x === 'number' && isFinite(x));
  const isMat = (M) => Array.isArray(M) && M.length === 3 && M.every(isVec);

  function lineCol(text, pos) {
    let line = 1, last = -1;
    for (let k = 0; k < pos && k < text.length; k++)
      if (text.charCodeAt(k) === 10) { line++; last = k; }
    return {line, column: pos - last};
  }

  /* ------------------------------------------------------------ JSON scanner */

  /* Strict RFC 8259 scan of text: {ok: true, where} where maps a JSON pointer
     to the offset of its value (of its member name, for an object member), or
     {ok: false, pos, message}. */
  function scanJSON(text) {
    const n = text.length, where = new Map();
    let i = 0;
    const NUMBER = /-?(?:0|[1-9][0-9]*)(?:\.[0-9]+)?(?:[eE][+-]?[0-9]+)?/y;
    class ScanError { constructor(pos, message) { this.pos = pos; this.message = message; } }
    const fail = (message, at) => { throw new ScanError(at === undefined ? i : at, message); };
    const describe = (k) => {
      if (k >= n) return 'end of input';
      const c = text[k];
      if (c === '\n' || c === '\r') return 'a line break';
      if (c === '\t') return 'a tab';
      if (c === '"') return 'a string';
      return "'" + c + "'";
    };
    const esc = (s) => s.replace(/~/g, '~0').replace(/\//g, '~1');
    /* the token that stopped the scan starts its line: the comma that
       should end the line before is the likely miss */
    const missingComma = () => {
      let k = i - 1;
      while (k >= 0 && (text[k] === ' ' || text[k] === '\t' || text[k] === '\r')) k--;
      if (k < 0 || text[k] !== '\n' || i >= n || '"{[-0123456789tfn'.indexOf(text[i]) < 0) return '';
      return ' (a comma missing at the end of line ' + (lineCol(text, k).line) + '?)';
    };
    const ws = () => {
      while (i < n) {
        const c = text.charCodeAt(i);
        if (c === 32 || c === 9 || c === 10 || c === 13) i++; else break;
      }
    };
    const string = () => {
      const start = i++;
      for (;;) {
        if (i >= n) fail('unterminated string', start);
        const c = text.charCodeAt(i);
        if (c === 34) { i++; return JSON.parse(text.slice(start, i)); }
        if (c === 92) {
          const e = text[i + 1];
          if (e === 'u') {
            if (!/^[0-9a-fA-F]{4}$/.test(text.slice(i + 2, i + 6))) fail('invalid \\u escape: four hex digits expected');
            i += 6;
          } else if (e !== undefined && '"\\/bfnrt'.includes(e)) {
            i += 2;
          } else {
            fail('invalid escape \\' + (e === undefined ? '' : e));
          }
          continue;
        }
        if (c < 0x20) fail('control character in a string (escape it, e.g. \\n)');
        i++;
      }
    };
    const value = (ptr) => {
      ws();
      if (i >= n) fail('unexpected end of input: a value was expected');
      if (!where.has(ptr)) where.set(ptr, i);
      const c = text[i];
      if (c === '{') return object(ptr);
      if (c === '[') return array(ptr);
      if (c === '"') return void string();
      if (c === '-' || (c >= '0' && c <= '9')) {
        NUMBER.lastIndex = i;
        const m = NUMBER.exec(text);
        if (!m) fail('invalid number');
        if (m[0] === '-' ) fail('invalid number: a digit must follow -');
        i += m[0].length;
        if (i < n && /[0-9]/.test(text[i])) fail('invalid number: no leading zeros');
        if (i < n && /[.eE]/.test(text[i])) fail('invalid number: a digit must follow ' + describe(i));
        return;
      }
      for (const w of ['true', 'false', 'null'])
        if (text.startsWith(w, i)) { i += w.length; return; }
      fail('unexpected ' + describe(i) + ': a value was expected');
    };
    const object = (ptr) => {
      i++;
      ws();
      if (text[i] === '}') { i++; return; }
      const seen = new Set();
      for (;;) {
        ws();
        if (text[i] !== '"') fail('expected a member name in double quotes, found ' + describe(i));
        const at = i, key = string();
        if (seen.has(key)) fail('duplicate member name "' + key + '"', at);
        seen.add(key);
        const mp = ptr + '/' + esc(key);
        if (!where.has(mp)) where.set(mp, at);
        ws();
        if (text[i] !== ':') fail("expected ':' after the member name, found " + describe(i));
        i++;
        value(mp);
        ws();
        if (text[i] === ',') { i++; continue; }
        if (text[i] === '}') { i++; return; }
        fail("expected ',' or '}' after a member, found " + describe(i) + missingComma());
      }
    };
    const array = (ptr) => {
      i++;
      ws();
      if (text[i] === ']') { i++; return; }
      for (let k = 0; ; k++) {
        value(ptr + '/' + k);
        ws();
        if (text[i] === ',') { i++; continue; }
        if (text[i] === ']') { i++; return; }
        fail("expected ',' or ']' after an element, found " + describe(i) + missingComma());
      }
    };
    try {
      value('');
      ws();
      if (i < n) fail('unexpected ' + describe(i) + ' after the end of the document');
      return {ok: true, where};
    } catch (e) {
      if (e instanceof ScanError) return {ok: false, pos: e.pos, message: e.message};
      if (e instanceof RangeError) return {ok: false, pos: i, message: 'nested too deeply'};
      throw e;
    }
  }

  /* The offset of the value a pointer names, or of its nearest ancestor
     present (a missing member: the object that lacks it). */
  function locate(where, pointer) {
    let p = pointer || '';
    for (;;) {
      if (where.has(p)) return {pos: where.get(p), exact: p === pointer, found: p};
      if (p === '') return null;
      p = p.slice(0, p.lastIndexOf('/'));
    }
  }

  /* ------------------------------------------------------------ editor */

  let markLine = 0;   /* the line of the error shown, 0 none */

  /* The gutter holds the numbers of the lines in view only (a long text
     would make hundreds of thousands of them), shifted with the scroll. */
  let lineCount = 1;

  function refreshGutter() {
    let n = 1;
    for (let k = editor.value.indexOf('\n'); k >= 0; k = editor.value.indexOf('\n', k + 1)) n++;
    lineCount = n;
    gutter.dataset.lines = String(n);
    placeMark();
  }

  function placeGutter() {
    const first = Math.floor(editor.scrollTop / LINE_PX);
    const rows = Math.ceil(editor.clientHeight / LINE_PX) + 2;
    const a = [];
    for (let k = first + 1; k <= Math.min(lineCount, first + rows); k++) a.push(k);
    const text = a.join('\n');
    if (gutter.textContent !== text) gutter.textContent = text;
    gutter.style.transform = 'translateY(' + (-(editor.scrollTop - first * LINE_PX)) + 'px)';
  }

  function placeMark() {
    placeGutter();
    let mark = $('line-mark');
    if (!markLine) { if (mark) mark.remove(); return; }
    if (!mark) { mark = el('div', {id: 'line-mark', class: 'line-mark'}); $('editor-box').append(mark); }
    const top = 6 + (markLine - 1) * LINE_PX - editor.scrollTop;
    mark.style.top = top + 'px';
    mark.hidden = top < 0 || top > editor.clientHeight;
  }

  function goTo(pos, len) {
    const {line} = lineCol(editor.value, pos);
    editor.focus();
    editor.setSelectionRange(pos, pos + (len || 0));
    editor.scrollTop = Math.max(0, (line - 1) * LINE_PX - editor.clientHeight / 3);
    placeMark();
  }

  /* kind: idle | busy | ok | warn | error. parts: strings and nodes. */
  let said = 0;
  function say(kind, ...parts) {
    messages.dataset.kind = kind;
    messages.dataset.seq = String(++said);   /* a new verdict, for the browser test */
    messages.replaceChildren(...parts.flat().map((p) => typeof p === 'string' ? el('span', {class: 'msg', text: p}) : p));
  }

  function setMark(line) { markLine = line || 0; placeMark(); }

  /* The drawing and the tables are of the text as it was solved: say so
     once it changes. */
  function markStale() {
    if (results.dataset.state === 'empty') return;
    results.dataset.stale = $('drawing').dataset.stale = '1';
  }

  function loadText(text) {
    editor.value = text;
    markStale();
    editor.scrollTop = 0;
    setMark(0);
    refreshGutter();
    scheduleCheck(0);
  }

  async function loadExample(id) {
    const ex = EXAMPLES.find((e) => e.id === id) || EXAMPLES[0];
    say('busy', 'loading ' + ex.url + ' …');
    try {
      const r = await fetch(ex.url);
      if (!r.ok) throw new Error('HTTP ' + r.status);
      loadText(await r.text());
    } catch (e) {
      say('error', 'could not load ' + ex.url + ': ' + e.message);
    }
  }

  /* ------------------------------------------------------------ validation */

  let checkTimer = 0, checkAbort = null, generation = 0;

  /* Local verdict: {ok, request, where} or {ok: false} after saying why. */
  function checkLocal(text) {
    if (!text.trim()) { say('idle', 'The editor is empty: pick an example or paste a request.'); setMark(0); return {ok: false}; }
    const s = scanJSON(text);
    if (!s.ok) {
      const lc = lineCol(text, s.pos);
      setMark(lc.line);
      say('error',
        el('span', {class: 'code', 'data-role': 'code', text: 'JSON'}),
        el('span', {class: 'msg', 'data-role': 'message', text: s.message}),
        el('a', {href: '#', class: 'where', 'data-role': 'location', 'data-line': lc.line, 'data-column': lc.column,
          text: 'line ' + lc.line + ', column ' + lc.column}));
      messages.querySelector('a.where').onclick = (ev) => { ev.preventDefault(); goTo(s.pos, 1); };
      return {ok: false};
    }
    let request;
    try { request = JSON.parse(text); } catch (e) { say('error', 'JSON: ' + e.message); return {ok: false}; }
    return {ok: true, request, where: s.where};
  }

  /* The daemon's error, with its pointer located in the editor. */
  function showDaemonError(err, text, where) {
    const parts = [el('span', {class: 'code', 'data-role': 'code', text: err.code}),
      el('span', {class: 'msg', 'data-role': 'message', text: err.message})];
    let line = 0;
    if (err.pointer !== undefined && err.pointer !== null && err.code !== 'malformed_json') {
      const loc = where ? locate(where, err.pointer) : null;
      const ptr = el('a', {href: '#', class: 'pointer', 'data-role': 'pointer', text: err.pointer === '' ? '(document)' : err.pointer});
      parts.push(el('span', {class: 'label', text: 'at'}), ptr);
      if (loc) {
        const lc = lineCol(text, loc.pos);
        line = lc.line;
        parts.push(el('span', {class: 'where', 'data-role': 'location', 'data-line': lc.line, 'data-column': lc.column,
          text: (loc.exact ? '' : 'in ' + (loc.found || '(document)') + ', ') + 'line ' + lc.line + ', column ' + lc.column}));
        ptr.onclick = (ev) => { ev.preventDefault(); goTo(loc.pos, 1); };
      }
    } else if (err.line) {
      line = err.line;
      parts.push(el('span', {class: 'where', 'data-role': 'location', text: 'line ' + err.line + ', column ' + err.column}));
    }
    setMark(line);
    say('error', el('span', {class: 'who', text: 'daemon:'}), parts);
  }

  /* ending: what follows the count, e.g. ". Press Solve to see it." */
  function showVerdict(body, ending) {
    const warnings = body.warnings || [];
    const j = (body.joints || []).length;
    setMark(0);
    say(warnings.length ? 'warn' : 'ok',
      el('span', {class: 'who', text: 'daemon:'}),
      el('span', {class: 'code', 'data-role': 'code', text: 'valid'}),
      el('span', {class: 'msg', text: j + ' joint' + (j === 1 ? '' : 's') + ' solved' +
        (warnings.length ? ', ' + warnings.length + ' warning' + (warnings.length > 1 ? 's' : '') + ': ' +
          warnings.map((w) => w.code + (w.pointer ? ' at ' + w.pointer : '')).join('; ') : '') + ending}));
  }

  function scheduleCheck(delay) {
    clearTimeout(checkTimer);
    if (checkAbort) { checkAbort.abort(); checkAbort = null; }
    checkTimer = setTimeout(runCheck, delay === undefined ? AUTO_CHECK_MS : delay);
  }

  async function runCheck() {
    const text = editor.value;
    const local = checkLocal(text);
    if (!local.ok || !$('autocheck').checked) {
      if (local.ok) say('idle', 'JSON is well-formed (check while typing is off: Solve asks the daemon).');
      return;
    }
    if (text.length > AUTO_CHECK_MAX) {
      say('idle', 'JSON is well-formed; the text is large, so the daemon checks it on Solve.');
      return;
    }
    const ctl = new AbortController();
    checkAbort = ctl;
    say('busy', 'JSON is well-formed; asking the daemon …');
    try {
      const body = await post(text, ctl.signal);
      if (ctl.signal.aborted || editor.value !== text) return;
      if (body.status === 'error') showDaemonError(body.error, text, local.where);
      else showVerdict(body, '. Press Solve to see it.');
    } catch (e) {
      if (e.name !== 'AbortError') say('error', 'daemon unreachable: ' + e.message);
    } finally {
      if (checkAbort === ctl) checkAbort = null;
    }
  }

  async function post(text, signal) {
    const r = await fetch('/v1/solve', {method: 'POST', headers: {'Content-Type': 'application/json'}, body: text, signal});
    const t = await r.text();
    try { return JSON.parse(t); } catch (e) { throw new Error('HTTP ' + r.status + ': ' + t.slice(0, 200)); }
  }

  /* ------------------------------------------------------------ solve */

  async function solve() {
    clearTimeout(checkTimer);
    if (checkAbort) { checkAbort.abort(); checkAbort = null; }
    const gen = ++generation;
    const text = editor.value;
    const local = checkLocal(text);
    if (!local.ok) { results.dataset.state = 'error'; return; }
    results.dataset.state = 'busy';
    say('busy', 'solving …');
    $('solve').disabled = true;
    try {
      const t0 = performance.now();
      const body = await post(text);
      if (gen !== generation) return;
      if (body.status === 'error') {
        showDaemonError(body.error, text, local.where);
        results.dataset.state = 'error';
        return;
      }
      showVerdict(body, ' (' + (performance.now() - t0).toFixed(0) + ' ms).');
      render(local.request, body);
      delete results.dataset.stale;
      delete $('drawing').dataset.stale;
      if (hasFriction(local.request, body)) {
        $('plot-box').hidden = false;
        drawPlotMessage('solving with both methods …');
        const runs = await Promise.all(['fixed_point', 'accelerated'].map(async (m) => {
          const rq = JSON.parse(text);
          rq.options = rq.options || {};
          rq.options.friction = Object.assign({}, rq.options.friction, {method: m});
          delete rq.options.include_matrix;
          return {method: m, body: await post(JSON.stringify(rq))};
        }));
        if (gen !== generation) return;
        drawPlot(runs, local.request);
      } else {
        $('plot-box').hidden = true;
      }
      results.dataset.state = 'done';
    } catch (e) {
      if (gen === generation) { say('error', 'daemon unreachable: ' + e.message); results.dataset.state = 'error'; }
    } finally {
      if (gen === generation) $('solve').disabled = false;
    }
  }

  function hasFriction(rq, body) {
    const loads = Array.isArray(rq.loads) ? rq.loads : [];
    return loads.some((l) => l && l.joint && l.joint.friction && l.joint.friction.coefficient > 0) ||
      (body.friction && Array.isArray(body.friction.history) && body.friction.history.length > 0);
  }

  /* ------------------------------------------------------------ tables */

  function numCell(k, v) { return el('td', {'data-k': k, text: fmt(v)}); }

  function vecCells(name, v) {
    return [0, 1, 2].map((c) => numCell(name + '.' + c, v[c])).concat([el('td', {'data-k': name + '.norm', class: 'norm', text: fmt(norm(v))})]);
  }

  function jointsTable(table, joints, released) {
    const head = el('thead', {},
      el('tr', {}, el('th', {rowspan: 2, text: 'load'}), el('th', {rowspan: 2, text: 'type'}), el('th', {rowspan: 2, text: 'axes'}),
        el('th', {colspan: 4, class: 'grp', text: 'force R (N)'}), el('th', {colspan: 4, class: 'grp', text: 'moment M (N·m)'})),
      el('tr', {}, ['x', 'y', 'z', '|R|', 'x', 'y', 'z', '|M|'].map((h) => el('th', {text: h}))));
    const tb = el('tbody');
    joints.slice(0, ROWS_MAX).forEach((j) => {
      const rel = released && released.has(j.load);
      for (const axes of ['carrier', 'load']) {
        const f = axes === 'carrier' ? j.force : j.force_load_axes;
        const m = axes === 'carrier' ? j.moment : j.moment_load_axes;
        const tr = el('tr', {'data-load': j.load, 'data-axes': axes, class: axes === 'load' ? 'second' : (rel ? 'released' : '')});
        if (axes === 'carrier')
          tr.append(el('th', {rowspan: 2, class: 'name', text: j.load + (rel ? ' (released)' : '')}),
            el('td', {rowspan: 2, class: 'type', text: j.type}));
        tr.append(el('td', {class: 'axes', text: axes}), ...vecCells('force', f), ...vecCells('moment', m));
        tb.append(tr);
      }
    });
    table.replaceChildren(head, tb);
    if (joints.length > ROWS_MAX)
      table.append(el('caption', {text: 'first ' + ROWS_MAX + ' of ' + joints.length + ' joints shown'}));
  }

  function frictionTable(joints) {
    const fj = joints.filter((j) => j.friction && j.friction.state !== 'none');
    $('friction-box').hidden = fj.length === 0;
    if (!fj.length) return;
    const head = el('thead', {},
      el('tr', {}, ['load', 'state', 'slide', 'turn'].map((h) => el('th', {rowspan: 2, text: h})),
        el('th', {colspan: 4, class: 'grp', text: 'friction force (N)'}), el('th', {colspan: 4, class: 'grp', text: 'friction moment (N·m)'})),
      el('tr', {}, ['x', 'y', 'z', '|F|', 'x', 'y', 'z', '|M|'].map((h) => el('th', {text: h}))));
    const tb = el('tbody');
    for (const j of fj.slice(0, ROWS_MAX))
      tb.append(el('tr', {'data-load': j.load},
        el('th', {class: 'name', text: j.load}),
        ['state', 'slide', 'turn'].map((k) => el('td', {class: 'state ' + j.friction[k], 'data-k': k, text: j.friction[k]})),
        vecCells('friction_force', j.friction.force), vecCells('friction_moment', j.friction.moment)));
    $('friction-table').replaceChildren(head, tb);
  }

  function dzTable(lc) {
    const tb = el('tbody');
    const total = lc.min_delta_z;
    for (const [name, v] of Object.entries(lc.by_body || {}))
      tb.append(el('tr', {'data-body': name}, el('th', {class: 'name', text: name}), numCell('term', v),
        el('td', {class: 'share', text: total ? (100 * v / total).toFixed(1) + ' %' : ''})));
    tb.append(el('tr', {'data-body': '', class: 'total'}, el('th', {text: 'min ΔZ'}), el('td', {'data-k': 'min_delta_z', text: fmt(total)}),
      el('td', {class: 'share', text: '100 %'})));
    $('dz-table').replaceChildren(el('thead', {}, el('tr', {}, el('th', {text: 'body'}), el('th', {text: 'ΔZ term'}), el('th', {text: 'share'}))), tb);
  }

  function separationTables(sep) {
    $('separation-box').hidden = !sep;
    if (!sep) return;
    const row = (label, k, v) => el('tr', {}, el('th', {text: label}), k ? el('td', {'data-k': k, text: fmt(v)}) : el('td', {text: v}));
    const fa = sep.friction_after || {};
    $('separation-table').replaceChildren(el('tbody', {},
      row('released', null, (sep.released || []).join(', ')),
      row('ΔS, energy acquired on release', 'delta_s', sep.delta_s),
      row('S⁻, before', 'energy_before', sep.energy_before),
      row('S⁺, after', 'energy_after', sep.energy_after),
      row('min ΔZ before', 'min_delta_z_before', sep.min_delta_z_before),
      row('min ΔZ after', 'min_delta_z_after', sep.min_delta_z_after),
      row('friction after release', null, (fa.method || '') + ': ' + (fa.iterations ?? 0) + ' iterations, ' +
        (fa.converged ? 'converged' : 'not converged'))));
    const head = el('thead', {},
      el('tr', {}, el('th', {rowspan: 2, text: 'load'}), el('th', {colspan: 4, class: 'grp', text: 'linear (m/s²)'}),
        el('th', {colspan: 4, class: 'grp', text: 'angular (rad/s²)'})),
      el('tr', {}, ['x', 'y', 'z', '|a|', 'x', 'y', 'z', '|α|'].map((h) => el('th', {text: h}))));
    const tb = el('tbody');
    for (const p of (sep.relative_pole_accelerations || []).slice(0, ROWS_MAX))
      tb.append(el('tr', {'data-load': p.load}, el('th', {class: 'name', text: p.load}), vecCells('linear', p.linear), vecCells('angular', p.angular)));
    $('parting-table').replaceChildren(head, tb);
    const after = sep.joints_after || [];
    $('after-box').hidden = after.length === 0;
    if (after.length) jointsTable($('after-table'), after, null);
  }

  function summary(rq, body) {
    const d = body.diagnostics || {}, f = body.friction || {};
    const nl = (body.joints || []).length;
    const items = [
      ['bodies', (nl + 1) + ' (carrier ' + ((rq.carrier && rq.carrier.name) || 'carrier') + ' + ' + nl + ' load' + (nl === 1 ? '' : 's') + ')'],
      ['solver', d.solver || ''],
      ['held rows', String(d.constraint_rows ?? '')],
      ['friction', f.iterations ? f.method + ', ' + f.iterations + ' iterations, ' + (f.converged ? 'converged' : 'NOT converged') : 'none'],
      ['min ΔZ', fmt(body.least_constraint.min_delta_z) + ' kg·m²/s⁴'],
    ];
    if (body.separation) items.push(['released', (body.separation.released || []).join(', ')]);
    $('summary').replaceChildren(...items.map(([k, v]) => el('span', {class: 'item'}, el('b', {text: k}), ' ' + v)));
    const w = body.warnings || [];
    $('warnings').replaceChildren(...w.map((x) => el('p', {class: 'warning', 'data-code': x.code},
      el('b', {text: x.code}), ' ' + x.message + (x.pointer ? ' (at ' + x.pointer + ')' : ''))));
    const rows = Object.entries(d).map(([k, v]) => el('tr', {}, el('th', {text: k}),
      typeof v === 'number' ? el('td', {'data-k': k, text: fmt(v)}) : el('td', {text: String(v)})));
    $('diag-table').replaceChildren(el('tbody', {}, rows));
  }

  function render(rq, body) {
    const released = new Set(body.separation ? body.separation.released || [] : []);
    summary(rq, body);
    jointsTable($('joints-table'), body.joints || [], released);
    frictionTable(body.joints || []);
    dzTable(body.least_constraint || {min_delta_z: 0, by_body: {}});
    separationTables(body.separation);
    drawSystem(rq, body);
  }

  /* ------------------------------------------------------------ the drawing */

  /* Eigen-decomposition of a symmetric 3×3 (cyclic Jacobi): values, and
     vectors as the columns of V. */
  function eigSym(A) {
    const a = A.map((r) => r.slice());
    const V = IDENTITY.map((r) => r.slice());
    for (let sweep = 0; sweep < 50; sweep++) {
      const off = a[0][1] ** 2 + a[0][2] ** 2 + a[1][2] ** 2;
      if (off < 1e-30 * (a[0][0] ** 2 + a[1][1] ** 2 + a[2][2] ** 2) || off === 0) break;
      for (const [p, q] of [[0, 1], [0, 2], [1, 2]]) {
        if (a[p][q] === 0) continue;
        const th = (a[q][q] - a[p][p]) / (2 * a[p][q]);
        const t = Math.sign(th || 1) / (Math.abs(th) + Math.sqrt(th * th + 1));
        const c = 1 / Math.sqrt(t * t + 1), s = t * c;
        for (let k = 0; k < 3; k++) {            /* a = Jᵀ a J */
          const akp = a[k][p], akq = a[k][q];
          a[k][p] = c * akp - s * akq; a[k][q] = s * akp + c * akq;
        }
        for (let k = 0; k < 3; k++) {
          const apk = a[p][k], aqk = a[q][k];
          a[p][k] = c * apk - s * aqk; a[q][k] = s * apk + c * aqk;
        }
        for (let k = 0; k < 3; k++) {
          const vkp = V[k][p], vkq = V[k][q];
          V[k][p] = c * vkp - s * vkq; V[k][q] = s * vkp + c * vkq;
        }
      }
    }
    return {values: [a[0][0], a[1][1], a[2][2]], V};
  }

  /* The uniform box with the body's mass and inertia: half sides along its
     principal axes (own axes), h_x² = 3 (I_y + I_z − I_x) / (2 m). A body with
     no usable inertia becomes a cube of water's density. */
  function boxOf(body) {
    const m = body && typeof body.mass === 'number' && body.mass > 0 ? body.mass : 1;
    let I = null;
    if (body && isVec(body.inertia)) I = [[body.inertia[0], 0, 0], [0, body.inertia[1], 0], [0, 0, body.inertia[2]]];
    else if (body && isMat(body.inertia)) I = body.inertia;
    const cube = Math.cbrt(m / 1000) / 2;
    if (!I) return {half: [cube, cube, cube], V: IDENTITY};
    const {values: l, V} = eigSym(I);
    let half = [0, 1, 2].map((k) => {
      const s = 3 * (l[(k + 1) % 3] + l[(k + 2) % 3] - l[k]) / (2 * m);
      return s > 0 ? Math.sqrt(s) : 0;
    });
    const big = Math.max(...half);
    if (!(big > 0) || !half.every(isFinite)) return {half: [cube, cube, cube], V: IDENTITY};
    half = half.map((h) => Math.max(h, 0.02 * big));
    return {half, V};
  }

  /* C_iᵀ, load axes → carrier axes. */
  function loadToCarrier(orientation) {
    if (isMat(orientation)) return transpose(orientation);
    if (orientation && Array.isArray(orientation.quaternion) && orientation.quaternion.length === 4) {
      let [w, x, y, z] = orientation.quaternion;
      const q = Math.hypot(w, x, y, z) || 1;
      w /= q; x /= q; y /= q; z /= q;
      return [[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]];
    }
    return IDENTITY;
  }

  function convexHull(pts) {
    const p = pts.slice().sort((a, b) => a[0] - b[0] || a[1] - b[1]);
    const cross = (o, a, b) => (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
    const lower = [], upper = [];
    for (const q of p) { while (lower.length >= 2 && cross(lower[lower.length - 2], lower[lower.length - 1], q) <= 0) lower.pop(); lower.push(q); }
    for (const q of p.reverse()) { while (upper.length >= 2 && cross(upper[upper.length - 2], upper[upper.length - 1], q) <= 0) upper.pop(); upper.push(q); }
    return lower.slice(0, -1).concat(upper.slice(0, -1));
  }

  /* Both views take carrier coordinates straight into SVG's y-down frame:
     side (x, z) seen from +y, top (x, y) seen from −z. depth: the coordinate
     that grows towards the viewer. */
  const VIEWS = [
    {id: 'view-side', u: 0, v: 2, depth: (p) => p[1], toward: (d) => d[1]},
    {id: 'view-top', u: 0, v: 1, depth: (p) => -p[2], toward: (d) => -d[2]},
  ];

  function drawSystem(rq, body) {
    const loads = Array.isArray(rq.loads) ? rq.loads.slice(0, DRAW_MAX) : [];
    const joints = new Map((body.joints || []).map((j) => [j.load, j]));
    const released = new Set(body.separation ? body.separation.released || [] : []);
    const parting = new Map(((body.separation && body.separation.relative_pole_accelerations) || []).map((p) => [p.load, p]));

    /* bodies: centre, corners, kind */
    const bodies = [];
    const addBody = (b, name, centre, Ct, kind) => {
      const {half, V} = boxOf(b);
      const corners = [];
      for (const sx of [-1, 1]) for (const sy of [-1, 1]) for (const sz of [-1, 1]) {
        const own = mulv(V, [sx * half[0], sy * half[1], sz * half[2]]);
        corners.push(add(centre, mulv(Ct, own)));
      }
      bodies.push({name, mass: b && b.mass, centre, corners, kind});
    };
    addBody(rq.carrier, (rq.carrier && rq.carrier.name) || 'carrier', [0, 0, 0], IDENTITY, 'carrier');
    const arrows = [];   /* {from, vec, kind, label} in metres once scaled */
    for (const l of loads) {
      const pole = (l.joint && l.joint.pole) || {};
      const pc = isVec(pole.carrier) ? pole.carrier : [0, 0, 0];
      const pl = isVec(pole.load) ? pole.load : [0, 0, 0];
      const Ct = loadToCarrier(l.orientation);
      const centre = sub(pc, mulv(Ct, pl));
      addBody(l, l.name, centre, Ct, released.has(l.name) ? 'released' : 'load');
      bodies[bodies.length - 1].pole = pc;
      const j = joints.get(l.name);
      if (j) {
        arrows.push({from: pc, vec: j.force, kind: 'reaction', unit: 'N'});
        if (j.friction && j.friction.state !== 'none' && norm(j.friction.force) > 0)
          arrows.push({from: pc, vec: j.friction.force, kind: 'friction', unit: 'N'});
      }
      const pa = parting.get(l.name);
      if (pa) arrows.push({from: pc, vec: pa.linear, kind: 'parting', unit: 'm/s²'});
    }

    /* the bodies' extent sets the arrows' length: the largest of a kind is
       0.3 of it (forces and friction share one scale) */
    const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
    for (const b of bodies) for (const c of b.corners) for (let k = 0; k < 3; k++) { lo[k] = Math.min(lo[k], c[k]); hi[k] = Math.max(hi[k], c[k]); }
    const span = Math.max(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]) || 1;
    const maxOf = (kinds) => Math.max(0, ...arrows.filter((a) => kinds.includes(a.kind)).map((a) => norm(a.vec)));
    const fmax = maxOf(['reaction', 'friction']), amax = maxOf(['parting']);
    for (const a of arrows) {
      const m = a.kind === 'parting' ? amax : fmax;
      a.mag = norm(a.vec);
      a.len = m > 0 ? scale(a.vec, 0.3 * span / m) : [0, 0, 0];
      a.to = add(a.from, a.len);
    }

    /* one metres-to-pixels scale for both views */
    const W = 720, H = 300, PADX = 66, PADY = 28;   /* room for the labels at the arrows' tips */
    const ext = VIEWS.map((vw) => {
      const us = [], vs = [];
      for (const b of bodies) for (const c of b.corners) { us.push(c[vw.u]); vs.push(c[vw.v]); }
      for (const a of arrows) { us.push(a.to[vw.u]); vs.push(a.to[vw.v]); }
      return {u0: Math.min(...us), u1: Math.max(...us), v0: Math.min(...vs), v1: Math.max(...vs)};
    });
    const px = Math.min(...ext.map((e) => Math.min((W - 2 * PADX) / ((e.u1 - e.u0) || 1), (H - 2 * PADY) / ((e.v1 - e.v0) || 1))));

    VIEWS.forEach((vw, n) => {
      const e = ext[n];
      const ou = W / 2 - px * (e.u0 + e.u1) / 2, ov = H / 2 - px * (e.v0 + e.v1) / 2;
      const P = (p) => [ou + px * p[vw.u], ov + px * p[vw.v]];
      const svg = $(vw.id);
      const g = [];
      g.push(sv('defs', {}, ['reaction', 'friction', 'parting'].map((k) =>
        sv('marker', {id: vw.id + '-head-' + k, viewBox: '0 0 10 10', refX: 9, refY: 5, markerWidth: 7, markerHeight: 7, orient: 'auto-start-reverse'},
          sv('path', {d: 'M0,0 L10,5 L0,10 z', class: 'head ' + k}))))); 
      g.push(grid(P, e, px, W, H, vw));
      const order = bodies.slice().sort((a, b) => vw.depth(a.centre) - vw.depth(b.centre));
      for (const b of order) {
        const hull = convexHull(b.corners.map(P));
        g.push(sv('polygon', {class: 'body ' + b.kind, 'data-body': b.name, points: hull.map((q) => q[0].toFixed(1) + ',' + q[1].toFixed(1)).join(' ')}));
        const c = P(b.centre);
        g.push(sv('g', {class: 'com'}, sv('line', {x1: c[0] - 3, y1: c[1] - 3, x2: c[0] + 3, y2: c[1] + 3}), sv('line', {x1: c[0] - 3, y1: c[1] + 3, x2: c[0] + 3, y2: c[1] - 3})));
      }
      for (const b of order) {
        if (!b.pole) continue;
        const c = P(b.centre), p = P(b.pole);
        g.push(sv('line', {class: 'arm', x1: c[0], y1: c[1], x2: p[0], y2: p[1]}));
      }
      for (const b of bodies) if (b.pole) { const p = P(b.pole); g.push(sv('circle', {class: 'pole', cx: p[0], cy: p[1], r: 3.5})); }
      /* labels, placed last so that none hides another: the magnitudes at
         the arrows' tips, the carrier's name above it, the loads' at their
         centres */
      const labels = [];
      for (const a of arrows) {
        if (a.mag === 0) continue;
        const p = P(a.from), q = P(a.to);
        const dl = Math.hypot(q[0] - p[0], q[1] - p[1]);
        const cls = 'arrow ' + a.kind;
        if (dl < 6) {
          /* along the line of sight: ⊙ towards the viewer, ⊗ away */
          const tw = vw.toward(a.vec) > 0;
          g.push(sv('g', {class: cls + ' sight'}, sv('circle', {cx: p[0], cy: p[1], r: 6}),
            tw ? sv('circle', {cx: p[0], cy: p[1], r: 1.6, class: 'dot'})
              : sv('path', {d: `M${p[0] - 4},${p[1] - 4}L${p[0] + 4},${p[1] + 4}M${p[0] - 4},${p[1] + 4}L${p[0] + 4},${p[1] - 4}`})));
          labels.push({x: p[0] + 9, y: p[1] + 14, anchor: 'start', cls: 'mag ' + a.kind, text: fmtSI(a.mag, a.unit)});
          continue;
        }
        g.push(sv('line', {class: cls, x1: p[0], y1: p[1], x2: q[0], y2: q[1], 'marker-end': 'url(#' + vw.id + '-head-' + a.kind + ')'}));
        const ux = (q[0] - p[0]) / dl, uy = (q[1] - p[1]) / dl;
        labels.push({x: q[0] + ux * 8, y: q[1] + uy * 10 + 4, anchor: ux > 0.3 ? 'start' : ux < -0.3 ? 'end' : 'middle',
          cls: 'mag ' + a.kind, text: fmtSI(a.mag, a.unit)});
      }
      for (const b of order) {
        const t = b.name + (typeof b.mass === 'number' ? ' ' + fmtSI(b.mass * 1000, 'g').replace('Mg', 't').replace('Gg', 'kt') : '');
        if (b.kind === 'carrier') {
          const hull = b.corners.map(P);
          const top = Math.min(...hull.map((q) => q[1]));
          const c = P(b.centre);
          labels.push({x: c[0], y: top - 5, anchor: 'middle', cls: 'label carrier', text: t, body: true});
        } else {
          const c = P(b.centre);
          labels.push({x: c[0], y: c[1] - 5, anchor: 'middle', cls: 'label ' + b.kind, text: t, body: true});
        }
      }
      /* past LABELS_MAX loads names and magnitudes would only hide each
         other (and placing them costs the square of their number) */
      const many = loads.length > LABELS_MAX;
      g.push(...placeLabels(many ? labels.filter((l) => l.cls === 'label carrier') : labels, W, H));
      if (many)
        g.push(sv('text', {class: 'note', x: W - 8, y: 16, 'text-anchor': 'end'}, loads.length + ' loads: names and magnitudes are in the tables'));
      if (rq.loads && rq.loads.length > DRAW_MAX)
        g.push(sv('text', {class: 'note', x: 8, y: H - 8}, 'first ' + DRAW_MAX + ' of ' + rq.loads.length + ' loads drawn'));
      svg.replaceChildren(...g);
    });
  }

  /* Text boxes are estimated (0.62 em a character, bold); each label takes
     the nearest of a few places around its own that overlaps no label placed
     before it (or overlaps least), inside the view. */
  const SPOTS = (() => {
    const a = [];
    for (const dy of [0, -13, 13, -26, 26, -39, 39, -52, 52, -65, 65])
      for (const dx of [0, 36, -36, 72, -72]) a.push([dx, dy]);
    return a.sort((p, q) => (Math.abs(p[0]) / 2 + Math.abs(p[1])) - (Math.abs(q[0]) / 2 + Math.abs(q[1])));
  })();

  function placeLabels(labels, W, H) {
    const placed = [], out = [];
    const HGT = 13, CH = 6.6;
    const box = (l, dx, dy) => {
      const w = l.text.length * CH;
      let x0 = (l.anchor === 'start' ? l.x : l.anchor === 'end' ? l.x - w : l.x - w / 2) + dx;
      x0 = Math.min(Math.max(x0, 2), W - 2 - w);
      const y = Math.min(Math.max(l.y + dy, HGT + 1), H - 3);
      return {x0, x1: x0 + w, y0: y - HGT + 2, y1: y + 3, y};
    };
    const overlap = (a) => placed.reduce((sum, b) =>
      sum + Math.max(0, Math.min(a.x1, b.x1) - Math.max(a.x0, b.x0)) * Math.max(0, Math.min(a.y1, b.y1) - Math.max(a.y0, b.y0)), 0);
    for (const l of labels) {
      let best = null, least = Infinity;
      for (const [dx, dy] of SPOTS) {
        const b = box(l, dx, dy), o = overlap(b);
        if (o < least) { best = b; least = o; }
        if (o === 0) break;
      }
      placed.push(best);
      out.push(sv('text', {class: l.cls, x: best.x0.toFixed(1), y: best.y.toFixed(1), 'text-anchor': 'start'}, l.text));
    }
    return out;
  }

  /* A light metre grid with a scale bar and the view's axes. */
  function grid(P, e, px, W, H, vw) {
    const g = sv('g', {class: 'grid'});
    const span = Math.max(e.u1 - e.u0, e.v1 - e.v0);
    const step = Math.pow(10, Math.floor(Math.log10(span / 4 || 1)));
    const s = step * (span / step > 20 ? 5 : span / step > 10 ? 2 : 1);
    const o = P([0, 0, 0]);
    for (let x = o[0] % (s * px); x < W; x += s * px) g.append(sv('line', {x1: x, y1: 0, x2: x, y2: H}));
    for (let y = o[1] % (s * px); y < H; y += s * px) g.append(sv('line', {x1: 0, y1: y, x2: W, y2: y}));
    /* axes of the view, at the lower left */
    const names = 'xyz';
    g.append(sv('g', {class: 'triad'},
      sv('line', {x1: 14, y1: H - 40, x2: 44, y2: H - 40}), sv('text', {x: 48, y: H - 36}, names[vw.u]),
      sv('line', {x1: 14, y1: H - 40, x2: 14, y2: H - 10}), sv('text', {x: 10, y: H - 0.5}, names[vw.v])));
    g.append(sv('g', {class: 'scalebar'},
      sv('line', {x1: W - 14 - s * px, y1: H - 14, x2: W - 14, y2: H - 14}),
      sv('text', {x: W - 14 - s * px / 2, y: H - 19, 'text-anchor': 'middle'}, fmt(s) + ' m')));
    return g;
  }

  /* ------------------------------------------------------------ the plot */

  function drawPlotMessage(text) {
    $('friction-plot').replaceChildren(sv('text', {x: 360, y: 150, 'text-anchor': 'middle', class: 'note'}, text));
    $('friction-plot').dataset.ready = '0';
  }

  const FLOOR = 1e-17;   /* a relative change of exactly 0 is drawn here */

  function drawPlot(runs, rq) {
    const svg = $('friction-plot');
    const W = 720, H = 300, L = 64, R = 200, T = 16, B = 40;
    const tol = (rq.options && rq.options.friction && rq.options.friction.tolerance) || 1e-10;
    const series = runs.map((r) => {
      const f = (r.body && r.body.friction) || {};
      const pts = (f.history || []).map((h, k) => ({it: h.iteration ?? k, rc: h.relative_change}))
        .filter((p) => typeof p.rc === 'number');
      return {method: r.method, f, pts, body: r.body, error: r.body && r.body.status === 'error' ? r.body.error : null};
    });
    const all = series.flatMap((s) => s.pts);
    if (!all.length) {
      const stick = series.some((x) => ((x.body && x.body.joints) || []).some((j) => j.friction && j.friction.state === 'stick'));
      drawPlotMessage('no friction iterations to plot: ' + series.map((x) => x.method + ' ' + (x.f.iterations ?? 0)).join(', ') +
        (stick ? ' (the joints stick)' : ''));
      svg.dataset.ready = '1';
      return;
    }
    const pos = all.map((p) => p.rc).filter((v) => v > 0).concat([tol]);
    let y0 = Math.floor(Math.log10(Math.min(...pos))), y1 = Math.ceil(Math.log10(Math.max(...pos)));
    if (all.some((p) => p.rc <= 0)) y0 = Math.min(y0, Math.log10(FLOOR));
    if (y1 <= y0) y1 = y0 + 1;
    const x1 = Math.max(1, ...all.map((p) => p.it));
    const X = (it) => L + (W - L - R) * (it / x1);
    const Y = (rc) => T + (H - T - B) * (y1 - Math.log10(Math.max(rc, FLOOR))) / (y1 - y0);
    const g = [];
    const ydec = Math.max(1, Math.ceil((y1 - y0) / 10));
    for (let d = y0; d <= y1; d += ydec) {
      g.push(sv('line', {class: 'gridline', x1: L, y1: Y(10 ** d), x2: W - R, y2: Y(10 ** d)}));
      g.push(sv('text', {class: 'tick', x: L - 6, y: Y(10 ** d) + 4, 'text-anchor': 'end'}, '1e' + d));
    }
    const xstep = Math.max(1, Math.ceil(x1 / 12));
    for (let it = 0; it <= x1; it += xstep)
      g.push(sv('text', {class: 'tick', x: X(it), y: H - B + 16, 'text-anchor': 'middle'}, String(it)));
    g.push(sv('rect', {class: 'frame', x: L, y: T, width: W - L - R, height: H - T - B}));
    g.push(sv('text', {class: 'axis-label', x: (L + W - R) / 2, y: H - 6, 'text-anchor': 'middle'}, 'iteration'));
    g.push(sv('text', {class: 'axis-label', x: 14, y: (T + H - B) / 2, transform: `rotate(-90 14 ${(T + H - B) / 2})`, 'text-anchor': 'middle'}, 'relative change'));
    g.push(sv('line', {class: 'tolerance', x1: L, y1: Y(tol), x2: W - R, y2: Y(tol)}));
    g.push(sv('text', {class: 'tick tol', x: L + 6, y: Y(tol) - 4, 'text-anchor': 'start'}, 'tolerance ' + tol));
    /* a marker: circles for fixed_point, squares for accelerated (drawn
       first and wider, so that where the two agree both stay visible) */
    const mark = (cls, method, x, y, title) => method === 'accelerated'
      ? sv('rect', {class: cls, x: x - 3.2, y: y - 3.2, width: 6.4, height: 6.4}, title && sv('title', {}, title))
      : sv('circle', {class: cls, cx: x, cy: y, r: 3.2}, title && sv('title', {}, title));
    const drawOrder = series.slice().sort((a, b) => (b.method === 'accelerated') - (a.method === 'accelerated'));
    for (const s of drawOrder) {
      const cls = 'series ' + s.method;
      const pts = s.pts.map((p) => X(p.it).toFixed(1) + ',' + Y(p.rc).toFixed(1)).join(' ');
      g.push(sv('polyline', {class: cls, points: pts, 'data-method': s.method, 'data-points': s.pts.length}));
      for (const p of s.pts)
        g.push(p.rc > 0 ? mark(cls, s.method, X(p.it), Y(p.rc), s.method + ' ' + p.it + ': ' + fmt(p.rc))
          : sv('path', {class: cls + ' zero', d: `M${X(p.it) - 4},${Y(p.rc) + 3}L${X(p.it) + 4},${Y(p.rc) + 3}L${X(p.it)},${Y(p.rc) - 4}z`}, sv('title', {}, s.method + ' ' + p.it + ': exactly 0')));
    }
    series.forEach((s, n) => {
      const cls = 'series ' + s.method;
      const ly = T + 18 + n * 44;
      g.push(sv('line', {class: cls, x1: W - R + 14, y1: ly, x2: W - R + 40, y2: ly}));
      g.push(mark(cls, s.method, W - R + 27, ly));
      g.push(sv('text', {class: 'legend', x: W - R + 46, y: ly + 4, 'data-method': s.method}, s.method));
      g.push(sv('text', {class: 'legend small', x: W - R + 46, y: ly + 20, 'data-method': s.method, 'data-iterations': s.f.iterations ?? ''},
        s.error ? s.error.code : (s.f.iterations ?? 0) + ' iterations, ' + (s.f.converged ? 'converged' : 'not converged')));
    });
    if (all.some((p) => p.rc <= 0))
      g.push(sv('text', {class: 'tick', x: W - R + 14, y: H - B, 'text-anchor': 'start'}, '▲ exactly 0 (drawn at 1e-17)'));
    svg.replaceChildren(...g);
    svg.dataset.ready = '1';
  }

  /* ------------------------------------------------------------ wiring */

  function init() {
    const sel = $('example');
    for (const ex of EXAMPLES) sel.append(el('option', {value: ex.id, text: ex.title}));
    sel.onchange = () => loadExample(sel.value);
    $('load').onclick = () => loadExample(sel.value);
    $('solve').onclick = solve;
    $('format').onclick = () => {
      const s = checkLocal(editor.value);
      if (s.ok) loadText(JSON.stringify(s.request, null, 1) + '\n');
    };
    $('file').onchange = async (ev) => {
      const f = ev.target.files && ev.target.files[0];
      if (f) loadText(await f.text());
      ev.target.value = '';
    };
    $('autocheck').onchange = () => scheduleCheck(0);
    editor.addEventListener('input', () => { refreshGutter(); markStale(); scheduleCheck(); });
    editor.addEventListener('scroll', placeMark);
    window.addEventListener('resize', placeMark);
    editor.addEventListener('keydown', (ev) => {
      if (ev.key === 'Enter' && (ev.ctrlKey || ev.metaKey)) { ev.preventDefault(); solve(); }
      if (ev.key === 'Tab') {
        ev.preventDefault();
        editor.setRangeText(' ', editor.selectionStart, editor.selectionEnd, 'end');
        refreshGutter(); scheduleCheck();
      }
    });
    fetch('/healthz').then((r) => r.json()).then((h) => {
      $('daemon').textContent = 'daemon: ' + (h.status || '?');
      $('daemon').dataset.state = h.status;
    }).catch(() => { $('daemon').textContent = 'daemon: unreachable'; $('daemon').dataset.state = 'down'; });
    const want = new URLSearchParams(location.search).get('example');
    if (want && EXAMPLES.some((e) => e.id === want)) sel.value = want;
    loadExample(sel.value);
  }

  /* for the browser test and the console */
  window.gaussrxWorkbench = {scanJSON, lineCol, fmt, loadExample, loadText, solve, examples: EXAMPLES};
  init();
})();
