"""The one place where cgconform's errors are defined (docs/design.md, "Bad-input policy")."""


class DomainError(ValueError):
    """An input broke a rule of the spec; the message names the argument and the rule."""

    def __init__(self, argument: str, rule: str):
        self.argument = argument
        self.rule = rule
        super().__init__(f"{argument}: {rule}")


class AffineTypeError(DomainError, TypeError):
    """An operation the affine space does not define (point + point, scalar * point, ...)."""
