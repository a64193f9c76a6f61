"""The domain exceptions of mecant_body_ctrl."""

__all__ = ['InfeasibleDistribution', 'RejectedInput']


class InfeasibleDistribution(RuntimeError):
    """No leg forces satisfy the wrench and the constraints; the message says which."""


class RejectedInput(ValueError):
    """An input message or request is refused; the message names the field."""
