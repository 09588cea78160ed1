"""adcc: the adaptive dynamic collision checker of Schwarzer, Saha and Latombe (IEEE T-RO 2005).

In process::

    import adcc, numpy as np
    scene = adcc.Scene("builtin:demo")
    checker = adcc.Checker(scene, threads=2)
    r = checker.check_segment(q_a, q_b, epsilon=1e-3)          # CheckResult
    batch = checker.check_batch(np.zeros((100, 2, scene.dof)))  # BatchResult; batch.verdicts is numpy

Against adccd daemons over DDS::

    with adcc.Client(domain=42) as client:
        remote = client.upload_scene(scene)
        batch = client.check(remote, segments)

See docs/python.md.
"""

from ._errors import (BlobError, BusyError, CancelledError, ConfigurationError, DeadlineExceededError, Error,
                      InputError, InvalidRequestError, MeshError, RobotModelError, SceneFileError, ServiceError,
                      UnavailableError)
from ._adcc import (BatchResult, Checker, CheckResult, Client, EditableScene, ErrorCode, Method, PairDistance,
                    PendingCheck, RemoteScene, Scene, ServerInfo, StaticResult, Stats, Verdict, Witness,
                    builtin_scenes, load_moveit, plan)

__version__ = "0.1.0"

__all__ = [
    "BatchResult", "Checker", "CheckResult", "Client", "ErrorCode", "Method", "PairDistance", "PendingCheck",
    "RemoteScene", "Scene", "ServerInfo", "StaticResult", "Stats", "Verdict", "Witness", "builtin_scenes", "plan",
    "EditableScene", "load_moveit",
    "Error", "InputError", "RobotModelError", "MeshError", "SceneFileError", "ConfigurationError", "BlobError",
    "ServiceError", "UnavailableError", "DeadlineExceededError", "BusyError", "InvalidRequestError",
    "CancelledError",
]
