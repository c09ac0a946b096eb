// Validates .glb/.gltf files with the Khronos glTF validator (npm package gltf-validator).
//
// Usage: node tools/gltf-validator/validate.mjs FILE...
// Prints one line of JSON per file:
//   {"file":..., "validatorVersion":..., "numErrors":0, "numWarnings":0, "numInfos":1,
//    "numHints":0, "messages":[{"code":..., "severity":"info", "message":..., "pointer":...}]}
// Exits 1 when any file has an error or a warning or cannot be read or validated, 2 on bad usage,
// 0 otherwise (infos and hints are listed but do not fail).
import { readFile } from "node:fs/promises";
import * as validator from "gltf-validator";

const severityName = ["error", "warning", "info", "hint"];

async function validateOne(file) {
  const bytes = new Uint8Array(await readFile(file));
  const report = await validator.validateBytes(bytes, {
    uri: file,
    maxIssues: 0, // every issue, not the first 100
    writeTimestamp: false,
  });
  const issues = report.issues;
  return {
    file,
    validatorVersion: report.validatorVersion,
    numErrors: issues.numErrors,
    numWarnings: issues.numWarnings,
    numInfos: issues.numInfos,
    numHints: issues.numHints,
    messages: issues.messages.map((m) => ({
      code: m.code,
      severity: severityName[m.severity] ?? String(m.severity),
      message: m.message,
      ...(m.pointer !== undefined ? { pointer: m.pointer } : {}),
      ...(m.offset !== undefined ? { offset: m.offset } : {}),
    })),
  };
}

const files = process.argv.slice(2);
if (files.length === 0) {
  console.error("usage: node validate.mjs FILE...");
  process.exit(2);
}

let failed = false;
for (const file of files) {
  let summary;
  try {
    summary = await validateOne(file);
  } catch (error) {
    // The validator rejects only input it cannot parse at all (or the file cannot be read).
    summary = { file, numErrors: 1, numWarnings: 0, numInfos: 0, numHints: 0,
                messages: [{ code: "CANNOT_VALIDATE", severity: "error", message: String(error) }] };
  }
  if (summary.numErrors > 0 || summary.numWarnings > 0) failed = true;
  console.log(JSON.stringify(summary));
}
process.exit(failed ? 1 : 0);
