// NPR wall operator page: status, wall map, tile cards, controls and log.
// Plain ES2020, no dependencies. Every /api request carries the bearer token
// kept in localStorage; the live data comes from an SSE stream read with fetch
// (EventSource cannot send an Authorization header).
'use strict';

const TOKEN_KEY = 'npr-operator-token';
const LOG_LIMIT = 200;
const RETRY_MS = 1000;        // reconnect delay after the stream ends or fails
const WATCHDOG_MS = 5000;     // status arrives >= 1 Hz; silence this long = dead stream
const TOAST_MS = 6000;
const PATTERNS = [['grid', 'grid'], ['white', 'white'], ['ramps', 'ramps'],
                  ['gray:128', 'gray 50%'], ['off', 'off']];
const PATTERN_LABEL = Object.fromEntries(PATTERNS);
const STATE_SYMBOL = { 'live': '✔', 'degraded': '▲', 'dropped': '✖', 'not joined': '○' };
const LEVEL_SYMBOL = { trace: '·', debug: '·', info: 'i', warning: '⚠', error: '✖', critical: '‼' };
const SVG_NS = 'http://www.w3.org/2000/svg';

const $ = (id) => document.getElementById(id);

// ---- Mutable page state -----------------------------------------------------
let token = '';
let streamGen = 0;          // bumped to cancel the running stream loop
let streamAbort = null;     // AbortController of the current /api/events fetch
let haveStatus = false;     // a status (event or fallback) has been rendered
let selectedTile = null;
let toastTimer = 0;
let logSeq = -Infinity;     // highest log seq shown (dedupe within a connection)
const cards = new Map();    // tile id -> card refs
const mapTiles = new Map(); // tile id -> svg refs
const thumbUrls = new Map();// tile id -> blob: URL currently shown
let mapKey = '';            // canvas size + tile rects the map was built for
let sourcesKey = '';
let actionsKey = '';

// ---- Small helpers ----------------------------------------------------------
const isNum = (v) => typeof v === 'number' && Number.isFinite(v);
const fmtInt = (v) => (isNum(v) ? String(Math.round(v)) : '–');
const fmtNum = (v, d = 1) => (isNum(v) ? v.toFixed(d) : '–');
const fmtMs = (v) => (isNum(v) ? `${v.toFixed(1)} ms` : '–');

function fmtBytes(v) {
  if (!isNum(v)) return '–';
  const units = ['B', 'kB', 'MB', 'GB', 'TB'];
  let i = 0;
  while (Math.abs(v) >= 1000 && i < units.length - 1) { v /= 1000; i++; }
  return `${i === 0 ? Math.round(v) : v.toFixed(v >= 100 ? 0 : 1)} ${units[i]}`;
}

function fmtDuration(s) {
  if (!isNum(s)) return '–';
  s = Math.max(0, s);
  if (s < 60) return `${s < 10 ? s.toFixed(1) : Math.round(s)} s`;
  const pad = (n) => String(Math.floor(n)).padStart(2, '0');
  if (s < 3600) return `${Math.floor(s / 60)}m ${pad(s % 60)}s`;
  if (s < 86400) return `${Math.floor(s / 3600)}h ${pad((s % 3600) / 60)}m`;
  return `${Math.floor(s / 86400)}d ${Math.floor((s % 86400) / 3600)}h`;
}

// ISO time -> local HH:MM:SS; anything else is shown as given.
function fmtTime(t) {
  if (typeof t !== 'string' || !t) return '';
  const d = new Date(t);
  return Number.isNaN(d.getTime()) || !t.includes('T') ? t : d.toLocaleTimeString([], { hour12: false });
}

// Only touch the DOM when the text really changes (status arrives >= 1 Hz).
function setText(el, text) {
  text = String(text);
  if (el.textContent !== text) el.textContent = text;
}

function el(tag, attrs = {}, ...children) {
  const node = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === 'class') node.className = v;
    else if (k === 'text') node.textContent = v;
    else node.setAttribute(k, v);
  }
  for (const c of children) node.append(c);
  return node;
}

function svg(tag, attrs = {}) {
  const node = document.createElementNS(SVG_NS, tag);
  for (const [k, v] of Object.entries(attrs)) node.setAttribute(k, String(v));
  return node;
}

// "not joined" -> "not-joined", for class names.
const stateClass = (s) => `state-${String(s || 'unknown').replace(/[^a-z0-9]+/gi, '-').toLowerCase()}`;
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

// localStorage may be disabled (private mode): then the token lives in memory only.
function storeToken(t) {
  token = t || '';
  try { if (token) localStorage.setItem(TOKEN_KEY, token); else localStorage.removeItem(TOKEN_KEY); } catch (_) { /* */ }
}
function readToken() {
  try { return localStorage.getItem(TOKEN_KEY) || ''; } catch (_) { return token; }
}

// ---- Views: login vs. app ---------------------------------------------------
function setView(loggedIn) {
  for (const id of ['app', 'stats', 'logout']) $(id).hidden = !loggedIn;
  $('login-view').hidden = loggedIn;
  if (!loggedIn) $('paused-badge').hidden = true;
}

function showLogin(message) {
  stopStream();
  setView(false);
  setConn('logged out', 'off');
  if (message) setText($('login-message'), message);
  const input = $('token-input');
  input.value = '';
  input.focus();
}

// A request answered 401: the stored token is wrong, ask for a new one.
function needLogin(message = 'The master rejected the token. Enter it again.') {
  storeToken('');
  showLogin(message);
}

function setConn(text, state) {
  const c = $('conn');
  setText(c, text);
  c.dataset.state = state; // live | wait | off
}

function toast(text, ok) {
  const t = $('toast');
  setText(t, text);
  t.dataset.kind = ok ? 'ok' : 'error';
  t.classList.add('visible');
  clearTimeout(toastTimer);
  toastTimer = setTimeout(() => t.classList.remove('visible'), TOAST_MS);
}

// ---- HTTP -------------------------------------------------------------------
class AuthError extends Error {}

async function apiFetch(path, init = {}) {
  const headers = Object.assign({ Authorization: `Bearer ${token}` }, init.headers || {});
  const res = await fetch(path, Object.assign({ cache: 'no-store', credentials: 'omit' }, init, { headers }));
  if (res.status !== 401) return res;
  needLogin();
  throw new AuthError('unauthorized');
}

async function readJson(res) {
  try { return await res.json(); } catch (_) { return null; }
}

// POST a control request and report the outcome in the toast.
// Returns the parsed answer when ok, otherwise null.
async function control(label, path, body = {}, describe = null) {
  try {
    const headers = { 'Content-Type': 'application/json' };
    const res = await apiFetch(path, { method: 'POST', headers, body: JSON.stringify(body) });
    const data = await readJson(res);
    if (res.ok && !(data && data.error)) {
      toast(`${label}: ${describe ? describe(data || {}) : 'ok'}`, true);
      return data || {};
    }
    const why = (data && data.error) || res.statusText || 'failed';
    toast(`${label} failed: ${why} (HTTP ${res.status})`, false);
  } catch (e) {
    if (!(e instanceof AuthError)) toast(`${label} failed: ${e.message || 'network error'}`, false);
  }
  return null;
}

// Disable a button while its request runs so a double tap does not repeat it.
async function busy(button, fn) {
  if (button.disabled) return;
  button.disabled = true;
  try { await fn(); } finally { button.disabled = false; }
}

// ---- Live stream (SSE over fetch) -------------------------------------------
function stopStream() {
  streamGen++;
  if (streamAbort) streamAbort.abort();
  streamAbort = null;
}

function startStream() {
  stopStream();
  runStream(streamGen);
}

async function runStream(gen) {
  let retryText = 'connecting';
  while (gen === streamGen) {
    setConn(retryText, 'wait');  // keeps e.g. "too many viewers" while retrying
    retryText = 'reconnecting';
    const ctrl = new AbortController();
    streamAbort = ctrl;
    try {
      const res = await apiFetch('/api/events', { headers: { Accept: 'text/event-stream' }, signal: ctrl.signal });
      if (gen !== streamGen) return;
      if (res.status === 503) retryText = 'too many viewers, retrying';
      else if (!res.ok || !res.body) retryText = `reconnecting (HTTP ${res.status})`;
      if (res.ok && res.body) await readEvents(res.body, gen, ctrl);
      else if (res.body) res.body.cancel().catch(() => {});
    } catch (e) {
      if (e instanceof AuthError || gen !== streamGen) return;
    }
    if (gen !== streamGen) return;
    ctrl.abort();
    setConn(retryText, 'wait');
    await sleep(RETRY_MS);
  }
}

// Parse the text/event-stream body: "event:" / "data:" lines, a blank line
// ends an event, lines starting with ':' are comments.
async function readEvents(body, gen, ctrl) {
  const reader = body.getReader();
  const decoder = new TextDecoder();
  let buffer = '';
  let eventName = '';
  let data = [];
  let firstLog = true;   // the first log event of a connection is a full snapshot
  let watchdog = 0;
  const kick = () => { clearTimeout(watchdog); watchdog = setTimeout(() => ctrl.abort(), WATCHDOG_MS); };
  kick();
  try {
    for (;;) {
      const { value, done } = await reader.read();
      if (done || gen !== streamGen) break;
      kick();
      buffer += decoder.decode(value, { stream: true });
      let nl;
      while ((nl = buffer.indexOf('\n')) >= 0) {
        let line = buffer.slice(0, nl);
        buffer = buffer.slice(nl + 1);
        if (line.endsWith('\r')) line = line.slice(0, -1);
        if (line === '') {
          if (data.length && eventName === 'log') { handleLog(data.join('\n'), firstLog); firstLog = false; }
          if (data.length && eventName === 'status') handleStatus(data.join('\n'));
          eventName = '';
          data = [];
          continue;
        }
        if (line.startsWith(':')) continue;
        const colon = line.indexOf(':');
        const field = colon < 0 ? line : line.slice(0, colon);
        let val = colon < 0 ? '' : line.slice(colon + 1);
        if (val.startsWith(' ')) val = val.slice(1);
        if (field === 'event') eventName = val;
        else if (field === 'data') data.push(val);
      }
    }
  } finally {
    clearTimeout(watchdog);
    reader.cancel().catch(() => {});
  }
}

function handleStatus(text) {
  let status;
  try { status = JSON.parse(text); } catch (_) { return; }
  setConn('live', 'live');
  renderStatus(status);
}

// Fallback before the first status event: one plain GET /api/status.
async function fetchStatusOnce() {
  try {
    const res = await apiFetch('/api/status');
    const data = res.ok ? await readJson(res) : null;
    if (data && !haveStatus) renderStatus(data);
  } catch (_) { /* the stream reconnect loop reports problems */ }
}

// ---- Rendering: status ------------------------------------------------------
function renderStatus(s) {
  if (!s || typeof s !== 'object') return;
  haveStatus = true;
  const m = s.master || {};
  const paused = s.paused ?? m.paused ?? null;

  setText($('version'), s.version ? `v${s.version}` : '');
  setText($('stat-frame'), fmtInt(m.frame ?? s.frame));
  setText($('stat-fps'), `${fmtNum(m.fps)} / ${fmtInt(m.rate)}`);
  setText($('stat-step'), fmtNum(m.stepMs));
  setText($('stat-primitives'), fmtInt(m.primitives));
  setText($('stat-layers'), fmtInt(m.layers));
  setText($('stat-uptime'), fmtDuration(m.uptimeSeconds));
  setText($('stat-barrier-timeouts'), fmtInt(m.barrierTimeouts));
  setText($('stat-snapshots'), fmtInt(m.snapshots));
  $('paused-badge').hidden = paused !== true;
  document.body.classList.toggle('is-paused', paused === true);

  const pause = $('pause');
  setText(pause, paused === true ? 'resume' : 'pause');
  pause.dataset.paused = String(paused === true);

  const tiles = Array.isArray(s.tiles) ? s.tiles.filter((t) => t && t.id != null) : [];
  tiles.sort((a, b) => a.id - b.id);
  renderMap(s.canvas, tiles, (s.input && s.input.contacts) || []);
  renderTiles(tiles);
  renderInput(s.input);
  renderJournal(s.journal);
  renderActions(s.actions);
}

// ---- Wall map ---------------------------------------------------------------
function canvasSize(canvas, tiles) {
  let w = canvas && isNum(canvas.width) && canvas.width > 0 ? canvas.width : 0;
  let h = canvas && isNum(canvas.height) && canvas.height > 0 ? canvas.height : 0;
  if (!w || !h) {  // unknown canvas: use the bounding box of the tiles
    for (const t of tiles) {
      const r = t.rect || [];
      w = Math.max(w, (r[0] || 0) + (r[2] || 0));
      h = Math.max(h, (r[1] || 0) + (r[3] || 0));
    }
  }
  return [w || 1920, h || 1080];
}

function renderMap(canvas, tiles, contacts) {
  const [w, h] = canvasSize(canvas, tiles);
  const key = JSON.stringify([w, h, tiles.map((t) => [t.id, t.rect])]);
  const group = $('map-tiles');
  if (key !== mapKey) {  // (re)build the tile shapes only when the layout changes
    mapKey = key;
    $('map').setAttribute('viewBox', `0 0 ${w} ${h}`);
    $('map-canvas').setAttribute('width', w);
    $('map-canvas').setAttribute('height', h);
    group.replaceChildren();
    mapTiles.clear();
    for (const t of tiles) {
      const [x = 0, y = 0, tw = 0, th = 0] = Array.isArray(t.rect) ? t.rect : [];
      const fs = Math.max(Math.min(tw, th) * 0.13, Math.max(w, h) * 0.015);
      const g = svg('g', { class: 'map-tile', 'data-map-tile': t.id, role: 'button', tabindex: 0 });
      const rect = svg('rect', { x, y, width: tw, height: th, 'stroke-width': Math.max(w, h) * 0.003 });
      const [cx, cy] = [x + tw / 2, y + th / 2];
      const label = svg('text', { x: cx, y: cy - fs * 0.2, 'font-size': fs, 'stroke-width': fs * 0.12 });
      const state = svg('text', { x: cx, y: cy + fs * 0.95, 'font-size': fs * 0.75, 'stroke-width': fs * 0.1 });
      label.textContent = `tile ${t.id}`;
      g.append(svg('title'), rect, label, state);
      group.append(g);
      mapTiles.set(t.id, { g, state, title: g.firstChild });
    }
  }
  for (const t of tiles) {
    const ref = mapTiles.get(t.id);
    if (!ref) continue;
    const st = t.state || 'unknown';
    const cls = `map-tile ${stateClass(st)}${t.id === selectedTile ? ' selected' : ''}`;
    if (ref.g.getAttribute('class') !== cls) ref.g.setAttribute('class', cls);
    ref.g.setAttribute('aria-label', `tile ${t.id}, ${st}`);
    setText(ref.state, `${STATE_SYMBOL[st] || '?'} ${st}`);
    setText(ref.title, `tile ${t.id}: ${st}`);
  }
  // Contacts: few and moving, simply redrawn every status.
  const r = Math.max(w, h) / 60;
  const dots = contacts.filter((c) => c && isNum(c.x) && isNum(c.y)).map((c) => {
    const src = isNum(c.source) ? Math.abs(Math.round(c.source)) % 8 : 0;
    return svg('circle', { class: `contact src-${src}`, cx: c.x, cy: c.y, r, 'stroke-width': r * 0.25 });
  });
  $('map-contacts').replaceChildren(...dots);
}

function selectTile(id) {
  selectedTile = id;
  for (const [tid, ref] of mapTiles) ref.g.classList.toggle('selected', tid === id);
  for (const [tid, card] of cards) card.el.classList.toggle('selected', tid === id);
  const card = cards.get(id);
  if (card) {
    card.el.scrollIntoView({ behavior: 'smooth', block: 'nearest' });
    card.el.focus({ preventScroll: true });
  }
}

// ---- Tile cards -------------------------------------------------------------
function makeCard(id) {
  const root = el('section', { class: 'tile', 'data-tile': id, 'data-state': 'unknown', tabindex: -1 });
  const badge = el('span', { class: 'state-badge' });
  root.append(el('header', { class: 'tile-head' }, el('h3', { text: `Tile ${id}` }), badge));

  const stats = el('dl', { class: 'kv tile-stats' });
  const f = {};
  for (const [key, label] of [['fps', 'fps'], ['renderMs', 'render'], ['barrierWaitMs', 'barrier wait'],
    ['resyncs', 'resyncs'], ['snapshots', 'snapshots'], ['bytesPerSecond', 'bandwidth'],
    ['presented', 'presented'], ['lastSeenMs', 'last seen']]) {
    f[key] = el('dd', { class: 'big' });
    stats.append(el('div', {}, el('dt', { text: label }), f[key]));
  }
  const calib = el('p', { class: 'calib' });
  const pattern = el('p', { class: 'pattern' });
  root.append(stats, calib, pattern);

  const patterns = el('div', { class: 'buttons', role: 'group', 'aria-label': `patterns for tile ${id}` });
  for (const [p, label] of PATTERNS) {
    patterns.append(el('button', { type: 'button', 'data-tile': id, 'data-pattern': p, 'aria-pressed': 'false', text: label }));
  }
  const tools = el('div', { class: 'buttons' },
    el('button', { type: 'button', 'data-thumbnail': id, text: 'thumbnail' }),
    el('button', { type: 'button', 'data-restart': id, class: 'danger', text: 'restart' }));
  const img = el('img', { class: 'thumb', alt: `thumbnail of tile ${id}` });
  const figure = el('figure', { class: 'thumb-wrap' }, img);
  figure.hidden = true;
  root.append(el('h4', { text: 'set-up pattern' }), patterns, tools, figure);
  return { el: root, badge, f, calib, pattern, patternButtons: patterns, img, figure };
}

function renderTiles(tiles) {
  const box = $('tiles');
  const seen = new Set();
  tiles.forEach((t, i) => {
    seen.add(t.id);
    let card = cards.get(t.id);
    if (!card) {
      card = makeCard(t.id);
      cards.set(t.id, card);
      if (t.id === selectedTile) card.el.classList.add('selected');
    }
    if (box.children[i] !== card.el) box.insertBefore(card.el, box.children[i] || null);
    updateCard(card, t);
  });
  for (const [id, card] of cards) {  // tiles that disappeared from the status
    if (seen.has(id)) continue;
    card.el.remove();
    cards.delete(id);
    if (thumbUrls.has(id)) { URL.revokeObjectURL(thumbUrls.get(id)); thumbUrls.delete(id); }
  }
  $('tiles-empty').hidden = tiles.length > 0;
}

function updateCard(card, t) {
  const st = t.state || 'unknown';
  if (card.el.dataset.state !== st) card.el.dataset.state = st;
  const cls = `tile ${stateClass(st)}${t.id === selectedTile ? ' selected' : ''}`;
  if (card.el.className !== cls) card.el.className = cls;
  setText(card.badge, `${STATE_SYMBOL[st] || '?'} ${st}`);
  const f = card.f;
  setText(f.fps, fmtNum(t.fps));
  setText(f.renderMs, fmtMs(t.renderMs));
  setText(f.barrierWaitMs, fmtMs(t.barrierWaitMs));
  setText(f.resyncs, fmtInt(t.resyncs));
  setText(f.snapshots, fmtInt(t.snapshots));
  setText(f.bytesPerSecond, isNum(t.bytesPerSecond) ? `${fmtBytes(t.bytesPerSecond)}/s` : '–');
  setText(f.presented, fmtInt(t.presented));
  const seen = t.lastSeenMs;
  setText(f.lastSeenMs, !isNum(seen) ? '–' : seen < 1000 ? `${Math.round(seen)} ms ago` : `${fmtDuration(seen / 1000)} ago`);

  const c = t.calibration || {};
  const loaded = c.loaded === true ? '✔ loaded' : c.loaded === false ? '✖ not loaded' : 'load state unknown';
  setText(card.calib, `calibration: ${c.source || 'unknown'} · ${loaded}${c.error ? ` · ${c.error}` : ''}`);
  card.calib.classList.toggle('bad', c.loaded === false || !!c.error);

  setText(card.pattern, t.pattern ? `▦ showing pattern: ${t.pattern}` : 'showing the canvas');
  card.pattern.classList.toggle('active', !!t.pattern);
  for (const b of card.patternButtons.children) {
    const on = t.pattern ? b.dataset.pattern === t.pattern : b.dataset.pattern === 'off';
    b.setAttribute('aria-pressed', String(on));
  }
}

// ---- Input, journal, actions ------------------------------------------------
function renderInput(input) {
  input = input || {};
  const contacts = Array.isArray(input.contacts) ? input.contacts.length : null;
  setText($('input-contacts'), contacts == null ? '–' : contacts);
  const lat = input.inputToPresentMs || {};
  setText($('latency-p50'), fmtMs(lat.p50));
  setText($('latency-p99'), fmtMs(lat.p99));
  setText($('latency-frames'), fmtInt(lat.frames));

  const sources = Array.isArray(input.sources) ? input.sources : [];
  const key = JSON.stringify(sources);
  if (key === sourcesKey) return;
  sourcesKey = key;
  const rows = sources.map((src) => {
    const running = src.running === true ? '✔ yes' : src.running === false ? '✖ no' : '–';
    return el('tr', { class: src.running === false ? 'bad' : '' },
      el('th', { scope: 'row', text: src.name ?? '–' }), el('td', { text: running }),
      el('td', { text: fmtInt(src.frames) }), el('td', { text: fmtInt(src.contacts) }),
      el('td', { text: fmtInt(src.failures), class: src.failures > 0 ? 'warn' : '' }));
  });
  $('input-sources').tBodies[0].replaceChildren(...rows);
  $('input-sources').hidden = rows.length === 0;
  $('input-empty').hidden = rows.length > 0;
}

function renderJournal(j) {
  $('journal-none').hidden = !!j;
  $('journal').hidden = !j;
  if (!j) return;
  setText($('journal-dir'), j.dir || '–');
  setText($('journal-age'), isNum(j.lastCheckpointAgeSeconds) ? `${fmtDuration(j.lastCheckpointAgeSeconds)} ago` : '–');
  setText($('journal-used'), fmtBytes(j.usedBytes));
  setText($('journal-free'), fmtBytes(j.freeBytes));
}

function renderActions(actions) {
  const list = Array.isArray(actions) ? actions.filter(Boolean) : [];
  const key = JSON.stringify(list);
  if (key === actionsKey) return;
  actionsKey = key;
  // The master appends, so reverse; then a stable sort on the ISO time keeps
  // newest first even if the order ever changes.
  const sorted = list.slice().reverse();
  if (sorted.every((a) => typeof a.time === 'string')) {
    sorted.sort((a, b) => (a.time < b.time ? 1 : a.time > b.time ? -1 : 0));
  }
  const items = sorted.map((a) => el('li', {},
    el('time', { datetime: a.time || '', text: fmtTime(a.time) }),
    el('strong', { text: a.action || '?' }),
    el('span', { class: 'detail', text: a.detail || '' }),
    el('span', { class: 'client muted', text: a.client ? `from ${a.client}` : '' })));
  $('actions').replaceChildren(...items);
  $('actions-empty').hidden = items.length > 0;
}

// ---- Log ------------------------------------------------------------------------
function handleLog(text, snapshot) {
  let lines;
  try { lines = JSON.parse(text).lines; } catch (_) { return; }
  if (!Array.isArray(lines)) return;
  const box = $('log');
  const list = $('log-list');
  const atBottom = box.scrollHeight - box.scrollTop - box.clientHeight < 40;
  if (snapshot) {  // first log event of a connection: replaces what we had
    list.replaceChildren();
    logSeq = -Infinity;
  }
  const frag = document.createDocumentFragment();
  for (const line of lines) {
    if (!line) continue;
    if (isNum(line.seq)) {
      if (line.seq <= logSeq) continue;
      logSeq = line.seq;
    }
    const level = LEVEL_SYMBOL[line.level] ? line.level : 'info';
    frag.append(el('li', { class: `log-line level-${level}`, 'data-seq': line.seq ?? '' },
      el('span', { class: 'log-time', text: line.time || '' }),
      el('span', { class: 'log-sym', 'aria-hidden': 'true', title: level, text: LEVEL_SYMBOL[level] }),
      el('span', { class: 'sr-only', text: `${level}:` }),
      el('span', { class: 'log-text', text: line.text ?? '' })));
  }
  list.append(frag);
  while (list.children.length > LOG_LIMIT) list.firstChild.remove();
  setText($('log-count'), `(${list.children.length})`);
  if (atBottom || snapshot) box.scrollTop = box.scrollHeight;
}

// ---- Controls ---------------------------------------------------------------
async function showThumbnail(id) {
  const tid = Number(id);
  try {
    const res = await apiFetch(`/api/tiles/${encodeURIComponent(id)}/thumbnail.jpg`);
    if (!res.ok) {
      const data = await readJson(res);
      toast(`thumbnail of tile ${id} failed: ${(data && data.error) || res.statusText} (HTTP ${res.status})`, false);
      return;
    }
    const blob = await res.blob();
    const card = cards.get(tid);
    if (!card) return;  // the tile vanished meanwhile
    const url = URL.createObjectURL(blob);
    const old = thumbUrls.get(tid);
    if (old) URL.revokeObjectURL(old);
    thumbUrls.set(tid, url);
    card.img.src = url;
    card.figure.hidden = false;
  } catch (e) {
    if (!(e instanceof AuthError)) toast(`thumbnail of tile ${id} failed: ${e.message || 'network error'}`, false);
  }
}

async function onButton(b) {
  const d = b.dataset;
  if (d.pattern !== undefined && d.tile !== undefined) {
    const where = d.tile === 'all' ? 'all tiles' : `tile ${d.tile}`;
    const label = `${d.pattern === 'off' ? 'pattern off' : PATTERN_LABEL[d.pattern] || d.pattern} on ${where}`;
    await control(label, `/api/tiles/${encodeURIComponent(d.tile)}/pattern`, { pattern: d.pattern });
  } else if (d.thumbnail !== undefined) {
    await showThumbnail(d.thumbnail);
  } else if (d.restart !== undefined) {
    if (!window.confirm(`Restart the render node of tile ${d.restart}?`)) return;
    await control(`restart tile ${d.restart}`, `/api/tiles/${encodeURIComponent(d.restart)}/restart`);
  } else if (b.id === 'pause') {
    const resume = d.paused === 'true';
    await control(resume ? 'resume' : 'pause', resume ? '/api/resume' : '/api/pause');
  } else if (b.id === 'reload-calibration') {
    await control('reload calibration', '/api/calibration/reload');
  } else if (b.id === 'checkpoint') {
    await control('checkpoint', '/api/checkpoint');
  } else if (b.id === 'save') {
    await control('save canvas', '/api/save', {}, (a) => (a.path ? `saved to ${a.path}` : 'ok'));
  } else if (b.id === 'clear') {
    const history = $('clear-history').checked;
    const note = history ? 'The history is kept in the saved document.' : 'The history is NOT kept in the saved document.';
    if (!window.confirm(`Clear the whole canvas?\n${note}`)) return;
    await control('clear canvas', '/api/clear', { confirm: true, history },
      (a) => (a.saved ? `cleared, previous canvas saved to ${a.saved}` : 'cleared'));
  }
}

// ---- Start-up ---------------------------------------------------------------
function start() {
  haveStatus = false;
  setView(true);
  startStream();
  fetchStatusOnce();
}

// Accept "#token=XYZ" once (the master logs such a URL), then drop the fragment.
function tokenFromFragment() {
  const t = new URLSearchParams(location.hash.slice(1)).get('token');
  if (t == null) return false;
  if (t) storeToken(t);
  history.replaceState(null, '', location.pathname + location.search);
  return !!t;
}

function init() {
  $('login').addEventListener('submit', (e) => {
    e.preventDefault();
    const t = new FormData(e.target).get('token');
    const value = typeof t === 'string' ? t.trim() : '';
    if (!value) { setText($('login-message'), 'The token must not be empty.'); return; }
    storeToken(value);
    start();
  });
  $('logout').addEventListener('click', () => {
    storeToken('');
    $('log-list').replaceChildren();
    showLogin('Token forgotten. Enter it again to operate the wall.');
  });
  // One delegated handler for every control button (cards are rebuilt freely).
  document.addEventListener('click', (e) => {
    const b = e.target.closest('button');
    if (!b || b.type === 'submit' || b.id === 'logout') return;
    busy(b, () => onButton(b));
  });
  // Tapping a tile on the map selects its card.
  const map = $('map');
  const pick = (e) => {
    const g = e.target.closest('[data-map-tile]');
    if (g) selectTile(Number(g.getAttribute('data-map-tile')));
  };
  map.addEventListener('click', pick);
  map.addEventListener('keydown', (e) => {
    if (e.key === 'Enter' || e.key === ' ') { e.preventDefault(); pick(e); }
  });
  window.addEventListener('pagehide', () => stopStream());
  // The token URL pasted into an already open tab only changes the fragment.
  window.addEventListener('hashchange', () => { if (tokenFromFragment()) start(); });

  tokenFromFragment();
  token = token || readToken();
  if (token) start();
  else showLogin();
}

init();
