"""A user's target module that imports its library at its top; the library (``fakedep``, written by
tests/test_check.py) is installed but imports a module that is not: "installed, but its import
raised", not "not installed"."""
import fakedep  # noqa: F401

from cgconform.properties import Target


class UsesFakedep(Target):
    name = "uses-fakedep"
