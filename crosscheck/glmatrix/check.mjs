// gl-matrix against cgconform's conformance vectors (vectors/<ID>.json).
//
//   node check.mjs --vectors DIR [--json OUT] [--known FILE] [--ops MODULE.mjs] [--id ID ...]
//
// The judging rules are those of crosscheck/vectors.py (`judge`, `run_test`), re-implemented here.
// Every entry of OPS is (inputs, dtype) -> output, both in the spec's convention (quaternions
// [w, x, y, z], matrices as nested row-major lists for column vectors, radians); the conversion to
// and from gl-matrix's conventions (quaternions [x, y, z, w], column-major flat matrices, degrees in
// quat.fromEuler) happens inside each entry and nowhere else. --ops replaces entries (planted bugs).
// Exit: 0 nothing fails (known deviations excepted), 1 something fails, 2 usage error.

import fs from 'node:fs';
import path from 'node:path';
import { pathToFileURL, fileURLToPath } from 'node:url';
import { glMatrix, mat2, mat3, mat4, quat, vec3, vec4 } from 'gl-matrix';

const HERE = path.dirname(fileURLToPath(import.meta.url));

// --- conventions at the edge ---------------------------------------------------------------------

class Unsupported extends Error {}     // a test this mapping cannot express: counted as skipped
class Refused extends Error {}         // gl-matrix signalled failure (returned null): counts as raising

const flat = (v) => (Array.isArray(v) ? v.flatMap(flat) : [v]);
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

// --- numbers and the judge (crosscheck/vectors.py: judge, run_test) ------------------------------

const SCHEMA_VERSION = 2;
const unnum = (x) => (x === 'NaN' ? NaN : x === 'Infinity' ? Infinity : x === '-Infinity' ? -Infinity : x);
const nest = (f, v) => (Array.isArray(v) ? v.map((x) => nest(f, x)) : f(v));
const show = (v) => JSON.stringify(nest((x) => (typeof x === 'number' && !Number.isFinite(x) ? String(x) : x), v));

// |h - w| <= b decided exactly: s = fl(h - w) and the TwoSum error e give h - w = s + e exactly; rounding
// is monotonic, so |s| < b or |s| > b decides, and only |s| = b needs e's sign (as vectors.py's Fractions).
function within(h, w, b) {
  if (!Number.isFinite(h)) return h === w;
  const s = h - w;
  if (!Number.isFinite(s)) return false;
  const hv = s + w, wv = s - hv;
  const e = (h - hv) + (-w - wv);
  const as = Math.abs(s);
  if (as !== b) return as < b;
  return e === 0 || Math.sign(e) !== Math.sign(s);
}
const ratio = (h, w, b) => (Number.isFinite(h) ? Math.abs(h - w) / b : (h === w ? 0 : Infinity));

// sqrt(x^2 + y^2 + z^2) - 1, the squares summed in double-double (Dekker), for unit-axis
function unitError(v) {
  const split = (a) => { const c = 134217729 * a; const hi = c - (c - a); return [hi, a - hi]; };
  const twoProd = (a, b) => {
    const p = a * b; const [ah, al] = split(a); const [bh, bl] = split(b);
    return [p, ((ah * bh - p) + ah * bl + al * bh) + al * bl];
  };
  let hi = 0, lo = 0;
  for (const x of v) {
    const [p, pe] = twoProd(x, x);
    const s = hi + p, bb = s - hi;
    lo += (hi - (s - bb)) + (p - bb) + pe;
    hi = s;
  }
  const sm1 = (hi - 1) + lo;  // hi - 1 is exact near 1 (Sterbenz)
  return Math.abs(sm1 / (Math.sqrt(hi + lo) + 1));
}

// vectors.RULES.traceTolerance on a 3x3 answer (flat): det > 0, and the trace within traceTolerance of the
// exact angle's. The trace's error is summed in double-double (TwoSum), so only an error within an ulp of the
// tolerance could be judged otherwise than by vectors.py's Fractions; det's sign has a margin of about 1.
function rotationRule(have, test) {
  const [a, b, c, d, e, f, g, h, i] = have;
  const det = a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g);
  if (!(det > 0)) throw new Violation(`det = ${det.toPrecision(3)}: not a rotation`, Infinity);
  let hi = 0, lo = 0;
  for (const x of [a, e, i, -unnum(test.trace)]) {
    const s = hi + x, bb = s - hi;
    lo += (hi - (s - bb)) + (x - bb);
    hi = s;
  }
  const err = Math.abs(hi + lo), r = err / test.traceTolerance;
  if (err > test.traceTolerance)
    throw new Violation(`trace ${a + e + i}, the exact angle's ${test.trace}: |error| ${err.toPrecision(3)} > traceTolerance ${test.traceTolerance}`, r);
  return r;
}

// a valid or acceptable test: null (exact output, equal) or the worst ratio; throws Violation above 1
class Violation extends Error { constructor(msg, r) { super(msg); this.ratio = r; } }

export function judge(test, got, exact = test.tolerance === undefined) {
  const eq = test.equivalence || 'none';
  const have = flat(got);
  if (exact) {  // exact outputs (the file's metric): equal; a null component (either) any finite value
    const want = flat(test.expected).map(unnum);
    if (have.length !== want.length || have.some((h, i) => want[i] !== null && h !== want[i]))
      throw new Violation(`got ${show(have)}, expected ${show(want)}`, Infinity);
    if (have.some((h, i) => want[i] === null && !(typeof h === 'boolean' || Number.isFinite(h))))
      throw new Violation(`got ${show(have)}: a null component still needs a finite answer`, Infinity);
    return null;
  }
  if (!have.every(Number.isFinite)) throw new Violation(`non-finite output ${show(have)}`, Infinity);
  if (eq === 'euler-set') throw new Unsupported('euler-set needs an Euler-to-matrix; gl-matrix has none');
  let members = [[test.expected, test.tolerance]];
  if (eq === 'any-of') members = test.expected.map((e, i) => [e, test.tolerance[i]]);
  else if (eq === 'sign') members.push([nest((x) => -unnum(x), test.expected), test.tolerance]);
  let best = Infinity, detail = '';
  for (let [want, tol] of members) {
    want = flat(want).map(unnum); tol = flat(tol).map(unnum);
    if (have.length !== want.length) throw new Violation(`got ${have.length} components, expected ${want.length}`, Infinity);
    const n = eq === 'unit-axis' ? 1 : want.length;
    let worst = 0, at = 0, pass = true;
    for (let i = 0; i < n; i++) {
      const r = ratio(have[i], want[i], tol[i]);
      if (!within(have[i], want[i], tol[i])) pass = false;
      if (r > worst || i === 0) { worst = r; at = i; }
    }
    // a member passes exactly; its ratio is reported (never above 1 for a passing member)
    const w = pass ? Math.min(worst, 1) : Math.max(worst, 1 + Number.EPSILON);
    if (w < best || !detail) {
      best = Math.min(w, best);
      detail = `component ${at}: got ${have[at]}, expected ${want[at]}, |error| ${Math.abs(have[at] - want[at]).toPrecision(3)}` +
        ` > tolerance ${tol[at].toPrecision(3)} (${worst.toPrecision(3)} x)`;
    }
  }
  if (eq === 'unit-axis' && Number.isFinite(best)) {
    const e = unitError(have.slice(1));
    if (e > test.axisNormTolerance) throw new Violation(`| |axis| - 1 | = ${e.toPrecision(3)} > ${test.axisNormTolerance}`, e / test.axisNormTolerance);
  }
  if (best > 1) throw new Violation(detail, best);
  if (test.traceTolerance !== undefined) best = Math.max(best, rotationRule(have, test));
  return best;
}

// one test: {status: pass|fail|skip, ratio, answer, message}
function runTest(fn, test, dtype, exact) {
  const inputs = {};
  for (const [k, v] of Object.entries(test.inputs)) inputs[k] = typeof v === 'string' ? unnum(v) : nest(unnum, v);
  let got;
  try {
    got = fn(inputs, dtype);
  } catch (e) {
    if (e instanceof Unsupported) return { status: 'skip', message: e.message };
    // gl-matrix's only refusal is returning null (Refused); any other exception is a crash of the
    // mapping or the library, never a rejection of the input
    if (e instanceof Refused && test.result === 'invalid' && (test.expect === 'raise' || test.expect === 'raise-or-nan'))
      return { status: 'pass', answer: `raises ${e.constructor.name}` };
    return { status: 'fail', ratio: Infinity, answer: `raises ${e.constructor.name}`, message: `raised ${e.constructor.name}: ${e.message}` };
  }
  if (test.result === 'invalid') {
    const f = flat(got);
    const pass = { raise: false, nan: f.some(Number.isNaN), 'raise-or-nan': f.every(Number.isNaN) }[test.expect];
    return pass ? { status: 'pass', answer: got }
      : { status: 'fail', ratio: Infinity, answer: got, message: `${test.comment}: gave ${show(got)} (expected ${test.expect})` };
  }
  try {
    return { status: 'pass', ratio: judge(test, got, exact), answer: got };
  } catch (e) {
    if (e instanceof Unsupported) return { status: 'skip', message: e.message };
    if (e instanceof Violation) return { status: 'fail', ratio: e.ratio, answer: got, message: e.message };
    throw e;
  }
}

// --- known deviations ----------------------------------------------------------------------------

const glob = (p) => new RegExp('^' + p.replace(/[.+^${}()|[\]\\]/g, '\\$&').replace(/\*/g, '.*').replace(/\?/g, '.') + '$');

function applyKnown(results, known) {
  const used = new Set();
  for (const r of results) {
    if (r.status !== 'fail') continue;
    known.deviations.forEach((dv, i) => {
      if (r.status !== 'fail' || !glob(dv.law).test(r.law) || (dv.dtype && dv.dtype !== r.dtype)) return;
      if (dv.tcIds && !r.failing.every((t) => dv.tcIds.includes(t))) return;
      r.status = 'known';
      r.message = `known: ${dv.reason}` + (dv.url ? ` (${dv.url})` : '') + ` [${r.message}]`;
      used.add(i);
    });
  }
  return known.deviations.filter((_, i) => !used.has(i));
}

// --- the run -------------------------------------------------------------------------------------

function usage(msg) {
  console.error(`check.mjs: ${msg}\nusage: node check.mjs --vectors DIR [--json OUT] [--known FILE] [--ops MODULE.mjs] [--id ID ...]`);
  process.exit(2);
}

function parseArgs(argv) {
  const a = { ids: [] };
  for (let i = 0; i < argv.length; i++) {
    const k = argv[i];
    if (k === '--id') {
      while (i + 1 < argv.length && !argv[i + 1].startsWith('--')) a.ids.push(argv[++i]);
    } else if (['--vectors', '--json', '--known', '--ops'].includes(k)) {
      if (i + 1 >= argv.length) usage(`${k} needs a value`);
      a[k.slice(2)] = argv[++i];
    } else usage(`unknown argument ${k}`);
  }
  if (!a.vectors) usage('--vectors DIR is required');
  return a;
}

function readJson(file, what) {
  try { return JSON.parse(fs.readFileSync(file, 'utf8')); } catch (e) { usage(`cannot read ${what} ${file}: ${e.message}`); }
}

const fmt = (r) => (r === null || r === undefined ? '-' : Number.isFinite(r) ? r.toPrecision(3) : String(r));

async function main() {
  const args = parseArgs(process.argv.slice(2));
  if (!fs.existsSync(args.vectors) || !fs.statSync(args.vectors).isDirectory()) usage(`no such folder: ${args.vectors}`);
  const ops = { ...OPS };
  if (args.ops) {
    let mod;
    try { mod = await import(pathToFileURL(path.resolve(args.ops)).href); } catch (e) { usage(`cannot load --ops ${args.ops}: ${e.message}`); }
    if (!mod.default || typeof mod.default !== 'object') usage(`--ops ${args.ops}: its default export must be {specId: fn}`);
    Object.assign(ops, mod.default);
  }
  const known = args.known ? readJson(args.known, 'known-deviations file') : { deviations: [] };
  if (!Array.isArray(known.deviations)) usage(`${args.known}: no "deviations" list`);
  const version = readJson(path.join(HERE, 'node_modules', 'gl-matrix', 'package.json'), 'gl-matrix package.json').version;

  const files = fs.readdirSync(args.vectors).filter((f) => f.endsWith('.json') && f !== 'schema.json').sort();
  const results = [];
  for (const f of files) {
    const doc = readJson(path.join(args.vectors, f), 'vectors file');
    if (doc.schema !== 'cgconform-vectors') continue;
    // version 2 added the rules beside the tolerance (traceTolerance): a file of another version may mean otherwise
    if (doc.schemaVersion !== SCHEMA_VERSION) usage(`${f}: schemaVersion ${doc.schemaVersion}: this check reads version ${SCHEMA_VERSION} only`);
    if (args.ids.length && !args.ids.includes(doc.specId)) continue;
    const fn = ops[doc.specId];
    for (const g of doc.testGroups) {
      const res = { law: g.law, dtype: g.dtype, status: 'pass', examples: 0, failing: [], message: '', worst: null };
      results.push(res);
      if (!fn) { res.status = 'skip'; res.message = `gl-matrix lacks ${doc.specId}`; continue; }
      // float64: plain Arrays; float32: Float32Array, gl-matrix's default storage
      glMatrix.setMatrixArrayType(g.dtype === 'float32' ? Float32Array : Array);
      let skipped = 0, first = null;
      for (const t of g.tests) {
        const o = runTest(fn, t, g.dtype, doc.metric === 'exact');
        if (o.status === 'skip') { skipped++; continue; }
        res.examples++;
        if (o.status === 'fail') { res.failing.push(t.tcId); first = first || [t, o]; }
        if (t.result !== 'invalid' && o.ratio !== undefined && o.ratio !== null && (res.worst === null || o.ratio > res.worst)) res.worst = o.ratio;
      }
      res.counts = { pass: res.examples - res.failing.length, fail: res.failing.length, skipped };
      if (first) {
        const [t, o] = first;
        res.status = 'fail';
        res.message = `${res.failing.length} of ${res.examples} tests fail; first, tcId ${t.tcId}: inputs ${show(t.inputs)}: ${o.message}` +
          (t.result !== 'invalid' ? `; got ${show(o.answer)}, expected ${show(t.expected)}` : '');
        res.first = { tcId: t.tcId, inputs: t.inputs, got: o.answer, expected: t.expected, ratio: o.ratio };
      } else if (res.examples === 0) {
        res.status = 'skip';
        res.message = skipped ? `${skipped} tests skipped (not expressible in gl-matrix)` : 'no test';
      }
    }
  }
  const stale = applyKnown(results, known);

  const n = { pass: 0, fail: 0, skip: 0, known: 0 };
  for (const r of results) {
    n[r.status]++;
    const c = r.counts || { pass: 0, fail: 0, skipped: 0 };
    console.log(`${r.status.toUpperCase().padEnd(5)} ${r.law} ${r.dtype}: ${c.pass} pass, ${c.fail} fail, ${c.skipped} skipped;` +
      ` worst ${fmt(r.worst)}${r.message ? '; ' + r.message : ''}` + (r.failing.length > 1 ? `; failing tcIds ${r.failing.join(',')}` : ''));
  }
  for (const dv of stale) console.log(`STALE deviation (matched no failing group): ${dv.law}${dv.dtype ? ' ' + dv.dtype : ''}: ${dv.reason}`);
  console.log(`gl-matrix ${version}: ${results.length} groups: ${n.pass} pass, ${n.fail} fail, ${n.known} known, ${n.skip} skip;` +
    ` ${stale.length} stale deviations`);

  if (args.json) {
    const out = {
      target: 'gl-matrix', version,
      mapped: Object.keys(ops).sort(),
      results: results.map(({ counts, first, ...r }) => ({
        ...r, worst: r.worst === null || Number.isFinite(r.worst) ? r.worst : String(r.worst), counts,
        ...(first ? { first: nest((x) => (typeof x === 'number' && !Number.isFinite(x) ? String(x) : x), first) } : {}),
      })),
      stale,
    };
    fs.writeFileSync(args.json, JSON.stringify(out, null, 1) + '\n');
  }
  process.exit(n.fail ? 1 : 0);
}

// run only as a script (the planted-bug module imports OPS from here)
if (process.argv[1] && import.meta.url === pathToFileURL(path.resolve(process.argv[1])).href) main();
