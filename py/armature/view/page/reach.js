// Shift-drag a part and its chain follows the pointer: the kit's server solves it (POST /api/reach,
// py/armature/view/reaching.py: the kit's solver, within the sliders, from the page's pose), and the
// answered pose is applied as a slider's change is, so the sliders and their fields follow.
//
// The target starts at the grabbed node's tip (the model's named tip, else the node's origin: the
// point the server moves) and moves as the pointer does, in the plane through the grabbed point facing
// the camera: target = tip at the press + (the pointer's point on that plane - the grabbed point). So
// the tip follows the pointer from where it is, with no jump to the spot the part was grabbed at.
//
// One request is in flight at a time; moves meanwhile only replace the next target (the latest wins),
// which is sent with the pose the answer before left. The target is a small marker, a line joins it to
// the tip, and the residual (mm) is shown as text; out of reach, the chain takes the nearest pose found
// and the text says how far that is. Orbiting is off while a shift-drag lasts (viewer.js gives a drag a
// handler takes to it alone); a plain drag still orbits.

import * as THREE from "three";

const MARKER_PIXELS = 6; // the target marker's radius on screen
const MARKER_COLOUR = "#d81b60";

export class Reach {
  // viewer, model: the page's Viewer and Model; api: the server's Api; tips: node -> [x, y, z] in the
  // node's frame (model.json's); info: the element the residual is written in; hooks: {pose() -> the
  // page's pose, apply(pose) as a slider would, select(node), refuse(message)}.
  constructor(viewer, model, api, tips, info, hooks) {
    this.viewer = viewer;
    this.model = model;
    this.api = api;
    this.tips = tips || {};
    this.info = info;
    this.hooks = hooks;
    this.drag = null;
    this.node = null;
    this.latest = null; // the next request's {node, to}: replaced by every move while one is in flight
    this.inFlight = false;
    this.last = null; // {answer, error} of the latest request answered
    this.requests = 0; // requests sent (a drag's moves send fewer: the latest wins)
    this.waiting = [];
    const overlay = { depthTest: false, depthWrite: false, transparent: true };
    this.marker = new THREE.Mesh(
      new THREE.SphereGeometry(1, 16, 12),
      new THREE.MeshBasicMaterial({ color: MARKER_COLOUR, opacity: 0.9, ...overlay }),
    );
    this.line = new THREE.Line(
      new THREE.BufferGeometry().setFromPoints([new THREE.Vector3(), new THREE.Vector3()]),
      new THREE.LineBasicMaterial({ color: MARKER_COLOUR, ...overlay }),
    );
    for (const o of [this.marker, this.line]) {
      o.renderOrder = 10;
      o.visible = false;
      o.name = "reach-target";
      viewer.scene.add(o);
    }
    viewer.addPointerHandler(this);
  }

  // The node's tip in the world frame (the page's own matrixWorld).
  tip(node) {
    const entry = this.model.nodes.get(node);
    const local = this.tips[node] || [0, 0, 0];
    return new THREE.Vector3(...local).applyMatrix4(entry.object.matrixWorld);
  }

  // A press: a shift + left press on a part takes the drag.
  down(event, hit) {
    if (!event.shiftKey || event.button !== 0 || !hit) return false;
    const node = hit.object.userData.node;
    const facing = this.viewer.camera.getWorldDirection(new THREE.Vector3());
    this.drag = {
      node,
      plane: new THREE.Plane().setFromNormalAndCoplanarPoint(facing, hit.point),
      grab: hit.point.clone(),
      from: this.tip(node),
    };
    this.hooks.select(node);
    this.show(node, this.drag.from);
    return true;
  }

  move(event) {
    if (!this.drag) return;
    const on = this.viewer.ray(event).intersectPlane(this.drag.plane, new THREE.Vector3());
    if (!on) return; // the plane faces the camera: only a ray past the horizon misses it
    this.send(this.drag.node, this.drag.from.clone().add(on.sub(this.drag.grab)));
  }

  up() {
    this.drag = null;
  }

  // Ask for node's tip at `to` (a THREE.Vector3 or [x, y, z]); a promise of the state once every
  // request sent is answered: {answer, error} of the last one.
  send(node, to) {
    const target = Array.isArray(to) ? new THREE.Vector3(...to) : to;
    this.show(node, target);
    this.latest = { node, to: [target.x, target.y, target.z] };
    if (!this.inFlight) this.flush();
    return this.idle();
  }

  async flush() {
    this.inFlight = true;
    while (this.latest) {
      const request = { ...this.latest, pose: this.hooks.pose() };
      this.latest = null;
      this.requests += 1;
      try {
        const answer = await this.api.reach(request);
        this.hooks.apply(answer.pose);
        this.last = { answer, error: null };
        this.residual(answer);
      } catch (error) {
        this.last = { answer: null, error: error.message };
        this.hooks.refuse(error.message);
      }
    }
    this.inFlight = false;
    for (const resolve of this.waiting.splice(0)) resolve(this.last);
  }

  idle() {
    if (!this.inFlight && !this.latest) return Promise.resolve(this.last);
    return new Promise((resolve) => this.waiting.push(resolve));
  }

  // The marker at the target, the line from the node's tip to it.
  show(node, target) {
    this.node = node;
    this.target = target.clone();
    const camera = this.viewer.camera;
    const pixel = (2 * Math.tan((camera.fov * Math.PI) / 360) * camera.position.distanceTo(target)) /
      Math.max(1, this.viewer.renderer.domElement.clientHeight);
    this.marker.position.copy(target);
    this.marker.scale.setScalar(MARKER_PIXELS * pixel);
    this.marker.visible = true;
    this.joinLine();
    this.viewer.requestRender();
  }

  joinLine() {
    if (!this.node || !this.model.nodes.has(this.node)) return;
    this.line.geometry.setFromPoints([this.tip(this.node), this.target]);
    this.line.visible = true;
  }

  residual(answer) {
    const at = answer.target.map((c) => c.toFixed(1)).join(", ");
    this.info.textContent = answer.reached
      ? `${answer.node}'s tip to (${at}): ${answer.residual.toFixed(6)} mm`
      : `${answer.node}'s tip to (${at}): out of reach, the nearest point ${answer.residual.toFixed(3)} mm away`;
    this.info.classList.toggle("out", !answer.reached);
    this.info.hidden = false;
    this.joinLine();
    this.viewer.requestRender();
  }

  // The pose changed by something else (a slider, a preset, the timeline): the target is gone.
  clear() {
    if (this.drag || this.inFlight) return;
    this.marker.visible = this.line.visible = false;
    this.info.hidden = true;
    this.node = null;
    this.viewer.requestRender();
  }

  state() {
    return { busy: this.inFlight || this.latest !== null, dragging: this.drag !== null, requests: this.requests, last: this.last };
  }
}
