// What the three.js readers of tests/node share: loading three (and one of
// its addons) or skipping, and the folder's <name>.expect.json files.
// Exit 77 (CTest: skipped) when three is not installed or there is nothing
// to read.
import { readdirSync, readFileSync } from 'node:fs';
import { join } from 'node:path';

export async function loadThree(addon) {
  try {
    return { THREE: await import('three'), addon: await import(`three/addons/loaders/${addon}.js`) };
  } catch (e) {
    console.log(`skipped: three is not installed (${e.code ?? e.message}); see tests/node/install.sh`);
    process.exit(77);
  }
}

export function expectations(dir) {
  const names = readdirSync(dir).filter((f) => f.endsWith('.expect.json')).sort();
  if (names.length === 0) {
    console.log(`skipped: no .expect.json in ${dir}`);
    process.exit(77);
  }
  return names.map((name) => JSON.parse(readFileSync(join(dir, name), 'utf8')));
}

// The largest difference of got from want, relative to max(1, |want|) per
// component; rotations (quaternions) up to sign.
export function difference(got, want, rotation) {
  const one = (sign) => Math.max(...want.map((w, i) => Math.abs(sign * got[i] - w) / Math.max(1, Math.abs(w))));
  return rotation ? Math.min(one(1), one(-1)) : one(1);
}
