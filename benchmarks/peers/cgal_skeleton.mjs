// Peer for benchmarks/roofs.py: CGAL's straight skeleton, compiled to WebAssembly in the
// npm package straight-skeleton (3.0.0), timed inside node on the polygons given on stdin
// as JSON (outer rings, counter-clockwise, open). Prints {"seconds", "built", "failed"}.
// The package is built for browsers; two globals let it load in node.
globalThis.self = globalThis;
globalThis.window = globalThis;
const { default: pkg } = await import("straight-skeleton");
const { SkeletonBuilder } = pkg;
await SkeletonBuilder.init();

const chunks = [];
for await (const chunk of process.stdin) chunks.push(chunk);
const polygons = JSON.parse(Buffer.concat(chunks).toString()).map((ring) => [[...ring, ring[0]]]);
for (const p of polygons.slice(0, 200)) SkeletonBuilder.buildFromPolygon(p); // warm-up
let built = 0;
let failed = 0;
const t0 = process.hrtime.bigint();
for (const p of polygons) {
  let result = null;
  try {
    result = SkeletonBuilder.buildFromPolygon(p);
  } catch {
    result = null;
  }
  if (result === null) failed += 1;
  else built += 1;
}
const seconds = Number(process.hrtime.bigint() - t0) / 1e9;
console.log(JSON.stringify({ seconds, built, failed }));
