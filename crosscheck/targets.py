"""Finding targets by name: impl on a backend (`impl-numpy`, `impl-jax`, `impl-torch`), a built-in
adapter for another library (crosscheck/adapters), an adapter another package registers (entry-point
group `cgconform.targets`: `name = "module:Adapter"`), or a user's own by import path
(`mypkg.module:Adapter`: a Target subclass, an instance, or a function returning one)."""
from __future__ import annotations

import importlib
import importlib.metadata
import importlib.util
import os
import re
import traceback

from cgconform.properties import BACKENDS, ImplTarget, Target
from cgconform.properties.target import VariantTarget

# Built-in adapters: name -> "module:attribute" (modules under cgconform.crosscheck.adapters)
_A = "cgconform.crosscheck.adapters."
ADAPTERS: dict[str, str] = {
    "scipy": _A + "scipy_rotation:ScipyRotation",
    "jax-scipy": _A + "jax_rotation:JaxRotation",
    "opencv": _A + "opencv:OpenCV",
    "kornia": _A + "kornia_:Kornia",
    "roma": _A + "roma_:Roma",
    "torch-expm": _A + "torch_expm:TorchExpm",
    "pytransform3d": _A + "pytransform3d_:Pytransform3d",
    "transforms3d": _A + "transforms3d_:Transforms3d",
    "pyquaternion": _A + "pyquaternion_:PyQuaternion",
    "numpy-quaternion": _A + "numpy_quaternion:NumpyQuaternion",
    "spatialmath": _A + "spatialmath_:Spatialmath",
    "jaxlie": _A + "jaxlie_:Jaxlie",
    "pypose": _A + "pypose_:PyPose",
}


ENTRY_POINTS = "cgconform.targets"  # a package's adapters: [project.entry-points."cgconform.targets"]


def registered() -> dict[str, str]:
    """The adapters installed packages register under ENTRY_POINTS, name -> "module:attribute"; a
    name the built-in targets have stays the built-in's."""
    own = set(builtin_names())
    return {e.name: e.value for e in sorted(importlib.metadata.entry_points(group=ENTRY_POINTS), key=lambda e: e.name)
            if e.name not in own}


def target_names() -> list[str]:
    """Every target known by name: the built-in ones, then the registered ones."""
    return builtin_names() + sorted(registered())


class UnknownTarget(KeyError):
    pass


class TargetUnavailable(ImportError):
    """A target whose library cannot be imported. ``kind`` is "not-installed" (the library is
    absent) or "import-error" (it is installed, but importing it raised: a missing dependency, an
    old release against a newer numpy); ``reason`` says which in words, starting "not installed"
    or "installed, but its import raised"."""

    def __init__(self, kind: str, reason: str):
        super().__init__(reason)
        self.kind, self.reason = kind, reason


def _installed(module: str, distribution: str = "") -> bool:
    """Whether a library is there to import: its top-level module is found (without running it),
    or its distribution's metadata is."""
    top = module.split(".")[0]
    try:
        if importlib.util.find_spec(top) is not None:
            return True
    except (ImportError, ValueError):  # ValueError: imported already, without a spec
        return True
    for dist in dict.fromkeys(d for d in (distribution, top) if d):
        try:
            importlib.metadata.distribution(dist)
            return True
        except importlib.metadata.PackageNotFoundError:
            pass
    return False


def _last_line(e: BaseException) -> str:
    return traceback.format_exception_only(type(e), e)[-1].strip()


def unavailable(e: BaseException, module: str, distribution: str = "") -> TargetUnavailable:
    """The TargetUnavailable for ``e``, raised while importing the library ``module`` (whose
    distribution is ``distribution``): not installed when neither is there, else an import error."""
    dist = distribution or module.split(".")[0]
    if not _installed(module, distribution):
        return TargetUnavailable("not-installed", f"not installed: {dist!r} ({_last_line(e)})")
    try:
        version = f" ({dist} {importlib.metadata.version(dist)})"
    except importlib.metadata.PackageNotFoundError:
        version = ""
    return TargetUnavailable("import-error", f"installed, but its import raised: {_last_line(e)}{version}")


def import_library(module: str, distribution: str = ""):
    """``importlib.import_module(module)``, or TargetUnavailable saying why not. Whatever the
    library's own import code raises (not only ImportError) is an import error of an installed
    library."""
    try:
        return importlib.import_module(module)
    except Exception as e:  # noqa: BLE001
        raise unavailable(e, module, distribution) from e


def _own_files(module: str) -> tuple:
    """The files whose import statements are the target's own: its module's and cgconform's."""
    import cgconform.crosscheck
    import cgconform.properties

    own = [os.path.dirname(m.__file__) + os.sep for m in (cgconform.crosscheck, cgconform.properties)]
    try:
        spec = importlib.util.find_spec(module)
        if spec is not None and spec.origin:
            own.append(spec.origin)
    except (ImportError, ValueError):
        pass
    return tuple(own)


def _classified(e: ImportError, module: str) -> TargetUnavailable:
    """An ImportError from a target that declares no library (a user's module importing it at its
    top, a plain Target's constructor): not installed when the module it names is absent and it
    was the target's own import that asked for it; an import error when it was raised inside
    another module that was found (kornia importing a missing torch: kornia is installed)."""
    name = getattr(e, "name", None)
    if isinstance(e, ModuleNotFoundError) and name and not _installed(name):
        importlib_dir = os.path.dirname(importlib.__file__) + os.sep
        frames = [f for f in traceback.extract_tb(e.__traceback__)
                  if not f.filename.startswith(("<frozen", importlib_dir))]
        if not frames or frames[-1].filename.startswith(_own_files(module)):
            return TargetUnavailable("not-installed", f"not installed: {name.split('.')[0]!r} ({_last_line(e)})")
    return TargetUnavailable("import-error", f"installed, but its import raised: {_last_line(e)}")


def builtin_names() -> list[str]:
    return [f"impl-{b}" for b in BACKENDS] + sorted(ADAPTERS)


def split_variant(name: str) -> tuple[str, str | None]:
    """``"pytransform3d[batch]"`` -> ``("pytransform3d", "batch")``; a name without one -> (name, None)."""
    m = _VARIANT.match(name)
    return (m.group(1), m.group(2)) if m else (name, None)


_VARIANT = re.compile(r"^(.+)\[([^\[\]]+)\]$")


def make_target(name: str) -> Target:
    """The target called ``name``. TargetUnavailable (an ImportError) when its library is not
    installed or its import raises, with the reason; UnknownTarget when no target has that name.
    ``base[variant]`` is one API variant of the target ``base`` (Target.variants): UnknownTarget,
    naming the variants it has, when it has no such variant."""
    base, variant = split_variant(name)
    if variant is not None:
        target = make_target(base)
        try:
            return VariantTarget(target, variant)
        except KeyError as e:
            raise UnknownTarget(f"unknown target {name!r}: {e.args[0]}") from None
    if name.startswith("impl-") and name[5:] in BACKENDS:
        try:
            return ImplTarget(name[5:])
        except ImportError as e:
            raise unavailable(e, name[5:]) from e
    spec = ADAPTERS.get(name) or (registered().get(name) if ":" not in name else None)
    if spec is None and ":" not in name:
        extra = sorted(registered())
        raise UnknownTarget(f"unknown target {name!r}; built in: {', '.join(builtin_names())}; "
                            + (f"registered ({ENTRY_POINTS}): {', '.join(extra)}; " if extra else "")
                            + "or give your own as module.path:Adapter")
    module, _, attr = (spec or name).partition(":")
    try:
        mod = importlib.import_module(module)
    except TargetUnavailable:
        raise
    except ImportError as e:
        if spec is None and getattr(e, "name", None) and module.startswith(e.name):
            raise UnknownTarget(f"cannot import {module!r} for target {name!r}: {e}") from None
        raise _classified(e, module) from e
    try:
        obj = getattr(mod, attr)
    except AttributeError:
        raise UnknownTarget(f"{module!r} has no {attr!r}") from None
    try:
        target = obj() if isinstance(obj, type) or (callable(obj) and not isinstance(obj, Target)) else obj
    except TargetUnavailable:  # an Adapter's library, classified where it is known
        raise
    except ImportError as e:
        raise _classified(e, module) from e
    if not isinstance(target, Target):
        raise UnknownTarget(f"{name!r} is not a cgconform Target (got {type(target).__name__}); "
                            "subclass cgconform.properties.Target")
    if not getattr(target, "name", None) or (spec is not None and name not in ADAPTERS):
        target.name = name  # a registered adapter is called by the name it is registered under
    return target
