// The 3D view: three.js's renderer, a camera framed as the OpenSCAD GUI frames a model, lights, orbit,
// pan and zoom, and the pointer: a click picks a part; other handlers (reach.js's shift-drag that poses
// a part by inverse kinematics) are added with addPointerHandler and see the part under the pointer first.
//
// The scene is the kit's frame: Z up, millimetres (camera.up is +Z), so a node's matrixWorld is its
// M_world as the kit writes it, with no conversion in between.

import * as THREE from "three";
import { OrbitControls } from "three/addons/controls/OrbitControls.js";

const VIEW_ROTATION = [62, 0, 50]; // the lib's view_rotation(): OpenSCAD's $vpr, from front right, above
const HALF_ANGLE = 10; // degrees: the model's bounding sphere inside this cone about the view's axis
const FOV = 22.5; // the GUI's vertical field of view, degrees
const CLICK_PIXELS = 4; // a press and release closer than this is a click, not a drag

export class Viewer {
  constructor(container) {
    this.container = container;
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(window.devicePixelRatio || 1);
    container.appendChild(this.renderer.domElement);
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color("#eef1f4");
    this.camera = new THREE.PerspectiveCamera(FOV, 1, 0.1, 1e5);
    this.camera.up.set(0, 0, 1);
    this.scene.add(new THREE.HemisphereLight("#ffffff", "#8a8f99", 1.6));
    this.headlight = new THREE.DirectionalLight("#ffffff", 1.8);
    this.camera.add(this.headlight);
    this.headlight.position.set(0.4, 0.8, 1);
    this.scene.add(this.camera);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.enableDamping = false;
    this.controls.addEventListener("change", () => this.requestRender());
    this.raycaster = new THREE.Raycaster();
    this.handlers = [];
    this.active = null;
    this.pending = false;
    this.frames = 0;
    this.installPointer();
    new ResizeObserver(() => this.resize()).observe(container);
    this.resize();
  }

  resize() {
    const w = Math.max(1, this.container.clientWidth), h = Math.max(1, this.container.clientHeight);
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.requestRender();
  }

  // Draw on the next animation frame (once, however many changes came before it).
  requestRender() {
    if (this.pending) return;
    this.pending = true;
    requestAnimationFrame(() => {
      this.pending = false;
      this.render();
    });
  }

  render() {
    this.renderer.render(this.scene, this.camera);
    this.frames += 1;
  }

  // The camera on the GUI's view of the objects' box: its centre, from view_rotation(), far enough back
  // that the box's bounding sphere lies within HALF_ANGLE of the view's axis (the lib's view_distance()).
  frame(object) {
    object.updateMatrixWorld(true);
    const box = new THREE.Box3().setFromObject(object);
    if (box.isEmpty()) return;
    const centre = box.getCenter(new THREE.Vector3());
    const radius = box.getSize(new THREE.Vector3()).length() / 2;
    const distance = Math.max(radius / Math.sin((HALF_ANGLE * Math.PI) / 180), 1);
    // rotate([62, 0, 50]) of +Z: OpenSCAD's Rz Ry Rx, three.js's Euler order "ZYX"
    const e = new THREE.Euler(...VIEW_ROTATION.map((a) => (a * Math.PI) / 180), "ZYX");
    const eye = new THREE.Vector3(0, 0, 1).applyEuler(e);
    this.camera.position.copy(centre).addScaledVector(eye, distance);
    this.camera.near = distance / 100;
    this.camera.far = distance * 100;
    this.camera.updateProjectionMatrix();
    this.controls.target.copy(centre);
    this.controls.update();
    this.requestRender();
  }

  // The ray from the camera through a pointer event's point (a THREE.Ray, world frame, mm).
  ray(event) {
    const rect = this.renderer.domElement.getBoundingClientRect();
    const ndc = new THREE.Vector2(
      ((event.clientX - rect.left) / rect.width) * 2 - 1,
      -((event.clientY - rect.top) / rect.height) * 2 + 1,
    );
    this.raycaster.setFromCamera(ndc, this.camera);
    return this.raycaster.ray;
  }

  // The drawn part under a pointer event: {object, point} or null.
  hit(event, objects) {
    this.ray(event);
    const found = this.raycaster.intersectObjects(objects(), false)[0];
    return found ? { object: found.object, point: found.point } : null;
  }

  // handler: {down(event, hit) -> true to take the drag, move(event), up(event)}; the latest added is
  // asked first. A handler that takes a drag has it alone: orbiting stops until the button is up.
  addPointerHandler(handler) {
    this.handlers.unshift(handler);
  }

  installPointer() {
    const el = this.renderer.domElement;
    el.addEventListener("pointerdown", (event) => {
      this.taken = false;
      if (!this.handlers.length) return;
      const hit = this.pickable ? this.hit(event, this.pickable) : null;
      for (const h of this.handlers) {
        if (h.down && h.down(event, hit)) {
          this.active = h;
          this.taken = true;
          this.controls.enabled = false;
          el.setPointerCapture(event.pointerId);
          return;
        }
      }
    });
    el.addEventListener("pointermove", (event) => {
      if (this.active && this.active.move) this.active.move(event);
    });
    el.addEventListener("pointerup", (event) => {
      if (this.active) {
        if (this.active.up) this.active.up(event);
        this.active = null;
        this.controls.enabled = true;
      }
    });
  }

  // A click (press and release in one place, no modifier) on a part, or on nothing: onClick(hit or null).
  onClick(callback) {
    const el = this.renderer.domElement;
    let start = null;
    el.addEventListener("pointerdown", (event) => {
      start = event.button === 0 && !event.shiftKey ? [event.clientX, event.clientY] : null;
    });
    el.addEventListener("pointerup", (event) => {
      if (!start || this.taken) return;
      const moved = Math.hypot(event.clientX - start[0], event.clientY - start[1]);
      start = null;
      if (moved <= CLICK_PIXELS) callback(this.pickable ? this.hit(event, this.pickable) : null);
    });
  }
}
