// Planted bugs for crosscheck/glmatrix/check.mjs --ops: each a plausible mistake in a gl-matrix
// mapping (an entry (inputs, dtype) -> output in the spec's convention, as check.mjs's OPS).
// CGCONFORM_PLANTED=<name> selects one; unset (or "all"), every one is planted.
import { OPS, edge, mat3, quat, vec3 } from '../../crosscheck/glmatrix/check.mjs';

const { arr, wxyz, xyzw, rows } = edge;

export const PLANTED = {
  // the rows and columns swapped when reading gl-matrix's column-major mat3: R(q)^T, the rotation by -theta
  quat_to_matrix_transposed: ['quat.to_matrix', (I, d) => {
    const R = OPS['quat.to_matrix'](I, d);
    return R.map((row, i) => row.map((_, j) => R[j][i]));
  }],
  // the [w, x, y, z] <-> [x, y, z, w] conversion forgotten: gl-matrix reads w as z
  quat_mul_layout: ['quat.mul', (I, d) => Array.from(quat.multiply(quat.create(), arr(I.p, d), arr(I.q, d)))],
  // the angle as acos of the raw dot product, the vectors never normalised (right for unit vectors only)
  angle_raw_acos: ['euclid.angle', (I, d) => Math.acos(vec3.dot(arr(I.P, d), arr(I.Q, d)))],
};

const pick = process.env.CGCONFORM_PLANTED || 'all';
if (pick !== 'all' && !(pick in PLANTED)) throw new Error(`CGCONFORM_PLANTED=${pick}: none of ${Object.keys(PLANTED).join(', ')}`);

export default Object.fromEntries(Object.entries(PLANTED).filter(([name]) => pick === 'all' || name === pick).map(([, entry]) => entry));
