// gl-matrix against cgconform's conformance vectors (vectors/<ID>.json).
//
//   node check.mjs --vectors DIR [--json OUT] [--known FILE] [--ops MODULE.mjs] [--id ID ...]
//
// The judging rules (crosscheck/vectors_judge.py's `judge` and `run_test`, re-implemented), the known
// deviations and the command line are crosscheck/js/vectors.mjs's, shared with crosscheck/threejs.
// Every entry of OPS is (inputs, dtype) -> output, both in the spec's convention (quaternions
// [w, x, y, z], matrices as nested row-major lists for column vectors, radians); the conversion to
// and from gl-matrix's conventions (quaternions [x, y, z, w], column-major flat matrices, degrees in
// quat.fromEuler) happens inside each entry and nowhere else. --ops replaces entries (planted bugs).
// Exit: 0 nothing fails (known deviations excepted), 1 something fails, 2 usage error or nothing judged.

import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { glMatrix, mat2, mat3, mat4, quat, vec3, vec4 } from 'gl-matrix';
import { Refused, Unsupported, flat, isScript, main } from '../js/vectors.mjs';

const HERE = path.dirname(fileURLToPath(import.meta.url));

// --- conventions at the edge ---------------------------------------------------------------------

// gl-matrix's storage for the group's dtype: Float32Array (its default) for float32, Array for float64
const arr = (v, dtype) => (dtype === 'float32' ? Float32Array.from(flat(v)) : flat(v));
const wxyz = (q) => [q[3], q[0], q[1], q[2]];                      // gl-matrix [x,y,z,w] -> spec
const xyzw = (q, dtype) => arr([q[1], q[2], q[3], q[0]], dtype);   // spec [w,x,y,z] -> gl-matrix
// row-major nested R (R[i][j], column vectors) <-> gl-matrix's column-major flat m[j*n + i]
const colMajor = (R, dtype) => arr(R[0].map((_, j) => R.map((row) => row[j])), dtype);
const rows = (m, n, k = n) => Array.from({ length: k }, (_, i) => Array.from({ length: k }, (_, j) => m[j * n + i]));
const list = (v) => Array.from(v);
const ok = (r) => { if (r === null) throw new Refused('gl-matrix returned null'); return r; };
const RAD2DEG = 180 / Math.PI;

function v3(f) { // a vec3 -> vec3 or (vec3, vec3) -> vec3 function of gl-matrix, names of the spec's inputs
  return (...names) => (I, d) => list(f(vec3.create(), ...names.map((n) => arr(I[n], d))));
}

// the conversions and gl-matrix itself, for --ops modules (which cannot resolve gl-matrix from elsewhere)
export const edge = { arr, wxyz, xyzw, colMajor, rows, list };
export { glMatrix, mat2, mat3, mat4, quat, vec3, vec4 };

export const OPS = {
  'euclid.dot': (I, d) => vec3.dot(arr(I.P, d), arr(I.Q, d)),
  'euclid.cross': v3(vec3.cross)('P', 'Q'),
  'euclid.norm': (I, d) => vec3.length(arr(I.P, d)),
  'euclid.distance': (I, d) => vec3.distance(arr(I.A, d), arr(I.B, d)),
  'euclid.normalize': v3(vec3.normalize)('P'),
  'euclid.angle': (I, d) => vec3.angle(arr(I.P, d), arr(I.Q, d)),
  'affine.point_difference': v3(vec3.subtract)('B', 'A'),
  'affine.point_plus_vector': v3(vec3.add)('A', 'P'),
  'affine.vector_sum': v3(vec3.add)('P', 'Q'),
  'affine.scalar_multiple': (I, d) => list(vec3.scale(vec3.create(), arr(I.P, d), I.a)),
  // vec3.lerp is A + t (B - A): line.parametric's form exactly; the same function as interpolate's
  // (1 - t) A + t B in exact arithmetic, so mapped there too (its exact endpoints are a finding)
  'affine.interpolate': (I, d) => list(vec3.lerp(vec3.create(), arr(I.A, d), arr(I.B, d), I.t)),
  'line.parametric': (I, d) => list(vec3.lerp(vec3.create(), arr(I.A, d), arr(I.B, d), I.t)),
  // vec3.bezier weights a, b, c, d by (1-t)^3, 3t(1-t)^2, 3t^2(1-t), t^3: the spec's Bernstein form
  'bezier.cubic': (I, d) => list(vec3.bezier(vec3.create(), ...I.points.map((p) => arr(p, d)), I.u)),

  'quat.mul': (I, d) => wxyz(quat.multiply(quat.create(), xyzw(I.p, d), xyzw(I.q, d))),
  'quat.conjugate': (I, d) => wxyz(quat.conjugate(quat.create(), xyzw(I.q, d))),
  'quat.inverse': (I, d) => wxyz(quat.invert(quat.create(), xyzw(I.q, d))),
  'quat.norm': (I, d) => quat.length(xyzw(I.q, d)),
  'quat.to_matrix': (I, d) => rows(mat3.fromQuat(mat3.create(), xyzw(I.q, d)), 3),
  'quat.from_matrix': (I, d) => wxyz(quat.fromMat3(quat.create(), colMajor(I.R, d))),
  'quat.from_axis_angle': (I, d) => wxyz(quat.setAxisAngle(quat.create(), arr(I.axis, d), I.angle)),
  'quat.to_axis_angle': (I, d) => {
    // getAxisAngle's angle is 2 acos(w), in [0, 2 pi]; the spec's is in [0, pi]: the same rotation
    // is (2 pi - angle, -axis), converted here
    // (exact, by Sterbenz: gl-matrix's 2 acos(-1) is 2 Math.PI, so Math.PI stands for pi here as in
    // its own acos). Its docs: "[0, 0, 1] and -90 ... [0, 0, 1] and 270. This method favors the latter".
    // Its fallback axis e_x (for sin(angle / 2) <= glMatrix.EPSILON) is the spec's at v = 0: kept.
    const axis = vec3.create();
    const a = quat.getAxisAngle(axis, xyzw(I.q, d));
    if (a <= Math.PI) return [a, axis[0], axis[1], axis[2]];
    const s = Math.sin(a / 2) > glMatrix.EPSILON ? -1 : 1;  // its test for "axis = v / sin(angle / 2)"
    return [2 * Math.PI - a, s * axis[0], s * axis[1], s * axis[2]];
  },
  'quat.rotate': (I, d) => list(vec3.transformQuat(vec3.create(), arr(I.v, d), xyzw(I.q, d))),
  'quat.slerp': (I, d) => wxyz(quat.slerp(quat.create(), xyzw(I.q1, d), xyzw(I.q2, d), I.u)),
  // rotation.align: quat.rotationTo (documented for unit vectors, so a and b are normalised first with
  // vec3.normalize: the spec takes any length), then mat3.fromQuat for the matrix
  'rotation.align': (I, d) => {
    const a = vec3.normalize(vec3.create(), arr(I.a, d));
    const b = vec3.normalize(vec3.create(), arr(I.b, d));
    return rows(mat3.fromQuat(mat3.create(), quat.rotationTo(quat.create(), a, b)), 3);
  },
  // Rodrigues: mat4.fromRotation(rad, axis), the top-left 3x3 (it returns null for |axis| < 1e-6)
  'axis_angle.to_matrix': (I, d) => rows(ok(mat4.fromRotation(mat4.create(), I.angle, arr(I.axis, d))), 4, 3),
  'rotation.x': (I) => rows(mat4.fromXRotation(mat4.create(), I.angle), 4, 3),
  'rotation.y': (I) => rows(mat4.fromYRotation(mat4.create(), I.angle), 4, 3),
  'rotation.z': (I) => rows(mat4.fromZRotation(mat4.create(), I.angle), 4, 3),
  'rotation.2d': (I) => rows(mat2.fromRotation(mat2.create(), I.angle), 2),
  'transform.rotate_x': (I) => rows(mat4.fromXRotation(mat4.create(), I.angle), 4),
  'transform.rotate_y': (I) => rows(mat4.fromYRotation(mat4.create(), I.angle), 4),
  'transform.rotate_z': (I) => rows(mat4.fromZRotation(mat4.create(), I.angle), 4),
  'transform.translation': (I, d) => rows(mat4.fromTranslation(mat4.create(), arr(I.t, d)), 4),
  'transform.scale': (I, d) => rows(mat4.fromScaling(mat4.create(), arr(I.s, d)), 4),
  // mat4.multiply(out, a, b) = a b for column vectors (b applied first), in either layout
  'transform.compose': (I, d) => rows(mat4.multiply(mat4.create(), colMajor(I.A, d), colMajor(I.B, d)), 4),
  // mat4.invert returns null for a zero determinant: gl-matrix's only refusal, read as raising
  'transform.invert': (I, d) => rows(ok(mat4.invert(mat4.create(), colMajor(I.M, d))), 4),
  'transform.apply': (I, d) => list(vec4.transformMat4(vec4.create(), arr(I.P, d), colMajor(I.M, d))),
  // perspective = perspectiveNO, ortho = orthoNO: OpenGL's depth range [-1, 1], the spec's choice
  'view.perspective': (I) => rows(mat4.perspectiveNO(mat4.create(), I.fovy, I.aspect, I.near, I.far), 4),
  'view.frustum': (I) => rows(mat4.frustum(mat4.create(), I.left, I.right, I.bottom, I.top, I.near, I.far), 4),
  'view.ortho': (I) => rows(mat4.orthoNO(mat4.create(), I.left, I.right, I.bottom, I.top, I.near, I.far), 4),
  'view.ortho_zo': (I) => rows(mat4.orthoZO(mat4.create(), I.left, I.right, I.bottom, I.top, I.near, I.far), 4),
  // lookAt(eye, center, up) builds rows s, u, -f with f = (center - eye)/|..|, as gluLookAt and the spec
  'view.look_at': (I, d) => rows(mat4.lookAt(mat4.create(), arr(I.eye, d), arr(I.target, d), arr(I.up, d)), 4),
  'euler.to_quat': (I, d) => {
    // quat.fromEuler(x, y, z), in degrees, is q_z(z) q_y(y) q_x(x) (read off its source and checked
    // against the spec's statement): the spec's extrinsic 'xyz'(a, b, c) = q_z(c) q_y(b) q_x(a), which
    // is also intrinsic 'ZYX'(a, b, c) = q_z(a) q_y(b) q_x(c). No other sequence has a gl-matrix function.
    const [a, b, c] = I.angles.map((t) => t * RAD2DEG);
    const xyz = { xyz: [a, b, c], ZYX: [c, b, a] }[I.seq];
    if (!xyz) throw new Unsupported(`quat.fromEuler has no sequence ${I.seq}`);
    return wxyz(quat.fromEuler(quat.create(), ...xyz));
  },
};

// the judge, for tests that check the rules on their own (tests/test_glmatrix.py)
export { judge } from '../js/vectors.mjs';

// run only as a script (the planted-bug module imports OPS from here)
if (isScript(import.meta)) {
  main({
    name: 'gl-matrix',
    packageJson: path.join(HERE, 'node_modules', 'gl-matrix', 'package.json'),
    ops: OPS,
    dtypes: ['float64', 'float32'],
    // float64: plain Arrays; float32: Float32Array, gl-matrix's default storage
    useDtype: (dtype) => glMatrix.setMatrixArrayType(dtype === 'float32' ? Float32Array : Array),
    load: (url) => import(url),
  });
}
