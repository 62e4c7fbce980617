"""An adapter for a library that is not installed: `cgconform run` skips it with the reason, `check` exits 2."""
import no_such_library_cgconform  # noqa: F401

from cgconform.properties import Target


class NotInstalled(Target):
    name = "not-installed"
