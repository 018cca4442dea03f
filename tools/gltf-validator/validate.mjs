// Validates glTF/GLB files with the Khronos validator; prints one JSON line per file with the
// error, warning and info counts and the first messages. Exit code 0 even for invalid files:
// the caller decides. Usage: node validate.mjs FILE...
import { readFileSync } from "node:fs";
import validator from "gltf-validator";

for (const path of process.argv.slice(2)) {
  const bytes = new Uint8Array(readFileSync(path));
  const report = await validator.validateBytes(bytes, { maxIssues: 50 });
  const issues = report.issues;
  console.log(
    JSON.stringify({
      path,
      errors: issues.numErrors,
      warnings: issues.numWarnings,
      infos: issues.numInfos,
      messages: issues.messages.slice(0, 10).map((m) => `${m.severity}:${m.code}:${m.pointer ?? ""}:${m.message}`),
    }),
  );
}
