#!/usr/bin/env node
// The status page in a real browser, against a real wall (tests/operator/README.md).
//
//   node browser_test.mjs --build BUILD_DIR --source SOURCE_DIR --out OUT_DIR
//
// Runs `npr-wall --headless` with the 2x2 example wall (its own ports), drives the operator
// page in Debian's Chromium through puppeteer-core and checks: the four tiles come up live,
// a killed render node leaves "live" within 3 s and comes back, the API refuses requests
// without the token, a tile's pattern button shows the pattern (on the status, on the card and
// in the node's own last frame, pixel for pixel against a reference render), a thumbnail
// loads, and the page fits a phone's width. Exit 0 when every check passes, 1 otherwise.
import { spawn } from 'node:child_process';
import { randomBytes } from 'node:crypto';
import fs from 'node:fs';
import net from 'node:net';
import path from 'node:path';
import { performance } from 'node:perf_hooks';
import { setTimeout as sleep } from 'node:timers/promises';

// ---- Fixed for this test (other tests use other ports) ---------------------------------------
const HOST = '127.0.0.1';
const OPERATOR_PORT = 18471;
const PUBLISH_PORT = 5641;
const CONTROL_PORT = 5642;
const ORIGIN = `http://${HOST}:${OPERATOR_PORT}`;
const CHROMIUM = '/usr/bin/chromium';
const TILE_COUNT = 4;
const KILLED_TILE = 2;
const LIVE_TIMEOUT_MS = 90_000;     // ASan nodes start slowly on 2 cores
const NOT_LIVE_LIMIT_MS = 3_000;    // a killed node must leave "live" within this
const STOP_TIMEOUT_MS = 60_000;

// ---- Output -----------------------------------------------------------------------------------
const started = performance.now();
const stamp = () => `[${((performance.now() - started) / 1000).toFixed(1).padStart(6)} s]`;
let aborting = false; // abort() runs: the steps stop, cleanup() undoes what was started
const step = (text) => {
  if (aborting) throw new Failure('aborted');
  console.log(`${stamp()} ${text}`);
};
const ok = (text) => console.log(`${stamp()}   ok: ${text}`);

class Failure extends Error {}
const fail = (text) => { throw new Failure(text); };
const check = (cond, text) => { if (!cond) fail(text); };

function usage(message) {
  console.error(`browser_test: ${message}\n` +
    'usage: node browser_test.mjs --build BUILD_DIR --source SOURCE_DIR --out OUT_DIR');
  process.exit(1);
}

function parseArgs(argv) {
  const o = {};
  for (let i = 0; i < argv.length; i++) {
    const key = argv[i];
    if (!['--build', '--source', '--out'].includes(key)) usage(`unknown argument ${key}`);
    if (i + 1 >= argv.length) usage(`${key} needs a value`);
    o[key.slice(2)] = path.resolve(argv[++i]);
  }
  for (const k of ['build', 'source', 'out']) if (!o[k]) usage(`--${k} is required`);
  return o;
}

const args = parseArgs(process.argv.slice(2));
const BUILD = args.build;
const SOURCE = args.source;
const OUT = args.out;
const WALL_EXE = path.join(BUILD, 'master', 'npr-wall');
const NODE_EXE = path.join(BUILD, 'render_node', 'npr-render-node');
const CONFIG = path.join(OUT, 'wall.json');
const TOKEN_FILE = path.join(OUT, 'operator.token');
const WALL_OUT = path.join(OUT, 'wall-out');
const WALL_LOG = path.join(OUT, 'wall.log');

const childEnv = { ...process.env };
if (!childEnv.ASAN_OPTIONS) childEnv.ASAN_OPTIONS = 'detect_leaks=0';

// ---- What cleanup must undo ---------------------------------------------------------------------
let browser = null;
let wall = null;        // { child, pid, exited: Promise, exit: {code, signal} | null, termAt }
let helper = null;      // a short-lived child (reference render, oiiotool), own process group

function groupAlive(pgid) {
  try { process.kill(-pgid, 0); return true; } catch (e) { return e.code === 'EPERM'; }
}
function killGroup(pgid, signal) {
  try { process.kill(-pgid, signal); } catch (_) { /* gone */ }
}

function tail(file, lines = 40) {
  try {
    const text = fs.readFileSync(file, 'utf8').trimEnd().split('\n');
    return text.slice(-lines).join('\n');
  } catch (_) { return '(no log)'; }
}

let cleaning = null;
function cleanup() {
  cleaning ??= (async () => {
    if (browser) {
      const b = browser;
      browser = null;
      await Promise.race([b.close().catch(() => {}), sleep(5000)]);
      const proc = b.process();
      if (proc && proc.exitCode === null && proc.signalCode === null) {
        try { process.kill(-proc.pid, 'SIGKILL'); } catch (_) { try { proc.kill('SIGKILL'); } catch (_) { /* */ } }
      }
    }
    if (helper && groupAlive(helper.pid)) killGroup(helper.pid, 'SIGKILL');
    if (wall) {
      if (!wall.exit) {
        console.log(`${stamp()} cleanup: SIGTERM to npr-wall (pid ${wall.pid})`);
        try { process.kill(wall.pid, 'SIGTERM'); } catch (_) { /* */ }
        await Promise.race([wall.exited, sleep(20_000)]);
      }
      if (groupAlive(wall.pid)) {
        console.log(`${stamp()} cleanup: SIGKILL to npr-wall's process group ${wall.pid}`);
        killGroup(wall.pid, 'SIGKILL');
        for (let i = 0; i < 50 && groupAlive(wall.pid); i++) await sleep(100);
      }
      if (!groupAlive(wall.pid)) wall.gone = true;
    }
  })();
  return cleaning;
}

// Last resort (synchronous): nothing of this run survives the test.
process.on('exit', () => {
  const proc = browser && browser.process();
  if (proc && proc.exitCode === null && proc.signalCode === null) {
    try { process.kill(-proc.pid, 'SIGKILL'); } catch (_) { try { proc.kill('SIGKILL'); } catch (_) { /* */ } }
  }
  if (wall && !wall.gone && groupAlive(wall.pid)) killGroup(wall.pid, 'SIGKILL');
  if (helper && groupAlive(helper.pid)) killGroup(helper.pid, 'SIGKILL');
});

async function abort(why) {
  if (aborting) return; // the first reason is the one reported
  aborting = true;
  console.error(`\nFAIL: ${why}`);
  if (wall) console.error(`---- last lines of ${WALL_LOG} ----\n${tail(WALL_LOG)}\n----`);
  await cleanup();
  process.exit(1);
}
for (const sig of ['SIGINT', 'SIGTERM', 'SIGHUP']) process.on(sig, () => abort(`interrupted (${sig})`));
process.on('uncaughtException', (e) => abort(`uncaught error: ${e && e.stack || e}`));
process.on('unhandledRejection', (e) => abort(`unhandled rejection: ${e && e.stack || e}`));

// ---- Helpers --------------------------------------------------------------------------------------
// Something listens on the port. (A connect, not a trial bind: the status page's server
// listens with SO_REUSEPORT, so its TIME_WAIT sockets from a previous run make a trial bind
// with SO_REUSEADDR fail although the wall can listen there again.)
function portTaken(port) {
  return new Promise((resolve) => {
    const s = net.connect({ host: HOST, port });
    s.setTimeout(2000);
    s.once('connect', () => { s.destroy(); resolve(true); });
    s.once('timeout', () => { s.destroy(); resolve(true); });
    s.once('error', () => resolve(false));
  });
}

// Poll fn() (async, returns a truthy value when done) every intervalMs until timeoutMs.
async function waitFor(what, fn, timeoutMs, intervalMs = 250, describe = null) {
  const until = performance.now() + timeoutMs;
  let last;
  for (;;) {
    if (aborting) throw new Failure('aborted');
    if (wall && wall.exit) fail(`npr-wall exited (${fmtExit(wall.exit)}) while waiting for ${what}`);
    try {
      last = await fn();
      if (last) return last;
    } catch (e) {
      if (e instanceof Failure) throw e;
      last = e;
    }
    if (performance.now() > until) {
      const seen = describe ? await describe().catch((e) => String(e)) : String(last);
      fail(`timed out after ${(timeoutMs / 1000).toFixed(0)} s waiting for ${what} (last seen: ${seen})`);
    }
    await sleep(intervalMs);
  }
}

const fmtExit = (e) => (e.signal ? `signal ${e.signal}` : `exit code ${e.code}`);

// Run a program to its end in its own process group; its output goes to logFile.
function run(exe, argv, logFile, timeoutMs) {
  return new Promise((resolve, reject) => {
    const fd = fs.openSync(logFile, 'w');
    const child = spawn(exe, argv, { detached: true, stdio: ['ignore', fd, fd], env: childEnv });
    fs.closeSync(fd);
    helper = child;
    const timer = setTimeout(() => {
      killGroup(child.pid, 'SIGKILL');
      reject(new Failure(`${path.basename(exe)} did not finish within ${timeoutMs / 1000} s (see ${logFile})`));
    }, timeoutMs);
    child.once('error', (e) => { clearTimeout(timer); reject(new Failure(`cannot run ${exe}: ${e.message}`)); });
    child.once('exit', (code, signal) => { clearTimeout(timer); helper = null; resolve({ code, signal }); });
  });
}

const auth = (token) => ({ Authorization: `Bearer ${token}` });

async function status(token) {
  const res = await fetch(`${ORIGIN}/api/status`, { headers: auth(token) });
  check(res.status === 200, `GET /api/status with the token answered HTTP ${res.status}`);
  return res.json();
}
const tileOf = (s, id) => (Array.isArray(s.tiles) ? s.tiles.find((t) => t.id === id) : undefined);

// /proc: the pids below `root` (children, grandchildren, ...).
function descendants(root) {
  const parent = new Map();
  for (const name of fs.readdirSync('/proc')) {
    if (!/^\d+$/.test(name)) continue;
    let stat;
    try { stat = fs.readFileSync(`/proc/${name}/stat`, 'utf8'); } catch (_) { continue; }
    // "pid (comm) state ppid ...": comm may hold spaces and parentheses.
    const rest = stat.slice(stat.lastIndexOf(')') + 2).split(' ');
    parent.set(Number(name), Number(rest[1]));
  }
  const out = [];
  const todo = [root];
  while (todo.length) {
    const p = todo.pop();
    for (const [pid, ppid] of parent) if (ppid === p) { out.push(pid); todo.push(pid); }
  }
  return out;
}

function cmdline(pid) {
  try { return fs.readFileSync(`/proc/${pid}/cmdline`, 'utf8').split('\0').filter((a) => a !== ''); } catch (_) { return []; }
}

function nodeOfTile(tile) {
  for (const pid of descendants(wall.pid)) {
    const argv = cmdline(pid);
    if (!argv.length || path.basename(argv[0]) !== 'npr-render-node') continue;
    const i = argv.indexOf('--tile');
    if (i >= 0 && argv[i + 1] === String(tile)) return pid;
  }
  return 0;
}

// ---- The page -------------------------------------------------------------------------------------
const cardStates = (page) => page.evaluate(() =>
  [...document.querySelectorAll('section.tile')].map((s) => `${s.dataset.tile}:${s.dataset.state}`).join(' '));

async function pageSummary(page) {
  const [cards, conn] = await Promise.all([
    cardStates(page),
    page.evaluate(() => {
      const c = document.getElementById('conn');
      const login = document.getElementById('login-view');
      return `conn "${c ? c.textContent : '?'}"${login && !login.hidden ? ', the sign-in form is shown' : ''}`;
    }),
  ]);
  return `cards [${cards || 'none'}], ${conn}`;
}

async function waitAllLive(page, why) {
  await waitFor(`${TILE_COUNT} live tile cards (${why})`, () => page.evaluate((n) =>
    document.querySelectorAll('section.tile').length === n &&
    document.querySelectorAll('section.tile[data-state="live"]').length === n, TILE_COUNT),
  LIVE_TIMEOUT_MS, 250, () => pageSummary(page));
}

const tileState = (page, id) => page.evaluate((t) => {
  const s = document.querySelector(`section.tile[data-tile="${t}"]`);
  return s ? s.dataset.state : '(no card)';
}, id);

// A reload restores the scroll position and a click scrolls to its button: a full-page
// screenshot starts at the top, so the sticky header must be there too.
async function toTop(page) {
  await page.evaluate(() => new Promise((resolve) => {
    window.scrollTo({ top: 0, left: 0, behavior: 'instant' });
    requestAnimationFrame(() => requestAnimationFrame(resolve));
  }));
}

async function showThumbnail(page, id) {
  await page.click(`button[data-thumbnail="${id}"]`);
  return waitFor(`the thumbnail of tile ${id} to load`, () => page.evaluate((t) => {
    const img = document.querySelector(`section.tile[data-tile="${t}"] img.thumb`);
    return img && img.complete && img.naturalWidth > 0 ? `${img.naturalWidth}x${img.naturalHeight}` : false;
  }, id), 20_000, 250, () => page.evaluate(() => document.getElementById('toast').textContent || 'no toast'));
}

// ---- The test ---------------------------------------------------------------------------------------
async function main() {
  // Set-up: a fresh OUT_DIR with the config and the token.
  for (const [what, exe] of [['npr-wall', WALL_EXE], ['npr-render-node', NODE_EXE], ['chromium', CHROMIUM]]) {
    try { fs.accessSync(exe, fs.constants.X_OK); } catch (_) { fail(`${what} is not at ${exe} (or not executable)`); }
  }
  for (const keep of ['/', SOURCE, BUILD]) {
    check(OUT !== keep && !(keep + path.sep).startsWith(OUT + path.sep),
      `--out ${OUT} would remove ${keep}: give a folder of its own`);
  }
  step(`fresh output folder ${OUT}`);
  fs.rmSync(OUT, { recursive: true, force: true });
  fs.mkdirSync(OUT, { recursive: true });

  const token = randomBytes(16).toString('hex');
  fs.writeFileSync(TOKEN_FILE, `${token}\n`, { mode: 0o600 });
  fs.chmodSync(TOKEN_FILE, 0o600);

  const exampleFile = path.join(SOURCE, 'configs', 'small-2x2.json');
  const config = JSON.parse(fs.readFileSync(exampleFile, 'utf8'));
  check(config.wall && config.wall.master && Array.isArray(config.wall.tiles) &&
        config.wall.tiles.length === TILE_COUNT, `${exampleFile} is not the ${TILE_COUNT}-tile wall expected`);
  // Relative paths resolve against the config's folder, which is now OUT_DIR: make them
  // absolute (against the example's folder); the saved document stays in OUT_DIR.
  for (const key of ['sourceImage', 'backgroundImage']) {
    if (typeof config[key] === 'string' && config[key] && !path.isAbsolute(config[key])) {
      config[key] = path.resolve(path.dirname(exampleFile), config[key]);
    }
  }
  if ('documentDir' in config) config.documentDir = path.join(OUT, 'wall-document');
  check(config.strokeTextures === undefined, `${exampleFile} has strokeTextures: this test does not rewrite their paths`);
  config.wall.master.publishPort = PUBLISH_PORT;
  config.wall.master.controlPort = CONTROL_PORT;
  config.wall.operator = { listen: `${HOST}:${OPERATOR_PORT}`, tokenFile: TOKEN_FILE };
  fs.writeFileSync(CONFIG, `${JSON.stringify(config, null, 2)}\n`);
  ok(`wrote ${CONFIG} (ports ${PUBLISH_PORT}/${CONTROL_PORT}, status page ${HOST}:${OPERATOR_PORT}) and the token file`);

  for (const port of [OPERATOR_PORT, PUBLISH_PORT, CONTROL_PORT]) {
    check(!(await portTaken(port)), `something listens on ${HOST}:${port} already (another run of this test?)`);
  }

  // The wall.
  const wallArgs = ['--config', CONFIG, '--headless', '--out', WALL_OUT, '--log-level', 'info'];
  step(`start ${WALL_EXE} ${wallArgs.join(' ')} (log: ${WALL_LOG})`);
  {
    const fd = fs.openSync(WALL_LOG, 'w');
    const child = spawn(WALL_EXE, wallArgs, { detached: true, stdio: ['ignore', fd, fd], env: childEnv });
    fs.closeSync(fd);
    const w = { child, pid: child.pid, exit: null, gone: false };
    w.exited = new Promise((resolve) => {
      child.once('exit', (code, signal) => { w.exit = { code, signal }; resolve(w.exit); });
      child.once('error', (e) => { w.exit = { code: null, signal: null, error: e }; resolve(w.exit); });
    });
    wall = w;
    await sleep(50);
    if (w.exit && w.exit.error) fail(`cannot start ${WALL_EXE}: ${w.exit.error.message}`);
    ok(`npr-wall runs, pid ${w.pid} (its own process group)`);
  }

  step(`wait for the status page at ${ORIGIN}/`);
  await waitFor('the status page to answer', async () => {
    const res = await fetch(`${ORIGIN}/`);
    return res.status === 200;
  }, LIVE_TIMEOUT_MS, 250);
  ok('the status page answers');

  // The browser.
  step(`launch ${CHROMIUM} (puppeteer-core, headless)`);
  let puppeteer;
  try {
    ({ default: puppeteer } = await import('puppeteer-core'));
  } catch (e) {
    fail(`cannot load puppeteer-core (${e.message}): run \`npm ci\` in ${path.dirname(new URL(import.meta.url).pathname)}`);
  }
  browser = await puppeteer.launch({
    executablePath: CHROMIUM,
    headless: 'new',
    args: ['--no-sandbox', '--disable-gpu', '--disable-dev-shm-usage'],
    handleSIGINT: false, handleSIGTERM: false, handleSIGHUP: false, // cleanup() closes it
    protocolTimeout: 60_000,
  });
  if (aborting) { // cleanup() ran while the browser started: it did not see it
    const b = browser;
    browser = null;
    if (b) await Promise.race([b.close().catch(() => {}), sleep(5000)]);
    fail('aborted');
  }
  ok(`${await browser.version()}`);
  const page = await browser.newPage();
  const pageErrors = [];
  page.on('pageerror', (e) => { pageErrors.push(String(e)); console.log(`${stamp()}   page error: ${e}`); });
  let quiet = false; // once the wall stops, the page's failed reconnects are expected
  let expect401 = false;
  page.on('console', (m) => {
    if (!quiet && ['error', 'warn', 'warning'].includes(m.type())) {
      const where = m.location() && m.location().url ? ` (${m.location().url})` : '';
      console.log(`${stamp()}   page console ${m.type()}: ${m.text()}${where}`);
    }
  });
  page.on('response', (r) => {
    if (r.status() < 400 || quiet) return;
    const text = `HTTP ${r.status()} for ${r.request().method()} ${r.url()}`;
    // The 401 of the in-page request without the token is what the security step asks for.
    if (!(r.status() === 401 && expect401)) pageErrors.push(text);
    console.log(`${stamp()}   page request: ${text}`);
  });
  await page.setViewport({ width: 1280, height: 900, deviceScaleFactor: 1 });

  step(`open ${ORIGIN}/#token=… and wait (up to ${LIVE_TIMEOUT_MS / 1000} s) for ${TILE_COUNT} live tiles`);
  await page.goto(`${ORIGIN}/#token=${token}`, { waitUntil: 'load' });
  await waitFor('the token fragment to be dropped from the address', async () =>
    !(await page.evaluate(() => location.hash)), 5000, 100);
  const stored = await page.evaluate(() => localStorage.getItem('npr-operator-token'));
  check(stored === token, 'the page did not keep the token from the #token= fragment in localStorage');
  ok('the page took the token and dropped the fragment');
  await waitAllLive(page, 'start');
  ok(`the page shows ${TILE_COUNT} live tiles`);

  // A render node dies.
  step(`kill -9 the render node of tile ${KILLED_TILE}`);
  const victim = nodeOfTile(KILLED_TILE);
  check(victim > 0, `no npr-render-node --tile ${KILLED_TILE} below npr-wall (pid ${wall.pid}) in /proc`);
  process.kill(victim, 'SIGKILL');
  const killedAt = performance.now();
  let leftLive = null;
  while (performance.now() - killedAt <= NOT_LIVE_LIMIT_MS + 100) {
    const st = await tileState(page, KILLED_TILE);
    if (st !== 'live') { leftLive = { state: st, ms: performance.now() - killedAt }; break; }
    await sleep(100);
  }
  check(leftLive && leftLive.ms <= NOT_LIVE_LIMIT_MS,
    `tile ${KILLED_TILE}'s card still said "live" ${NOT_LIVE_LIMIT_MS} ms after its node (pid ${victim}) was killed`);
  const notLiveMs = Math.round(leftLive.ms);
  ok(`killed pid ${victim}; the card left "live" after ${notLiveMs} ms (it shows "${leftLive.state}")`);
  step(`wait (up to ${LIVE_TIMEOUT_MS / 1000} s) for tile ${KILLED_TILE} to be live again (npr-wall restarts the node)`);
  const backAt = performance.now();
  await waitFor(`tile ${KILLED_TILE} live again`, async () =>
    (await tileState(page, KILLED_TILE)) === 'live', LIVE_TIMEOUT_MS, 250, () => pageSummary(page));
  const restarted = nodeOfTile(KILLED_TILE);
  check(restarted > 0 && restarted !== victim, `tile ${KILLED_TILE} is live but no new render node runs for it`);
  ok(`tile ${KILLED_TILE} is live again after ${((performance.now() - backAt) / 1000).toFixed(1)} s (new node pid ${restarted})`);

  // Without the token nothing is done.
  step('requests without the token (from the page\'s origin) are refused');
  const noToken = async (what, url, headers, body) => {
    const res = await fetch(`${ORIGIN}${url}`, {
      method: 'POST', body: JSON.stringify(body),
      headers: { 'Content-Type': 'application/json', Origin: ORIGIN, Referer: `${ORIGIN}/`, ...headers },
    });
    await res.arrayBuffer();
    check(res.status === 401, `POST ${url} ${what} answered HTTP ${res.status}, not 401`);
    ok(`POST ${url} ${what}: 401`);
  };
  await noToken('without Authorization', '/api/pause', {}, {});
  await noToken('with "Authorization: Bearer wrong"', '/api/pause', { Authorization: 'Bearer wrong' }, {});
  expect401 = true;
  const inPage = await page.evaluate(async () => {
    const res = await fetch('/api/pause', { method: 'POST', headers: { 'Content-Type': 'application/json' }, body: '{}' });
    return res.status;
  });
  expect401 = false;
  check(inPage === 401, `POST /api/pause from a script in the page without the token answered HTTP ${inPage}, not 401`);
  ok('POST /api/pause from a script in the page, without the token: 401');
  await noToken('without Authorization', '/api/tiles/1/pattern', {}, { pattern: 'white' });
  await sleep(1500); // a pattern would reach the status within a status period
  const after = await status(token);
  check(after.paused === false, `after the refused requests /api/status says paused: ${JSON.stringify(after.paused)}`);
  const t1 = tileOf(after, 1);
  check(t1 && t1.pattern === null, `after the refused request tile 1's pattern is ${JSON.stringify(t1 && t1.pattern)}, not null`);
  ok('the wall is unchanged: paused false, tile 1 shows no pattern');

  // A pattern from the page.
  step(`press the page's "grid" button of tile ${KILLED_TILE}`);
  await page.click(`button[data-tile="${KILLED_TILE}"][data-pattern="grid"]`);
  let apiPattern;
  await waitFor(`/api/status to show tile ${KILLED_TILE} pattern "grid"`, async () => {
    apiPattern = (tileOf(await status(token), KILLED_TILE) || {}).pattern;
    return apiPattern === 'grid';
  }, 15_000, 250, async () => `pattern ${JSON.stringify(apiPattern)}, toast "${await page.evaluate(() => document.getElementById('toast').textContent)}"`);
  ok(`/api/status: tile ${KILLED_TILE} pattern "grid"`);
  const cardPattern = (t) => page.evaluate((id) => {
    const p = document.querySelector(`section.tile[data-tile="${id}"] .pattern`);
    return p ? p.textContent : '(no .pattern)';
  }, t);
  await waitFor(`tile ${KILLED_TILE}'s card to mention grid`, async () => /grid/.test(await cardPattern(KILLED_TILE)),
    10_000, 250, () => cardPattern(KILLED_TILE));
  ok(`the card says "${await cardPattern(KILLED_TILE)}"`);
  step(`show tile ${KILLED_TILE}'s thumbnail`);
  ok(`the thumbnail loaded (${await showThumbnail(page, KILLED_TILE)})`);

  // A phone.
  step('phone width: 390x844 @2x, touch; reload');
  await page.setViewport({ width: 390, height: 844, deviceScaleFactor: 2, isMobile: true, hasTouch: true });
  await page.reload({ waitUntil: 'load' });
  await waitAllLive(page, 'phone');
  const fit = await page.evaluate(() => ({
    scrollWidth: document.documentElement.scrollWidth,
    innerWidth: window.innerWidth,
    cards: [...document.querySelectorAll('section.tile')].map((s) => {
      const r = s.getBoundingClientRect();
      return { tile: s.dataset.tile, left: r.left, right: r.right };
    }),
  }));
  check(fit.scrollWidth <= 390, `at 390 px the page is ${fit.scrollWidth} px wide (scrolls sideways)`);
  for (const c of fit.cards) {
    check(c.left >= -0.5 && c.right <= 390.5,
      `at 390 px tile ${c.tile}'s card spans x ${c.left.toFixed(1)}..${c.right.toFixed(1)}, outside the viewport`);
  }
  ok(`scrollWidth ${fit.scrollWidth} <= 390, every card within 0..390 (window.innerWidth ${fit.innerWidth})`);
  await toTop(page);
  await page.screenshot({ path: path.join(OUT, 'operator-390.png'), fullPage: true });
  ok(`screenshot ${path.join(OUT, 'operator-390.png')}`);

  // The docs' screenshot: desktop, all live, tile 2 on grid, its thumbnail shown.
  step('desktop 1280x900: the screenshot for the docs');
  await page.setViewport({ width: 1280, height: 900, deviceScaleFactor: 1, isMobile: false, hasTouch: false });
  await page.reload({ waitUntil: 'load' });
  await waitAllLive(page, 'desktop');
  await waitFor(`tile ${KILLED_TILE}'s card to mention grid`, async () => /grid/.test(await cardPattern(KILLED_TILE)),
    10_000, 250, () => cardPattern(KILLED_TILE));
  await showThumbnail(page, KILLED_TILE);
  await waitAllLive(page, 'desktop, before the screenshot');
  await toTop(page);
  await page.screenshot({ path: path.join(OUT, 'operator.png'), fullPage: true });
  ok(`screenshot ${path.join(OUT, 'operator.png')}`);

  // Stop the wall: SIGTERM to npr-wall only, which forwards it.
  step(`SIGTERM to npr-wall (pid ${wall.pid}); wait up to ${STOP_TIMEOUT_MS / 1000} s`);
  const termAt = performance.now();
  quiet = true;
  process.kill(wall.pid, 'SIGTERM');
  const exit = await Promise.race([wall.exited, sleep(STOP_TIMEOUT_MS).then(() => null)]);
  check(exit, `npr-wall did not exit within ${STOP_TIMEOUT_MS / 1000} s of SIGTERM`);
  check(exit.code === 0, `npr-wall ended with ${fmtExit(exit)}, not exit code 0`);
  ok(`npr-wall exited 0 after ${((performance.now() - termAt) / 1000).toFixed(1)} s`);
  for (let i = 0; i < 50 && groupAlive(wall.pid); i++) await sleep(100);
  check(!groupAlive(wall.pid), `processes of npr-wall's group ${wall.pid} are still running after it exited`);
  wall.gone = true;
  await cleanup(); // the browser, now that the wall is gone

  // The node's own output: tile 2's last presented frame is the grid.
  step(`check ${WALL_OUT}`);
  for (let t = 0; t < TILE_COUNT; t++) {
    check(fs.existsSync(path.join(WALL_OUT, `tile-${t}.png`)), `${WALL_OUT}/tile-${t}.png was not written`);
  }
  check(fs.existsSync(path.join(WALL_OUT, 'wall.png')), `${WALL_OUT}/wall.png was not written`);
  const metaFile = path.join(WALL_OUT, `tile-${KILLED_TILE}.json`);
  let meta;
  try { meta = JSON.parse(fs.readFileSync(metaFile, 'utf8')); } catch (e) { fail(`cannot read ${metaFile}: ${e.message}`); }
  check(meta.pattern === 'grid', `${metaFile} says "pattern": ${JSON.stringify(meta.pattern)}, not "grid"`);
  ok(`tile-0..3.png and wall.png written; tile-${KILLED_TILE}.json says "pattern": "grid"`);

  const ref = path.join(OUT, `ref-grid-${KILLED_TILE}.png`);
  const refArgs = ['--config', CONFIG, '--tile', String(KILLED_TILE), '--pattern', 'grid', '--headless', '--last-frame', ref];
  step(`reference: ${NODE_EXE} ${refArgs.join(' ')}`);
  const refLog = path.join(OUT, `ref-grid-${KILLED_TILE}.log`);
  const refExit = await run(NODE_EXE, refArgs, refLog, 180_000);
  check(refExit.code === 0 && fs.existsSync(ref),
    `the reference render ended with ${fmtExit(refExit)}${fs.existsSync(ref) ? '' : ' and wrote no image'}:\n${tail(refLog, 20)}`);
  ok(`wrote ${ref}`);

  const shown = path.join(WALL_OUT, `tile-${KILLED_TILE}.png`);
  const diffArgs = ['--fail', '0', '--failpercent', '0', '--hardfail', '0', shown, ref, '--diff'];
  step(`compare: oiiotool ${diffArgs.join(' ')}`);
  const diffLog = path.join(OUT, `diff-tile-${KILLED_TILE}.txt`);
  const diffExit = await run('oiiotool', diffArgs, diffLog, 60_000);
  check(diffExit.code === 0,
    `tile ${KILLED_TILE}'s presented frame differs from the grid reference (oiiotool ${fmtExit(diffExit)}):\n${tail(diffLog, 20)}`);
  ok(`tile-${KILLED_TILE}.png is the grid reference pixel for pixel`);

  if (pageErrors.length) console.log(`${stamp()} note (not a failure): ${pageErrors.join('; ')}`);
  console.log(`\nPASS: all checks (kill -> not live ${notLiveMs} ms; ${((performance.now() - started) / 1000).toFixed(0)} s in all)`);
}

try {
  await main();
  await cleanup();
  process.exit(0);
} catch (e) {
  if (aborting) await cleanup(); // abort() is under way and exits
  else await abort(e instanceof Failure ? e.message : (e && e.stack) || String(e));
}
