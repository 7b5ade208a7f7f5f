// Armature's browser page: a model of the kit posed live. It reads the kit's joint description
// (model.json) and glTF (model.glb), builds the tree in three.js (model.js), computes every M_local
// itself (kinematics.js), and wires the Customizer's sliders and presets (controls.js), the tree and its
// matrices (tree.js), the animations (timeline.js) and, from the kit's server, saving (api.js) and the
// shift-drag that poses a part's chain (reach.js).
// window.armature is the scripting handle (docs/view.md).

import { GLTFLoader } from "three/addons/loaders/GLTFLoader.js";
import { Api } from "./api.js";
import { checkValue, Controls, Presets, text } from "./controls.js";
import { Model } from "./model.js";
import { Reach } from "./reach.js";
import { Timeline } from "./timeline.js";
import { TreePanel } from "./tree.js";
import { Viewer } from "./viewer.js";

const $ = (id) => document.getElementById(id);
const config = JSON.parse($("armature-config").textContent);

function status(message, refused = false) {
  const el = $("status");
  el.textContent = message;
  el.classList.toggle("refused", refused);
}

// symbol -> geometry: each mesh of the kit's glTF is one symbol's, named as the symbol (formats/gltf.py).
async function geometries(url) {
  const gltf = await new GLTFLoader().loadAsync(url);
  const out = {};
  const meshes = gltf.parser.json.meshes || [];
  for (let i = 0; i < meshes.length; i++) {
    const mesh = await gltf.parser.getDependency("mesh", i);
    out[meshes[i].name] = mesh.geometry;
  }
  return out;
}

async function start() {
  const data = await (await fetch("model.json")).json();
  const description = data.description;
  const parameters = description.parameters;
  const byName = new Map(parameters.map((p) => [p.name, p]));
  let sets = data.sets;
  let raw = data.raw || {};
  const model = new Model(description, await geometries("model.glb"));
  const viewer = new Viewer($("view"));
  viewer.scene.add(model.root);
  viewer.pickable = () => model.meshes();
  document.title = `${description.model} · Armature`;

  let pose = {};
  for (const p of parameters) pose[p.name] = p.default;
  if (data.pose) pose = { ...pose, ...data.pose };

  const tree = new TreePanel(
    { tree: $("tree"), local: $("m-local"), world: $("m-world"), selected: $("selected"), table: $("table") },
    model,
    (name) => select(name),
  );

  function select(name) {
    model.select(name);
    tree.mark();
    tree.update();
    viewer.requestRender();
    return model.selected;
  }

  let reach = null; // the shift-drag (a server's page only)

  // Check every value first (as a slider would: a number within its range), then apply them all.
  // reaching: the pose is a dragged chain's answer (its target stays shown); any other change clears it.
  function setPose(values, { reframe = false, reaching = false } = {}) {
    if (values === null || typeof values !== "object") throw new Error("setPose takes {parameter: value}");
    const checked = {};
    for (const [name, v] of Object.entries(values)) {
      const p = byName.get(name);
      if (!p) throw new Error(`unknown parameter ${name} for ${description.model} (it has: ${[...byName.keys()].join(", ")})`);
      checked[name] = checkValue(p, v);
    }
    pose = { ...pose, ...checked };
    const rebuilt = model.apply(pose);
    if (rebuilt) tree.build();
    controls.show(pose);
    tree.update();
    if (rebuilt || reframe) viewer.frame(model.root);
    viewer.requestRender();
    status("");
    if (reach && !reaching) reach.clear();
    return { ...pose };
  }

  const controls = new Controls($("controls"), parameters, (values) => setPose(values), (message) => status(message, true));
  const api = config.mode === "server" ? new Api(config.token) : null;
  const presets = new Presets(
    { choice: $("preset"), save: $("save"), saveAs: $("save-as"), name: $("save-name") },
    (name) => setPose(sets[name], { reframe: true }),
    api ? (name, asNew) => save(name, asNew) : null,
  );
  presets.list(sets);

  if (api) {
    reach = new Reach(viewer, model, api, data.tips, $("reach"), {
      pose: () => ({ ...pose }),
      apply: (p) => setPose(p, { reaching: true }),
      select: (name) => select(name),
      refuse: (message) => status(message, true),
    });
  }

  async function save(name, asNew) {
    const values = {};
    for (const p of parameters) values[p.name] = text(pose[p.name]);
    const request = { name, values, replace: !asNew, base: asNew ? null : raw[name] ?? null };
    try {
      const answer = await api.save(request);
      sets = answer.sets;
      raw = answer.raw;
      timeline.sets = sets;
      presets.list(sets, name);
      status(`saved ${name} in ${answer.file}`);
      return answer;
    } catch (error) {
      status(error.message, true);
      throw error;
    }
  }

  const timeline = new Timeline(
    { root: $("timeline"), choice: $("animation"), play: $("play"), scrub: $("scrub"), time: $("time") },
    data.animations,
    sets,
    (p) => setPose(p),
  );

  viewer.onClick((hit) => select(hit ? hit.object.userData.node : null));
  $("frame").addEventListener("click", () => viewer.frame(model.root));
  for (const button of document.querySelectorAll("[data-show]")) {
    button.addEventListener("click", () => {
      for (const other of document.querySelectorAll("[data-show]")) {
        other.classList.toggle("active", other === button);
        $(other.dataset.show).hidden = other !== button;
      }
      tree.update();
    });
  }

  setPose({});
  tree.build();
  viewer.frame(model.root);
  viewer.render();

  window.armature = {
    model: description.model,
    joints: () =>
      parameters.map((p) => ({ name: p.name, min: p.minimum, max: p.maximum, step: p.step, default: p.default, tab: p.tab, description: p.description })),
    pose: () => ({ ...pose }),
    setPose: (values) => setPose(values),
    nodes: () => [...model.order],
    world: (node) => matrix(node, "world"),
    local: (node) => matrix(node, "local"),
    select: (node) => select(node),
    selected: () => model.selected,
    animations: () => data.animations.map((a) => a.name),
    time: () => ({ animation: timeline.current ? timeline.current.name : null, t: timeline.time, playing: timeline.playing }),
    seek: (name, t) => {
      timeline.choose(name, false);
      timeline.seek(t);
      return { ...pose };
    },
    save: api ? (name, asNew = true) => save(name, asNew) : undefined,
    reach: api ? (node, to) => reach.send(node, to) : undefined,
    reaching: () => (reach ? reach.state() : null),
    frames: () => viewer.frames,
    viewer,
    api,
  };

  function matrix(node, which) {
    const m = model.matrices(node);
    if (!m) throw new Error(`no node ${node} in ${description.model}`);
    return m[which];
  }
  document.body.dataset.ready = "true";
}

start().catch((error) => {
  status(`the page could not start: ${error.message}`, true);
  document.body.dataset.ready = "failed";
  throw error;
});
