// Writes Foxglove's JSON schemas that dg-report's MCAP export names into OUT_DIR/foxglove/, from
// the pinned @foxglove/schemas package, so the file carries exactly the schemas Foxglove knows.
const fs = require("node:fs");
const path = require("node:path");
const schemas = require("@foxglove/schemas/jsonschema");

const out = path.join(process.argv[2], "foxglove");
fs.mkdirSync(out, { recursive: true });
for (const name of ["SceneUpdate", "PointCloud"]) fs.writeFileSync(path.join(out, `${name}.json`), JSON.stringify(schemas[name]));
