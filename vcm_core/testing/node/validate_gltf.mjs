// Validate glTF/GLB files with the Khronos glTF-Validator; print one JSON report per file.
// Usage (as vcm_core.testing.gltf runs it, so that packages resolve from the folder
// holding node_modules): node --input-type=module - FILE... < validate_gltf.mjs
import { readFile } from "node:fs/promises";
import { createRequire } from "node:module";
import path from "node:path";

const require = createRequire(import.meta.url);
const validator = require("gltf-validator");

let failed = false;
for (const file of process.argv.slice(2)) {
  const data = new Uint8Array(await readFile(file));
  const report = await validator.validateBytes(data, {
    uri: path.basename(file),
    maxIssues: 200,
    externalResourceFunction: (uri) =>
      readFile(path.resolve(path.dirname(file), decodeURIComponent(uri))).then((b) => new Uint8Array(b)),
  });
  const out = {
    file,
    errors: report.issues.numErrors,
    warnings: report.issues.numWarnings,
    infos: report.issues.numInfos,
    messages: report.issues.messages.map((m) => ({ code: m.code, severity: m.severity, pointer: m.pointer, message: m.message })),
  };
  console.log(JSON.stringify(out));
  if (out.errors > 0) failed = true;
}
// exitCode, not exit(): exit() cuts off what is still queued for a piped stdout (64 kB).
process.exitCode = failed ? 1 : 0;
