// Validate one glTF/glb with the Khronos glTF validator (npm gltf-validator);
// print its report's issue counts as one JSON line.
// Usage: NODE_PATH=.venv/node/node_modules node tests/tools/validate_gltf.cjs FILE.glb
const fs = require("fs");
const validator = require("gltf-validator");

const file = process.argv[2];
const data = new Uint8Array(fs.readFileSync(file));
validator.validateBytes(data, { maxIssues: 100 }).then((report) => {
  const issues = report.issues;
  const errors = issues.messages.filter((m) => m.severity === 0).map((m) => `${m.code} ${m.pointer || ""}: ${m.message}`);
  console.log(JSON.stringify({ errors: issues.numErrors, warnings: issues.numWarnings, infos: issues.numInfos,
                               hints: issues.numHints, first: errors.slice(0, 5), info: report.info }));
}, (err) => { console.error(`validator failed: ${err}`); process.exit(2); });
