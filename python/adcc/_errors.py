"""The exceptions of adcc.

Bad input raises an :class:`InputError` (a ``ValueError``) naming the file, field or index
(``source``, ``element``); the service's request-level failures raise a :class:`ServiceError`
(a ``RuntimeError``) whose subclass says what happened: :class:`UnavailableError` (no server,
or the server was lost), :class:`DeadlineExceededError` (also a ``TimeoutError``),
:class:`BusyError` (``retry_after`` seconds), :class:`InvalidRequestError` (also a
``ValueError``: the server refused the request's content).
"""

from typing import Any, Optional


class Error(Exception):
    """Base of every adcc exception."""


class InputError(Error, ValueError):
    """Bad input: ``source`` is the file (or "options", "q", "paths", ...), ``element`` the field or index."""

    source: str = ""
    element: str = ""


class RobotModelError(InputError):
    """A robot description (URDF/SRDF) that cannot be used."""


class MeshError(InputError):
    """A mesh file that is missing, unreadable or has no triangles."""


class SceneFileError(InputError):
    """A scene file that is malformed."""


class ConfigurationError(InputError):
    """A configuration or array of the wrong shape or dtype, with a non-finite value, or out of limits."""


class BlobError(InputError):
    """A compiled scene blob that is truncated, of another version or corrupt."""


class ServiceError(Error, RuntimeError):
    """A request the service could not carry out. ``code`` is the adcc.ErrorCode, ``result`` the
    partial BatchResult when there is one (paths not answered are UNDECIDED)."""

    code: Any = None
    retry_after: float = 0.0
    result: Optional[Any] = None


class UnavailableError(ServiceError):
    """No server answered: none in the domain, or the one holding the request was lost."""


class DeadlineExceededError(ServiceError, TimeoutError):
    """The server did not answer before the request's deadline (plus the client's grace)."""


class BusyError(ServiceError):
    """The server's admission queue is full; retry after ``retry_after`` seconds."""


class InvalidRequestError(ServiceError, ValueError):
    """The server refused the request's content: bad argument, too large, unknown or invalid scene."""


class CancelledError(ServiceError):
    """The request was cancelled."""


__all__ = [
    "Error", "InputError", "RobotModelError", "MeshError", "SceneFileError", "ConfigurationError", "BlobError",
    "ServiceError", "UnavailableError", "DeadlineExceededError", "BusyError", "InvalidRequestError",
    "CancelledError",
]
