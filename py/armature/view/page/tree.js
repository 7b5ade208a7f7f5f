// The lecture's tree: node names indented as the hierarchy, each node's symbol, and for the selected
// node its M_local and M_world as 4 x 4 tables, read from three.js (matrix, matrixWorld) as the pose
// moves. A second tab holds the linear model table (armature table): one row per node, its world
// matrix split into scale, OpenSCAD's rotate angles and translation.

import { decompose } from "./kinematics.js";

const DIGITS = 4;

function number(v, digits = DIGITS) {
  const r = Math.abs(v) < 0.5 * 10 ** -digits ? 0 : v; // no -0.0000
  return r.toFixed(digits);
}

export class TreePanel {
  // elements: {tree, local, world, selected, table}; onSelect(name) selects a node (from a click here).
  constructor(elements, model, onSelect) {
    this.el = elements;
    this.model = model;
    this.onSelect = onSelect;
    this.rows = new Map();
    this.pending = false;
  }

  // The tree as indented rows, after the model's nodes changed.
  build() {
    const list = this.el.tree;
    list.replaceChildren();
    this.rows.clear();
    const depth = new Map();
    for (const name of this.model.order) {
      const { node } = this.model.nodes.get(name);
      const d = node.parent === null ? 0 : depth.get(node.parent) + 1;
      depth.set(name, d);
      const row = document.createElement("li");
      row.className = "node";
      row.dataset.node = name;
      row.style.paddingLeft = `${0.4 + d * 1.1}em`;
      const label = document.createElement("span");
      label.className = "node-name";
      label.textContent = name;
      const symbol = document.createElement("span");
      symbol.className = "node-symbol";
      symbol.textContent = node.drawn || node.symbol !== name ? node.symbol : "";
      row.append(label, symbol);
      row.addEventListener("click", () => this.onSelect(name));
      list.appendChild(row);
      this.rows.set(name, row);
    }
    this.mark();
  }

  mark() {
    for (const [name, row] of this.rows) row.classList.toggle("selected", name === this.model.selected);
    const row = this.rows.get(this.model.selected);
    if (row) row.scrollIntoView({ block: "nearest" });
  }

  // Refresh the matrices (and the table, when shown) once per animation frame.
  update() {
    if (this.pending) return;
    this.pending = true;
    requestAnimationFrame(() => {
      this.pending = false;
      this.matrices();
      if (!this.el.table.closest("[hidden]")) this.table();
    });
  }

  matrices() {
    const name = this.model.selected;
    this.el.selected.textContent = name ? `${name} (symbol ${this.model.nodes.get(name).node.symbol})` : "no node selected";
    const m = name ? this.model.matrices(name) : null;
    fill(this.el.local, m && m.local);
    fill(this.el.world, m && m.world);
  }

  table() {
    const body = this.el.table.tBodies[0];
    const rows = [];
    for (const name of this.model.order) {
      const { node, object } = this.model.nodes.get(name);
      const e = object.matrixWorld.elements;
      const r = decompose([e[0], e[4], e[8], e[12], e[1], e[5], e[9], e[13], e[2], e[6], e[10], e[14], 0, 0, 0, 1]);
      rows.push([name, node.symbol, r.scale.map((v) => number(v, 3)).join(" "), r.rotate.map((v) => number(v, 2)).join(" "), r.translate.map((v) => number(v, 3)).join(" ")]);
    }
    while (body.rows.length > rows.length) body.deleteRow(-1);
    rows.forEach((cells, i) => {
      const tr = body.rows[i] || body.insertRow();
      cells.forEach((text, j) => {
        const td = tr.cells[j] || tr.insertCell();
        if (td.textContent !== text) td.textContent = text;
      });
    });
  }
}

// A 4 x 4 table's cells from 16 numbers, row-major (or dashes).
function fill(table, values) {
  const cells = table.querySelectorAll("td");
  cells.forEach((td, i) => {
    td.textContent = values ? number(values[i], (i + 1) % 4 === 0 ? 3 : DIGITS) : "–";
  });
}
