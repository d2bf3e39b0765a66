// The Khronos glTF validator on every .glb and .gltf of a folder (animix's
// writer output, tests/test_gltf_write.c): fails on any error or warning.
// Exit 77 (CTest: skipped) when the validator is not installed or the folder
// has no glTF file.
import { readFileSync, readdirSync } from 'node:fs';
import { join } from 'node:path';

let validator;
try {
  validator = (await import('gltf-validator')).default;
} catch (e) {
  console.log(`skipped: gltf-validator is not installed (${e.code ?? e.message}); see tests/node/install.sh`);
  process.exit(77);
}
const dir = process.argv[2];
const files = readdirSync(dir).filter((f) => f.endsWith('.glb') || f.endsWith('.gltf')).sort();
if (files.length === 0) {
  console.log(`skipped: no glTF file in ${dir}`);
  process.exit(77);
}
let bad = 0;
for (const name of files) {
  const path = join(dir, name);
  const report = await validator.validateBytes(new Uint8Array(readFileSync(path)), {
    uri: name,
    maxIssues: 50,
    externalResourceFunction: (uri) => Promise.resolve(new Uint8Array(readFileSync(join(dir, decodeURIComponent(uri))))),
  });
  const i = report.issues;
  console.log(`${name}: ${i.numErrors} errors, ${i.numWarnings} warnings, ${i.numInfos} infos, ${i.numHints} hints`);
  for (const m of i.messages)
    if (m.severity <= 1) console.log(`  ${m.severity === 0 ? 'error' : 'warning'} ${m.code} ${m.pointer ?? ''}: ${m.message}`);
  if (i.numErrors > 0 || i.numWarnings > 0) bad++;
}
console.log(`${files.length} files validated, ${bad} with errors or warnings`);
process.exit(bad ? 1 : 0);
