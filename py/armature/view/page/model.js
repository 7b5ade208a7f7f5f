// The model in three.js: one Object3D per node of the kit's tree, its matrix the M_local this page
// computes (kinematics.js), three.js composing matrixWorld = parent's matrixWorld * matrix. A drawn
// node is a Mesh of its symbol's geometry, taken from the kit's glTF (each symbol's mesh once, shared
// by every node that instances it), in the symbol's colour from the kit's table.
//
// A change of a Scene parameter that changes the nodes (a scene's count) rebuilds the objects from the
// description's instance template; any other change only sets matrices.

import * as THREE from "three";
import { expand, localMatrix } from "./kinematics.js";

export class Model {
  // description: the kit's joint description; geometries: symbol -> THREE.BufferGeometry.
  constructor(description, geometries) {
    this.description = description;
    this.geometries = geometries;
    this.materials = {};
    for (const [symbol, s] of Object.entries(description.symbols)) {
      this.materials[symbol] = new THREE.MeshStandardMaterial({
        color: new THREE.Color(s.color), // a CSS name: sRGB, as OpenSCAD's color() and the 3MF
        roughness: 0.75,
        metalness: 0.0,
        flatShading: true, // the kit's meshes carry no normals: facets shade flat, as OpenSCAD's preview
      });
    }
    this.highlight = new THREE.MeshStandardMaterial({ color: "#ffb000", emissive: "#7a4a00", flatShading: true });
    this.root = new THREE.Group();
    this.root.name = "armature";
    this.nodes = new Map(); // name -> {object, node}
    this.order = []; // node names, depth first
    this.key = "";
    this.selected = null;
  }

  // Pose the model: every node's M_local at the pose's values; true when the node list changed.
  apply(pose) {
    const nodes = expand(this.description.tree, pose);
    const key = nodes.map((n) => n.name).join("\n");
    const rebuilt = key !== this.key;
    if (rebuilt) this.rebuild(nodes, key);
    for (const n of nodes) {
      const m = localMatrix(n.factors, n.env);
      const object = this.nodes.get(n.name).object;
      object.matrix.set(...m);
      object.matrixWorldNeedsUpdate = true;
    }
    this.root.updateMatrixWorld(true);
    return rebuilt;
  }

  rebuild(nodes, key) {
    for (const child of [...this.root.children]) this.root.remove(child);
    this.nodes.clear();
    this.order = [];
    for (const n of nodes) {
      let object;
      if (n.drawn) {
        object = new THREE.Mesh(this.geometries[n.symbol], this.materials[n.symbol]);
      } else {
        object = new THREE.Group();
      }
      object.name = n.name;
      object.matrixAutoUpdate = false;
      object.userData = { node: n.name, symbol: n.symbol, parent: n.parent };
      (n.parent === null ? this.root : this.nodes.get(n.parent).object).add(object);
      this.nodes.set(n.name, { object, node: n });
      this.order.push(n.name);
    }
    this.key = key;
    const again = this.selected;
    this.selected = null;
    if (again && this.nodes.has(again)) this.select(again);
  }

  // The drawn meshes (what a click can hit).
  meshes() {
    const out = [];
    for (const { object } of this.nodes.values()) if (object.isMesh) out.push(object);
    return out;
  }

  // Select a node (or none): its mesh, if it has one, in the highlight colour.
  select(name) {
    if (this.selected && this.nodes.has(this.selected)) {
      const old = this.nodes.get(this.selected);
      if (old.object.isMesh) old.object.material = this.materials[old.node.symbol];
    }
    this.selected = name && this.nodes.has(name) ? name : null;
    if (this.selected) {
      const now = this.nodes.get(this.selected);
      if (now.object.isMesh) now.object.material = this.highlight;
    }
    return this.selected;
  }

  // M_local and M_world of a node, row-major, from three.js's own matrix and matrixWorld (mm).
  matrices(name) {
    const entry = this.nodes.get(name);
    if (!entry) return null;
    return { local: rowMajor(entry.object.matrix), world: rowMajor(entry.object.matrixWorld) };
  }
}

// A THREE.Matrix4 (column-major elements) as 16 numbers, row-major.
export function rowMajor(m) {
  const e = m.elements;
  return [e[0], e[4], e[8], e[12], e[1], e[5], e[9], e[13], e[2], e[6], e[10], e[14], e[3], e[7], e[11], e[15]];
}
