"""SkySim's exception hierarchy: every error a user can see is a `SkySimError`.

The CLI prints ``str(error)`` as one line and exits non-zero; no traceback reaches a user.
"""


class SkySimError(Exception):
    """Base of every error SkySim raises on purpose."""


class InvalidInput(SkySimError, ValueError):
    """User input (a count, positions, a flag, a config field) is malformed or out of range."""


class ConfigError(InvalidInput):
    """A configuration field is wrong; the message names the field and why."""


class CommandNotUnderstood(SkySimError):
    """The planner could not turn the text into a formation; the message says what it did get.

    unused: the runs of words it could not place, when that is why (else empty).
    """

    unused: tuple[str, ...] = ()


class NotFlown(CommandNotUnderstood):
    """The text is not an order to fly now: a negation, a condition or a question.

    kind: "negation", "condition" or "question"; word: the word that made it so.
    """

    def __init__(self, message: str, kind: str = "negation", word: str = "") -> None:
        super().__init__(message)
        self.kind = kind
        self.word = word


class PlanRejected(SkySimError):
    """A plan was understood but is unsafe (outside the geofence, non-finite, wrong count)."""


class PlannerTimeout(SkySimError):
    """The planner did not answer within its time limit; the swarm holds."""


class BackendUnavailable(SkySimError):
    """A backend, filter or planner needs an optional dependency that is not installed."""


class UnknownName(InvalidInput):
    """A registry lookup failed; the message lists the valid names."""
