// three.js against cgconform's conformance vectors (vectors/<ID>.json).
//
//   node check.mjs --vectors DIR [--json OUT] [--known FILE] [--ops MODULE.mjs] [--id ID ...]
//
// The judging rules (crosscheck/vectors_judge.py's `judge` and `run_test`, re-implemented), the known
// deviations and the command line are crosscheck/js/vectors.mjs's, shared with crosscheck/glmatrix.
// Every entry of OPS is (inputs, dtype) -> output, both in the spec's convention (quaternions
// [w, x, y, z], matrices as nested row-major lists for column vectors, radians, Euler sequences by the
// spec's names); the conversion to and from three's conventions (Quaternion(x, y, z, w), column-major
// Matrix4.elements, Euler orders, degrees in PerspectiveCamera) happens inside each entry and nowhere
// else. --ops replaces entries (planted bugs).
// Exit: 0 nothing fails (known deviations excepted), 1 something fails, 2 usage error or nothing judged.

import path from 'node:path';
import { fileURLToPath } from 'node:url';
import {
  CubicBezierCurve3, Euler, MathUtils, Matrix4, PerspectiveCamera, Quaternion, Vector3, Vector4,
  WebGLCoordinateSystem, WebGPUCoordinateSystem,
} from 'three';
import { Unsupported, isScript, main } from '../js/vectors.mjs';

const HERE = path.dirname(fileURLToPath(import.meta.url));

// --- conventions at the edge ---------------------------------------------------------------------

// three's math classes hold plain numbers (Vector3.x, Quaternion._x, ...) and Matrix4.elements is a plain
// Array: it computes in doubles only, so only the float64 groups are run (float32 ones are skipped)
const vec = (p) => new Vector3(p[0], p[1], p[2]);
const xyz = (v) => [v.x, v.y, v.z];
const quat = (q) => new Quaternion(q[1], q[2], q[3], q[0]);  // spec [w, x, y, z] -> three (x, y, z, w)
const wxyz = (q) => [q.w, q.x, q.y, q.z];                     // three -> spec
// nested row-major M[i][j] (column vectors) <-> three's column-major Matrix4.elements[j * 4 + i]
const colMajor = (M) => M[0].flatMap((_, j) => M.map((row) => row[j]));
const pad = (R) => [...R.map((r) => [...r, 0]), [0, 0, 0, 1]];  // a 3x3 as the upper left of a Matrix4
const mat4 = (M) => new Matrix4().fromArray(colMajor(M.length === 3 ? pad(M) : M));
const rows = (m, k = 4) => Array.from({ length: k }, (_, i) => Array.from({ length: k }, (_, j) => m.elements[j * 4 + i]));

// Euler sequences. three's order 'ABC' is the matrix R_A(a) R_B(b) R_C(c) (Matrix4.makeRotationFromEuler,
// Quaternion.setFromEuler), a, b, c its angles about A, B, C (Euler.x, .y, .z by axis): the spec's intrinsic
// 'ABC'(a, b, c) = R_A(a) R_B(b) R_C(c), and its extrinsic 'cba'(c, b, a) = R_A(a) R_B(b) R_C(c) too. So
// 'XYZ' is three's 'XYZ' and 'zyx' is three's 'XYZ' as well; in both the spec's n-th angle is three's angle
// about the axis seq[n]. three has the 6 Tait-Bryan orders only; the 12 proper Euler sequences ('XYX',
// 'zxz', ...) are not expressible. A string that is no spec sequence is handed to three unchanged.
const TAIT_BRYAN = ['XYZ', 'XZY', 'YXZ', 'YZX', 'ZXY', 'ZYX'];
const PROPER = ['XYX', 'XZX', 'YXY', 'YZY', 'ZXZ', 'ZYZ'];
function order(seq) {
  const up = seq.toUpperCase(), intrinsic = seq === up, extrinsic = seq === seq.toLowerCase();
  if (PROPER.includes(up) && (intrinsic || extrinsic)) throw new Unsupported(`three's Euler has no proper Euler order ${seq}`);
  if (!TAIT_BRYAN.includes(up) || !(intrinsic || extrinsic)) return null;
  return intrinsic ? up : [...up].reverse().join('');
}
function euler(angles, seq) {
  const o = order(seq);
  if (o === null) return new Euler(angles[0], angles[1], angles[2], seq);  // no spec sequence: as given
  const e = new Euler(0, 0, 0, o);
  [...seq.toLowerCase()].forEach((ax, n) => { e[ax] = angles[n]; });
  return e;
}
const anglesOf = (e, seq) => (order(seq) === null ? [e.x, e.y, e.z] : [...seq.toLowerCase()].map((ax) => e[ax]));
const threeOrder = (seq) => order(seq) ?? seq;

// the conversions and three itself, for --ops modules (which cannot resolve three from elsewhere)
export const edge = { vec, xyz, quat, wxyz, colMajor, mat4, rows, order: threeOrder, euler, anglesOf };
export { Euler, Matrix4, Quaternion, Vector3, Vector4 };

const v3 = (fn) => (I, d) => xyz(fn(I, d));

export const OPS = {
  'euclid.dot': (I) => vec(I.P).dot(vec(I.Q)),
  'euclid.cross': v3((I) => new Vector3().crossVectors(vec(I.P), vec(I.Q))),
  'euclid.norm': (I) => vec(I.P).length(),
  'euclid.distance': (I) => vec(I.A).distanceTo(vec(I.B)),
  'euclid.normalize': v3((I) => vec(I.P).normalize()),
  'euclid.angle': (I) => vec(I.P).angleTo(vec(I.Q)),
  // projectOnVector(v) is v (v . this) / |v|^2 (the zero vector for v = 0); reflect(normal) is
  // this - 2 (this . normal) normal, documented for a normalized normal: plane.reflect's form
  'euclid.vector_projection': v3((I) => vec(I.A).projectOnVector(vec(I.B))),
  'plane.reflect': v3((I) => vec(I.v).reflect(vec(I.n))),
  'affine.point_difference': v3((I) => new Vector3().subVectors(vec(I.B), vec(I.A))),
  'affine.point_plus_vector': v3((I) => new Vector3().addVectors(vec(I.A), vec(I.P))),
  'affine.vector_sum': v3((I) => new Vector3().addVectors(vec(I.P), vec(I.Q))),
  'affine.scalar_multiple': v3((I) => vec(I.P).multiplyScalar(I.a)),
  // lerpVectors is v1 + (v2 - v1) alpha: line.parametric's form exactly; three's only interpolation of
  // points, so mapped to interpolate's (1 - t) A + t B too (the same function in exact arithmetic)
  'affine.interpolate': v3((I) => new Vector3().lerpVectors(vec(I.A), vec(I.B), I.t)),
  'line.parametric': v3((I) => new Vector3().lerpVectors(vec(I.A), vec(I.B), I.t)),
  // CubicBezierCurve3.getPoint weights v0..v3 by (1-t)^3, 3t(1-t)^2, 3t^2(1-t), t^3 (core Interpolations)
  'bezier.cubic': v3((I) => new CubicBezierCurve3(...I.points.map(vec)).getPoint(I.u)),

  // multiplyQuaternions(a, b) is Hamilton's a b (w = aw bw - a.b, v = aw bv + bw av + av x bv)
  'quat.mul': (I) => wxyz(new Quaternion().multiplyQuaternions(quat(I.p), quat(I.q))),
  'quat.conjugate': (I) => wxyz(quat(I.q).conjugate()),
  'quat.norm': (I) => quat(I.q).length(),
  'quat.to_matrix': (I) => rows(new Matrix4().makeRotationFromQuaternion(quat(I.q)), 3),
  'quat.from_matrix': (I) => wxyz(new Quaternion().setFromRotationMatrix(mat4(I.R))),
  'quat.from_axis_angle': (I) => wxyz(new Quaternion().setFromAxisAngle(vec(I.axis), I.angle)),
  'quat.rotate': v3((I) => vec(I.v).applyQuaternion(quat(I.q))),
  // slerpQuaternions(qa, qb, t) is copy(qa).slerp(qb, t): both three entry points in one
  'quat.slerp': (I) => wxyz(new Quaternion().slerpQuaternions(quat(I.q1), quat(I.q2), I.u)),
  // rotation.align: setFromUnitVectors (documented for normalized vectors, so a and b are normalised first
  // with Vector3.normalize: the spec takes any length), then makeRotationFromQuaternion for the matrix
  'rotation.align': (I) => {
    const q = new Quaternion().setFromUnitVectors(vec(I.a).normalize(), vec(I.b).normalize());
    return rows(new Matrix4().makeRotationFromQuaternion(q), 3);
  },
  'axis_angle.to_matrix': (I) => rows(new Matrix4().makeRotationAxis(vec(I.axis), I.angle), 3),
  'rotation.x': (I) => rows(new Matrix4().makeRotationX(I.angle), 3),
  'rotation.y': (I) => rows(new Matrix4().makeRotationY(I.angle), 3),
  'rotation.z': (I) => rows(new Matrix4().makeRotationZ(I.angle), 3),
  'transform.rotate_x': (I) => rows(new Matrix4().makeRotationX(I.angle)),
  'transform.rotate_y': (I) => rows(new Matrix4().makeRotationY(I.angle)),
  'transform.rotate_z': (I) => rows(new Matrix4().makeRotationZ(I.angle)),
  'transform.translation': (I) => rows(new Matrix4().makeTranslation(...I.t)),
  'transform.scale': (I) => rows(new Matrix4().makeScale(...I.s)),
  // multiplyMatrices(a, b) = a b for column vectors (b applied first)
  'transform.compose': (I) => rows(new Matrix4().multiplyMatrices(mat4(I.A), mat4(I.B))),
  'transform.invert': (I) => rows(mat4(I.M).invert()),
  'transform.apply': (I) => {
    const p = new Vector4(...I.P).applyMatrix4(mat4(I.M));
    return [p.x, p.y, p.z, p.w];
  },

  // makePerspective(left, right, top, bottom, near, far, coordinateSystem) (top before bottom): WebGL's is
  // glFrustum's, depth in [-1, 1] (view.frustum); WebGPU's, depth in [0, 1], is view.frustum_zo's.
  // makeOrthographic likewise: view.ortho and view.ortho_zo
  'view.frustum': (I) => rows(new Matrix4().makePerspective(I.left, I.right, I.top, I.bottom, I.near, I.far, WebGLCoordinateSystem)),
  'view.frustum_zo': (I) => rows(new Matrix4().makePerspective(I.left, I.right, I.top, I.bottom, I.near, I.far, WebGPUCoordinateSystem)),
  'view.ortho': (I) => rows(new Matrix4().makeOrthographic(I.left, I.right, I.top, I.bottom, I.near, I.far, WebGLCoordinateSystem)),
  'view.ortho_zo': (I) => rows(new Matrix4().makeOrthographic(I.left, I.right, I.top, I.bottom, I.near, I.far, WebGPUCoordinateSystem)),
  // gluPerspective's matrix is three's PerspectiveCamera(fov in degrees, aspect, near, far).projectionMatrix:
  // updateProjectionMatrix takes top = near tan(fov / 2), the frustum of width aspect 2 top, and
  // makePerspective (WebGL): three's own path from fovy to the matrix (Matrix4 has no fovy form)
  'view.perspective': (I) => rows(new PerspectiveCamera(I.fovy * MathUtils.RAD2DEG, I.aspect, I.near, I.far).projectionMatrix),
  // Matrix4.lookAt(eye, target, up) sets only a rotation, the object's orientation: columns x = up x z / |..|,
  // y = z x x, z = (eye - target) / |..|, +z toward the eye. Those are the spec's s, u and -f, so the rotation
  // is the view matrix's 3x3 transposed (eye space to world). gluLookAt's V is its inverse after moving the
  // eye to the origin: V = R^T T(-eye), composed of three's transpose (exact, the inverse of a rotation),
  // makeTranslation and multiply (the translation column is the spec's -s.E, -u.E, f.E as three dot products)
  'view.look_at': (I) => {
    const R = new Matrix4().lookAt(vec(I.eye), vec(I.target), vec(I.up));
    return rows(R.transpose().multiply(new Matrix4().makeTranslation(-I.eye[0], -I.eye[1], -I.eye[2])));
  },

  'euler.to_matrix': (I) => rows(new Matrix4().makeRotationFromEuler(euler(I.angles, I.seq)), 3),
  'euler.to_quat': (I) => wxyz(new Quaternion().setFromEuler(euler(I.angles, I.seq))),
  'euler.from_matrix': (I) => anglesOf(new Euler().setFromRotationMatrix(mat4(I.R), threeOrder(I.seq)), I.seq),
  'euler.from_quat': (I) => anglesOf(new Euler().setFromQuaternion(quat(I.q), threeOrder(I.seq)), I.seq),
};

// the judge, for tests that check the rules on their own (tests/test_threejs.py)
export { judge } from '../js/vectors.mjs';

// run only as a script (the planted-bug module imports OPS from here)
if (isScript(import.meta)) {
  main({
    name: 'three',
    packageJson: path.join(HERE, 'node_modules', 'three', 'package.json'),
    ops: OPS,
    dtypes: ['float64'],
    load: (url) => import(url),
  });
}
