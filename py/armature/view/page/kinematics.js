// The page's kinematics: each node's M_local from the kit's joint description, in JavaScript.
//
// The description (py/armature/view/description.py) gives every node its
// chain of factors in order; this module evaluates their formulas
// (py/armature/view/formula.py says what a formula is) and multiplies the
// factors, as OpenSCAD's translate() and rotate() and the kit's joints do:
//   {translate: [x, y, z]}            T(x, y, z), mm
//   {rotate: [x, y, z]}               Rz(z) Ry(y) Rx(x), degrees (OpenSCAD's extrinsic X, Y, Z)
//   {joint, kind, axis, value}        a turn about the unit axis (Rodrigues), or a slide along it
//   {matrix: [16, row-major]}         a fixed placement
// Matrices here are arrays of 16 numbers, row-major. Nothing here knows
// three.js: the page hands each M_local to its node's Object3D and three.js
// composes M_world = M_parent * M_local (matrixWorld).

const DEG = Math.PI / 180;

export const IDENTITY = Object.freeze([1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]);

const ARITY = { "+": 0, "*": 0, "-": 2, "/": 2, floor: 1, sin: 1, mod: 2, min: 0, max: 0 };

// The value of a formula: a number, a variable's name, or [op, arg, ...].
export function evaluate(formula, env) {
  if (typeof formula === "number") return formula;
  if (typeof formula === "string") {
    if (!(formula in env)) throw new Error(`formula variable ${formula} is not a parameter`);
    return env[formula];
  }
  if (!Array.isArray(formula) || !(formula[0] in ARITY)) {
    throw new Error(`formula ${JSON.stringify(formula)}: not a number, a variable or [op, ...]`);
  }
  const op = formula[0];
  const want = ARITY[op];
  const args = formula.slice(1).map((a) => evaluate(a, env));
  if ((want === 0 && args.length === 0) || (want > 0 && args.length !== want)) {
    throw new Error(`formula ${JSON.stringify(formula)}: ${op} takes ${want || "one or more"} arguments`);
  }
  switch (op) {
    case "+":
      return args.reduce((a, b) => a + b, 0);
    case "*":
      return args.reduce((a, b) => a * b, 1);
    case "-":
      return args[0] - args[1];
    case "/":
      return args[0] / args[1];
    case "floor":
      return Math.floor(args[0]);
    case "sin":
      return Math.sin(args[0] * DEG);
    case "mod":
      return args[0] - args[1] * Math.floor(args[0] / args[1]);
    case "min":
      return Math.min(...args);
    default:
      return Math.max(...args);
  }
}

// a * b, both row-major 4 x 4.
export function multiply(a, b) {
  const out = new Array(16);
  for (let r = 0; r < 4; r++) {
    for (let c = 0; c < 4; c++) {
      let s = 0;
      for (let k = 0; k < 4; k++) s += a[r * 4 + k] * b[k * 4 + c];
      out[r * 4 + c] = s;
    }
  }
  return out;
}

export function translation(x, y, z) {
  return [1, 0, 0, x, 0, 1, 0, y, 0, 0, 1, z, 0, 0, 0, 1];
}

function rx(a) {
  const c = Math.cos(a * DEG), s = Math.sin(a * DEG);
  return [1, 0, 0, 0, 0, c, -s, 0, 0, s, c, 0, 0, 0, 0, 1];
}

function ry(a) {
  const c = Math.cos(a * DEG), s = Math.sin(a * DEG);
  return [c, 0, s, 0, 0, 1, 0, 0, -s, 0, c, 0, 0, 0, 0, 1];
}

function rz(a) {
  const c = Math.cos(a * DEG), s = Math.sin(a * DEG);
  return [c, -s, 0, 0, s, c, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1];
}

// OpenSCAD's rotate([x, y, z]): about X, then Y, then Z (fixed axes).
export function rotation(x, y, z) {
  return multiply(multiply(rz(z), ry(y)), rx(x));
}

// A turn of `degrees` about the unit axis through the origin (Rodrigues: I + sin K + (1 - cos) K^2).
export function axisTurn(axis, degrees) {
  const n = Math.hypot(axis[0], axis[1], axis[2]);
  const [x, y, z] = [axis[0] / n, axis[1] / n, axis[2] / n];
  const s = Math.sin(degrees * DEG), t = 1 - Math.cos(degrees * DEG);
  const k = [0, -z, y, z, 0, -x, -y, x, 0];
  const k2 = new Array(9);
  for (let r = 0; r < 3; r++) {
    for (let c = 0; c < 3; c++) {
      let v = 0;
      for (let j = 0; j < 3; j++) v += k[r * 3 + j] * k[j * 3 + c];
      k2[r * 3 + c] = v;
    }
  }
  const m = IDENTITY.slice();
  for (let r = 0; r < 3; r++) {
    for (let c = 0; c < 3; c++) m[r * 4 + c] = (r === c ? 1 : 0) + s * k[r * 3 + c] + t * k2[r * 3 + c];
  }
  return m;
}

// One factor's matrix at the values of env.
export function factorMatrix(factor, env) {
  if (factor.translate) {
    const [x, y, z] = factor.translate.map((f) => evaluate(f, env));
    return translation(x, y, z);
  }
  if (factor.rotate) {
    const [x, y, z] = factor.rotate.map((f) => evaluate(f, env));
    return rotation(x, y, z);
  }
  if (factor.matrix) return factor.matrix.slice();
  const value = evaluate(factor.value, env);
  if (factor.kind === "prismatic") {
    const [x, y, z] = factor.axis;
    return translation(value * x, value * y, value * z);
  }
  return axisTurn(factor.axis, value);
}

// A node's M_local: the product of its factors, parent side first.
export function localMatrix(factors, env) {
  let m = IDENTITY.slice();
  for (const f of factors) m = multiply(m, factorMatrix(f, env));
  return m;
}

// The name of instance env.i: INSTANCES' literal parts and {formula, digits} parts.
export function instanceName(parts, env) {
  return parts
    .map((p) => {
      if (typeof p === "string") return p;
      const v = String(Math.round(evaluate(p.formula, env)));
      return v.padStart(p.digits || 1, "0");
    })
    .join("");
}

// Every node of the description at env, depth first, parents first:
// [{name, parent, symbol, drawn, color, factors, env}], a scene's instances built from its template.
export function expand(tree, env) {
  const out = [];
  const visit = (node, parent, prefix, scope) => {
    const name = prefix + node.name;
    out.push({ name, parent, symbol: node.symbol, drawn: node.drawn, color: node.color, factors: node.factors, env: scope });
    for (const child of node.children) visit(child, name, prefix, scope);
    const spec = node.instances;
    if (!spec) return;
    const count = Math.round(evaluate(spec.count, scope));
    for (let i = 0; i < count; i++) {
      const inner = { ...scope, i };
      const inst = instanceName(spec.name, inner);
      out.push({ name: inst, parent: name, symbol: spec.symbol, drawn: false, color: null, factors: [{ translate: spec.place }], env: inner });
      visit(spec.body, inst, `${inst}_`, inner);
    }
  };
  visit(tree, null, "", env);
  return out;
}

// The lecture's linear model table row of a world matrix (row-major): scale, OpenSCAD's rotate angles
// (extrinsic X, Y, Z, y in [-90, 90]) and translation, as py/armature/hierarchy/table.py splits it.
export function decompose(m) {
  const col = (c) => [m[c], m[4 + c], m[8 + c]];
  const scale = [0, 1, 2].map((c) => Math.hypot(...col(c)));
  const r = (i, j) => m[i * 4 + j] / scale[j];
  const det =
    m[0] * (m[5] * m[10] - m[6] * m[9]) - m[1] * (m[4] * m[10] - m[6] * m[8]) + m[2] * (m[4] * m[9] - m[5] * m[8]);
  if (det < 0) scale[0] = -scale[0];
  const rr = (i, j) => (j === 0 && det < 0 ? -r(i, j) : r(i, j));
  const y = Math.asin(Math.max(-1, Math.min(1, -rr(2, 0))));
  let x, z;
  if (Math.abs(Math.cos(y)) > 1e-9) {
    x = Math.atan2(rr(2, 1), rr(2, 2));
    z = Math.atan2(rr(1, 0), rr(0, 0));
  } else {
    x = 0;
    z = Math.atan2(-rr(0, 1), rr(1, 1));
  }
  return { scale, rotate: [x / DEG, y / DEG, z / DEG], translate: [m[3], m[7], m[11]] };
}
