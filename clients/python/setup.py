"""Build hook of spg-client: generates the spg.v1 and google.rpc modules into the build.

protoc (protobuf-compiler) and grpc_python_plugin (protobuf-compiler-grpc) compile the .proto
files of the repository's proto/ folder (override with SPG_PROTO_ROOT; the tools with SPG_PROTOC
and SPG_GRPC_PYTHON_PLUGIN) next to the spg_client package, so that the wheel holds spg/v1/*_pb2*.py
and google/rpc/*_pb2.py. Metadata is in pyproject.toml.
"""
import os
import pathlib
import shutil
import subprocess

from setuptools import setup
from setuptools.command.build_py import build_py

HERE = pathlib.Path(__file__).resolve().parent
PROTOS = [
    "spg/v1/error.proto", "spg/v1/model.proto", "spg/v1/profile.proto",
    "spg/v1/progress.proto", "spg/v1/camera.proto", "spg/v1/lease.proto",
    "spg/v1/gripper.proto",
    "google/rpc/status.proto", "google/rpc/error_details.proto",
]
WITH_SERVICES = {"spg/v1/gripper.proto"}


def tool(env, name):
    found = os.environ.get(env) or shutil.which(name)
    if not found:
        raise SystemExit(f"spg-client: {name} not found (set {env})")
    return found


class BuildWithStubs(build_py):
    def run(self):
        super().run()
        root = pathlib.Path(os.environ.get("SPG_PROTO_ROOT", HERE.parent.parent / "proto"))
        out = pathlib.Path(self.build_lib)
        out.mkdir(parents=True, exist_ok=True)
        protoc = tool("SPG_PROTOC", "protoc")
        plugin = tool("SPG_GRPC_PYTHON_PLUGIN", "grpc_python_plugin")
        plain = [p for p in PROTOS if p not in WITH_SERVICES]
        services = [p for p in PROTOS if p in WITH_SERVICES]
        subprocess.run([protoc, f"-I{root}", f"--python_out={out}", *plain], check=True)
        subprocess.run([protoc, f"-I{root}", f"--python_out={out}", f"--grpc_python_out={out}",
                        f"--plugin=protoc-gen-grpc_python={plugin}", *services], check=True)


setup(cmdclass={"build_py": BuildWithStubs})
