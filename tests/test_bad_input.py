"""Bad input: a DomainError (a ValueError) naming the argument and the rule; NaN under jit."""
import numpy as np
import pytest

import cgconform.impl as I
from cgconform.impl import IMPLS
from cgconform.spec import AffineTypeError, DomainError, all_formulas

from .samples import sample

ARRAY_IDS = [f for f in all_formulas() if f.output.kind != "kind"]
SHAPED = [(f, a) for f in ARRAY_IDS for a in f.inputs if a.shape]


@pytest.mark.parametrize("formula,arg", SHAPED, ids=[f"{f.id}-{a.name}" for f, a in SHAPED])
def test_wrong_shape_names_the_argument(formula, arg):
    case = sample(formula, np.random.default_rng(0))
    bad = case[arg.name]
    case[arg.name] = np.concatenate([bad, bad[..., :1]], axis=-1)  # one component too many
    with pytest.raises(DomainError) as e:
        IMPLS[formula.id](**case)
    assert e.value.argument == arg.name
    assert "shape" in e.value.rule or "one weight per point" in e.value.rule


@pytest.mark.parametrize("formula", ARRAY_IDS, ids=lambda f: f.id)
def test_non_numbers_are_rejected(formula):
    case = sample(formula, np.random.default_rng(0))
    name = formula.inputs[0].name
    case[name] = "not a number"
    with pytest.raises(DomainError) as e:
        IMPLS[formula.id](**case)
    assert e.value.argument == name


def test_domain_error_is_a_value_error():
    assert issubclass(DomainError, ValueError)
    assert issubclass(AffineTypeError, DomainError) and issubclass(AffineTypeError, TypeError)


def as_inputs(kwargs: dict) -> dict:
    """A table row's inputs as float64 arrays (choices such as seq stay strings)."""
    return {k: v if isinstance(v, str) else np.asarray(v, dtype=np.float64) for k, v in kwargs.items()}


def assert_raises_naming(fn, kwargs, argument, words):
    """fn raises the spec's DomainError, naming ``argument`` and a rule containing ``words``."""
    with pytest.raises(DomainError) as e:
        fn(**as_inputs(kwargs))
    assert e.value.argument == argument and words in e.value.rule, e.value
    assert argument in str(e.value)


def under_jit(fn, kwargs) -> np.ndarray:
    """fn's answer under jax.jit, the array inputs traced and the choices fixed (where it cannot
    raise, bad values must give NaN)."""
    pytest.importorskip("jax")
    from cgconform.properties.target import backend_module

    jnp = backend_module("jax")
    import jax

    choices = {k: v for k, v in kwargs.items() if isinstance(v, str)}
    names = [k for k in kwargs if k not in choices]
    args = [jnp.asarray(np.asarray(kwargs[n], dtype=np.float64)) for n in names]
    return np.asarray(jax.jit(lambda *a: fn(**dict(zip(names, a)), **choices))(*args))


# (function, kwargs, argument named, words of the rule)
BAD = [
    (I.affine_combination, dict(weights=[1.0, 1.0], points=[[0, 0, 0], [1, 1, 1]]), "weights", "sum to 1"),
    (I.affine_combination, dict(weights=[0.5, 0.5], points=[[0, 0, 0], [1, 1, 1], [2, 2, 2]]), "weights",
     "one weight per point"),
    (I.interpolate, dict(A=[0, 0, 0], B=[1, 1, 1], t=1.5), "t", "[0, 1]"),
    (I.interpolate, dict(A=[0, 0, 0], B=[1, 1, 1], t=-0.25), "t", "[0, 1]"),
    (I.normalize, dict(P=[0.0, -0.0, 0.0]), "P", "nonzero"),
    (I.angle, dict(P=[0, 0, 0], Q=[1, 0, 0]), "P", "nonzero"),
    (I.angle, dict(P=[1, 0, 0], Q=[0, 0, 0]), "Q", "nonzero"),
    (I.scalar_projection, dict(A=[1, 2, 3], B=[0, 0, 0]), "B", "nonzero"),
    (I.vector_projection, dict(A=[1, 2, 3], B=[0, 0, 0]), "B", "nonzero"),
    (I.perpendicular, dict(P=[np.nan, 0, 0], Q=[1, 0, 0]), "P", "finite"),
]


@pytest.mark.parametrize("fn,kwargs,argument,words", BAD, ids=[f"{b[0].__name__}-{b[2]}" for b in BAD])
def test_bad_values_raise_naming_the_argument(fn, kwargs, argument, words):
    assert_raises_naming(fn, kwargs, argument, words)


# shapes are known while tracing, so shape errors raise under jit too; values are not
JIT_NAN = [b for b in BAD if b[0] is not I.perpendicular and "weight per point" not in b[3]]


@pytest.mark.parametrize("fn,kwargs,argument,words", JIT_NAN, ids=[f"{b[0].__name__}-{b[2]}" for b in JIT_NAN])
def test_bad_values_give_nan_under_jit(fn, kwargs, argument, words):
    assert np.all(np.isnan(under_jit(fn, kwargs)))


def test_nan_weights_give_nan_not_an_error():
    out = I.affine_combination(np.array([np.nan, 0.5]), np.array([[0.0, 0, 0], [1, 1, 1]]))
    assert np.all(np.isnan(out))


def test_point_plus_point_is_an_error_that_says_what_to_use():
    A, B = I.Point([1, 2, 0]), I.Point([2, 1, 0])
    with pytest.raises(AffineTypeError) as e:
        A + B
    assert "point + point" in str(e.value) and "affine_combination" in str(e.value)
    for bad in (lambda: 2 * A, lambda: A * 2, lambda: -A, lambda: I.Vector([1, 0, 0]) - A, lambda: A / 2):
        with pytest.raises(AffineTypeError):
            bad()


def _array_inputs(f):
    return [a for a in f.inputs if a.kind != "choice"]


@pytest.mark.parametrize("formula", [f for f in ARRAY_IDS if len(_array_inputs(f)) > 1], ids=lambda f: f.id)
def test_batch_shapes_that_do_not_broadcast_name_the_argument(formula):
    rng = np.random.default_rng(0)
    case = {k: v for k, v in sample(formula, rng, (2,)).items()}
    last = _array_inputs(formula)[-1].name
    case[last] = np.stack([sample(formula, rng, (3,))[last]] * 1)[0]  # batch 3 against batch 2
    with pytest.raises(DomainError) as e:
        IMPLS[formula.id](**case)
    assert e.value.argument == last and "broadcast" in e.value.rule
