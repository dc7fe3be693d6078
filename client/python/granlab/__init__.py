"""granlab from Python: granlabd's HTTP API as a client (docs/python.md).

    import granlab
    with granlab.Client() as c:
        job = c.fc(amplitude="3cm", accuracy="quick")
        job.wait()
        print(job.result().to_dataframe())
"""
from .client import Client, Frame
from .errors import (ApiError, BadRequest, Conflict, ConnectionFailed, FieldProblem, Forbidden,
                     GranlabError, InvalidArgument, NotFound, Refused, TooManyRequests,
                     Unauthorized, Unavailable)
from .jobs import Job, WaitTimeout, as_completed
from .results import AmplitudeResult, Cost, Estimate, JobResult, Scaling, Shortcut

__all__ = ["Client", "Frame", "Job", "as_completed", "WaitTimeout", "Estimate", "JobResult",
           "AmplitudeResult", "Scaling", "Cost", "Shortcut", "GranlabError", "ApiError",
           "BadRequest", "Unauthorized", "Forbidden", "NotFound", "Conflict", "Refused", "TooManyRequests",
           "Unavailable", "ConnectionFailed", "InvalidArgument", "FieldProblem"]
__version__ = "0.1.0"
