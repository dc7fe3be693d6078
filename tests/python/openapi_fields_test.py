"""The fields the Python client reads exist in granlabd's OpenAPI document: a field renamed in
the daemon breaks this test, not a user's script. Each path is walked through the schemas
(following $ref, array items and allOf), and each key is one the package's source reads.
    python3 -m pytest -c tests/pytest.ini tests/python/openapi_fields_test.py"""
import glob
import json
import os

import pytest

TOP = os.path.join(os.path.dirname(__file__), "..", "..")
DOC = json.load(open(os.path.join(TOP, "server", "daemon", "http", "openapi.json")))
SOURCE = "".join(open(f).read() for f in glob.glob(os.path.join(TOP, "client", "python",
                                                                 "granlab", "*.py")))

# (schema, path) for every field client/python/granlab reads from a reply; [] is an array's items.
READS = [
    ("Job", "id"), ("Job", "kind"), ("Job", "state"), ("Job", "error"),
    ("Job", "progress.steps_done"), ("Job", "progress.steps_planned"),
    ("Job", "progress.runs_done"), ("Job", "progress.runs_planned"),
    ("Job", "progress.more_runs_possible"),
    ("Result", "job_id"), ("Result", "kind"), ("Result", "state"),
    ("Result", "amplitudes[].amplitude"), ("Result", "amplitudes[].fc.value"),
    ("Result", "amplitudes[].fc.sigma"), ("Result", "amplitudes[].exponents.e_kin"),
    ("Result", "amplitudes[].exponents.t_gran"), ("Result", "amplitudes[].points"),
    ("Result", "amplitudes[].analysis.fc"), ("Result", "scaling"), ("Result", "search"),
    ("Result", "cost.cpu_seconds"), ("Result", "cost.wall_seconds"), ("Result", "cost.runs"),
    ("Result", "cost.cached_runs"), ("Result", "cost.steps"), ("Result", "cost.shortcuts"),
    ("Run", "id"), ("Run", "amplitude"), ("Run", "frequency"), ("Run", "state"),
    ("Run", "purpose"), ("Run", "t_gran.value"), ("Run", "t_gran.sigma"), ("Run", "e_kin.value"),
    ("Run", "cost.cpu_seconds"), ("Run", "cached"),
    ("FrameList", "frames[].k"), ("FrameList", "frames[].step"), ("FrameList", "frames[].time"),
    ("FrameList", "frames[].cycle"), ("FrameList", "frames[].phase"),
    ("Problem", "title"), ("Problem", "detail"), ("Problem", "type"), ("Problem", "errors[].path"),
    ("Problem", "errors[].value"), ("Problem", "errors[].allowed"), ("Problem", "errors[].message"),
]


def resolve(schema):
    while "$ref" in schema:
        schema = DOC["components"]["schemas"][schema["$ref"].split("/")[-1]]
    for s in schema.get("allOf", []):
        merged = dict(schema)
        merged.setdefault("properties", {}).update(resolve(s).get("properties", {}))
        schema = merged
    return schema


def walk(schema_name, path):
    node = resolve({"$ref": f"#/components/schemas/{schema_name}"})
    for part in path.split("."):
        items = part.endswith("[]")
        key = part[:-2] if items else part
        props = node.get("properties")
        if props is None:  # an object the document leaves open (analysis, scaling): no deeper check
            return node
        assert key in props, f"{schema_name}.{path}: no '{key}' in {sorted(props)}"
        node = resolve(props[key])
        if items:
            node = resolve(node["items"])
    return node


@pytest.mark.parametrize("schema,path", READS, ids=[f"{s}.{p}" for s, p in READS])
def test_a_field_the_client_reads_is_in_the_document(schema, path):
    walk(schema, path)
    key = path.split(".")[-1].rstrip("[]")
    assert f'"{key}"' in SOURCE or f"'{key}'" in SOURCE, \
        f"the client no longer reads '{key}': drop it from READS"


def test_the_events_reply_has_what_the_wait_reads():
    events = DOC["paths"]["/v1/jobs/{id}/events"]["get"]["responses"]["200"]["content"][
        "application/json"]["schema"]
    props = resolve(events)["properties"]
    assert {"events", "job", "last_event_id"} <= set(props), sorted(props)
