// Load glTF/GLB files with three.js's GLTFLoader, as a browser player would, and
// print what it built: meshes with their morph targets, skins, and animation clips.
// Usage (as vcm_core.testing.gltf runs it, so that packages resolve from the folder
// holding node_modules): node --input-type=module - FILE... < load_three.mjs
import { readFile } from "node:fs/promises";
// Node has no DOM: GLTFLoader reads embedded images through createImageBitmap, which is
// given here as a stand-in that decodes nothing (the check is of what the loader builds).
globalThis.self ??= globalThis;
globalThis.createImageBitmap ??= async () => ({ width: 1, height: 1, close() {} });
const { GLTFLoader } = await import("three/examples/jsm/loaders/GLTFLoader.js");
import { AnimationMixer } from "three";

let failed = false;
for (const file of process.argv.slice(2)) {
  const bytes = await readFile(file);
  const data = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength);
  try {
    const gltf = await new Promise((resolve, reject) => new GLTFLoader().parse(data, "", resolve, reject));
    const meshes = [];
    gltf.scene.traverse((o) => {
      if (!o.isMesh) return;
      meshes.push({
        name: o.name,
        skinned: Boolean(o.isSkinnedMesh),
        bones: o.isSkinnedMesh ? o.skeleton.bones.length : 0,
        boneNames: o.isSkinnedMesh ? o.skeleton.bones.map((b) => b.name) : [],
        vertices: o.geometry.attributes.position.count,
        instances: o.isInstancedMesh ? o.count : 0,
        morphTargets: o.morphTargetDictionary ? Object.keys(o.morphTargetDictionary) : [],
      });
    });
    // Play each clip to its middle, to prove its tracks bind to the loaded objects.
    const mixer = new AnimationMixer(gltf.scene);
    const clips = gltf.animations.map((clip) => {
      const action = mixer.clipAction(clip);
      action.play();
      mixer.setTime(clip.duration / 2);
      const bound = action._propertyBindings.filter((b) => b && b.binding && b.binding.node).length;
      action.stop();
      return { name: clip.name, duration: clip.duration, tracks: clip.tracks.length, bound,
               trackNames: clip.tracks.map((t) => t.name) };
    });
    console.log(JSON.stringify({ file, ok: true, meshes, clips }));
  } catch (err) {
    failed = true;
    console.log(JSON.stringify({ file, ok: false, error: String(err && err.message ? err.message : err) }));
  }
}
// exitCode, not exit(): exit() cuts off what is still queued for a piped stdout (64 kB).
process.exitCode = failed ? 1 : 0;
