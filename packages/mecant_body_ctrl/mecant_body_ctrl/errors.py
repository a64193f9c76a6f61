"""The domain exceptions of mecant_body_ctrl: what a cycle or a request can meet and handle.

Anything else (a ``ValueError`` of a wrong shape, a ``TypeError``) is a bug
and is raised, not turned into a hold.
"""

__all__ = ['InfeasibleDistribution', 'DegenerateSupport', 'RejectedInput']


class InfeasibleDistribution(RuntimeError):
    """No leg forces satisfy the wrench and the constraints; the message says which."""


class DegenerateSupport(InfeasibleDistribution):
    """The supporting feet cannot carry any wrench: fewer than three, or without area (collinear, coinciding)."""


class RejectedInput(ValueError):
    """An input message or request is refused; the message names the field."""
