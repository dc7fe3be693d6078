"""Writes the corpus of malformed and hostile requests: one raw HTTP/1.1 request per file,
named <expected status>-<what it is>.http. hostile_requests_test.py sends each to a live
granlabd; http_fuzz_replay feeds each to the request handler without sockets, and libFuzzer
starts from them. Rerun after changing a case here (the files are committed):
    python3 tests/data/http_corpus/make_corpus.py"""
import json
import os

HERE = os.path.dirname(os.path.abspath(__file__))
SCENE = {"preset": "ristow1997", "grains": {"count": 60}, "channel": {"length": 0.02016},
         "contact": {"kn": 1e4}, "integrator": {"kind": "verlet"},
         "drive": {"amplitude": 0.03, "frequency": 2.0},
         "run": {"transient_cycles": 0, "measured_cycles": 1}}
cases = []


def raw(status, name, data):
    cases.append((status, name, data))


def req(status, name, method="GET", target="/v1/jobs", body=None, ctype="application/json",
        headers=()):
    if isinstance(body, str):
        body = body.encode()
    head = f"{method} ".encode() + (target.encode() if isinstance(target, str) else target)
    head += b" HTTP/1.1\r\nHost: localhost\r\n"
    if body is not None:
        if ctype:
            head += f"Content-Type: {ctype}\r\n".encode()
        head += f"Content-Length: {len(body)}\r\n".encode()
    for h in headers:
        head += (h.encode() if isinstance(h, str) else h) + b"\r\n"
    head += b"Connection: close\r\n\r\n"
    raw(status, name, head + (body or b""))


def post(status, name, body, **kw):
    req(status, name, "POST", "/v1/jobs", body if isinstance(body, (str, bytes)) else json.dumps(body), **kw)


def job(**over):
    j = {"kind": "run", "scene": json.loads(json.dumps(SCENE))}
    for k, v in over.items():
        j[k] = v
    return j


def scene_with(path, value):
    j = job()
    node = j["scene"]
    keys = path.split(".")
    for k in keys[:-1]:
        node = node.setdefault(k, {})
    node[keys[-1]] = value
    return j


# Truncated JSON.
full = json.dumps(job())
for i, cut in enumerate([1, 2, 9, 20, len(full) // 2, len(full) - 1]):
    post(400, f"truncated-json-{i}", full[:cut])
for i, text in enumerate(["", "[", "\"abc", "{\"kind\":", "nul", "tru", "{\"a\":1,"]):
    post(400, f"truncated-literal-{i}", text)
# Not JSON at all, or JSON extensions granlabd does not take.
for i, text in enumerate(["{'kind': 'run'}", "{kind: run}", "{\"kind\": \"run\",}", "// c\n{}",
                          "{\"a\" 1}", "run", "NaN", "Infinity", "-Infinity", "{\"a\": NaN}",
                          "{\"a\": Infinity}", "{\"a\": 0x10}", "{\"a\": 01}", "{\"a\": .5}",
                          "{\"a\": +1}", "{} {}", "{\"kind\": \"run\"}}"]):
    post(400, f"not-json-{i}", text)
post(400, "nan-in-the-scene", full.replace("2.0", "NaN"))
# Invalid UTF-8: in a string, a key, overlong and surrogate encodings, a lone continuation.
for i, bad in enumerate([b"\xff", b"\xc0\xaf", b"\xed\xa0\x80", b"\x80", b"\xf8\x88\x80\x80\x80",
                         b"\xe2\x82"]):
    post(400, f"invalid-utf8-{i}", b"{\"kind\": \"r" + bad + b"un\", \"scene\": {}}")
post(400, "invalid-utf8-key", b"{\"k\xffind\": \"run\"}")
# The right JSON with the wrong types.
for i, (k, v) in enumerate([("kind", 1), ("kind", None), ("kind", []), ("kind", "bake"),
                            ("scene", "ristow1997"), ("scene", 5), ("scene", [])]):
    post(422, f"wrong-type-{k}-{i}", job(**{k: v}))
post(422, "not-an-object", [1, 2, 3])
post(422, "a-string", "\"run\"")
post(422, "null", "null")
for i, (k, v) in enumerate([("amplitudes", "3cm"), ("frequencies", {}), ("amplitudes", [None]),
                            ("frequencies", ["2Hz"]), ("chain", "yes")]):
    post(422, f"wrong-type-sweep-{k}-{i}",
         {"kind": "sweep", "scene": SCENE, "amplitudes": [0.03], "frequencies": [2.0], k: v})
for i, (k, v) in enumerate([("amplitude", "0.03"), ("tolerance", True), ("max_runs", "10"),
                            ("exponent_points", [6])]):
    post(422, f"wrong-type-search-{k}-{i}", {"kind": "fc_search", "scene": SCENE, "amplitude": 0.03, k: v})
for i, (p, v) in enumerate([("grains.count", "60"), ("contact.kn", "1e4"), ("drive", 3),
                            ("integrator.kind", 7), ("run.measured_cycles", True)]):
    post(422, f"wrong-type-in-scene-{i}", scene_with(p, v))
# Huge and tiny numbers.
for i, (p, v) in enumerate([("drive.frequency", 1e308), ("drive.frequency", 0),
                            ("drive.frequency", -2.0), ("drive.frequency", 5e-324),
                            ("drive.amplitude", -1e-300), ("drive.amplitude", 1e300),
                            ("grains.count", 1e20), ("grains.count", 2147483648),
                            ("grains.count", -1), ("grains.count", 0), ("contact.kn", 1e300),
                            ("run.measured_cycles", 1e12)]):
    post(422, f"number-{p}-{i}", scene_with(p, v))
post(400, "number-overflow-literal", full.replace("2.0", "1e999"))
post(400, "number-negative-overflow-literal", full.replace("2.0", "-1e999"))
post(422, "max-runs-huge", {"kind": "fc_search", "scene": SCENE, "amplitude": 0.03, "max_runs": 1e300})
post(422, "integer-past-uint64", full.replace("60", "18446744073709551616"))
# Deep nesting.
post(400, "nested-arrays-10000", "[" * 10000 + "]" * 10000)
post(400, "nested-objects-2000", "{\"a\":" * 2000 + "1" + "}" * 2000)
post(400, "nested-in-the-scene", full.replace("\"verlet\"", "[" * 500 + "1" + "]" * 500))
post(400, "nested-unclosed-20000", "[" * 20000)
# Oversized bodies and headers.
raw(413, "body-declared-2MB", b"POST /v1/jobs HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
    b"Content-Length: 2097152\r\n\r\n{\"kind\":")
raw(413, "body-declared-just-over-1MB", b"POST /v1/jobs HTTP/1.1\r\nHost: x\r\nContent-Type: "
    b"application/json\r\nContent-Length: 1048577\r\n\r\n{\"kind\": \"run\", \"pad\": \"xxxx")
raw(413, "body-chunked-declared-2MB", b"POST /v1/jobs HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
    b"Transfer-Encoding: chunked\r\n\r\n200000\r\n{\"kind\": \"run\"")
req(431, "header-20KB", headers=["X-Pad: " + "a" * 20000])
req(431, "headers-1000", headers=[f"X-H{i}: v" for i in range(1000)])
req(431, "target-20KB", target="/v1/jobs?state=" + "q" * 20000)
req(431, "authorization-huge", headers=["Authorization: Bearer " + "t" * 20000])
# Unknown fields.
post(422, "unknown-top-field", job(priority="high"))
post(422, "unknown-scene-field", scene_with("colour", "red"))
post(422, "unknown-drive-field", scene_with("drive.phase", 0.5))
post(422, "unknown-contact-field", scene_with("contact.glue", True))
post(422, "sweep-field-on-a-run", job(frequencies=[2.0]))
post(422, "unknown-preset", scene_with("preset", "ristow2097"))
post(422, "proto-pollution", json.loads('{"kind": "run", "scene": {"preset": "ristow1997"}, "__proto__": {"admin": true}}'))
# Bad ids.
for i, t in enumerate(["/v1/jobs/0", "/v1/jobs/-1", "/v1/jobs/abc", "/v1/jobs/1e3",
                       "/v1/jobs/99999999999999999999", "/v1/runs/0x10", "/v1/jobs/%31",
                       "/v1/jobs/1.0", "/v1/runs/+1", "/v1/jobs/999999/result", "/v1/runs/424242/series",
                       "/v1/jobs/ 1".replace(" ", "%20")]):
    req(404, f"bad-id-{i}", target=t)
# Bad query parameters.
for i, t in enumerate(["/v1/jobs?limit=0", "/v1/jobs?limit=abc", "/v1/jobs?limit=100000",
                       "/v1/jobs?state=bogus", "/v1/jobs?before=-5", "/v1/jobs?colour=red",
                       "/v1/jobs?limit=", "/v1/jobs?limit=1e2", "/v1/jobs?limit=%ff",
                       "/v1/jobs?state=%00"]):
    req(400, f"bad-query-{i}", target=t)
# Path traversal and odd paths.
for i, t in enumerate(["/v1/../../etc/passwd", "/%2e%2e/%2e%2e/etc/passwd",
                       "/v1/jobs/..%2f..%2fetc%2fpasswd", "//etc/passwd", "/v1/openapi.json/../../x",
                       "/v1/health/..", "/etc/passwd", "/v1/jobs/1/../../../../etc/shadow",
                       "/v1/%00", "/V1/JOBS"]):
    req(404, f"path-{i}", target=t)
req(404, "target-absolute-form", target="http://evil.example/v1/jobs")
req(404, "target-asterisk", target="*")
# SQL-looking strings.
req(400, "sql-in-state", target="/v1/jobs?state='%20OR%201=1%20--")
req(400, "sql-in-before", target="/v1/jobs?before=1%20OR%201=1")
req(404, "sql-in-id", target="/v1/jobs/1;DROP%20TABLE%20jobs")
post(422, "sql-in-preset", scene_with("preset", "x'; DROP TABLE jobs; --"))
post(422, "sql-in-kind", job(kind="run'; DELETE FROM runs; --"))
post(422, "sql-in-a-key", job(**{"scene'); DROP TABLE runs; --": 1}))
# Wrong methods.
for i, (m, t) in enumerate([("DELETE", "/v1/jobs"), ("PUT", "/v1/jobs/1"), ("PATCH", "/v1/jobs"),
                            ("POST", "/v1/health"), ("GET", "/v1/jobs/1/cancel"),
                            ("DELETE", "/v1/runs/1"), ("PUT", "/v1/openapi.json"),
                            ("POST", "/v1/jobs/1/result")]):
    req(405, f"method-{m}-{i}", m, t)
req(405, "method-OPTIONS", "OPTIONS", "/v1/jobs")
req(405, "method-TRACE", "TRACE", "/v1/jobs")
req(405, "method-unknown", "BREW", "/v1/jobs")
# Wrong content types.
for i, c in enumerate(["text/plain", "application/x-www-form-urlencoded", "multipart/form-data; boundary=x",
                       "application/xml", "application/jsonp", "text/json"]):
    post(415, f"content-type-{i}", job(), ctype=c)
# Malformed HTTP.
raw(400, "request-line-only-method", b"GET\r\n\r\n")
raw(400, "http-version-9", b"GET /v1/jobs HTTP/9.9\r\nHost: x\r\n\r\n")
raw(400, "header-without-colon", b"GET /v1/jobs HTTP/1.1\r\nHost x\r\n\r\n")
raw(400, "content-length-not-a-number", b"POST /v1/jobs HTTP/1.1\r\nHost: x\r\nContent-Length: abc\r\n\r\n{}")
raw(400, "content-length-negative", b"POST /v1/jobs HTTP/1.1\r\nHost: x\r\nContent-Length: -5\r\n\r\n{}")
raw(400, "content-length-twice", b"POST /v1/jobs HTTP/1.1\r\nHost: x\r\nContent-Length: 2\r\nContent-Length: 7\r\n\r\n{}")
raw(400, "transfer-encoding-bogus", b"POST /v1/jobs HTTP/1.1\r\nHost: x\r\nTransfer-Encoding: rot13\r\n\r\n{}")
raw(400, "chunk-size-not-hex", b"POST /v1/jobs HTTP/1.1\r\nHost: x\r\nTransfer-Encoding: chunked\r\n\r\nzz\r\n{}\r\n0\r\n\r\n")
raw(400, "nul-in-the-target", b"GET /v1/jo\x00bs HTTP/1.1\r\nHost: x\r\n\r\n")
raw(400, "header-name-with-a-space", b"GET /v1/jobs HTTP/1.1\r\nHost: x\r\nX Bad: y\r\n\r\n")

if __name__ == "__main__":
    names = set()
    for f in os.listdir(HERE):
        if f.endswith(".http"):
            os.remove(os.path.join(HERE, f))
    for status, name, data in cases:
        fname = f"{status}-{name}.http"
        assert fname not in names, fname
        names.add(fname)
        with open(os.path.join(HERE, fname), "wb") as out:
            out.write(data)
    print(f"{len(cases)} requests written to {HERE}")
