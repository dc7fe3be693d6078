"""One HTTP/1.1 response read straight off a socket: for the tests that send what
http.client would not (raw bytes, slow bytes, too many connections)."""


def read_response(s):
    """status, headers (lower-case names), body of the next response; (None, {}, data) when
    the peer closes before the end of the headers."""
    data = b""
    while b"\r\n\r\n" not in data:
        chunk = s.recv(4096)
        if not chunk:
            return None, {}, data
        data += chunk
    head, body = data.split(b"\r\n\r\n", 1)
    lines = head.decode(errors="replace").split("\r\n")
    headers = {k.strip().lower(): v.strip() for k, v in (h.split(":", 1) for h in lines[1:])}
    while len(body) < int(headers.get("content-length", 0)):
        chunk = s.recv(4096)
        if not chunk:
            break
        body += chunk
    return int(lines[0].split()[1]), headers, body
