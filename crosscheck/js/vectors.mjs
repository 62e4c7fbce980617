// The judging rules of crosscheck/vectors_judge.py (`judge`, `run_test`), the known deviations and the
// command line, shared by the JavaScript consumers of the conformance vectors (crosscheck/glmatrix,
// crosscheck/threejs). Each consumer's check.mjs holds only its OPS map and its conventions edge, and
// calls main(target). No npm imports here: each library resolves from its own consumer's node_modules.
//
//   node check.mjs --vectors DIR [--json OUT] [--known FILE] [--ops MODULE.mjs] [--id ID ...]
//
// Exit: 0 nothing fails (known deviations excepted), 1 something fails, 2 usage error or nothing judged.

import fs from 'node:fs';
import path from 'node:path';
import { pathToFileURL } from 'node:url';

export class Unsupported extends Error {}  // a test this mapping cannot express: counted as skipped
export class Refused extends Error {}      // the library signalled failure its own way (gl-matrix: null): counts as raising

export const flat = (v) => (Array.isArray(v) ? v.flatMap(flat) : [v]);

// --- numbers and the judge (crosscheck/vectors_judge.py: judge, run_test) ------------------------

const SCHEMA_VERSION = 2;
export const unnum = (x) => (x === 'NaN' ? NaN : x === 'Infinity' ? Infinity : x === '-Infinity' ? -Infinity : x);
export const nest = (f, v) => (Array.isArray(v) ? v.map((x) => nest(f, x)) : f(v));
export const show = (v) => JSON.stringify(nest((x) => (typeof x === 'number' && !Number.isFinite(x) ? String(x) : x), v));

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
function unitError(v) {  // (split and twoProd: the double-double helpers below)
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

// --- double-double arithmetic, for the euler-set rule ---------------------------------------------
// A value is [hi, lo] with |lo| <= ulp(hi) / 2: about 106 bits, so a comparison whose exact sides differ
// by more than about 1e-30 of their size is decided as vectors.py's exact arithmetic decides it.

const twoSum = (a, b) => { const s = a + b, bb = s - a; return [s, (a - (s - bb)) + (b - bb)]; };
const fastTwoSum = (a, b) => { const s = a + b; return [s, b - (s - a)]; };
const split = (a) => { const c = 134217729 * a; const hi = c - (c - a); return [hi, a - hi]; };
function twoProd(a, b) {
  const p = a * b; const [ah, al] = split(a); const [bh, bl] = split(b);
  return [p, ((ah * bh - p) + ah * bl + al * bh) + al * bl];
}
function ddAdd(x, y) {
  let [s, e] = twoSum(x[0], y[0]);
  const [t, f] = twoSum(x[1], y[1]);
  e += t; [s, e] = fastTwoSum(s, e); e += f;
  return fastTwoSum(s, e);
}
const ddNeg = (x) => [-x[0], -x[1]];
function ddMul(x, y) {
  const [p, e] = twoProd(x[0], y[0]);
  return fastTwoSum(p, e + (x[0] * y[1] + x[1] * y[0]));
}
function ddDivInt(x, n) {  // x / n for a small integer n
  const q1 = x[0] / n;
  const [p1, p2] = twoProd(q1, n);
  let [s, e] = twoSum(x[0], -p1);
  e = e - p2 + x[1];
  return fastTwoSum(q1, (s + e) / n);
}
const ddSign = (x) => (x[0] !== 0 ? Math.sign(x[0]) : Math.sign(x[1]));

const PIO2 = [1.5707963267948966, 6.123233995736766e-17, -1.4973849048591698e-33];  // pi / 2 in three parts
const TWOPI = [6.283185307179586, 2.4492935982947064e-16, -5.989539619436679e-33];   // 2 pi in three parts
const INV_FACT = [[1, 0]];                                                           // 1 / n!, n <= 40
for (let n = 1; n <= 40; n++) INV_FACT.push(ddDivInt(INV_FACT[n - 1], n));

// x - k c for the three-part constant c (k a small integer: each k c_i is exact by twoProd)
function ddReduce(x, k, c) {
  let r = [x, 0];
  for (const ci of c) r = ddAdd(r, ddNeg(twoProd(k, ci)));
  return r;
}

// [sin x, cos x] of a double |x| <= 8, to about 1e-31 absolute: x reduced by k pi/2 to |r| <= pi/4 + ulp,
// then the Taylor series to the 33rd power (its remainder below 1e-33 there)
function ddSinCos(x) {
  const k = Math.round(x / PIO2[0]);
  const r = ddReduce(x, k, PIO2), r2 = ddMul(r, r);
  let s = INV_FACT[33], c = INV_FACT[34];
  for (let n = 31; n >= 1; n -= 2) s = ddAdd(INV_FACT[n], ddNeg(ddMul(r2, s)));  // s_n = 1/n! - r^2 s_{n+2}
  for (let n = 32; n >= 0; n -= 2) c = ddAdd(INV_FACT[n], ddNeg(ddMul(r2, c)));
  s = ddMul(r, s);
  const q = ((k % 4) + 4) % 4;  // x = r + q pi/2 (mod 2 pi)
  return [[s, c], [c, ddNeg(s)], [ddNeg(s), ddNeg(c)], [ddNeg(c), s]][q];
}

// R_axis(t) of the spec (spec.transforms.rotation3: the turn of e_i towards e_j), double-double entries
function ddRotation(axis, t) {
  const n = 'xyz'.indexOf(axis), i = (n + 1) % 3, j = (n + 2) % 3;
  const [s, c] = ddSinCos(t);
  const R = [0, 1, 2].map((r) => [0, 1, 2].map((q) => [r === q ? 1 : 0, 0]));
  R[i][i] = c; R[i][j] = ddNeg(s); R[j][i] = s; R[j][j] = c;
  return R;
}
const ddMatmul = (A, B) => A.map((row) => B[0].map((_, j) => row.reduce((acc, a, k) => ddAdd(acc, ddMul(a, B[k][j])), [0, 0])));

// the spec's euler.to_matrix of float angles (spec.euler.rotation_factors): 'XYZ'(a, b, c) = Rx(a) Ry(b) Rz(c),
// 'xyz'(a, b, c) = Rz(c) Ry(b) Rx(a)
function ddEulerMatrix(angles, seq) {
  let f = [...seq.toLowerCase()].map((ax, n) => [ax, angles[n]]);
  if (seq !== seq.toUpperCase()) f = f.reverse();
  const [A, B, C] = f.map(([ax, t]) => ddRotation(ax, t));
  return ddMatmul(ddMatmul(A, B), C);
}

const SEQUENCES = new Set(['XYZ', 'XZY', 'YXZ', 'YZX', 'ZXY', 'ZYX', 'XYX', 'XZX', 'YXY', 'YZY', 'ZXZ', 'ZYZ']);

// spec.euler.canonical: outer angles in (-fl(pi), fl(pi)], the middle in [-fl(pi/2), fl(pi/2)] (Tait-Bryan) or
// [0, fl(pi)] (proper Euler), fl the group's dtype
function canonical([a, b, c], seq, dtype) {
  const fl = dtype === 'float32' ? Math.fround : (x) => x;
  const pi = fl(Math.PI), half = fl(Math.PI / 2);
  for (const [name, v] of [['first', a], ['third', c]]) if (!(-pi < v && v <= pi)) return `${name} angle ${v} not in (-pi, pi]`;
  const up = seq.toUpperCase();
  if (up[0] !== up[2]) { if (!(-half <= b && b <= half)) return `middle angle ${b} not in [-pi/2, pi/2]`; }
  else if (!(0 <= b && b <= pi)) return `middle angle ${b} not in [0, pi]`;
  return '';
}

// |x| <= b for a double-double x and a double b: [pass, |x| as a double]
function ddWithin(x, b) {
  const ax = ddSign(x) < 0 ? ddNeg(x) : x;
  return [ddSign(ddAdd(ax, [-b, 0])) <= 0, ax[0]];
}

// properties.euler.euler_set_judge: the canonical ranges; the rebuilt rotation (exact, from the answer) within
// rotationTolerance of `rotation` in the geodesic angle 2 asin(|R' - Q|_F / (2 sqrt 2)); the middle angle
// within tolerance[1]; the outer angles, modulo 2 pi, within theirs where outerJudged. In double-double
// (above): the geodesic test |R' - Q|_F^2 <= 8 sin^2(tol / 2) and the outer angles' wrapped differences are
// decided as vectors.py decides them unless the two sides agree to about 1e-30 of their size.
function eulerSet(have, test, dtype) {
  const seq = test.inputs.seq;
  if (typeof seq !== 'string' || !SEQUENCES.has(seq.toUpperCase()) || (seq !== seq.toUpperCase() && seq !== seq.toLowerCase()))
    throw new Violation(`euler-set test of an unknown sequence ${seq}`, Infinity);
  const bad = canonical(have, seq, dtype);
  if (bad) throw new Violation(`${seq}: ${show(have)}: ${bad}`, Infinity);
  const R = ddEulerMatrix(have, seq), Q = test.rotation.map((row) => row.map(unnum));
  let f2 = [0, 0];
  for (let i = 0; i < 3; i++) for (let j = 0; j < 3; j++) { const d = ddAdd(R[i][j], [-Q[i][j], 0]); f2 = ddAdd(f2, ddMul(d, d)); }
  const tol = test.rotationTolerance;
  const geo = 2 * Math.asin(Math.min(1, Math.sqrt(f2[0]) / (2 * Math.SQRT2)));
  let worst = geo / tol;
  const [st] = ddSinCos(tol / 2);  // tol / 2 is exact; the geodesic is at most pi, so tol >= pi always passes
  const passes = tol >= Math.PI || ddSign(ddAdd(f2, ddNeg(ddMul([8, 0], ddMul(st, st))))) <= 0;
  if (!passes) throw new Violation(`${seq}: the rebuilt rotation of ${show(have)}: geodesic ${geo.toPrecision(3)} > rotationTolerance ${tol.toPrecision(3)}`, Math.max(worst, 1 + Number.EPSILON));
  const want = test.expected.map(unnum), t = test.tolerance.map(unnum);
  worst = Math.min(worst, 1);
  if (!within(have[1], want[1], t[1]))
    throw new Violation(`${seq}: the middle angle: got ${have[1]}, expected ${want[1]}, |error| ${Math.abs(have[1] - want[1]).toPrecision(3)} > tolerance ${t[1].toPrecision(3)}`, Math.max(ratio(have[1], want[1], t[1]), 1 + Number.EPSILON));
  worst = Math.max(worst, Math.min(ratio(have[1], want[1], t[1]), 1));
  if (test.outerJudged) {
    for (const n of [0, 2]) {
      const d = twoSum(have[n], -want[n]);                          // exact
      const w = ddReduce(0, Math.round(d[0] / TWOPI[0]), TWOPI);    // - k 2 pi, k = nint(d / 2 pi)
      const [ok, err] = ddWithin(ddAdd(d, w), t[n]);
      if (!ok) throw new Violation(`${seq}: the outer angles ${show(have)} vs ${show(want)}: component ${n} off by ${err.toPrecision(3)} (modulo 2 pi), tolerance ${t[n].toPrecision(3)}`, Math.max(err / t[n], 1 + Number.EPSILON));
      worst = Math.max(worst, Math.min(err / t[n], 1));
    }
  }
  return worst;
}

// a valid or acceptable test: null (exact output, equal) or the worst ratio; throws Violation above 1
export class Violation extends Error { constructor(msg, r) { super(msg); this.ratio = r; } }

export function judge(test, got, exact = test.tolerance === undefined, dtype = 'float64') {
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
  if (eq === 'euler-set') {
    if (have.length !== 3) throw new Violation(`got ${have.length} components, expected 3`, Infinity);
    return eulerSet(have, test, dtype);
  }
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
    // a library's own refusal is what its mapping throws as Refused (gl-matrix: a null return); any other
    // exception is a crash of the mapping or the library, never a rejection of the input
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
    return { status: 'pass', ratio: judge(test, got, exact, dtype), answer: got };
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

// Whether the module `meta` (its import.meta) is the script node was started with: a check.mjs runs main()
// only then, since the planted-bug modules import its OPS.
export const isScript = (meta) => Boolean(process.argv[1]) && meta.url === pathToFileURL(path.resolve(process.argv[1])).href;

// The run of one consumer. target: {name, packageJson (the library's, for its version), ops ({specId:
// (inputs, dtype) -> output}), dtypes (the groups' dtypes it computes in; others are skipped as
// "<name> computes in ... only"), useDtype(dtype) (optional: called before each group it runs),
// load(url) (its own `(u) => import(u)`, for --ops, so that node names the consumer as the importer)}.
export async function main(target) {
  const args = parseArgs(process.argv.slice(2));
  if (!fs.existsSync(args.vectors) || !fs.statSync(args.vectors).isDirectory()) usage(`no such folder: ${args.vectors}`);
  const ops = { ...target.ops };
  if (args.ops) {
    let mod;
    try { mod = await target.load(pathToFileURL(path.resolve(args.ops)).href); } catch (e) { usage(`cannot load --ops ${args.ops}: ${e.message}`); }
    if (!mod.default || typeof mod.default !== 'object') usage(`--ops ${args.ops}: its default export must be {specId: fn}`);
    Object.assign(ops, mod.default);
  }
  const known = args.known ? readJson(args.known, 'known-deviations file') : { deviations: [] };
  if (!Array.isArray(known.deviations)) usage(`${args.known}: no "deviations" list`);
  const version = readJson(target.packageJson, `${target.name} package.json`).version;

  const files = fs.readdirSync(args.vectors).filter((f) => f.endsWith('.json') && f !== 'schema.json').sort();
  const results = [];
  const docs = [];  // the spec IDs of the vectors files read
  for (const f of files) {
    const doc = readJson(path.join(args.vectors, f), 'vectors file');
    if (doc.schema !== 'cgconform-vectors') continue;
    docs.push(doc.specId);
    // version 2 added the rules beside the tolerance (traceTolerance): a file of another version may mean otherwise
    if (doc.schemaVersion !== SCHEMA_VERSION) usage(`${f}: schemaVersion ${doc.schemaVersion}: this check reads version ${SCHEMA_VERSION} only`);
    if (args.ids.length && !args.ids.includes(doc.specId)) continue;
    const fn = ops[doc.specId];
    for (const g of doc.testGroups) {
      const res = { law: g.law, dtype: g.dtype, status: 'pass', examples: 0, failing: [], message: '', worst: null };
      results.push(res);
      if (!fn) { res.status = 'skip'; res.message = `${target.name} lacks ${doc.specId}`; continue; }
      if (!target.dtypes.includes(g.dtype)) { res.status = 'skip'; res.message = `${target.name} computes in ${target.dtypes.join(', ')} only`; continue; }
      if (target.useDtype) target.useDtype(g.dtype);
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
        res.message = skipped ? `${skipped} tests skipped (not expressible in ${target.name})` : 'no test';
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
  console.log(`${target.name} ${version}: ${results.length} groups: ${n.pass} pass, ${n.fail} fail, ${n.known} known, ${n.skip} skip;` +
    ` ${stale.length} stale deviations`);

  if (args.json) {
    const out = {
      target: target.name, version,
      mapped: Object.keys(ops).sort(),
      results: results.map(({ counts, first, ...r }) => ({
        ...r, worst: r.worst === null || Number.isFinite(r.worst) ? r.worst : String(r.worst), counts,
        ...(first ? { first: nest((x) => (typeof x === 'number' && !Number.isFinite(x) ? String(x) : x), first) } : {}),
      })),
      stale,
    };
    fs.writeFileSync(args.json, JSON.stringify(out, null, 1) + '\n');
  }
  // a check that judged nothing is not a pass (as `cgconform vectors check` and crosscheck/cpp exit)
  const seen = new Set(docs);
  const unknown = args.ids.filter((id) => !seen.has(id));
  if (!docs.length) nothingJudged(`no vectors files in ${args.vectors}`);
  if (unknown.length) nothingJudged(`no vectors file for --id ${unknown.join(', ')}`);
  if (!results.some((r) => r.examples > 0)) nothingJudged(`${target.name} judged no test (every group skipped)`);
  process.exit(n.fail ? 1 : 0);
}

function nothingJudged(why) {
  console.error(`check.mjs: ${why}: nothing was checked (exit 2)`);
  process.exit(2);
}
