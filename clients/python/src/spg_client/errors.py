"""Refused calls as exceptions, decoded from the standard google.rpc.Status trailer."""
from typing import Dict, List, Optional, Tuple

import grpc
from google.protobuf import message as _message

from google.rpc import error_details_pb2, status_pb2
from spg.v1 import error_pb2

STATUS_DETAILS_KEY = "grpc-status-details-bin"
SPG_ERROR_KEY = "spg-error-bin"


class SpgError(Exception):
    """A call spgd refused.

    code: grpc.StatusCode; reason: stable UPPER_SNAKE reason ("TARGET_UNREACHABLE"); message: the
    status message ("[REASON] text"); field: the request field at fault ("" if none); range:
    (lo, hi) for OUT_OF_RANGE, else None; metadata: google.rpc.ErrorInfo.metadata; details: the
    decoded detail messages (ErrorInfo, BadRequest, spg.v1.ErrorDetail).
    """

    def __init__(self, code: grpc.StatusCode, message: str, reason: str = "", field: str = "",
                 value_range: Optional[Tuple[float, float]] = None,
                 metadata: Optional[Dict[str, str]] = None,
                 details: Optional[List[_message.Message]] = None):
        super().__init__(f"{code.name}: {message}")
        self.code = code
        self.message = message
        self.reason = reason
        self.field = field
        self.range = value_range
        self.metadata = dict(metadata or {})
        self.details = list(details or [])

    @property
    def running_operation(self) -> str:
        return self.metadata.get("running_operation", "")


class InvalidArgumentError(SpgError):
    pass


class OutOfRangeError(SpgError):
    pass


class NotFoundError(SpgError):
    pass


class FailedPreconditionError(SpgError):
    pass


class AbortedError(SpgError):
    """Another motion holds the gripper (reason MOTION_IN_PROGRESS)."""


class UnavailableError(SpgError):
    pass


_BY_CODE = {
    grpc.StatusCode.INVALID_ARGUMENT: InvalidArgumentError,
    grpc.StatusCode.OUT_OF_RANGE: OutOfRangeError,
    grpc.StatusCode.NOT_FOUND: NotFoundError,
    grpc.StatusCode.FAILED_PRECONDITION: FailedPreconditionError,
    grpc.StatusCode.ABORTED: AbortedError,
    grpc.StatusCode.UNAVAILABLE: UnavailableError,
}

_DETAIL_TYPES = (error_details_pb2.ErrorInfo, error_details_pb2.BadRequest,
                 error_pb2.ErrorDetail)


def _trailer(err: grpc.RpcError, key: str) -> Optional[bytes]:
    for k, v in (err.trailing_metadata() or ()):
        if k == key:
            return v
    return None


def _unpack(status: status_pb2.Status) -> List[_message.Message]:
    out = []
    for any_detail in status.details:
        for cls in _DETAIL_TYPES:
            if any_detail.Is(cls.DESCRIPTOR):
                msg = cls()
                any_detail.Unpack(msg)
                out.append(msg)
    return out


def _bracket_reason(text: str) -> str:
    return text[1:text.index("]")] if text.startswith("[") and "]" in text else ""


def decode_rpc_error(err: grpc.RpcError) -> SpgError:
    """The SpgError of a failed call: from grpc-status-details-bin, else spg-error-bin, else the
    message's "[REASON]" prefix."""
    code = err.code() if callable(getattr(err, "code", None)) else grpc.StatusCode.UNKNOWN
    text = (err.details() if callable(getattr(err, "details", None)) else "") or ""
    details: List[_message.Message] = []
    raw = _trailer(err, STATUS_DETAILS_KEY)
    if raw:
        status = status_pb2.Status()
        status.ParseFromString(raw)
        details = _unpack(status)
    if not any(isinstance(d, error_pb2.ErrorDetail) for d in details):
        raw = _trailer(err, SPG_ERROR_KEY)
        if raw:
            detail = error_pb2.ErrorDetail()
            detail.ParseFromString(raw)
            details.append(detail)
    reason, field, metadata, value_range = _bracket_reason(text), "", {}, None
    for d in details:
        if isinstance(d, error_details_pb2.ErrorInfo):
            reason = d.reason or reason
            metadata = dict(d.metadata)
            field = metadata.get("field", field)
        elif isinstance(d, error_details_pb2.BadRequest) and d.field_violations and not field:
            field = d.field_violations[0].field
        elif isinstance(d, error_pb2.ErrorDetail):
            reason = reason or d.reason
            field = field or d.field
            if d.HasField("range"):
                value_range = (d.range.lo, d.range.hi)
    cls = _BY_CODE.get(code, SpgError)
    return cls(code, text, reason, field, value_range, metadata, details)
