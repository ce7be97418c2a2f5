// Rotafold's exports judged by other tools' code, run under node (tests/js/exports_test.sh):
//   node check_exports.mjs fold FILE.fold [--sheet]  rabbit-ear flattens every frame (its
//       frame_parent / frame_inherit) and validates it; with --sheet, every frame must be the
//       top level's mesh (same faces and edges) with only new coordinates and fold angles (and
//       assignments, "F" for a crease flat in the frame), and its edges away from the seam as
//       long as in the flat sheet to 1e-3 mm.
//   node check_exports.mjs gltf FILE.glb FRAMES  the Khronos glTF validator: no errors and no
//       warnings; one mesh with FRAMES morph targets and one animation of its weights.
// Prints what it checked; exits 1 on the first file that fails.

import { readFileSync } from "node:fs";
import ear from "rabbit-ear";
import validator from "gltf-validator";

function fail(message) {
    console.error(`FAIL: ${message}`);
    process.exit(1);
}

function checkFold(path, sheet) {
    const fold = JSON.parse(readFileSync(path, "utf8"));
    const frameCount = ear.graph.countFrames(fold);
    if (frameCount < 2) fail(`${path}: no folded frames`);
    const top = ear.graph.flattenFrame(fold, 0);
    const kinds = fold["rotafold:vertices_kind"];
    let worstIsometry = 0;
    for (let f = 0; f < frameCount; f += 1) {
        const frame = ear.graph.flattenFrame(fold, f);
        const problems = ear.graph.validate(frame);
        if (problems.length) fail(`${path}: frame ${f}: rabbit-ear: ${problems.slice(0, 5).join("; ")}`);
        if (!sheet) continue;
        if (f > 0) {
            const own = fold.file_frames[f - 1];
            const allowed = new Set(["frame_title", "frame_inherit", "frame_parent", "frame_classes",
                "frame_attributes", "vertices_coords", "edges_foldAngle", "edges_assignment"]);
            for (const key of Object.keys(own)) {
                if (!allowed.has(key) && !key.startsWith("rotafold:")) {
                    fail(`${path}: frame ${f} overrides ${key}`);
                }
            }
        }
        if (frame.faces_vertices.length !== top.faces_vertices.length
            || frame.edges_vertices.length !== top.edges_vertices.length
            || frame.vertices_coords.length !== top.vertices_coords.length
            || (f > 0 && frame.edges_foldAngle.length !== top.edges_vertices.length)) {
            fail(`${path}: frame ${f} is not the top level's mesh`);
        }
        if (f === 0) continue;
        // The frame against the flat sheet, away from the seam (apex and seam vertices moved).
        frame.edges_vertices.forEach(([a, b]) => {
            if (kinds[a] === "seam" || kinds[a] === "apex" || kinds[b] === "seam" || kinds[b] === "apex") return;
            const p = frame.vertices_coords[a], q = frame.vertices_coords[b];
            const u = top.vertices_coords[a], v = top.vertices_coords[b];
            const folded = Math.hypot(p[0] - q[0], p[1] - q[1], p[2] - q[2]);
            const flat = Math.hypot(u[0] - v[0], u[1] - v[1]);
            worstIsometry = Math.max(worstIsometry, Math.abs(folded - flat));
        });
    }
    // The file rounds coordinates to 1e-6 mm: two ends may each be off by √3/2 of that.
    if (sheet && worstIsometry > 1e-3 + 2e-6) {
        fail(`${path}: an edge away from the seam is ${worstIsometry} mm off its flat length`);
    }
    console.log(`${path}: rabbit-ear read and validated ${frameCount} frames`
        + (sheet ? `; one mesh of ${top.vertices_coords.length} vertices, ${top.faces_vertices.length}`
            + ` faces in every frame; isometry away from the seam ${worstIsometry.toExponential(3)} mm` : ""));
}

async function checkGltf(path, frames) {
    const bytes = new Uint8Array(readFileSync(path));
    const report = await validator.validateBytes(bytes, { maxIssues: 100 });
    const { numErrors, numWarnings, numInfos, messages } = report.issues;
    if (numErrors || numWarnings) {
        const shown = messages.filter((m) => m.severity <= 1).slice(0, 10)
            .map((m) => `${m.code} ${m.pointer ?? ""}: ${m.message}`);
        fail(`${path}: the glTF validator found ${numErrors} errors, ${numWarnings} warnings:\n  `
            + shown.join("\n  "));
    }
    // The JSON chunk of the GLB (or the .gltf itself).
    let json;
    if (bytes[0] === 0x67 && bytes[1] === 0x6c && bytes[2] === 0x54 && bytes[3] === 0x46) {
        const view = new DataView(bytes.buffer, bytes.byteOffset);
        const length = view.getUint32(12, true);
        json = JSON.parse(new TextDecoder().decode(bytes.subarray(20, 20 + length)));
    } else {
        json = JSON.parse(new TextDecoder().decode(bytes));
    }
    if (json.meshes.length !== 1) fail(`${path}: ${json.meshes.length} meshes, not one`);
    for (const primitive of json.meshes[0].primitives) {
        if ((primitive.targets ?? []).length !== frames) {
            fail(`${path}: a primitive has ${(primitive.targets ?? []).length} morph targets, not ${frames}`);
        }
    }
    if ((json.animations ?? []).length !== 1) fail(`${path}: not one animation`);
    const channel = json.animations[0].channels[0];
    if (channel.target.path !== "weights") fail(`${path}: the animation does not drive the weights`);
    console.log(`${path}: the Khronos glTF validator ${report.validatorVersion}: 0 errors, 0 warnings`
        + ` (${numInfos} infos); one mesh, ${frames} morph targets, one animation of its weights`);
}

const [kind, path, extra] = process.argv.slice(2);
if (kind === "fold") {
    checkFold(path, extra === "--sheet");
} else if (kind === "gltf") {
    await checkGltf(path, Number(extra));
} else {
    fail("usage: check_exports.mjs fold FILE [--sheet] | gltf FILE FRAMES");
}
