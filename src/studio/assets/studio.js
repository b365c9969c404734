// lrc studio: the page. Vanilla JavaScript, no build step. The page holds
// the demonstration being made and sends it whole to the server, which
// checks it with lrc's own checker; nothing here decides legality.
"use strict";

const CELL = 32;
const DIRS = { N: [0, 1], NE: [1, 1], E: [1, 0], SE: [1, -1], S: [0, -1], SW: [-1, -1], W: [-1, 0], NW: [-1, 1] };
const SVGNS = "http://www.w3.org/2000/svg";

const S = {
  start: { floor: true, modules: [], obstacles: [] },
  steps: [],      // done: {move:[x,y],dir} | {decide:[x,y],label} | {check:true}
  future: [],     // undone, or the rest of an opened demonstration
  selected: null, // [x, y] of the selected module
  legal: [],      // the selected module's moves from /api/moves
  gait: null,     // the episode from /api/play
  gaitK: 0,       // moves shown
  timer: null,
};

const $ = (id) => document.getElementById(id);
const key = (p) => p[0] + "," + p[1];

// Requests in flight (the browser tests wait for none).
let pending = 0;
window.studioIdle = () => pending === 0;

async function api(path, body) {
  pending++;
  try { return await request(path, body); } finally { pending--; }
}

async function request(path, body) {
  const init = body === undefined ? {} : { method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(body) };
  const r = await fetch(path, init);
  let data = {};
  try { data = await r.json(); } catch (e) { data = { error: "the server's answer is not JSON" }; }
  return { status: r.status, data };
}

function say(id, text, kind) {
  const el = $(id);
  el.textContent = text;
  el.className = "message" + (kind ? " " + kind : "");
}

// ---- worlds ----------------------------------------------------------

function copyWorld(w) {
  return { floor: w.floor, modules: w.modules.map((p) => p.slice()), obstacles: w.obstacles.map((p) => p.slice()), goal: w.goal };
}

function goalOf() {
  const g = parseInt($("goal").value, 10);
  return Number.isFinite(g) && g >= 1 ? g : undefined;
}

function startWorld() {
  const w = copyWorld(S.start);
  w.floor = $("floor").checked;
  const g = goalOf();
  if (g === undefined) delete w.goal; else w.goal = g;
  return w;
}

// The world after the done steps (moves the server has accepted).
function currentWorld() {
  const w = copyWorld(S.start);
  for (const s of S.steps) {
    if (!s.move) continue;
    const i = w.modules.findIndex((p) => p[0] === s.move[0] && p[1] === s.move[1]);
    const d = DIRS[s.dir];
    if (i >= 0) w.modules[i] = [s.move[0] + d[0], s.move[1] + d[1]];
  }
  return w;
}

// Letters as the saved file will have them: modules lettered in the order
// they first act.
function letters() {
  const at = new Map(S.start.modules.map((p) => [key(p), key(p)])); // now -> id
  const letter = new Map(); // id -> letter
  for (const s of S.steps) {
    const p = s.move || s.decide;
    if (!p) continue;
    const id = at.get(key(p));
    if (id === undefined) continue;
    if (!letter.has(id)) letter.set(id, String.fromCharCode(65 + letter.size));
    if (s.move) {
      const d = DIRS[s.dir];
      at.delete(key(p));
      at.set(key([p[0] + d[0], p[1] + d[1]]), id);
    }
  }
  const out = new Map();
  for (const [now, id] of at) if (letter.has(id)) out.set(now, letter.get(id));
  return out;
}

function demoJson(steps) {
  return {
    name: $("demo-name").value.trim(),
    start: startWorld(),
    steps: steps,
    cycle: $("cycle").checked,
  };
}

// ---- drawing -----------------------------------------------------------

function bounds(worlds, floor) {
  let x0 = 0, x1 = 11, y0 = floor ? 0 : 0, y1 = 6;
  for (const w of worlds) {
    for (const p of w.modules.concat(w.obstacles)) {
      x0 = Math.min(x0, p[0] - 2); x1 = Math.max(x1, p[0] + 3);
      if (!floor) y0 = Math.min(y0, p[1] - 2);
      y1 = Math.max(y1, p[1] + 3);
    }
  }
  return { x0, x1, y0: floor ? -1 : y0, y1 };
}

function rect(svg, b, p, cls, extra) {
  const r = document.createElementNS(SVGNS, "rect");
  r.setAttribute("x", (p[0] - b.x0) * CELL + 1);
  r.setAttribute("y", (b.y1 - p[1]) * CELL + 1);
  r.setAttribute("width", CELL - 2);
  r.setAttribute("height", CELL - 2);
  r.setAttribute("class", cls);
  r.dataset.x = p[0];
  r.dataset.y = p[1];
  for (const k in extra || {}) r.dataset[k] = extra[k];
  svg.appendChild(r);
  return r;
}

function drawWorld(svg, w, opts) {
  const b = opts.bounds;
  svg.innerHTML = "";
  svg.setAttribute("width", (b.x1 - b.x0 + 1) * CELL);
  svg.setAttribute("height", (b.y1 - b.y0 + 1) * CELL);
  for (let y = b.y1; y >= b.y0; y--) {
    for (let x = b.x0; x <= b.x1; x++) {
      rect(svg, b, [x, y], w.floor && y < 0 ? "floor" : "cell");
    }
  }
  for (const p of w.obstacles) rect(svg, b, p, "obstacle");
  const names = opts.letters || new Map();
  for (const p of w.modules) {
    let cls = "module";
    if (opts.selected && key(opts.selected) === key(p)) cls += " selected";
    if (opts.mover && key(opts.mover) === key(p)) cls += " mover";
    rect(svg, b, p, cls);
    const name = names.get(key(p));
    if (name) {
      const t = document.createElementNS(SVGNS, "text");
      t.setAttribute("x", (p[0] - b.x0) * CELL + 11);
      t.setAttribute("y", (b.y1 - p[1]) * CELL + 21);
      t.setAttribute("class", "letter");
      t.textContent = name;
      svg.appendChild(t);
    }
  }
  for (const m of opts.targets || []) rect(svg, b, m.to, "target", { dir: m.dir });
  if (opts.goal) {
    const l = document.createElementNS(SVGNS, "line");
    const gx = (opts.goal - b.x0 + 0.5) * CELL;
    l.setAttribute("x1", gx); l.setAttribute("x2", gx);
    l.setAttribute("y1", 0); l.setAttribute("y2", (b.y1 - b.y0 + 1) * CELL);
    l.setAttribute("class", "goal");
    svg.appendChild(l);
  }
}

// The goal line: the start's centre of mass plus the goal distance.
function goalLine(w) {
  if (!w.modules.length) return null;
  const com = w.modules.reduce((s, p) => s + p[0], 0) / w.modules.length;
  return com + (goalOf() || 5);
}

function render() {
  const w = currentWorld();
  const start = startWorld();
  drawWorld($("board"), w, {
    bounds: bounds([start, w], start.floor),
    selected: S.selected,
    targets: S.legal.filter((m) => m.legal),
    letters: letters(),
    goal: goalLine(start),
  });
  const moves = S.steps.filter((s) => s.move).length;
  const count = (n, what) => `${n} ${what}${n === 1 ? "" : "s"}`;
  $("status").textContent = `${count(w.modules.length, "module")} · ${count(moves, "move")} · ${count(S.steps.length, "step")} done · ${S.future.length} to redo`;
}

// ---- demonstrating -------------------------------------------------------

async function refreshText() {
  if (!S.start.modules.length) {
    $("demo-text").textContent = "";
    return;
  }
  const r = await api("/api/demo", { demo: demoJson(S.steps) });
  if (r.status !== 200) { say("message", r.data.error, "error"); return; }
  $("demo-text").textContent = r.data.text;
  $("demo-report").textContent = r.data.ok ? r.data.report : r.data.rendered || r.data.error;
  if (!r.data.ok) say("message", r.data.error, "error");
}

async function select(p) {
  S.selected = p;
  S.legal = [];
  if (p) {
    const r = await api("/api/moves", { world: currentWorld(), at: p });
    if (r.status === 200) S.legal = r.data.moves;
  }
  render();
}

// One step, kept only when lrc's checker accepts the demonstration with it.
async function tryStep(step) {
  const r = await api("/api/demo", { demo: demoJson(S.steps.concat([step])) });
  if (r.status !== 200) { say("message", r.data.error, "error"); return false; }
  if (!r.data.ok) { say("message", r.data.error, "error"); return false; }
  S.steps.push(step);
  S.future = [];
  $("demo-text").textContent = r.data.text;
  $("demo-report").textContent = r.data.report;
  say("message", step.move ? `moved ${step.dir}` : "checkpoint", "ok");
  return true;
}

function hasModule(w, p) { return w.modules.some((q) => key(q) === key(p)); }

async function boardClick(ev) {
  const t = ev.target;
  if (!t.dataset || t.dataset.x === undefined) return;
  const p = [parseInt(t.dataset.x, 10), parseInt(t.dataset.y, 10)];
  const mode = document.querySelector("input[name=mode]:checked").value;
  if (mode !== "demonstrate") return editStart(mode, p);
  const w = currentWorld();
  if (S.selected) {
    const dx = p[0] - S.selected[0], dy = p[1] - S.selected[1];
    const dir = Object.keys(DIRS).find((d) => DIRS[d][0] === dx && DIRS[d][1] === dy);
    if (dir && !hasModule(w, p)) {
      const ok = await tryStep({ move: S.selected.slice(), dir });
      await select(ok ? p : S.selected);
      return;
    }
  }
  // A module is selected (it stays selected after it moves); an empty
  // cell that is no neighbour of the selection clears it.
  await select(hasModule(w, p) ? p : null);
}

async function editStart(mode, p) {
  if (S.steps.length || S.future.length) {
    if (!confirm("Editing the start world drops the steps made. Go on?")) return;
    S.steps = []; S.future = [];
  }
  const floor = $("floor").checked;
  const k = key(p);
  S.start.modules = S.start.modules.filter((q) => key(q) !== k);
  S.start.obstacles = S.start.obstacles.filter((q) => key(q) !== k);
  if (floor && p[1] < 0) { render(); return; }
  if (mode === "module") S.start.modules.push(p);
  if (mode === "obstacle") S.start.obstacles.push(p);
  S.selected = null; S.legal = [];
  render();
  await refreshText();
}

async function undo() {
  if (!S.steps.length) return;
  S.future.unshift(S.steps.pop());
  await select(null);
  await refreshText();
  say("message", "undone", "ok");
}

// Redo keeps the rest of the redo list (tryStep empties it for new steps).
async function redoKeeping() {
  const rest = S.future.slice(1);
  if (!S.future.length) return;
  const ok = await tryStep(S.future[0]);
  S.future = ok ? rest : S.future;
  await select(null);
}

async function checkpoint() {
  if (S.steps.length && S.steps[S.steps.length - 1].check) return;
  await tryStep({ check: true });
  render();
}

async function backToCheckpoint() {
  if (!S.steps.length) return;
  do { S.future.unshift(S.steps.pop()); } while (S.steps.length && !S.steps[S.steps.length - 1].check);
  await select(null);
  await refreshText();
  say("message", "back at the last checkpoint", "ok");
}

// Saves through `api` (the endpoint), asking before an overwrite.
async function saveAs(endpoint, body) {
  let r = await api(endpoint, body);
  if (r.status === 409 && confirm(r.data.error)) {
    body.overwrite = true;
    r = await api(endpoint, body);
  }
  if (r.status === 200) say("message", "saved " + r.data.saved, "ok");
  else say("message", r.data.error, "error");
}

function save() {
  return saveAs("/api/save", { path: $("save-path").value.trim(), demo: demoJson(S.steps), overwrite: false });
}

function saveWorld() {
  return saveAs("/api/save-world", { path: $("world-path").value.trim(), world: startWorld(), overwrite: false });
}

function setStart(w) {
  S.start = { floor: w.floor, modules: w.modules, obstacles: w.obstacles || [] };
  $("floor").checked = w.floor;
  $("goal").value = w.goal || "";
  S.steps = []; S.future = []; S.selected = null; S.legal = [];
}

async function openFile() {
  const path = $("open-file").value;
  if (!path) return;
  const r = await api("/api/open", { path });
  if (r.status !== 200) { say("message", r.data.error, "error"); return; }
  if (r.data.kind === "world") {
    setStart(r.data.world);
    say("message", "opened " + path, "ok");
  } else {
    const d = r.data.demos[0];
    setStart(d.start);
    S.future = d.steps;
    $("demo-name").value = d.name;
    $("cycle").checked = d.cycle;
    $("save-path").value = path;
    say("message", `opened ${path}: ${d.name}, ${d.steps.length} steps (Redo steps through them)` +
      (r.data.demos.length > 1 ? `; ${r.data.demos.length - 1} more demonstrations in the file are not shown` : ""), "ok");
  }
  render();
  await refreshText();
}

function clearWorld() {
  if ((S.steps.length || S.future.length) && !confirm("Clearing the world drops the steps made. Go on?")) return;
  setStart({ floor: $("floor").checked, modules: [], obstacles: [] });
  $("demo-text").textContent = "";
  render();
}

function newRectangle() {
  const rows = parseInt($("rect-rows").value, 10), cols = parseInt($("rect-cols").value, 10);
  const modules = [];
  for (let x = 0; x < cols; x++) for (let y = 0; y < rows; y++) modules.push([x, y]);
  setStart({ floor: true, modules, obstacles: [] });
  render();
  refreshText();
}

// ---- watching a gait -------------------------------------------------------

function gaitWorld(k) {
  const w = copyWorld(S.gait.start);
  for (const m of S.gait.steps.slice(0, k)) {
    if (m.disconnects) continue;
    const i = w.modules.findIndex((p) => key(p) === key(m.from));
    if (i >= 0) w.modules[i] = m.to.slice();
  }
  return w;
}

function renderGait() {
  const g = S.gait;
  if (!g) return;
  const k = S.gaitK;
  const w = gaitWorld(k);
  const last = k > 0 ? g.steps[k - 1] : null;
  drawWorld($("gait-board"), w, { bounds: g.bounds, mover: last && !last.disconnects ? last.to : null, goal: g.goal });
  const win = $("gait-window");
  win.innerHTML = "";
  const rows = last ? last.window : [".....", ".....", ".....", ".....", "....."];
  rows.forEach((row, r) => [...row].forEach((c, i) => {
    const d = document.createElement("div");
    d.className = r === 2 && i === 2 && last ? "c" : c === "o" ? "m" : c === "#" ? "o" : "";
    win.appendChild(d);
  }));
  $("gait-rule").textContent = last ? (last.rule || (g.controller.endsWith(".lr") ? "(no rule: STAY)" : "(not a rule table)")) : "–";
  $("gait-dir").textContent = last ? last.dir + (last.disconnects ? " (would disconnect: not executed)" : "") : "–";
  const end = k === g.steps.length ? ` · ${g.outcome} after ${g.moves} moves, ${g.rounds} rounds, centre of mass +${g.com_dx.toFixed(2)}` : "";
  $("gait-status").textContent = `move ${k} of ${g.steps.length}${end}`;
}

async function runEpisode() {
  stopGait();
  const world = startWorld();
  const body = {
    controller: $("controller").value,
    world,
    scheduler: $("scheduler").value,
    seed: parseInt($("seed").value, 10) || 0,
  };
  const mm = parseInt($("max-moves").value, 10);
  if (mm > 0) body.max_moves = mm;
  const r = await api("/api/play", body);
  if (r.status !== 200) { say("gait-message", r.data.error, "error"); return; }
  const g = r.data;
  g.start = world;
  const all = [world].concat(g.steps.map((m) => ({ modules: [m.to], obstacles: [] })));
  g.bounds = bounds(all, world.floor);
  g.goal = goalLine(world);
  S.gait = g;
  S.gaitK = 0;
  say("gait-message", g.warning || `${g.controller}: ${g.outcome}`, g.outcome === "success" ? "ok" : "error");
  renderGait();
}

function stopGait() {
  if (S.timer) clearInterval(S.timer);
  S.timer = null;
  $("gait-play").textContent = "Play";
}

function gaitStep(d) {
  if (!S.gait) return;
  S.gaitK = Math.max(0, Math.min(S.gait.steps.length, S.gaitK + d));
  renderGait();
  if (S.gaitK === S.gait.steps.length) stopGait();
}

function playGait() {
  if (!S.gait) return;
  if (S.timer) { stopGait(); return; }
  $("gait-play").textContent = "Pause";
  S.timer = setInterval(() => gaitStep(1), 1000 / parseInt($("gait-speed").value, 10));
}

// ---- verifying -------------------------------------------------------------

async function runVerify() {
  const world = startWorld();
  const body = { controller: $("verify-controller").value, world, max_states: parseInt($("verify-states").value, 10) || 200000 };
  $("verify-list").innerHTML = "";
  const r = await api("/api/verify", body);
  if (r.status !== 200) { say("verify-message", r.data.error, "error"); return; }
  $("verify-text").textContent = r.data.text;
  const n = r.data.counterexamples.length;
  say("verify-message", r.data.clean ? "no counterexample: both properties hold" : `${n} counterexamples`, r.data.clean ? "ok" : "error");
  r.data.counterexamples.forEach((c, i) => {
    const li = document.createElement("li");
    const b = document.createElement("button");
    b.id = "counterexample-" + i;
    b.textContent = `${c.kind} #${c.rank}: ${c.depth} move${c.depth === 1 ? "" : "s"}` + (c.cycle ? `, then a cycle of ${c.cycle}` : "");
    b.addEventListener("click", () => showCounterexample(world, body.controller, c));
    li.appendChild(b);
    $("verify-list").appendChild(li);
  });
}

// A counterexample in the gait view, to step through.
function showCounterexample(world, controller, c) {
  stopGait();
  const all = [world].concat(c.steps.map((m) => ({ modules: [m.to], obstacles: [] })));
  const moves = c.steps.filter((m) => !m.disconnects).length;
  S.gait = { start: world, controller, steps: c.steps, outcome: c.kind, moves, rounds: 0, com_dx: 0, bounds: bounds(all, world.floor), goal: goalLine(world) };
  S.gaitK = 0;
  showView("gait");
  say("gait-message", `${controller}: ${c.kind} (a counterexample of lrc verify)`, "error");
  renderGait();
}

// ---- teaching ----------------------------------------------------------------

// The round being answered: {round, questions, k, answers, figures}.
S.teach = null;

function drawWindow(el, rows, centre) {
  el.innerHTML = "";
  rows.forEach((row, r) => [...row].forEach((c, i) => {
    const d = document.createElement("div");
    d.className = centre && r === 2 && i === 2 ? "c" : c === "o" ? "m" : c === "#" ? "o" : "";
    el.appendChild(d);
  }));
}

function figures(t) {
  const pc = (s) => s.episodes ? (100 * s.success / s.episodes).toFixed(1) : "100.0";
  return `round ${t.round} · answers given ${t.answers_given} · sequential ${t.sequential.success}/${t.sequential.episodes} (${pc(t.sequential)}%) · random ${t.random.success}/${t.random.episodes} (${pc(t.random)}%) · hazard windows ${t.hazards} · failing episodes ${t.failing} · questions ${t.questions_in_all}`;
}

function renderTeach() {
  const t = S.teach;
  if (!t) return;
  $("teach-status").textContent = figures(t);
  const list = $("teach-answers");
  list.innerHTML = "";
  for (const a of t.answers) {
    const li = document.createElement("li");
    li.textContent = `${a.label} (${a.failure})`;
    list.appendChild(li);
  }
  const q = t.questions[t.k];
  if (!q) {
    $("teach-board").innerHTML = "";
    $("teach-question").textContent = t.answers.length ? "No more questions this round: write the answers." : "No questions: every episode succeeds, or people labelled every window asked.";
    drawWindow($("teach-window"), [".....", ".....", ".....", ".....", "....."], false);
    return;
  }
  const w = q.world;
  drawWorld($("teach-board"), w, {
    bounds: bounds([w], w.floor),
    selected: q.at,
    targets: q.choices.filter((c) => c.to && !hasModule(w, c.to)).map((c) => ({ to: c.to, dir: c.label })),
    letters: new Map([[key(q.at), "A"]]),
  });
  $("teach-question").textContent = `Question ${t.k + 1} of ${t.questions.length}: ${q.episodes} failing episodes, the first: ${q.failure}. The table decides ${q.table}. What does A do?`;
  drawWindow($("teach-window"), q.window, true);
}

async function teachAsk() {
  const body = {
    folder: $("teach-folder").value.trim(),
    rect: $("teach-rect").value.trim(),
    seeds: parseInt($("teach-seeds").value, 10) || 0,
    per_round: parseInt($("teach-per-round").value, 10) || 5,
  };
  say("teach-message", "compiling and examining…");
  const r = await api("/api/teach/questions", body);
  if (r.status !== 200) { say("teach-message", r.data.error, "error"); return; }
  S.teach = Object.assign(r.data, { k: 0, answers: [], body });
  say("teach-message", r.data.questions.length ? "click where A goes, or STAY" : "nothing to ask", "ok");
  renderTeach();
}

function teachAnswer(label) {
  const t = S.teach;
  const q = t && t.questions[t.k];
  if (!q) return;
  const c = q.choices.find((c) => c.label === label);
  if (!c || !c.legal) { say("teach-message", c ? c.reason : `${label} is not an answer`, "error"); return; }
  t.answers.push({ world: q.world, at: q.at, label, failure: q.failure, table: q.table, episodes: q.episodes });
  t.k++;
  say("teach-message", `answered ${label}`, "ok");
  renderTeach();
  if (t.k >= t.questions.length) teachWrite();
}

function teachSkip() {
  const t = S.teach;
  if (!t || !t.questions[t.k]) return;
  t.k++;
  renderTeach();
  if (t.k >= t.questions.length && t.answers.length) teachWrite();
}

async function teachWrite() {
  const t = S.teach;
  if (!t || !t.answers.length) { say("teach-message", "no answers to write", "error"); return; }
  const r = await api("/api/teach/answer", { folder: t.body.folder, round: t.round, answers: t.answers });
  if (r.status !== 200) { say("teach-message", r.data.error, "error"); return; }
  $("teach-text").textContent = r.data.text;
  const saved = r.data.saved;
  await teachAsk();
  say("teach-message", `wrote ${saved} (${r.data.answers} answers) and compiled again`, "ok");
}

function teachBoardClick(ev) {
  const t = ev.target;
  const q = S.teach && S.teach.questions[S.teach.k];
  if (!q || !t.dataset || t.dataset.x === undefined) return;
  const p = [parseInt(t.dataset.x, 10), parseInt(t.dataset.y, 10)];
  const c = q.choices.find((c) => c.to && key(c.to) === key(p));
  if (c) teachAnswer(c.label);
}

// ---- set up ------------------------------------------------------------

function option(sel, value, text) {
  const o = document.createElement("option");
  o.value = value;
  o.textContent = text || value;
  sel.appendChild(o);
}

async function loadFiles() {
  const r = await api("/api/files");
  if (r.status !== 200) return;
  $("folder").textContent = r.data.folder;
  const open = $("open-file");
  open.innerHTML = "";
  option(open, "", "— a .demo or .world file —");
  for (const f of r.data.demos.concat(r.data.worlds)) option(open, f);
  const c = $("controller");
  c.innerHTML = "";
  for (const f of r.data.tables.concat(r.data.models, r.data.builtins)) option(c, f);
  const v = $("verify-controller");
  v.innerHTML = "";
  for (const f of r.data.tables.concat(r.data.models, r.data.builtins.filter((b) => !b.startsWith("builtin:planner")))) option(v, f);
}

function showView(name) {
  for (const b of document.querySelectorAll(".tab")) b.classList.toggle("active", b.dataset.view === name);
  for (const v of document.querySelectorAll(".view")) v.classList.toggle("hidden", v.id !== "view-" + name);
}

window.addEventListener("DOMContentLoaded", async () => {
  for (const b of document.querySelectorAll(".tab")) b.addEventListener("click", () => showView(b.dataset.view));
  $("board").addEventListener("click", boardClick);
  $("undo").addEventListener("click", undo);
  $("redo").addEventListener("click", redoKeeping);
  $("checkpoint").addEventListener("click", checkpoint);
  $("back").addEventListener("click", backToCheckpoint);
  $("save").addEventListener("click", save);
  $("save-world").addEventListener("click", saveWorld);
  $("open").addEventListener("click", openFile);
  $("rect").addEventListener("click", newRectangle);
  $("clear").addEventListener("click", clearWorld);
  $("floor").addEventListener("change", () => { render(); refreshText(); });
  $("goal").addEventListener("change", render);
  $("cycle").addEventListener("change", refreshText);
  $("demo-name").addEventListener("change", refreshText);
  $("run").addEventListener("click", runEpisode);
  $("gait-step").addEventListener("click", () => { stopGait(); gaitStep(1); });
  $("gait-back").addEventListener("click", () => { stopGait(); gaitStep(-1); });
  $("gait-reset").addEventListener("click", () => { stopGait(); S.gaitK = 0; renderGait(); });
  $("gait-play").addEventListener("click", playGait);
  $("verify").addEventListener("click", runVerify);
  $("teach-ask").addEventListener("click", teachAsk);
  $("teach-stay").addEventListener("click", () => teachAnswer("STAY"));
  $("teach-skip").addEventListener("click", teachSkip);
  $("teach-write").addEventListener("click", teachWrite);
  $("teach-board").addEventListener("click", teachBoardClick);
  await loadFiles();
  newRectangle();
  document.body.dataset.ready = "1";
});
