"""Laws every implementation must obey, written against a Target, with the strategies that
reach the inputs where geometry code breaks."""
from .law import LAWS, Law, OutOfDomain, Violation, all_laws, get_law, law  # noqa: F401
from .runner import PROFILES, LawResult, run_law  # noqa: F401
from .target import BACKENDS, DTYPES, ImplTarget, OverrideTarget, Target  # noqa: F401
