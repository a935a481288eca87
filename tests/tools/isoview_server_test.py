#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""isoview as a server, over loopback only: the token (403 without it), 200+ malformed requests
(each answered 4xx, never a crash, and the server still serving after them), bit-for-bit images
against isorender run on the copied command line, two clients at once, a newer request
superseding an older one (answered 204, no content), and a clean stop on SIGTERM and SIGINT.

Usage: isoview_server_test.py ISOVIEW ISORENDER TABLES_DIR (ctest passes them).
"""
import http.client
import os
import random
import shlex
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time
import urllib.parse

ISOVIEW, ISORENDER, TABLES = (os.path.abspath(a) for a in sys.argv[1:4])
FAILURES = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        FAILURES.append(what)


class Server:
    def __init__(self, *args):
        self.proc = subprocess.Popen([ISOVIEW, *args, "--port", "0", "--no-browser", "--tables", TABLES],
                                     stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        self.url = self.proc.stdout.readline().strip()
        parts = urllib.parse.urlsplit(self.url)
        assert parts.hostname == "127.0.0.1", self.url
        self.port = parts.port
        self.token = urllib.parse.parse_qs(parts.query)["token"][0]
        for _ in range(600):
            status, body, _ = self.get("/info")
            if status == 200 and b'"ready":true' in body:
                return
            time.sleep(0.1)
        raise RuntimeError("isoview did not get ready: " + body.decode())

    def get(self, path, params=None, token=True, headers=None):
        query = [("token", self.token)] if token else []
        query += list(params or [])
        target = path + ("?" + urllib.parse.urlencode(query) if query else "")
        conn = http.client.HTTPConnection("127.0.0.1", self.port, timeout=60)
        conn.request("GET", target, headers=headers or {})
        r = conn.getresponse()
        body = r.read()
        conn.close()
        return r.status, body, dict(r.getheaders())

    def raw(self, data, timeout=10):
        """Sends bytes as they are; returns the status line (or '' when the server closed)."""
        with socket.create_connection(("127.0.0.1", self.port), timeout=timeout) as s:
            s.sendall(data)
            try:
                s.shutdown(socket.SHUT_WR)
            except OSError:
                pass
            out = b""
            try:
                while len(out) < 65536:
                    chunk = s.recv(4096)
                    if not chunk:
                        break
                    out += chunk
            except (socket.timeout, ConnectionResetError):
                pass
        return out.split(b"\r\n", 1)[0].decode("latin-1")

    def alive(self):
        return self.proc.poll() is None and self.get("/info")[0] == 200

    def stop(self, sig=signal.SIGTERM):
        self.proc.send_signal(sig)
        try:
            rc = self.proc.wait(timeout=20)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            rc = "hung"
        return rc, self.proc.stderr.read()


def frame(server, seq, client="t1", **params):
    p = [("client", client), ("seq", str(seq))] + [(k, v) for k, v in params.items()]
    return server.get("/frame", p)


def isorender_bytes(command, workdir):
    """Runs the copied command (isorender ... -o isoview.png) in workdir; returns the PNG's bytes."""
    words = shlex.split(command)
    assert words[0] == "isorender" and words[-2:] == ["-o", "isoview.png"], command
    subprocess.run([ISORENDER, *words[1:], "--quiet"], cwd=workdir, check=True)
    with open(os.path.join(workdir, "isoview.png"), "rb") as f:
        return f.read()


def test_token(server):
    status, body, _ = server.get("/info", token=False)
    check(status == 403, "no token: 403 (%d)" % status)
    status, _, _ = server.get("/", [("token", "0" * 64)], token=False)
    check(status == 403, "wrong token: 403 (%d)" % status)
    status, _, _ = server.get("/frame", [("token", server.token[:-1])], token=False)
    check(status == 403, "truncated token: 403 (%d)" % status)
    status, _, _ = server.get("/info", token=False, headers={"X-Isoview-Token": server.token})
    check(status == 200, "token in the X-Isoview-Token header: 200 (%d)" % status)
    status, body, _ = server.get("/")
    check(status == 200 and b"iso-slider" in body and server.token.encode() in body, "the page with the token")
    for path in ("/isoview.js", "/isoview.css", "/histogram"):
        status, _, _ = server.get(path)
        check(status == 200, path + ": 200 (%d)" % status)


def test_same_bytes(server, workdir):
    cases = [dict(iso="80", view="30,20"),
             dict(iso="150.5", view="123.4,-35", scale="0.75", paper="1"),
             dict(iso="80", view="200,10", r="6", method="vector-area", background="0.1,0.2,0.3"),
             dict(iso="190", view="10,60", normals="gradient", color="0.5,0.7,0.9", light="1,0,0", headlight="1"),
             dict(iso="80", view="31,20", moving="1", paper="1", scale="0.5")]
    for seq, params in enumerate(cases, 1):
        status, body, headers = frame(server, seq, **params)
        command = urllib.parse.unquote(headers.get("X-Isoview-Command", ""))
        same = status == 200 and body == isorender_bytes(command, workdir)
        check(same, "frame %s equals `%s` byte for byte" % (params, command))
    # A second view of the same isovalue reads kept surface cells: still isorender's bytes.
    for seq, az in enumerate(("40", "50", "60"), 10):
        status, body, headers = frame(server, seq, client="keep", iso="80", view=az + ",20")
        command = urllib.parse.unquote(headers["X-Isoview-Command"])
        check(status == 200 and body == isorender_bytes(command, workdir), "kept surface cells, view %s" % az)


def scene_cases(dims, iso):
    """Layers, cut-aways and perspective states the page sends, at rest and moving (reduced size),
    placed by the volume's dims (the engine, or the sphere without the shared data)."""
    x, y, z = (n - 1 for n in dims)
    c = "%g,%g,%g" % (x / 2, y / 2, z / 2)
    lo = "%g" % (0.75 * float(iso))
    return [dict(surface=[lo + ",0.3,0.95,0.75,0.6", iso + ",1,0.9,0.86,0.78"], view="40,15"),
            dict(surface=[iso + ",0.5,1,0,0"], view="100,-20", scale="0.6", moving="1"),
            dict(iso=iso, clip="1,0,0,%g" % (x / 2), cap="1", view="30,20"),
            dict(iso=iso, clip="0.5,0.5,0.7071,%g" % (0.6 * (x + y)), view="210,40", composite="over"),
            dict(iso=iso, crop="0:%g,%g:%g,0:%g" % (x / 2, y / 10, 0.8 * y, z / 2), cap="1", view="300,25", scale="0.7", moving="1"),
            dict(iso=iso, eye="%g,%g,%g" % (1.3 * x, -0.35 * y, 3 * z), look_at=c, fov="45"),
            dict(iso=iso, eye="%g,%g,%g" % (0.78 * x, 0.16 * y, 0.86 * z), look_at="%g,%g,%g" % (0.47 * x, 0.5 * y, 0.47 * z),
                 fov="70", size="180x180", moving="1"),
            dict(iso=iso, eye="%g,%g,%g" % (1.3 * x, -0.35 * y, 3 * z), look_at=c, size="200x150", normals="gradient"),
            dict(surface=[lo + ",0.3", lo + ",0.3", iso], view="60,30", scale="0.5")]  # two equal layers are two


def test_scene_bytes(server, workdir):
    """Every scene state's image is the image isorender writes for the copied command."""
    status, body, _ = server.get("/info")
    dims = [int(v) for v in body.decode().split('"dims":[')[1].split("]")[0].replace('"', "").split(",")]
    for seq, params in enumerate(scene_cases(dims, "80" if dims[0] == 256 else "127.5"), 1):
        p = [("client", "scene"), ("seq", str(seq))]
        for k, v in params.items():
            p += [(k, x) for x in (v if isinstance(v, list) else [v])]
        status, body, headers = server.get("/frame", p)
        command = urllib.parse.unquote(headers.get("X-Isoview-Command", ""))
        same = status == 200 and body == isorender_bytes(command, workdir)
        same = same and command.count("--surface") == len(params.get("surface", []))
        check(same, "scene frame %s equals `%s` byte for byte (%d %s)" % (params, command, status, body[:100] if status != 200 else ""))
    # Turning a layered or cut scene while moving (the renderer may keep cells from one view to the next).
    for seq, az in enumerate((10, 20, 30, 40), 20):
        for what, extra in (("layers", [("surface", "60,0.3"), ("surface", "80")]), ("clip", [("iso", "80"), ("clip", "1,0,0,100")])):
            p = [("client", "turn-" + what), ("seq", str(seq)), ("moving", "1"), ("view", "%d,20" % az), ("scale", "0.5")] + extra
            status, body, headers = server.get("/frame", p)
            command = urllib.parse.unquote(headers.get("X-Isoview-Command", ""))
            check(status == 200 and body == isorender_bytes(command, workdir), "turning %s, view %d: `%s`" % (what, az, command))
    status, body, _ = server.get("/info")
    check(status == 200 and b'"refusals":[' in body and b'"feature":"layers"' in body,
          "/info lists the refused pairs: " + body.decode()[body.find(b"refusals"):][:160])
    # A refused pair asked for anyway: a 400 with the renderer's reason, never an error of the server.
    status, body, _ = server.get("/frame", [("client", "scene"), ("seq", "50"), ("surface", "60,0.3"), ("surface", "120"),
                                            ("clip", "1,0,0,100")])
    check(status == 400 and b"--surface" in body, "layers with a clip plane: 400 naming them (%d %r)" % (status, body[:120]))


def test_walk(server, workdir, steps=40):
    """A random walk through states the page reaches, on one server: every image is isorender's."""
    rng = random.Random(7)
    state = dict(iso="80", view="30,20")
    choices = {"iso": ["60", "80", "100.5", "190"], "view": ["%d,%d" % (a, e) for a in (0, 45, 170, 300) for e in (-30, 20, 70)],
               "scale": ["0.5", "0.8", "1", "1.3"], "r": ["4", "8"], "normals": ["table", "gradient", "central"],
               "paper": ["0", "1"], "light": ["1,0,0", "0,1,1,1,0.5,0.5"], "color": ["0.5,0.7,0.9"],
               "background": ["0,0,0", "0.2,0.3,0.4"], "quant": ["cell", "scale"], "moving": ["0", "1"]}
    for step in range(steps):
        key = rng.choice(list(choices) + ["iso", "view", "view"])
        value = rng.choice(choices[key])
        if rng.random() < 0.2 and key in state and key not in ("iso", "view"):
            del state[key]
        else:
            state[key] = value
        status, body, headers = frame(server, 1000 + step, client="walk", **state)
        command = urllib.parse.unquote(headers.get("X-Isoview-Command", ""))
        check(status == 200 and body == isorender_bytes(command, workdir), "walk step %d %s: `%s`" % (step, state, command))


def malformed_requests(server):
    """(description, raw bytes or None, GET path, params) for 200+ requests that must be refused."""
    t = server.token
    cases = []
    bad_values = {
        "iso": ["", "nan", "inf", "-inf", "1e999", "abc", "1,2", "1:5:1", "0x", "--help", "1 2", "%00", "\u00e9",
                "9" * 200, "+-1", "..", "-"],
        "view": ["", "1", "1,2,3", "a,b", "nan,0", "1e999,0", ",", "30;20", "--view"],
        "scale": ["0", "-1", "0.0001", "nan", "1e9", "100", "x", "1,2", ""],
        "r": ["0", "1", "11", "-3", "8.5", "x", "99999999999", ""],
        "method": ["none", "EDGE", "", "edge crossings", "x" * 121],
        "quant": ["round", "", "1"],
        "composite": ["multiply", ""],
        "normals": ["sobel", ""],
        "paper": ["2", "yes", "", "-1"],
        "headlight": ["true", "2"],
        "color": ["1,1", "2,0,0", "-1,0,0", "a,b,c", "0.5,0.5,nan", ""],
        "background": ["1,1,1,1", "1.5,0,0", ""],
        "light": ["0,0,0", "1,2", "1,2,3,4", "a,b,c", ""],
        "seq": ["-1", "x", "1.5", "1e99", ""],
        "client": ["", "a" * 41, "a b", "../x", "a;b"],
        "moving": ["2", "yes"],
        "surface": ["", "80,0", "80,1.5", "80,0.5,1,1", "80,0.5,2,0,0", "nan", "a", "80,0.5,1,0,0,1"],
        "clip": ["", "1,0,0", "0,0,0,5", "1,0,0,nan", "1,0,0,5,6", "x"],
        "crop": ["", "0:10", "0:300,0:10,0:10", "5:1,0:10,0:10", "0:10,0:10", "a:b,0:1,0:1", "-1:5,0:5,0:5"],
        "cap": ["2", "yes", ""],
        "eye": ["", "1,2", "nan,0,0", "1e9,0,0", "a,b,c"],
        "look_at": ["", "1,2", "1e9,0,0"],
        "fov": ["0", "170", "-5", "x", "40"],
        "near": ["0", "-1", "x", "0.5"],
        "size": ["0x0", "10", "5000x5000", "axb"],
    }
    for key, values in bad_values.items():
        for v in values:
            params = [("client", "fuzz"), ("seq", str(len(cases) + 1000))] + [("iso", "80")] * (key != "iso")
            params = [(k, x) for k, x in params if k != key] + [(key, v)]
            cases.append(("%s=%r" % (key, v[:20]), None, "/frame", params))
    for key in ("tables", "table", "threads", "output", "o", "raw-out", "views", "turntable", "stats", "x", ""):
        cases.append(("unknown key %r" % key, None, "/frame", [("client", "f"), ("seq", "5"), ("iso", "80"), (key, "1")]))
    cases.append(("iso twice", None, "/frame", [("client", "f"), ("seq", "6"), ("iso", "80"), ("iso", "81")]))
    cases.append(("17 surfaces", None, "/frame", [("client", "f"), ("seq", "11")] + [("surface", "%d,0.5" % k) for k in range(17)]))
    cases.append(("7 clips", None, "/frame", [("client", "f"), ("seq", "12"), ("iso", "80")] + [("clip", "1,0,0,%d" % k) for k in range(7)]))
    cases.append(("crop twice", None, "/frame", [("client", "f"), ("seq", "13"), ("iso", "80"), ("crop", "0:9,0:9,0:9"), ("crop", "0:9,0:9,0:9")]))
    cases.append(("eye without look_at", None, "/frame", [("client", "f"), ("seq", "14"), ("iso", "80"), ("eye", "1,2,3")]))
    cases.append(("eye with scale", None, "/frame", [("client", "f"), ("seq", "15"), ("iso", "80"), ("eye", "1,2,3"), ("look_at", "0,0,0"), ("scale", "2")]))
    cases.append(("perspective too large", None, "/frame", [("client", "f"), ("seq", "16"), ("iso", "80"), ("eye", "1,2,3"), ("look_at", "0,0,0"), ("size", "4097x4096")]))
    cases.append(("eye far away", None, "/frame", [("client", "f"), ("seq", "17"), ("iso", "80"), ("eye", "1e7,2,3"), ("look_at", "0,0,0")]))
    cases.append(("iso with surface", None, "/frame", [("client", "f"), ("seq", "18"), ("iso", "80"), ("surface", "90")]))
    cases.append(("cap without a cut", None, "/frame", [("client", "f"), ("seq", "19"), ("iso", "80"), ("cap", "1")]))
    cases.append(("9 lights", None, "/frame", [("client", "f"), ("seq", "7")] + [("light", "1,0,%d" % k) for k in range(9)]))
    cases.append(("no client", None, "/frame", [("seq", "1"), ("iso", "80")]))
    cases.append(("no seq", None, "/frame", [("client", "f"), ("iso", "80")]))
    cases.append(("too many params", None, "/frame", [("client", "f"), ("seq", "8")] + [("light", "1,%d,0" % k) for k in range(70)]))
    cases.append(("image too large", None, "/frame", [("client", "f"), ("seq", "9"), ("iso", "80"), ("scale", "40")]))
    cases.append(("long target", None, "/frame", [("client", "f"), ("seq", "10"), ("pad", "x" * 5000)]))
    for path in ("/nope", "/../etc/passwd", "/index.html/x", "/%2e%2e/x", "/frame/", "/info.json", "/a" * 40):
        cases.append(("path " + path[:20], None, path, []))
    raws = [b"GARBAGE\r\n\r\n", b"GET\r\n\r\n", b"GET / HTTP/9.9\r\n\r\n", b"\x00\x01\x02\x03\r\n\r\n",
            b"GET /info?token=%s HTTP/1.1\r\nHost: x\r\nContent-Length: -5\r\n\r\n" % t.encode(),
            b"POST /frame?token=%s HTTP/1.1\r\nHost: x\r\nContent-Length: 100000\r\n\r\n" % t.encode() + b"x" * 100000,
            b"PUT /info?token=%s HTTP/1.1\r\nHost: x\r\nContent-Length: 3\r\n\r\nabc" % t.encode(),
            b"DELETE /info?token=%s HTTP/1.1\r\nHost: x\r\n\r\n" % t.encode(),
            b"GET /info?token=%s HTTP/1.1\r\nHost: x\r\nX-Big: %s\r\n\r\n" % (t.encode(), b"y" * 20000),
            b"GET /" + b"a" * 10000 + b" HTTP/1.1\r\nHost: x\r\n\r\n",
            b"GET /info?token=%s HTTP/1.1\r\n" % t.encode() + b"H: v\r\n" * 200 + b"\r\n",
            b"GET /info?token=%s HTTP/1.1\r\nTransfer-Encoding: chunked\r\n\r\nzz\r\n" % t.encode(),
            b"GET /info?token=%s&token=%s HTTP/1.1\r\nHost: x\r\n\r\n" % (t.encode(), t.encode()),
            b"GET /frame?token=%s&client=%%ff%%fe&seq=1 HTTP/1.1\r\nHost: x\r\n\r\n" % t.encode(),
            b"GET /frame?token=%s&iso=%%zz HTTP/1.1\r\nHost: x\r\n\r\n" % t.encode(),
            b"GET /info HTTP/1.1\r\nHost: x\r\n\r\n", b"\r\n\r\n\r\n", b"GET / HTTP/1.1\r\n"]
    for i, data in enumerate(raws):
        cases.append(("raw request %d" % i, data, None, None))
    rng = random.Random(20261224)
    alphabet = "0123456789.,:-+eE_abcxyz%&=?/ "
    keys = ["iso", "view", "scale", "r", "method", "light", "color", "seq", "client", "paper", "zz"]
    while len(cases) < 260:
        params = [("client", "rnd"), ("seq", str(rng.randrange(1, 10**6)))]
        for _ in range(rng.randrange(1, 6)):
            params.append((rng.choice(keys), "".join(rng.choice(alphabet) for _ in range(rng.randrange(0, 30)))))
        params.append(("light", "0,0,0"))  # makes every random request invalid
        cases.append(("random %d" % len(cases), None, "/frame", params))
    return cases


def test_malformed(server):
    cases = malformed_requests(server)
    refused, accepted = 0, []
    for what, data, path, params in cases:
        if data is not None:
            line = server.raw(data)
            ok = not line.startswith("HTTP/1.1 5")  # refused or answered, never an internal error
        else:
            status, body, _ = server.get(path, params)
            ok = 400 <= status < 500
            line = "%d %s" % (status, body[:80])
        refused += ok
        if not ok:
            accepted.append("%s -> %s" % (what, line))
    check(len(cases) >= 200, "%d malformed requests" % len(cases))
    check(not accepted, "every malformed request refused with 4xx (%d of %d); not: %s" % (refused, len(cases), accepted[:5]))
    check(server.proc.poll() is None, "isoview still running after them")
    status, body, _ = frame(server, 10**9, client="after", iso="80")
    check(status == 200 and body[:8] == b"\x89PNG\r\n\x1a\n", "still serving images after them")
    status, body, _ = frame(server, 1, client="f", iso="80", scale="40")
    check(b"4096" in body, "the size refusal says why: " + body.decode()[:100])
    status, body, _ = frame(server, 2, client="f", iso="nan")
    check(status == 400 and b"--iso" in body, "a bad value names the option: " + body.decode()[:100])


def test_two_clients_and_supersession(server):
    results = {}

    def run(name, client, seq, view):
        results[name] = frame(server, seq, client=client, iso="80", view=view)

    threads = [threading.Thread(target=run, args=("a%d" % k, "tab-a", 100 + k, "%d,20" % (10 * k))) for k in range(6)]
    threads += [threading.Thread(target=run, args=("b", "tab-b", 1, "5,5"))]
    for th in threads:
        th.start()
        time.sleep(0.005)
    for th in threads:
        th.join()
    a = {k: v[0] for k, v in results.items() if k.startswith("a")}
    check(results["b"][0] == 200, "the second tab gets its image while the first one drags")
    check(a["a5"] == 200, "the newest request of a tab is rendered")
    check(list(a.values()).count(204) >= 1, "older requests of a tab are superseded (204): %s" % sorted(a.items()))
    status, body, _ = frame(server, 3, client="tab-b", iso="80")
    status2, body2, _ = frame(server, 2, client="tab-b", iso="80")
    check(status == 200 and status2 == 204, "a request older than the tab's last one is stale (204)")


def test_stops(workdir):
    for sig in (signal.SIGTERM, signal.SIGINT):
        s = Server("builtin:sphere:64", "--threads", "2")
        t0 = time.time()
        rc, err = s.stop(sig)
        check(rc == 0 and "stopped" in err, "%s stops it, exit 0, in %.2f s (%s, %r)" % (sig.name, time.time() - t0, rc, err[-80:]))
    bad = subprocess.run([ISOVIEW, os.path.join(workdir, "missing.nhdr"), "--port", "0", "--no-browser"],
                         capture_output=True, text=True, timeout=60)
    check(bad.returncode == 1 and "missing.nhdr" in bad.stderr, "a missing input: exit 1 naming it (%r)" % bad.stderr[-120:])
    usage = subprocess.run([ISOVIEW, "builtin:sphere:8", "--iso", "1,2"], capture_output=True, text=True, timeout=60)
    check(usage.returncode == 2, "a sweep of isovalues is a usage error: exit 2 (%r)" % usage.stderr[-120:])


def main():
    engine = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..", "shared", "data", "engine", "engine.nhdr")
    source = engine if os.path.exists(engine) else "builtin:sphere:96"
    if source != engine:
        print("note: %s absent, testing on builtin:sphere:96" % engine)
    with tempfile.TemporaryDirectory() as workdir:
        server = Server(source, "--threads", "2")
        try:
            test_token(server)
            test_same_bytes(server, workdir)
            test_walk(server, workdir)
            test_scene_bytes(server, workdir)
            test_malformed(server)
            test_two_clients_and_supersession(server)
            check(server.alive(), "still serving at the end")
        finally:
            rc, err = server.stop()
            check(rc == 0, "SIGTERM at the end: exit 0 (%s)" % rc)
        test_stops(workdir)
    print("%d failure(s)" % len(FAILURES))
    return 1 if FAILURES else 0


if __name__ == "__main__":
    sys.exit(main())
