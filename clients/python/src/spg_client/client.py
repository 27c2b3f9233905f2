"""Typed wrapper over the generated spg.v1 stubs."""
from typing import Callable, Iterable, Optional

import grpc

from spg.v1 import gripper_pb2, gripper_pb2_grpc, progress_pb2

from .errors import decode_rpc_error

Progress = progress_pb2.OperationProgress
ProgressFn = Callable[[Progress], None]


_SIDES = {"both": gripper_pb2.FINGER_SIDE_UNSPECIFIED, "left": gripper_pb2.FINGER_SIDE_LEFT,
          "right": gripper_pb2.FINGER_SIDE_RIGHT}


def finger_side(side: str) -> int:
    """spg.v1.FingerSide of "left", "right" or "both" (both fingers: UNSPECIFIED)."""
    try:
        return _SIDES[side]
    except KeyError:
        raise ValueError(f"side must be one of left, right, both; got {side!r}") from None


class Client:
    """One channel to spgd; every call has the client's timeout (seconds) as its deadline.

    Calls return the response messages of spg.v1 (gripper_pb2) and raise SpgError when refused.
    sense(), grasp() and fit_rig() take `progress`: a function that sees each
    spg.v1.OperationProgress as the operation runs (the *Stream RPCs).
    """

    def __init__(self, address: str = "127.0.0.1:50051", timeout: float = 60.0,
                 channel: Optional[grpc.Channel] = None, metadata=None):
        self.address = address
        self.timeout = timeout
        # Sent with every call: e.g. ("authorization", "Bearer ..."), ("spg-lease", id).
        self.metadata = list(metadata or [])
        self._channel = channel or grpc.insecure_channel(address)
        self.stub = gripper_pb2_grpc.GripperStub(self._channel)

    @staticmethod
    def decode(err: grpc.RpcError) -> Exception:
        """The SpgError (subclass) of a failed call made on `stub` directly."""
        return decode_rpc_error(err)

    def close(self) -> None:
        self._channel.close()

    def __enter__(self) -> "Client":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    # ---- plumbing ----
    def _call(self, method: str, request):
        try:
            return getattr(self.stub, method)(request, timeout=self.timeout,
                                              metadata=self.metadata)
        except grpc.RpcError as err:
            raise decode_rpc_error(err) from None

    def _follow(self, method: str, request, progress: ProgressFn):
        result = None
        try:
            for event in getattr(self.stub, method)(request, timeout=self.timeout,
                                                    metadata=self.metadata):
                if event.HasField("progress"):
                    progress(event.progress)
                elif event.HasField("result"):
                    result = event.result
        except grpc.RpcError as err:
            raise decode_rpc_error(err) from None
        if result is None:
            raise RuntimeError(f"{method}: the stream ended without a result")
        return result

    # ---- reads ----
    def info(self) -> gripper_pb2.GetInfoResponse:
        return self._call("GetInfo", gripper_pb2.GetInfoRequest())

    def state(self) -> gripper_pb2.GripperState:
        return self._call("GetState", gripper_pb2.GetStateRequest()).state

    def get_profile(self, profile_id: str = ""):
        return self._call("GetProfile", gripper_pb2.GetProfileRequest(id=profile_id))

    def list_profiles(self, page_size: int = 0) -> gripper_pb2.ListProfilesResponse:
        return self._call("ListProfiles", gripper_pb2.ListProfilesRequest(page_size=page_size))

    # ---- motions ----
    def sense(self, pressures_kpa: Iterable[float] = (), name: str = "", per_side: bool = False,
              hold_between_steps: bool = False,
              progress: Optional[ProgressFn] = None, ramp: bool = False,
              ramp_rate_kpa_per_s: float = 0.0) -> gripper_pb2.SenseStiffnessResponse:
        """ramp: a continuous ramp to the largest pressure (docs/sensing.md) at
        ramp_rate_kpa_per_s (0: the server's default, 10 kPa/s) instead of settled steps."""
        request = gripper_pb2.SenseStiffnessRequest(
            pressures_kpa=list(pressures_kpa), name=name, hold_between_steps=hold_between_steps,
            deflection_source=(gripper_pb2.DEFLECTION_SOURCE_PER_SIDE if per_side else 0),
            mode=(gripper_pb2.SENSE_MODE_RAMP if ramp else 0),
            ramp_rate_kpa_per_s=ramp_rate_kpa_per_s)
        if progress:
            return self._follow("SenseStiffnessStream", request, progress)
        return self._call("SenseStiffness", request)

    def grasp(self, force_n: Optional[float] = None, deformation_mm: Optional[float] = None,
              pressure_kpa: Optional[float] = None, profile_id: str = "",
              closed_loop: bool = False, dry_run: bool = False, max_iterations: int = 0,
              progress: Optional[ProgressFn] = None) -> gripper_pb2.GraspResponse:
        targets = [t for t in (force_n, deformation_mm, pressure_kpa) if t is not None]
        if len(targets) != 1:
            raise ValueError("grasp: give exactly one of force_n, deformation_mm, pressure_kpa")
        request = gripper_pb2.GraspRequest(profile_id=profile_id, closed_loop=closed_loop,
                                           dry_run=dry_run, max_iterations=max_iterations)
        if force_n is not None:
            request.target_force_n = force_n
        elif deformation_mm is not None:
            request.target_deformation_mm = deformation_mm
        else:
            request.target_pressure_kpa = pressure_kpa
        if progress:
            return self._follow("GraspStream", request, progress)
        return self._call("Grasp", request)

    # side: the finger the model is for, "left", "right" or "both" (activate makes it that
    # finger's active model). A rig fit only for the side the rig blocks, or both.
    def fit_table(self, table_csv: str, name: str = "", activate: bool = False,
                  side: str = "both") -> gripper_pb2.FitSPAModelResponse:
        return self._call("FitSPAModel", gripper_pb2.FitSPAModelRequest(
            table_csv=table_csv, name=name, activate=activate, side=finger_side(side)))

    def fit_rig(self, name: str = "", activate: bool = False,
                grid: Optional[gripper_pb2.RigGrid] = None,
                progress: Optional[ProgressFn] = None,
                side: str = "both") -> gripper_pb2.FitSPAModelResponse:
        request = gripper_pb2.FitSPAModelRequest(rig_grid=grid or gripper_pb2.RigGrid(),
                                                 name=name, activate=activate,
                                                 side=finger_side(side))
        if progress:
            return self._follow("FitSPAModelStream", request, progress)
        return self._call("FitSPAModel", request)

    def set_active_model(self, model_id: str, side: str = "both"):
        """Makes the model the active one of one finger ("left", "right") or of both."""
        return self._call("SetActiveModel", gripper_pb2.SetActiveModelRequest(
            id=model_id, side=finger_side(side)))

    def release(self) -> gripper_pb2.ReleaseResponse:
        return self._call("Release", gripper_pb2.ReleaseRequest())

    def stop(self) -> gripper_pb2.StopResponse:
        return self._call("Stop", gripper_pb2.StopRequest())
