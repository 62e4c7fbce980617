"""Chapter 4 specifics: the seed's translation-is-linear erratum, the bad inputs of the transforms
(each a DomainError naming the argument and the rule; NaN under jit), and the structure of what
the transforms return."""
from fractions import Fraction

import numpy as np
import pytest

import cgconform.impl as I
from cgconform.impl import IMPLS
from cgconform.spec import DomainError, all_formulas
from cgconform.spec import transforms as S
from cgconform.spec.conventions import FINITE_RULE

from .samples import sample


def test_seed_translation_is_not_linear():
    """seed-translation-linear: the seed lists translation among the linear transforms. A linear
    map fixes the origin and is additive; the translation does neither, on the exact oracle and
    on impl."""
    t = [Fraction(1), Fraction(-2), Fraction(3)]
    T = S.translation_matrix(t)
    origin = S.matvec(T, [0, 0, 0, 1])
    assert origin[:3] == t  # T(0) = t, not 0
    p, q = [Fraction(1), Fraction(0), Fraction(2)], [Fraction(-1), Fraction(5), Fraction(1)]
    lhs = S.matvec(T, [a + b for a, b in zip(p, q)] + [1])[:3]
    rhs = [a + b for a, b in zip(S.matvec(T, p + [1])[:3], S.matvec(T, q + [1])[:3])]
    assert lhs != rhs  # T(p + q) = p + q + t, T(p) + T(q) = p + q + 2t
    M = I.translation(np.array([1.0, -2.0, 3.0]))
    assert I.apply(M, np.array([0.0, 0.0, 0.0, 1.0])).tolist() == [1.0, -2.0, 3.0, 1.0]


SINGULAR = np.array([[1.0, 2, 3, 4], [2, 4, 6, 8], [0, 1, 0, 1], [1, 0, 1, 0]])
ROT = I.rotate_z(np.array(0.7))
BAD = [
    (I.to_cartesian, dict(P=[1.0, 2.0, 3.0, 0.0]), "P", "W must not be 0"),
    (I.to_cartesian, dict(P=[[1.0, 2.0, 3.0, 1.0], [1.0, 2.0, 3.0, -0.0]]), "P", "vector"),
    (I.from_cartesian, dict(p=[1.0, 2.0, 3.0], w=0.0), "w", "must not be 0"),
    (I.symmetry, dict(about="XY"), "about", "must be one of"),
    (I.shear, dict(plane="zy", sh=[1.0, 2.0]), "plane", "must be one of"),
    (I.shear_cot, dict(theta=0.0), "theta", "must not be 0"),
    (I.about_point, dict(M=np.eye(4) + np.eye(4)[::-1] * 0.5, p=[1.0, 2.0, 3.0]), "M", "last row"),
    (I.invert, dict(M=SINGULAR), "M", "invertible"),
    (I.invert, dict(M=np.zeros((4, 4))), "M", "invertible"),
    (I.invert, dict(M=np.array([[1.0, 1, 0, 0], [1, 1 + 2.0 ** -50, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])), "M",
     "singular to working precision"),
    (I.translation_inverse, dict(M=np.diag([2.0, 1, 1, 1])), "M", "translation"),
    (I.scale_inverse, dict(M=np.diag([2.0, 0, 1, 1])), "M", "s_i != 0"),
    (I.scale_inverse, dict(M=ROT), "M", "scale matrix"),
    (I.rotation_inverse, dict(M=np.diag([2.0, 1, 1, 1])), "M", "orthonormal"),
    (I.rotation_inverse, dict(M=I.compose(I.translation(np.array([1.0, 0, 0])), ROT)), "M", "[[R, 0], [0, 1]]"),
    (I.rigid_inverse, dict(M=I.compose(ROT, I.scale(np.array([1.0, 1.0, 1.001])))), "M", "orthonormal"),
    (I.key_translation, dict(t0=[0.0, 0, 0], t1=[1.0, 1, 1], u=1.5), "u", "[0, 1]"),
    (I.matrix_lerp, dict(R0=np.eye(3), R1=np.eye(3), u=-0.5), "u", "[0, 1]"),
]


@pytest.mark.parametrize("fn,kwargs,argument,words", BAD, ids=[f"{b[0].__name__}-{i}" for i, b in enumerate(BAD)])
def test_bad_values_raise_naming_the_argument(fn, kwargs, argument, words):
    with pytest.raises(DomainError) as e:
        fn(**kwargs)
    assert e.value.argument == argument and words in e.value.rule, e.value
    assert argument in str(e.value)


# under jit values are unknown: bad values give NaN (choices are static and still raise)
JIT_NAN = [b for b in BAD if b[0] not in (I.symmetry, I.shear)]


@pytest.mark.parametrize("fn,kwargs,argument,words", JIT_NAN,
                         ids=[f"{b[0].__name__}-{i}" for i, b in enumerate(JIT_NAN)])
def test_bad_values_give_nan_under_jit(fn, kwargs, argument, words):
    jax = pytest.importorskip("jax")
    import jax.numpy as jnp

    names = list(kwargs)
    args = [jnp.asarray(np.asarray(kwargs[n], dtype=np.float64)) for n in names]
    out = np.asarray(jax.jit(lambda *a: fn(**dict(zip(names, a))))(*args))
    assert np.any(np.isnan(out)), out
    if fn is not I.to_cartesian:  # a batch: only the bad element is NaN there
        assert np.all(np.isnan(out))


FINITE_IDS = [f for f in all_formulas() if f.chapter in (4, 5, 8) and any(a.kind != "choice" for a in f.inputs)]


@pytest.mark.parametrize("formula", FINITE_IDS, ids=lambda f: f.id)
def test_infinite_input_names_the_argument(formula):
    """+-inf is bad input for every float argument of chapters 4, 5 and 8 (conventions.FINITE_RULE;
    where the argument breaks another of its rules first, that one may be named)."""
    for arg in [a for a in formula.inputs if a.kind != "choice"]:
        case = sample(formula, np.random.default_rng(0))
        v = np.array(case[arg.name], dtype=np.float64)
        v.reshape(-1)[0] = -np.inf
        case[arg.name] = v
        with pytest.raises(DomainError) as e:
            IMPLS[formula.id](**case)
        rules = {rule for name, rule in formula.bad_input if name == arg.name}
        assert FINITE_RULE in rules
        assert e.value.argument == arg.name and e.value.rule in rules, (arg.name, e.value)


def test_invert_is_not_fooled_by_units():
    """A translation by 1e300 (normwise condition number 1e600) is as invertible as the identity:
    the equilibrated condition number is small, and LU inverts it exactly."""
    for t in (1e8, 1e300, 1e-300):
        X = I.invert(I.translation(np.array([t, -t, 0.0])))
        assert X.tolist() == I.translation(np.array([-t, t, -0.0])).tolist()


def test_torch_singular_matrix_is_a_domain_error():
    torch = pytest.importorskip("torch")
    with pytest.raises(DomainError) as e:
        I.invert(torch.tensor(SINGULAR))
    assert e.value.argument == "M"


def test_nan_matrix_inverts_to_nan():
    """NaN in, NaN out: where the answer depends on the NaN (not an error, not a silent number)."""
    M = np.eye(4)
    M[0, 0] = np.nan
    assert np.all(np.isnan(I.invert(M)[0]))  # row 0 of M^-1 is 1 / M[0, 0]


@pytest.mark.parametrize("backend", ["numpy", "jax", "torch"])
@pytest.mark.parametrize("dtype", ["float32", "float64"])
def test_symmetry_takes_library_and_dtype_from_like(backend, dtype):
    from cgconform.properties.target import from_backend, to_backend

    like = to_backend(backend, np.zeros(3, dtype=dtype))
    S_ = I.symmetry("xy", like=like)
    assert type(S_) is type(like) and str(S_.dtype).endswith(dtype)
    assert from_backend(S_).tolist() == np.diag([1.0, 1.0, -1.0, 1.0]).tolist()

