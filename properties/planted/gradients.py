"""Planted bugs for the gradient laws (properties/gradients.py): right values, wrong derivatives,
on torch. One of each shape users meet:
- a detach on the way (a custom backward, a no_grad block, a value taken through numpy): for
  every ID, the value right and the gradient halved, so each gradient law is shown to fail;
- Rodrigues guarded by where(theta > 0, ..., I): right at r = 0, a NaN gradient there (the
  discarded branch's 0/0 flows back through where);
- Shepperd's branch picked by max(d): at a tie of the four d (the 120-degree turn about (1, 1, 1),
  a cyclic permutation matrix) the derivative of max is split among the tied entries (a bug impl
  itself had)."""
from __future__ import annotations

from cgconform import impl as I
from cgconform.properties.gradients import CHAPTERS, EXCLUDED
from cgconform.spec import all_formulas

from . import Planted


def _half_gradient(fid):
    fn = I.IMPLS[fid]

    def half(**kw):
        out = fn(**kw)
        return out.detach() + 0.5 * (out - out.detach())

    return half


def _rodrigues_where_guarded(r):
    import torch

    theta = torch.linalg.vector_norm(r, dim=-1, keepdim=True)
    k = r / theta  # 0/0 at r = 0: masked in the value below, not in the gradient
    K = torch.zeros(r.shape[:-1] + (3, 3), dtype=r.dtype)
    K[..., 0, 1], K[..., 0, 2], K[..., 1, 2] = -k[..., 2], k[..., 1], -k[..., 0]
    K[..., 1, 0], K[..., 2, 0], K[..., 2, 1] = k[..., 2], -k[..., 1], k[..., 0]
    s, c = torch.sin(theta)[..., None], torch.cos(theta)[..., None]
    R = torch.eye(3, dtype=r.dtype) + s * K + (1 - c) * (K @ K)
    return torch.where((theta > 0)[..., None], R, torch.eye(3, dtype=r.dtype).expand(R.shape))


def _shepperd_by_max(R):
    import torch

    d = torch.stack([1 + R[..., 0, 0] + R[..., 1, 1] + R[..., 2, 2], 1 + R[..., 0, 0] - R[..., 1, 1] - R[..., 2, 2],
                     1 - R[..., 0, 0] + R[..., 1, 1] - R[..., 2, 2],
                     1 - R[..., 0, 0] - R[..., 1, 1] + R[..., 2, 2]], -1)
    m = torch.amax(d, dim=-1)  # the bug: its derivative is split at ties
    k = torch.argmax(d, dim=-1)
    a, b, c = R[..., 2, 1] - R[..., 1, 2], R[..., 0, 2] - R[..., 2, 0], R[..., 1, 0] - R[..., 0, 1]
    pxy, pxz, pyz = R[..., 0, 1] + R[..., 1, 0], R[..., 0, 2] + R[..., 2, 0], R[..., 1, 2] + R[..., 2, 1]
    rows = [[m, a, b, c], [a, m, pxy, pxz], [b, pxy, m, pyz], [c, pxz, pyz, m]]
    N = torch.stack(rows[3], -1)
    for j in (2, 1, 0):
        N = torch.where((k == j)[..., None], torch.stack(rows[j], -1), N)
    return N / (2 * torch.sqrt(m))[..., None]


PLANTED = [
    Planted(f"{f.id}-half-gradient", f.id, _half_gradient(f.id), (f"{f.id}:gradient",),
            "the value right, the gradient halved (a detach on the way)", backend="torch")
    for f in all_formulas()
    if f.chapter in CHAPTERS and f.differentiable and not f.id.startswith(EXCLUDED) and f.id in I.IMPLS
] + [
    Planted("rodrigues-where-guarded", "rotvec.to_matrix", _rodrigues_where_guarded, ("rotvec.to_matrix:gradient",),
            "R = I at r = 0 by where(): the discarded branch's 0/0 gives a NaN gradient", backend="torch"),
    Planted("shepperd-by-max", "quat.from_matrix", _shepperd_by_max, ("quat.from_matrix:gradient",),
            "the branch's m taken as max(d): its derivative split at tied diagonals", backend="torch"),
]
