"""The one domain exception of mecant_body_ctrl."""

__all__ = ['InfeasibleDistribution']


class InfeasibleDistribution(RuntimeError):
    """No leg forces satisfy the wrench and the constraints; the message says which."""
