// Planted bugs for crosscheck/threejs/check.mjs --ops: each a plausible mistake in a three.js mapping
// (an entry (inputs, dtype) -> output in the spec's convention, as check.mjs's OPS).
// CGCONFORM_PLANTED=<name> selects one; unset (or "all"), every one is planted.
import { Euler, Matrix4, Quaternion, edge } from '../../crosscheck/threejs/check.mjs';

const { vec, xyz, wxyz, mat4, anglesOf } = edge;

export const PLANTED = {
  // the spec's [w, x, y, z] handed to Quaternion(x, y, z, w) unconverted: three reads w as x, x as y, ...
  quat_layout: ['quat.rotate', (I) => xyz(vec(I.v).applyQuaternion(new Quaternion(...I.q)))],
  // an extrinsic sequence given to three by its letters, not reversed: 'xyz' as three's 'XYZ' (R_x R_y R_z,
  // the intrinsic one) where R_z(c) R_y(b) R_x(a) is three's 'ZYX'
  euler_extrinsic_not_reversed: ['euler.from_matrix',
    (I) => anglesOf(new Euler().setFromRotationMatrix(mat4(I.R), I.seq.toUpperCase()), I.seq)],
  // the nested row-major R flattened row by row into Matrix4.fromArray, which reads column-major: three
  // sees R^T, the inverse rotation, and answers the conjugate quaternion
  matrix_row_major: ['quat.from_matrix', (I) => {
    const m = new Matrix4().fromArray([...I.R[0], 0, ...I.R[1], 0, ...I.R[2], 0, 0, 0, 0, 1]);
    return wxyz(new Quaternion().setFromRotationMatrix(m));
  }],
};

const pick = process.env.CGCONFORM_PLANTED || 'all';
if (pick !== 'all' && !(pick in PLANTED)) throw new Error(`CGCONFORM_PLANTED=${pick}: none of ${Object.keys(PLANTED).join(', ')}`);

export default Object.fromEntries(Object.entries(PLANTED).filter(([name]) => pick === 'all' || name === pick).map(([, entry]) => entry));
