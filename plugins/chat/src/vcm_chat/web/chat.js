// The vcm chat client: the city in 3D (or the members round a table in 2D), each member's
// head speaking their messages with the expression the Emotion Analyser read in them.
// Message text only ever reaches the page as textContent: it is never parsed as HTML.
import * as THREE from "three";
import { GLTFLoader } from "three/addons/loaders/GLTFLoader.js";
import { OrbitControls } from "three/addons/controls/OrbitControls.js";
import * as SkeletonUtils from "three/addons/utils/SkeletonUtils.js";

const PROTOCOL = 1;
const BUBBLE_AFTER_S = 2.5;     // a bubble stays this long after its message is spoken
const HOLD_HALF_LIFE_S = 12;    // an expression fades by half in this long once its message ends
const $ = (id) => document.getElementById(id);

// ENU metres (east, north, up) to glTF's (x = east, y = up, z = -north).
const gl = ([e, n, u]) => new THREE.Vector3(e, u, -n);

const state = {
  ws: null, you: null, room: null, rig: null, token: null, lastSeq: 0, seen: new Set(),
  members: new Map(), mode: "3d", leaving: false, ready: false, retries: 0, typingTimer: null, typingOn: false,
  typers: new Map(), lastJoin: null,
};

// ---- the scene ------------------------------------------------------------------------

const canvas = $("view");
const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(Math.min(2, window.devicePixelRatio || 1));
const scene = new THREE.Scene();
scene.background = new THREE.Color(0xcfdde6);
scene.add(new THREE.HemisphereLight(0xffffff, 0x8d8070, 1.0));
const sun = new THREE.DirectionalLight(0xffffff, 1.5);
sun.position.set(-60, 120, 80);
scene.add(sun);
const ground = new THREE.Mesh(new THREE.CircleGeometry(1500, 64), new THREE.MeshLambertMaterial({ color: 0xa9aca5 }));
ground.rotation.x = -Math.PI / 2;
ground.position.y = -0.02;  // just under the streets, so that nothing flickers with it
scene.add(ground);
const camera = new THREE.PerspectiveCamera(50, 1, 0.05, 4000);
const controls = new OrbitControls(camera, canvas);
controls.enableDamping = true;
const portraitCamera = new THREE.PerspectiveCamera(28, 1, 0.05, 50);
const loader = new GLTFLoader();
const heads = new Map();  // head URL -> promise of the loaded glTF

function resize() {
  const w = Math.max(1, canvas.clientWidth), h = Math.max(1, canvas.clientHeight);
  renderer.setSize(w, h, false);
  camera.aspect = w / h;
  camera.updateProjectionMatrix();
}
window.addEventListener("resize", resize);

function loadGlb(url) {
  if (!heads.has(url)) heads.set(url, new Promise((ok, fail) => loader.load(url, ok, undefined, fail)));
  return heads.get(url);
}

// The world's sky and fog (an environment.sky step writes them to the scene's extras;
// docs/environment.md): glTF has no fog, so the page makes three.js's own.
function applyEnvironment(env) {
  if (!env) return;
  const linear = (c) => new THREE.Color().setRGB(c[0], c[1], c[2], THREE.LinearSRGBColorSpace);
  scene.background = linear(env.sky.horizon);
  const fog = env.fog;
  if (fog) {
    scene.fog = fog.mode === "linear" ? new THREE.Fog(linear(fog.color), fog.start_m, fog.end_m)
      : new THREE.FogExp2(linear(fog.color), fog.density);
  }
}

// Walking: the arrow keys or WASD move the camera and what it looks at, along the ground.
const held = new Set();
window.addEventListener("keydown", (e) => { if (e.target === document.body) held.add(e.key.toLowerCase()); });
window.addEventListener("keyup", (e) => held.delete(e.key.toLowerCase()));
function walk(dt) {
  const forward = new THREE.Vector3().subVectors(controls.target, camera.position).setY(0);
  if (forward.lengthSq() < 1e-6) return;
  forward.normalize();
  const right = new THREE.Vector3().crossVectors(forward, new THREE.Vector3(0, 1, 0));
  const step = new THREE.Vector3();
  if (held.has("w") || held.has("arrowup")) step.add(forward);
  if (held.has("s") || held.has("arrowdown")) step.sub(forward);
  if (held.has("d") || held.has("arrowright")) step.add(right);
  if (held.has("a") || held.has("arrowleft")) step.sub(right);
  if (step.lengthSq() === 0) return;
  step.normalize().multiplyScalar(4 * dt);
  camera.position.add(step);
  controls.target.add(step);
}

// ---- members and their faces -----------------------------------------------------------

async function addMember(info) {
  removeMember(info.name);
  const m = { ...info, object: null, meshes: [], headBone: null, rest: null, playing: null, hold: {},
              holdSince: 0, bubble: null, bubbleUntil: 0, nextBlink: 2 + Math.random() * 3, weights: {} };
  state.members.set(info.name, m);
  renderPeople();
  const gltf = await loadGlb(info.head.url);
  if (state.members.get(info.name) !== m) return;  // left while loading
  const object = SkeletonUtils.clone(gltf.scene);
  const seat = state.room.seats[info.seat];
  const at = gl(seat.position);
  object.position.set(at.x, at.y - info.head.eye_m, at.z);
  object.rotation.y = THREE.MathUtils.degToRad(180 - seat.facing_deg);  // the head looks south as built
  // A body under the head, in a colour of its own, so that a head reads as a person.
  const shirt = new THREE.Color().setHSL(((info.look.seed ?? hashName(info.name)) * 0.618) % 1, 0.45, 0.45);
  const body = new THREE.Mesh(new THREE.CapsuleGeometry(0.16, 0.32, 4, 12), new THREE.MeshLambertMaterial({ color: shirt }));
  body.position.set(0, info.head.eye_m - 0.5, 0);
  object.add(body);
  object.traverse((o) => {
    if (o.isMesh && o.morphTargetDictionary) { o.frustumCulled = false; m.meshes.push(o); }
    if (o.isBone && o.name === "head" && !m.headBone) m.headBone = o;
  });
  if (m.headBone) m.rest = m.headBone.quaternion.clone();
  m.object = object;
  scene.add(object);
}

function hashName(name) {
  let h = 0;
  for (const c of name) h = (h * 31 + c.codePointAt(0)) >>> 0;
  return h % 1000;
}

function removeMember(name) {
  const m = state.members.get(name);
  if (!m) return;
  if (m.object) scene.remove(m.object);
  if (m.bubble) m.bubble.remove();
  state.members.delete(name);
  renderPeople();
}

function interp(t, points) {
  if (!points.length) return 0;
  if (t <= points[0][0]) return points[0][1];
  for (let i = 1; i < points.length; i++) {
    const [t0, v0] = points[i - 1], [t1, v1] = points[i];
    if (t <= t1) return t1 > t0 ? v0 + (v1 - v0) * (t - t0) / (t1 - t0) : v1;
  }
  return points[points.length - 1][1];
}

// Morph weights of a face at t seconds into a message: expressions through the rig's
// action-unit table (level 0-10, gamma), visemes with coarticulation, blinks and gasps;
// the same arithmetic as vcm_chat.speech.weights_at, which the tests compare with.
function sample(keys, levels, t) {
  const rig = state.rig, out = {};
  const add = (name, w) => { out[name] = (out[name] || 0) + w; };
  for (const [emotion, level] of Object.entries(levels)) {
    const share = Math.pow(Math.min(Math.max(level, 0), 10) / 10, rig.gamma);
    if (share <= 0) continue;
    for (const [name, w] of Object.entries(rig.expressions[emotion])) add(name, share * w);
  }
  if (keys) {
    const co = rig.coarticulation_s;
    for (const [viseme, start, end, weight] of keys.visemes) {
      if (t < start - co || t > end + co) continue;
      const edge = Math.min(co, (end - start) / 2);
      const env = weight * rig.articulation * interp(t, [[start - co, 0], [start + edge, 1], [end - edge, 1], [end + co, 0]]);
      const name = "viseme_" + viseme;
      out[name] = Math.max(out[name] || 0, env);
    }
    for (const [when, kind] of keys.breaths) {
      if (kind !== "gasp" || t < when || t > when + 0.6) continue;
      const env = interp(t, [[when, 0], [when + 0.18, 1], [when + 0.3, 1], [when + 0.6, 0]]);
      add("jawOpen", 0.35 * env); add("browInnerUp", 0.45 * env); add("eyeWideLeft", 0.4 * env); add("eyeWideRight", 0.4 * env);
    }
  }
  for (const k of Object.keys(out)) out[k] = Math.min(1, Math.max(0, out[k]));
  return out;
}

function blink(m, now) {
  if (m.playing) {
    for (const [start, length] of m.playing.keys.blinks) {
      const t = now - m.playing.t0;
      if (t >= start && t <= start + length) return interp(t, [[start, 0], [start + 0.4 * length, 1], [start + 0.55 * length, 1], [start + length, 0]]);
    }
    return 0;
  }
  if (now >= m.nextBlink + 0.15) m.nextBlink = now + 3 + Math.random() * 3;
  return now >= m.nextBlink ? interp(now - m.nextBlink, [[0, 0], [0.06, 1], [0.08, 1], [0.15, 0]]) : 0;
}

function animate(m, now) {
  let levels = {}, keys = null, t = 0;
  if (m.playing) {
    keys = m.playing.keys; t = now - m.playing.t0;
    for (const [emotion, points] of Object.entries(keys.expressions)) levels[emotion] = interp(t, points);
    if (t > keys.duration) {  // spoken: hold the last expression, fading
      m.hold = levels; m.holdSince = now; m.playing = null; keys = null;
    }
  }
  if (!m.playing) {
    const fade = Math.pow(0.5, (now - m.holdSince) / HOLD_HALF_LIFE_S);
    levels = Object.fromEntries(Object.entries(m.hold).map(([e, v]) => [e, v * fade]));
  }
  const weights = sample(keys, levels, t);
  const b = blink(m, now);
  if (b > 0) {
    weights.eyeBlinkLeft = Math.max(weights.eyeBlinkLeft || 0, b);
    weights.eyeBlinkRight = Math.max(weights.eyeBlinkRight || 0, b);
  }
  m.weights = weights;
  for (const mesh of m.meshes) {
    const influences = mesh.morphTargetInfluences;
    influences.fill(0);
    for (const [name, w] of Object.entries(weights)) {
      const i = mesh.morphTargetDictionary[name];
      if (i !== undefined) influences[i] = w;
    }
  }
  if (m.headBone && m.rest) {
    let yaw = 0, pitch = Math.sin(now * 2 * Math.PI / state.rig.breath_period_s) * 0.006, roll = 0;
    if (keys && keys.head.length) {
      const h = keys.head;
      yaw = interp(t, h.map((k) => [k[0], k[1]]));
      pitch += interp(t, h.map((k) => [k[0], k[2]]));
      roll = interp(t, h.map((k) => [k[0], k[3]]));
    }
    const q = new THREE.Quaternion().setFromAxisAngle(new THREE.Vector3(0, 1, 0), yaw)
      .multiply(new THREE.Quaternion().setFromAxisAngle(new THREE.Vector3(1, 0, 0), pitch))
      .multiply(new THREE.Quaternion().setFromAxisAngle(new THREE.Vector3(0, 0, 1), -roll));
    m.headBone.quaternion.copy(m.rest).multiply(q);
  }
}

// ---- bubbles and portraits -------------------------------------------------------------

function showBubble(m, frame, seconds) {
  if (!m.bubble) {
    m.bubble = document.createElement("div");
    m.bubble.className = "bubble";
    $("bubbles").appendChild(m.bubble);
  }
  m.bubble.replaceChildren();
  const who = document.createElement("span");
  who.className = "who";
  who.textContent = frame.to ? `${frame.from} to ${frame.to}` : frame.from;
  m.bubble.append(who, document.createTextNode(frame.text));
  m.bubble.classList.toggle("private", !!frame.to);
  m.bubble.dataset.seq = frame.seq;
  m.bubbleUntil = performance.now() / 1000 + seconds;
  m.bubble.hidden = false;
}

function headScreenPoint(m) {
  if (state.mode === "2d") {
    const slot = document.querySelector(`.portrait[data-name="${CSS.escape(m.name)}"]`);
    if (!slot) return null;
    const r = slot.getBoundingClientRect(), base = $("bubbles").getBoundingClientRect();
    return { x: r.left + r.width / 2 - base.left, y: r.top - base.top - 6 };
  }
  if (!m.object) return null;
  const top = gl(state.room.seats[m.seat].position).add(new THREE.Vector3(0, 0.3, 0)).project(camera);
  if (top.z > 1) return null;
  return { x: (top.x + 1) / 2 * canvas.clientWidth, y: (1 - top.y) / 2 * canvas.clientHeight };
}

function placeBubbles(now) {
  const placed = [];
  for (const m of state.members.values()) {
    if (!m.bubble) continue;
    const p = now < m.bubbleUntil ? headScreenPoint(m) : null;
    m.bubble.hidden = !p;
    if (!p) continue;
    // Stacked where they would overlap: each later bubble rises above the earlier ones.
    let y = p.y;
    const h = m.bubble.offsetHeight || 40, w = m.bubble.offsetWidth || 120;
    for (const q of placed) if (Math.abs(q.x - p.x) < (w + q.w) / 2 && Math.abs(q.y - y) < h) y = q.y - q.h - 6;
    m.bubble.style.left = `${p.x}px`;
    m.bubble.style.top = `${y}px`;
    placed.push({ x: p.x, y, w, h });
  }
}

function renderPeople() {
  const list = [...state.members.values()];
  const to = $("to"), keep = to.value;
  to.replaceChildren(new Option("everyone", ""));
  for (const m of list) if (state.you && m.name !== state.you.name) to.add(new Option(m.name, m.name));
  to.value = [...to.options].some((o) => o.value === keep) ? keep : "";
  const box = $("portraits");
  box.replaceChildren();
  const table = document.createElement("div");
  table.className = "table";
  box.appendChild(table);
  list.sort((a, b) => a.seat - b.seat).forEach((m, k) => {
    const a = 2 * Math.PI * k / Math.max(1, list.length) - Math.PI / 2;
    const slot = document.createElement("div");
    slot.className = "portrait";
    slot.dataset.name = m.name;
    slot.style.left = `${50 + 36 * Math.cos(a)}%`;
    slot.style.top = `${50 + 27 * Math.sin(a)}%`;
    const label = document.createElement("div");
    label.className = "label";
    label.textContent = m.name;
    label.style.left = slot.style.left;
    label.style.top = `calc(${slot.style.top} + 4.9rem)`;
    box.append(slot, label);
  });
  $("status").textContent = state.room ? `${state.room.name}: ${list.length} here${state.ws && state.ws.readyState === 1 ? "" : " (reconnecting)"}` : "";
}

function renderPortraits() {
  const base = canvas.getBoundingClientRect();
  renderer.setScissorTest(true);
  renderer.setClearColor(0xdfe6ea);
  renderer.setViewport(0, 0, canvas.clientWidth, canvas.clientHeight);
  renderer.setScissor(0, 0, canvas.clientWidth, canvas.clientHeight);
  renderer.clear();
  for (const m of state.members.values()) {
    const slot = document.querySelector(`.portrait[data-name="${CSS.escape(m.name)}"]`);
    if (!slot || !m.object) continue;
    const r = slot.getBoundingClientRect();
    const x = r.left - base.left, y = base.bottom - r.bottom;
    renderer.setViewport(x, y, r.width, r.height);
    renderer.setScissor(x, y, r.width, r.height);
    const seat = state.room.seats[m.seat];
    const eye = gl(seat.position), a = THREE.MathUtils.degToRad(seat.facing_deg);
    const front = gl([seat.position[0] + 0.62 * Math.sin(a), seat.position[1] + 0.62 * Math.cos(a), seat.position[2] - 0.02]);
    portraitCamera.position.copy(front);
    portraitCamera.aspect = r.width / r.height;
    portraitCamera.updateProjectionMatrix();
    portraitCamera.lookAt(eye.x, eye.y - 0.04, eye.z);
    renderer.render(scene, portraitCamera);
  }
  renderer.setScissorTest(false);
}

let last = performance.now() / 1000;
function frame() {
  requestAnimationFrame(frame);
  const now = performance.now() / 1000, dt = Math.min(0.1, now - last);
  last = now;
  if (!state.room) return;
  for (const m of state.members.values()) animate(m, now);
  if (state.mode === "2d") renderPortraits();
  else { walk(dt); controls.update(); renderer.render(scene, camera); }
  placeBubbles(now);
}

// ---- the protocol ----------------------------------------------------------------------

function send(frame) {
  if (state.ws && state.ws.readyState === WebSocket.OPEN) state.ws.send(JSON.stringify(frame));
}

function logLine(text, cls) {
  const li = document.createElement("li");
  if (cls) li.className = cls;
  li.textContent = text;
  $("log").appendChild(li);
  li.scrollIntoView({ block: "end" });
  return li;
}

function logMessage(frame) {
  const li = logLine(`${frame.from}${frame.to ? " (to " + frame.to + ")" : ""}: ${frame.text}`);
  const a = frame.analysis || {};
  const tag = document.createElement("div");
  tag.className = "emotion";
  tag.textContent = a.emotion ? `${a.emotion} ${a.intensity}${a.rules && a.rules.length ? " · " + a.rules.join(", ") : ""}` : "neutral";
  li.appendChild(tag);
}

function onMessage(frame, live) {
  if (state.seen.has(frame.seq)) return;  // sent again after a reconnection: shown once
  state.seen.add(frame.seq);
  state.lastSeq = Math.max(state.lastSeq, frame.seq);
  logMessage(frame);
  const m = state.members.get(frame.from);
  if (!live || !m) return;
  m.playing = { keys: frame.keyframes, t0: performance.now() / 1000 };
  showBubble(m, frame, frame.keyframes.duration + BUBBLE_AFTER_S);
  state.typers.delete(frame.from);
  renderTyping();
}

function renderTyping() {
  const names = [...state.typers.keys()];
  $("typing").textContent = names.length ? `${names.join(", ")} ${names.length > 1 ? "are" : "is"} typing…` : "";
}

async function onWelcome(w) {
  const again = !!state.room;
  state.room = w.room; state.rig = w.rig; state.you = w.you; state.token = w.you.token; state.retries = 0;
  const present = new Set([w.you.name, ...w.members.map((m) => m.name)]);
  for (const name of [...state.members.keys()]) if (!present.has(name)) removeMember(name);
  const loads = [addMember(w.you), ...w.members.map(addMember)];
  if (!again) {
    // Over the shoulder of one's own seat, looking across the room at eye height.
    const c = gl(w.room.centre), mine = gl(w.room.seats[w.you.seat].position);
    controls.target.set(c.x, mine.y - 0.1, c.z);
    const away = new THREE.Vector3().subVectors(mine, c).setY(0);
    if (away.lengthSq() < 1e-6) away.set(0, 0, 1);
    away.normalize().multiplyScalar(1.6);
    camera.position.set(mine.x + away.x, mine.y + 0.45, mine.z + away.z);
    ground.position.y = c.y - 0.02;
    loads.push(loadGlb(w.world).then((g) => { applyEnvironment(g.scene.userData.environment); scene.add(g.scene); })
      .catch(() => logLine("the world did not load", "notice")));
  }
  for (const h of w.history) onMessage(h, false);
  logLine(again ? "reconnected" : `you are in ${w.room.name}`, "notice");
  renderPeople();
  await Promise.all(loads);
  state.ready = true;
}

function connect() {
  const ws = new WebSocket(`${location.protocol === "https:" ? "wss" : "ws"}://${location.host}/ws`);
  state.ws = ws;
  ws.onopen = () => {
    const join = { ...state.lastJoin, v: PROTOCOL };
    if (state.token) { join.token = state.token; join.since = state.lastSeq; join.seat = state.you.seat; }
    ws.send(JSON.stringify(join));
  };
  ws.onmessage = (event) => {
    const f = JSON.parse(event.data);
    if (f.type === "welcome") onWelcome(f);
    else if (f.type === "message") onMessage(f, true);
    else if (f.type === "presence") {
      if (f.event === "leave") { removeMember(f.name); logLine(`${f.name} left`, "notice"); }
      else { addMember(f); if (f.event === "join") logLine(`${f.name} joined`, "notice"); }
    } else if (f.type === "typing") { if (f.on) state.typers.set(f.name, 1); else state.typers.delete(f.name); renderTyping(); }
    else if (f.type === "notice") logLine(f.message, "notice");
    else if (f.type === "error") {
      if (!state.room) { $("join-error").textContent = f.message; state.leaving = true; ws.close(); showJoin(); }
      else logLine(f.message, "notice");
    }
  };
  ws.onclose = () => {
    renderPeople();
    if (state.leaving || !state.room) return;
    const delay = Math.min(5000, 200 * 2 ** state.retries++);
    setTimeout(connect, delay);
  };
}

function showJoin() {
  $("join").hidden = false;
  $("world").hidden = true;
}

function setMode(mode) {
  state.mode = mode;
  $("portraits").hidden = mode !== "2d";
  renderPeople();
}

async function start() {
  const rooms = await (await fetch("/rooms")).json();
  for (const r of rooms.rooms) $("room").add(new Option(`${r.name} (${r.layout}, ${r.members}/${r.seats})`, r.name));
  const params = new URLSearchParams(location.search);
  if (params.get("name")) $("name").value = params.get("name");
  if (params.get("room")) $("room").value = params.get("room");
  if (params.get("seed")) $("seed").value = params.get("seed");
  if (params.get("mode")) $("mode").value = params.get("mode");
  $("join").addEventListener("submit", (e) => {
    e.preventDefault();
    $("join-error").textContent = "";
    state.leaving = false;
    state.lastJoin = { type: "join", room: $("room").value, name: $("name").value.trim(),
                       look: { seed: Number($("seed").value) || 0, skin_tone: Number($("skin").value) } };
    $("join").hidden = true;
    $("world").hidden = false;
    resize();
    setMode($("mode").value);
    connect();
  });
  $("send").addEventListener("submit", (e) => {
    e.preventDefault();
    const text = $("text").value;
    if (!text.trim()) return;
    send({ type: "say", text, to: $("to").value || null, id: `${Date.now()}` });
    $("text").value = "";
    if (state.typingOn) { state.typingOn = false; send({ type: "typing", on: false }); }
  });
  $("text").addEventListener("input", () => {
    if (!state.typingOn) { state.typingOn = true; send({ type: "typing", on: true }); }
    clearTimeout(state.typingTimer);
    state.typingTimer = setTimeout(() => { state.typingOn = false; send({ type: "typing", on: false }); }, 2000);
  });
  $("toggle").addEventListener("click", () => setMode(state.mode === "3d" ? "2d" : "3d"));
  if (params.get("join")) $("join").requestSubmit();
  requestAnimationFrame(frame);
}

// What the tests (and curious users, in the console) can read of the page.
window.vcmChat = {
  get ready() { return state.ready; },
  get mode() { return state.mode; },
  setMode,
  say(text, to = null) { send({ type: "say", text, to }); },
  state() {
    const members = {};
    for (const m of state.members.values()) {
      members[m.name] = { seat: m.seat, loaded: !!m.object, weights: { ...m.weights }, speaking: !!m.playing,
                          bubble: m.bubble && !m.bubble.hidden ? m.bubble.textContent : null };
    }
    const fog = scene.fog && { kind: scene.fog.isFogExp2 ? "exponential" : "linear", density: scene.fog.density,
                               near: scene.fog.near, far: scene.fog.far };
    return { room: state.room && state.room.name, you: state.you && state.you.name, lastSeq: state.lastSeq, members,
             fog: fog || null };
  },
};

start();
