// The design page: reads the form, calls the JSON API, draws the answers. No physics here.
import * as THREE from "three";
import { GLTFLoader } from "three/addons/loaders/GLTFLoader.js";
import { OrbitControls } from "three/addons/controls/OrbitControls.js";

const $ = (id) => document.getElementById(id);
const state = { fields: [], design: null, paper: null, calibration: null, bounds: {}, free: [], job: null,
                forwardSeq: 0, ready: { forward: 0, view3d: false, plot: false, stages: [] } };
window.__ppsa = state.ready; // for the end-to-end test: what has rendered

// ---------- API ----------
async function api(path, opts = {}) {
  const res = await fetch(path, opts);
  let body = null;
  const text = await res.text();
  try { body = JSON.parse(text); } catch { body = { detail: text }; }
  if (!res.ok && res.status !== 202) {
    const err = new Error(messageOf(body, res.status));
    err.status = res.status; err.body = body;
    throw err;
  }
  return body;
}
function messageOf(body, status) {
  const d = body && body.detail;
  if (Array.isArray(d)) return d.map((e) => e.msg).join("; ");
  if (d && typeof d === "object") {
    const near = typeof d.nearest === "number" ? ` (nearest feasible target: ${d.nearest.toFixed(3)})` : "";
    return (d.message || JSON.stringify(d)) + near;
  }
  return `${status}: ${d}`;
}
function post(path, obj) {
  return api(path, { method: "POST", headers: { "content-type": "application/json" }, body: JSON.stringify(obj) });
}
function showError(err) {
  const box = $("error");
  document.querySelectorAll(".bad").forEach((el) => el.classList.remove("bad"));
  if (!err) { box.hidden = true; box.textContent = ""; return; }
  box.hidden = false;
  box.textContent = err.message;
  const d = err.body && err.body.detail;
  if (Array.isArray(d)) for (const e of d) {
    const el = document.querySelector(`[data-key="${e.field}"]`) || $(e.field);
    if (el) el.classList.add("bad");
  }
}

// ---------- form ----------
const num = (id) => { const v = $(id).value.trim(); return v === "" ? null : Number(v); };
function common() {
  return { design: state.design, calibration: state.calibration, model: $("model").value,
           lamp_scale: num("lamp_scale") ?? 1, ambient_c: num("ambient_c") };
}
function growthSpeed() { const v = num("growth_mm_s"); return v === null ? null : v / 1000; }

function buildDesignForm() {
  const form = $("design-form");
  form.innerHTML = "";
  for (const f of state.fields) {
    const label = document.createElement("label");
    label.title = `${f.description} (${f.source})`;
    label.textContent = `${f.name} [${f.unit}] `;
    const input = document.createElement("input");
    input.type = "number"; input.step = "any"; input.dataset.key = f.name; input.id = `d-${f.name}`;
    input.value = state.design[f.name];
    input.addEventListener("input", () => {
      const v = input.value.trim();
      state.design = { ...state.design, [f.name]: v === "" ? null : Number(v) };
      schedule();
    });
    label.appendChild(input);
    form.appendChild(label);
  }
}
function buildFreeTable() {
  const body = document.querySelector("#free-table tbody");
  body.innerHTML = "";
  for (const name of state.free) {
    const [lo, hi] = state.bounds[name];
    const tr = document.createElement("tr");
    tr.innerHTML = `<td><input type="checkbox" checked data-free="${name}"></td><td>${name}</td>` +
      `<td><input type="number" step="any" data-low="${name}" value="${lo}"></td>` +
      `<td><input type="number" step="any" data-high="${name}" value="${hi}"></td>`;
    body.appendChild(tr);
  }
}
function designRequest() {
  const kind = $("target_kind").value;
  const scene = kind === "scene" ? state.targetScene : null;
  const free = [...document.querySelectorAll("[data-free]")].filter((c) => c.checked).map((c) => c.dataset.free);
  const bounds = {};
  for (const name of state.free) {
    const lo = Number(document.querySelector(`[data-low="${name}"]`).value);
    const hi = Number(document.querySelector(`[data-high="${name}"]`).value);
    if (lo !== state.bounds[name][0] || hi !== state.bounds[name][1]) bounds[name] = [lo, hi];
  }
  return { target: scene ? {} : { [kind]: num("target_value") },
           scene: scene ? scene.text : null, scene_name: scene ? scene.name : "scene.toml",
           objective: $("objective").value, confidence: num("confidence") ?? 0.9, nominal: $("nominal").checked,
           bed: $("bed").value, lamp_scale: num("lamp_scale") ?? 1, ambient_c: num("ambient_c"),
           growth_speed: growthSpeed(), model: $("model").value, calibration: state.calibration,
           base: isPaper() ? null : state.design, free, bounds: Object.keys(bounds).length ? bounds : null,
           tolerance: $("tolerance").checked, samples: num("samples") ?? 2000, sheet: $("sheet").value,
           kerf: num("kerf") ?? 0, page: $("page").value };
}
const isPaper = () => JSON.stringify(state.design) === JSON.stringify(state.paper);

// ---------- forward model, while typing ----------
let timer = null;
function schedule() { clearTimeout(timer); timer = setTimeout(forward, 120); }

async function forward() {
  const seq = ++state.forwardSeq;
  const t0 = performance.now();
  const body = common();
  try {
    // the hit test needs the success radius: it starts as soon as that arrives, beside the others
    const srThenHits = post("/api/success-radius", body).then(async (sr) => {
      const R = sr.success_radius_m;
      const offsets = [0.5 * R, 0.9 * R, 1.1 * R].map((x) => +x.toFixed(4));
      return [sr, await post("/api/hit-test", { ...body, offsets_m: offsets })];
    });
    const dist = num("distance_m") ?? 0.5;
    const [[sr, hits], k, check, pouch] = await Promise.all([
      srThenHits,
      post("/api/curvature", { ...body, distance_m: dist }),
      post("/api/check", { ...body, growth_speed: growthSpeed() }).catch((e) => {
        if (e.status === 409) return { feasible: false, ...e.body.detail };
        throw e;
      }),
      post("/api/pouch", { ...body, distance_m: dist }),
    ]);
    const R = sr.success_radius_m;
    if (seq !== state.forwardSeq) return;
    showError(null);
    $("out-sr").textContent = `${R.toFixed(3)} m`;
    $("out-k").textContent = `${k.curvature_per_m.toFixed(2)} 1/m`;
    $("out-feasible").textContent = check.feasible ? "yes" : `no: ${check.binding}`;
    $("out-feasible").className = "big " + (check.feasible ? "ok" : "fail");
    drawPlot($("plot"), hits.cases.map((c) => ({ path: c.path_m, label: `${c.offset_m.toFixed(2)} m: ${c.reached ? "reached" : "missed"}`, star: c.end_m })),
             [hits.lamp], hits.target, R);
    drawBars(check.constraints);
    $("out-kp").textContent = `${k.curvature_paper_circle_per_m.toFixed(2)} 1/m`;
    drawPouch(pouch);
    $("fwd-time").textContent = `(${Math.round(performance.now() - t0)} ms)`;
    state.ready.forward += 1;
  } catch (e) {
    if (seq === state.forwardSeq) showError(e);
  }
}

// ---------- pictures ----------
const tick = (g) => (Math.abs(g) < 1e-9 ? 0 : g).toFixed(1);
const COLORS = ["#1f77b4", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2"];
function drawPlot(svg, paths, lamps, target, radius, obstacles = []) {
  const W = 640, H = 420, pad = 36;
  const pts = paths.flatMap((p) => p.path);
  lamps.forEach((l) => pts.push(l.position_m));
  if (target) target.corners_m.forEach((c) => pts.push(c));
  if (radius) { const [x, y] = lamps[0].position_m; pts.push([x - radius, y - radius], [x + radius, y + radius]); }
  let [x0, x1, y0, y1] = [Infinity, -Infinity, Infinity, -Infinity];
  for (const [x, y] of pts) { x0 = Math.min(x0, x); x1 = Math.max(x1, x); y0 = Math.min(y0, y); y1 = Math.max(y1, y); }
  const s = Math.min((W - 2 * pad) / (x1 - x0 || 1), (H - 2 * pad) / (y1 - y0 || 1));
  const X = (x) => pad + (x - x0) * s, Y = (y) => H - pad - (y - y0) * s;
  let out = `<rect x="0" y="0" width="${W}" height="${H}" fill="#fff"/>`;
  // grid every 0.2 m
  for (let g = Math.ceil(x0 / 0.2) * 0.2; g <= x1; g += 0.2) out += `<line x1="${X(g)}" y1="${pad / 2}" x2="${X(g)}" y2="${H - pad}" class="grid"/><text x="${X(g)}" y="${H - pad / 3}" class="tick">${tick(g)}</text>`;
  for (let g = Math.ceil(y0 / 0.2) * 0.2; g <= y1; g += 0.2) out += `<line x1="${pad}" y1="${Y(g)}" x2="${W - pad / 2}" y2="${Y(g)}" class="grid"/><text x="${pad / 4}" y="${Y(g)}" class="tick">${tick(g)}</text>`;
  if (target) out += `<polygon points="${target.corners_m.map(([x, y]) => `${X(x)},${Y(y)}`).join(" ")}" class="target"/>`;
  for (const ob of obstacles) {
    if (ob.radius_m !== undefined) out += `<circle cx="${X(ob.center_m[0])}" cy="${Y(ob.center_m[1])}" r="${ob.radius_m * s}" class="obstacle"/>`;
    else out += `<polygon points="${ob.vertices_m.map(([x, y]) => `${X(x)},${Y(y)}`).join(" ")}" class="obstacle"/>`;
  }
  if (radius) { const [lx, ly] = lamps[0].position_m; out += `<circle cx="${X(lx)}" cy="${Y(ly)}" r="${radius * s}" class="circle"/>`; }
  for (const l of lamps) {
    const [x, y] = l.position_m, [fx, fy] = l.facing;
    out += `<line x1="${X(x - 0.12 * fy)}" y1="${Y(y + 0.12 * fx)}" x2="${X(x + 0.12 * fy)}" y2="${Y(y - 0.12 * fx)}" class="lamp"/>`;
  }
  paths.forEach((p, i) => {
    const c = COLORS[i % COLORS.length];
    out += `<polyline points="${p.path.map(([x, y]) => `${X(x).toFixed(1)},${Y(y).toFixed(1)}`).join(" ")}" fill="none" stroke="${c}" stroke-width="2"/>`;
    if (p.star) out += `<circle cx="${X(p.star[0])}" cy="${Y(p.star[1])}" r="4" fill="#ff7f0e"/>`;
    out += `<text x="${W - 210}" y="${20 + 16 * i}" fill="${c}" class="legend">${p.label}</text>`;
  });
  if (radius) out += `<text x="${W - 210}" y="${20 + 16 * paths.length}" class="legend" fill="#888">success circle r = ${radius.toFixed(3)} m</text>`;
  svg.innerHTML = out;
  state.ready.plot = true;
}

function drawBars(constraints) {
  const box = $("bars");
  box.innerHTML = "";
  for (const c of constraints) {
    const m = Math.max(-1, Math.min(1, c.margin));
    const row = document.createElement("div");
    row.className = "bar-row";
    row.title = c.source;
    row.innerHTML = `<span class="bar-name">${c.name}</span>` +
      `<span class="bar-track"><span class="bar ${c.ok ? "ok" : "fail"}" style="${m >= 0 ? `left:50%;width:${50 * m}%` : `left:${50 + 50 * m}%;width:${-50 * m}%`}"></span></span>` +
      `<span class="bar-text">${fmt(c.value)} ${c.unit} (${c.bound === "upper" ? "max" : "min"} ${fmt(c.limit)}), margin ${(100 * c.margin).toFixed(0)} %</span>`;
    box.appendChild(row);
  }
}
function drawPouch(b) {
  const w = (x) => `${x.toFixed(3)} W`;
  const rows = [
    ["where", b.where],
    ["incident light", `${w(b.incident_w)} (flux ${b.flux_w_m2.toFixed(0)} W/m^2)`],
    ["absorbed", `${w(b.absorbed_w.total)}: ${Object.entries(b.absorbed_w).filter(([k]) => k !== "total").map(([k, v]) => `${k} ${w(v)}`).join(", ")}`],
    ["reflected, transmitted", `${w(b.reflected_w)}, ${w(b.transmitted_w)}`],
    ["losses", `${w(b.losses_w.total)}: ${Object.entries(b.losses_w).filter(([k]) => k !== "total").map(([k, v]) => `${k.replace("_", " ")} ${w(v)}`).join(", ")}`],
    ["temperature", `${b.temperature_c.toFixed(1)} C (room ${b.ambient_c.toFixed(1)} C)`],
    ["pressure", `${(b.vapour_pressure_pa / 1e3).toFixed(1)} kPa vapour, ${(b.gauge_pressure_pa / 1e3).toFixed(1)} kPa gauge`],
    ["contraction", `${(100 * b.contraction).toFixed(1)} % under ${b.load_n.toFixed(2)} N`],
    ["response time", `${b.response_time_s.toFixed(0)} s`],
  ];
  $("pouch").querySelector("tbody").innerHTML = rows.map(([k, v]) => `<tr><th>${k}</th><td>${v}</td></tr>`).join("");
}
const fmt = (v) => (Math.abs(v) >= 1000 || (Math.abs(v) < 0.01 && v !== 0) ? v.toExponential(2) : v.toPrecision(4));

// ---------- 3-D view ----------
let viewer = null;
function view3d(url) {
  const canvas = $("view3d");
  if (!viewer) {
    const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
    renderer.setSize(canvas.width, canvas.height, false);
    const scene = new THREE.Scene();
    scene.background = new THREE.Color(0xf4f6f8);
    const camera = new THREE.PerspectiveCamera(40, canvas.width / canvas.height, 0.001, 100);
    scene.add(new THREE.HemisphereLight(0xffffff, 0x667788, 2.0));
    const sun = new THREE.DirectionalLight(0xffffff, 1.5);
    sun.position.set(1, 2, 3);
    scene.add(sun);
    const controls = new OrbitControls(camera, canvas);
    viewer = { renderer, scene, camera, controls, model: null };
    controls.addEventListener("change", () => renderer.render(scene, camera));
  }
  new GLTFLoader().load(url, (gltf) => {
    if (viewer.model) viewer.scene.remove(viewer.model);
    viewer.model = gltf.scene;
    viewer.scene.add(gltf.scene);
    const box = new THREE.Box3().setFromObject(gltf.scene);
    const size = box.getSize(new THREE.Vector3()).length();
    const center = box.getCenter(new THREE.Vector3());
    viewer.camera.position.copy(center).add(new THREE.Vector3(0.45 * size, -0.7 * size, 0.9 * size));
    viewer.camera.up.set(0, 0, 1);
    viewer.controls.target.copy(center);
    viewer.controls.update();
    viewer.renderer.render(viewer.scene, viewer.camera);
    state.ready.view3d = true;
  }, undefined, (e) => showError(new Error(`3-D preview could not be loaded: ${e.message || e}`)));
}

// ---------- jobs ----------
async function runJob(path, body, onDone) {
  showError(null);
  let job;
  try { job = await post(path, body); } catch (e) { showError(e); return; }
  state.job = job.id;
  state.ready.stages = [];
  $("cancel-btn").disabled = false;
  showJob(job);
  for (;;) {
    await new Promise((r) => setTimeout(r, 300));
    if (state.job !== job.id) return;
    let s;
    try { s = await api(`/api/jobs/${job.id}`); } catch (e) {
      showError(e); state.job = null; $("cancel-btn").disabled = true; return;
    }
    showJob(s);
    if (s.state === "queued" || s.state === "running") continue;
    $("cancel-btn").disabled = true;
    state.job = null;
    if (s.state === "cancelled") return;
    try { onDone(job.id, await api(`/api/jobs/${job.id}/result`)); } catch (e) { showError(e); }
    return;
  }
}
// a job's stage (the library's progress hook, relayed by the server) and its share done
function showJob(s) {
  const pct = `${Math.floor(100 * s.progress)} %`;
  const bar = $("job-progress");
  bar.value = s.progress;
  bar.textContent = pct; // shown by browsers without <progress>
  bar.setAttribute("aria-valuetext", `${pct}: ${s.stage}`);
  $("job-percent").textContent = s.state === "queued" ? "" : pct;
  $("job-stage").textContent = `${s.kind}: ${s.stage}${s.elapsed_s !== null ? ` (${s.elapsed_s.toFixed(1)} s)` : ""}`;
  $("job").className = `job-${s.state}`;
  const seen = state.ready.stages;
  if (!seen.length || seen[seen.length - 1].stage !== s.stage) seen.push({ stage: s.stage, progress: s.progress, state: s.state });
}
function designDone(id, r) {
  const d = r.design, v = r.verified, p = r.reach_probability;
  $("design-summary").textContent = `pouch ${(d.pouch_length_m * 1e3).toFixed(1)} x ${(d.pouch_width_m * 1e3).toFixed(1)} mm, ` +
    `${(d.novec_volume_per_pouch_m3 * 1e6).toFixed(2)} mL Novec 7000 per pouch, spine ${(d.spine_diameter_m * 1e3).toFixed(1)} mm at ` +
    `${(d.backbone_pressure_pa / 1e3).toFixed(2)} kPa. Verified: success radius ${v.success_radius_m.toFixed(3)} m, saturation curvature ` +
    `${v.curvature_saturation_per_m.toFixed(2)} 1/m, response time ${v.response_time_s.toFixed(0)} s; all ${r.constraints.length} constraints met. ` +
    `Reach probability ${(100 * p.estimate).toFixed(1)} % (95 % interval ${(100 * p.ci_low).toFixed(1)}-${(100 * p.ci_high).toFixed(1)} %, ` +
    `${p.samples} samples); objective ${r.solver.objective} = ${r.solver.objective_value.toPrecision(4)}.`;
  $("zip-link").href = `/api/jobs/${id}/files/build.zip`;
  $("zip-link").download = `${r.outputs.folder}.zip`;
  $("pattern").src = `/api/jobs/${id}/files/pattern.svg`;
  $("design-result").hidden = false;
  drawBars(r.constraints);
  view3d(`/api/jobs/${id}/files/preview.glb`);
}
function mcDone(id, r) {
  const box = $("mc-result");
  box.hidden = false;
  box.innerHTML = `<p>Reach probability from ${r.design_offset_m.toFixed(3)} m: <b>${(100 * r.probability_at_design_offset).toFixed(1)} %</b> ` +
    `(${r.samples} samples, seed ${r.seed}); 90 % from up to ${r.offset_90_percent_m.toFixed(3)} m.</p>` +
    `<ul>${r.probability_vs_offset.map((c) => `<li>${c.offset_m.toFixed(3)} m: ${(100 * c.probability).toFixed(1)} %</li>`).join("")}</ul>`;
}

// ---------- uploads ----------
async function upload(path, file, extra = {}) {
  const fd = new FormData();
  fd.append(path.endsWith("verify") ? "data" : path.endsWith("simulate") ? "scene" : "file", file);
  for (const [k, v] of Object.entries(extra)) if (v !== null && v !== undefined) fd.append(k, v);
  return api(path, { method: "POST", body: fd });
}

// ---------- start ----------
async function start() {
  const f = await api("/api/fields");
  state.fields = f.fields; state.paper = f.paper_design; state.design = { ...f.paper_design };
  state.bounds = f.bounds; state.free = f.free;
  $("objective").innerHTML = Object.entries(f.objectives).map(([k, h]) =>
    `<option value="${k}" title="${h}"${k === f.objective ? " selected" : ""}>${k.replaceAll("_", " ")}</option>`).join("");
  $("confidence").value = f.confidence;
  $("target_value").value = f.default_success_radius_m;  // the command's default target
  $("target-scene-file").addEventListener("change", async (ev) => {
    const file = ev.target.files[0];
    state.targetScene = file ? { name: file.name, text: await file.text() } : null;
    if (file) $("target_kind").value = "scene";
  });
  buildDesignForm(); buildFreeTable();
  document.querySelectorAll("#target-form input, #target-form select").forEach((el) => el.addEventListener("input", schedule));
  $("reset-design").addEventListener("click", () => { state.design = { ...state.paper }; buildDesignForm(); schedule(); });
  $("design-file").addEventListener("change", async (ev) => {
    try { state.design = await upload("/api/files/design", ev.target.files[0]); buildDesignForm(); schedule(); } catch (e) { showError(e); }
  });
  $("calibration-file").addEventListener("change", async (ev) => {
    try { state.calibration = await upload("/api/files/calibration", ev.target.files[0]); schedule(); } catch (e) { showError(e); }
  });
  $("scene-file").addEventListener("change", async (ev) => {
    try {
      const r = await upload("/api/simulate", ev.target.files[0], { design: JSON.stringify(state.design), model: $("model").value });
      const box = $("scene-result");
      box.innerHTML = `<svg id="scene-plot" viewBox="0 0 640 420"></svg><ul>${r.robots.map((b, i) => `<li>robot ${i}: ${b.reached ? "reached the target" : "did not reach the target"} (${b.stop_reason}) after ${b.length_m.toFixed(3)} m</li>`).join("")}</ul>`;
      drawPlot($("scene-plot"), r.robots.map((b, i) => ({ path: b.path_m, label: `robot ${i}: ${b.stop_reason}` })), r.scene.lamps, r.scene.target, null, r.scene.obstacles);
    } catch (e) { showError(e); }
  });
  $("verify-file").addEventListener("change", async (ev) => {
    try {
      const r = await upload("/api/verify", ev.target.files[0], { design: JSON.stringify(state.design), model: $("model").value,
        calibration: state.calibration ? JSON.stringify(state.calibration) : null });
      const s = r.summary;
      $("verify-summary").textContent = `${s.kind} test, ${s.n} rows: ${s.pass ? "PASS" : "FAIL"}`;
      $("report").srcdoc = r.report_html; $("report").hidden = false;
    } catch (e) { showError(e); }
  });
  $("design-btn").addEventListener("click", () => runJob("/api/jobs/design", designRequest(), designDone));
  $("mc-btn").addEventListener("click", () => runJob("/api/jobs/robustness",
    { ...common(), samples: num("samples") ?? 2000 }, mcDone));
  $("cancel-btn").addEventListener("click", async () => {
    const id = state.job;
    if (!id) return;
    state.job = null;
    await api(`/api/jobs/${id}`, { method: "DELETE" });
    $("job-stage").textContent = "cancelled"; $("job").className = "job-cancelled"; $("cancel-btn").disabled = true;
  });
  forward();
}
start().catch(showError);
