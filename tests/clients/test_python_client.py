"""The Python client (clients/python/liqsph_client.py) against a stub server made with
http.server, which answers as liqsphd does (server/routes_*.cpp on the service branch):
statusInfo and 201 + Location on submit, problem+json errors, Retry-After on polling, SSE
with ids and retry, downloads with ETag and byte ranges. The stub cuts a stream and a
download short on purpose to check that the client resumes. Run by ctest
(python_client_test) with PYTHONPATH=clients/python."""

import http.server
import json
import os
import re
import shutil
import sys
import tempfile
import threading
import unittest

from liqsph_client import Client, LiqsphError, SseParser, repoint_xdmf

FILE_V1 = bytes((i * 7) % 251 for i in range(300000))
FILE_V2 = b"second version " * 1000


STUDY_TABLE = {"members": [{"member": 0, "axis_values": {"spacing": 5e-05}, "outcome": "completed", "particles": 200,
                              "wall_seconds": 0.3, "quantities": {"linf_error": 0.0035}, "errors": {"linf_error": 0.0035}}],
               "analysis": [{"quantity": "linf_error", "observed_order": 2.0}], "pareto": {"linf_error": [0]}}
STUDY_RUNNING = {"studyID": "s1", "status": "running", "members": [{"member": 0, "jobID": "j1"}],
                 "table": {"members": [], "analysis": [], "pareto": {}}}
STUDY_DONE = {"studyID": "s1", "status": "successful", "members": [{"member": 0, "jobID": "j1"}], "table": STUDY_TABLE}


class Stub(http.server.BaseHTTPRequestHandler):
    # HTTP/1.0: a body without Content-Length runs to the close, as an SSE stream does here.
    protocol_version = "HTTP/1.0"
    state = None  # set per test

    def log_message(self, *args):
        pass

    def _send(self, code, body, ctype="application/json", headers=()):
        data = body if isinstance(body, bytes) else json.dumps(body).encode()
        self.send_response(code)
        self.send_header("Content-Type", ctype)
        self.send_header("Content-Length", str(len(data)))
        for k, v in headers:
            self.send_header(k, v)
        self.end_headers()
        self.wfile.write(data)

    def _problem(self, code, title, detail="", **extra):
        self._send(code, dict(type="about:blank", title=title, status=code, detail=detail, **extra),
                   "application/problem+json")

    # Request headers are recorded with lower-case names (urllib sends "Last-event-id").
    def do_POST(self):
        s = self.state
        s["requests"].append(("POST", self.path, {k.lower(): v for k, v in self.headers.items()}))
        body = self.rfile.read(int(self.headers.get("Content-Length", 0)))
        if self.path == "/studies":
            study = json.loads(body)
            s["study"] = study
            if "axes" not in study:
                return self._problem(422, "The study or one of its members is invalid", "1 problem found",
                                     violations=[{"pointer": "", "rule": "required", "message": "missing 'axes'"}])
            return self._send(201, STUDY_DONE if s.get("study_done") else STUDY_RUNNING,
                              headers=[("Location", "/studies/s1")])
        if self.path == "/estimate":
            case = json.loads(body)
            if not isinstance(case.get("name"), str):
                return self._problem(422, "The case does not satisfy the case schema", "1 problem found",
                                     violations=[{"pointer": "/name", "rule": "type", "message": "must be a string"}])
            return self._send(200, {"case": case["name"], "particles": {"fluid": 800, "wall": 160}, "steps": 10000,
                                    "wall_seconds": {"predicted": 4.0, "low": 3.2, "high": 5.0, "basis": "same pipeline",
                                                     "calibrating_runs": 3}})
        if self.path == "/jobs/j1/cancel":
            return self._send(202, {"jobID": "j1", "status": "running", "progress": 40},
                              headers=[("Location", "/jobs/j1")])
        if self.headers.get("Authorization") != "Bearer tok":
            return self._problem(401, "Unauthorized")
        case = json.loads(body)
        if not isinstance(case.get("name"), str):
            return self._problem(422, "The case does not satisfy the case schema", "1 problem found",
                                 violations=[{"pointer": "/name", "rule": "type", "message": "must be a string"}])
        s["submitted"] = case
        self._send(201, {"jobID": "j1", "status": "accepted", "progress": 0, "links": []},
                   headers=[("Location", "/jobs/j1")])

    def do_GET(self):
        s = self.state
        s["requests"].append(("GET", self.path, {k.lower(): v for k, v in self.headers.items()}))
        if self.path == "/jobs/j1":
            status = s["statuses"].pop(0) if len(s["statuses"]) > 1 else s["statuses"][0]
            if status == "gone":
                return self._problem(410, "Job dismissed", "job 'j1' was dismissed")
            return self._send(200, {"jobID": "j1", "status": status, "progress": 100 if status == "successful" else 40},
                              headers=[("Retry-After", "0")])
        if self.path == "/studies/s2":  # dismissed by someone else
            return self._problem(410, "Study dismissed", "study 's2' was dismissed")
        if self.path == "/studies/s1":
            s["study_polls"] = s.get("study_polls", 0) + 1
            return self._send(200, STUDY_DONE if s["study_polls"] >= 2 else STUDY_RUNNING)
        if self.path == "/jobs/j1/events":
            s["streams"] += 1
            self.send_response(200)
            self.send_header("Content-Type", "text/event-stream")
            self.end_headers()
            if s["streams"] == 1:  # two events and half of a third, then the line drops
                self.wfile.write(b"retry: 10\n\nid: 1\nevent: progress\ndata: {\"time\": 0.1}\n\n"
                                 b": heartbeat\n\nid: 2\nevent: snapshot\r\ndata: {\"index\": 0}\r\n\r\nid: 3\nevent: pro")
            elif self.headers.get("Last-Event-ID") == "2":
                self.wfile.write(b"id: 3\nevent: end\ndata: {\"status\": \"successful\"}\n\n")
            else:
                self.wfile.write(b"id: 99\nevent: end\ndata: {\"status\": \"wrong Last-Event-ID\"}\n\n")
            return
        if self.path == "/studies/s1/events":
            s["study_streams"] = s.get("study_streams", 0) + 1
            self.send_response(200)
            self.send_header("Content-Type", "text/event-stream")
            self.end_headers()
            if s["study_streams"] == 1:  # the first member, then the line drops
                self.wfile.write(b"retry: 10\n\nevent: status\ndata: {\"member\": 1, \"status\": \"running\"}\n\n"
                                 b"id: 1\nevent: member\ndata: {\"member\": 0, \"row\": {\"wall_seconds\": 0.3}}\n\n")
            elif self.headers.get("Last-Event-ID") == "1":
                self.wfile.write(b"id: 2\nevent: member\ndata: {\"member\": 1, \"row\": {}}\n\n"
                                 b"id: 3\nevent: end\ndata: {\"status\": \"successful\", \"analysis\": []}\n\n")
            else:
                self.wfile.write(b"id: 99\nevent: end\ndata: {\"status\": \"wrong Last-Event-ID\"}\n\n")
            return
        if self.path == "/studies/s1/plots/error-vs-wall.svg":
            return self._send(200, b"<svg xmlns=\"http://www.w3.org/2000/svg\"></svg>\n", "image/svg+xml")
        if self.path == "/jobs/j1/results/results.h5":
            return self._download()
        return self._problem(404, "No such job", "no job with id '%s'" % self.path.split("/")[2])

    def _download(self):
        s = self.state
        body, etag = s["file"]
        rng, if_range = self.headers.get("Range"), self.headers.get("If-Range")
        if rng and (if_range is None or if_range == etag):
            first = int(rng[len("bytes="):].rstrip("-"))
            if first >= len(body):
                self.send_response(416)
                self.send_header("Content-Range", "bytes */%d" % len(body))
                self.send_header("Content-Length", "0")
                self.end_headers()
                return
            self.send_response(206)
            self.send_header("Content-Range", "bytes %d-%d/%d" % (first, len(body) - 1, len(body)))
            self.send_header("Content-Length", str(len(body) - first))
            self.send_header("ETag", etag)
            self.end_headers()
            self.wfile.write(body[first:])
            return
        self.send_response(200)
        self.send_header("Content-Length", str(len(body)))
        self.send_header("ETag", etag)
        self.end_headers()
        if s["cut_first_download"]:
            s["cut_first_download"] = False
            self.wfile.write(body[: len(body) // 3])  # and close: the client sees IncompleteRead
            return
        self.wfile.write(body)


class ClientTest(unittest.TestCase):
    def setUp(self):
        Stub.state = {"requests": [], "statuses": ["accepted", "running", "running", "successful"], "streams": 0,
                      "file": (FILE_V1, '"v1"'), "cut_first_download": True}
        self.server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), Stub)
        self.thread = threading.Thread(target=self.server.serve_forever, daemon=True)
        self.thread.start()
        self.client = Client("http://127.0.0.1:%d" % self.server.server_address[1], token="tok", timeout=10)
        self.dir = tempfile.mkdtemp(prefix="liqsph-pyclient-")

    def tearDown(self):
        self.server.shutdown()
        self.server.server_close()
        shutil.rmtree(self.dir, ignore_errors=True)

    def test_submit_sends_case_token_and_key_and_returns_the_job(self):
        info = self.client.submit({"name": "tiny", "dimension": 2}, idempotency_key="k-1")
        self.assertEqual(info["jobID"], "j1")
        self.assertEqual(Stub.state["submitted"], {"name": "tiny", "dimension": 2})
        method, path, headers = Stub.state["requests"][0]
        self.assertEqual((method, path), ("POST", "/jobs"))
        self.assertEqual(headers["idempotency-key"], "k-1")
        self.assertEqual(headers["authorization"], "Bearer tok")
        self.assertEqual(headers["content-type"], "application/json")

    def test_errors_carry_status_and_problem(self):
        with self.assertRaises(LiqsphError) as e:
            self.client.submit('{"name": 1}')
        self.assertEqual(e.exception.status, 422)
        self.assertEqual(e.exception.problem["violations"][0]["pointer"], "/name")
        self.assertIn("/name: [type] must be a string", str(e.exception))
        with self.assertRaises(LiqsphError) as e:
            self.client.status("missing")
        self.assertEqual(e.exception.status, 404)
        self.assertIn("No such job", str(e.exception))
        with self.assertRaises(LiqsphError) as e:
            Client("http://127.0.0.1:1", timeout=2).status("j1")
        self.assertIsNone(e.exception.status)

    def test_wait_polls_until_terminal(self):
        seen = []
        info = self.client.wait("j1", timeout=10, on_status=lambda i: seen.append(i["status"]))
        self.assertEqual(info["status"], "successful")
        self.assertEqual(seen, ["accepted", "running", "running", "successful"])

    def test_cancel_posts_and_wait_ends_on_a_dismissed_job(self):
        info = self.client.cancel("j1")
        self.assertEqual(info["status"], "running")
        self.assertEqual(self.state_requests()[-1][:2], ("POST", "/jobs/j1/cancel"))
        Stub.state["statuses"] = ["running", "gone"]  # dismissed by someone else meanwhile
        self.assertEqual(self.client.wait("j1", timeout=10)["status"], "dismissed")

    def state_requests(self):
        return Stub.state["requests"]

    def test_events_resume_with_last_event_id(self):
        events = list(self.client.events("j1"))
        self.assertEqual([(e.id, e.event) for e in events], [("1", "progress"), ("2", "snapshot"), ("3", "end")])
        self.assertEqual(events[0].data, {"time": 0.1})
        self.assertEqual(events[2].data["status"], "successful")
        self.assertEqual(Stub.state["streams"], 2)
        second = [r for r in Stub.state["requests"] if r[1] == "/jobs/j1/events"][1]
        self.assertEqual(second[2]["last-event-id"], "2")

    def test_download_resumes_a_cut_transfer_with_range(self):
        dest = os.path.join(self.dir, "results.h5")
        self.assertEqual(self.client.download("j1", "results.h5", dest), dest)
        with open(dest, "rb") as f:
            self.assertEqual(f.read(), FILE_V1)
        gets = [r for r in Stub.state["requests"] if r[1].endswith("results.h5")]
        self.assertEqual(len(gets), 2)
        self.assertNotIn("range", gets[0][2])
        self.assertEqual(gets[1][2]["range"], "bytes=%d-" % (len(FILE_V1) // 3))
        self.assertEqual(gets[1][2]["if-range"], '"v1"')
        self.assertFalse(os.path.exists(dest + ".part"))
        self.assertFalse(os.path.exists(dest + ".part.etag"))

    def test_download_makes_the_folder_it_writes_to(self):
        # The README's example writes to out/results.h5 in a fresh clone, where out/ is absent.
        dest = os.path.join(self.dir, "out", "job", "results.h5")
        Stub.state["cut_first_download"] = False
        self.assertEqual(self.client.download("j1", "results.h5", dest), dest)
        with open(dest, "rb") as f:
            self.assertEqual(f.read(), FILE_V1)

    def test_download_of_a_changed_file_starts_over_and_a_complete_part_is_kept(self):
        dest = os.path.join(self.dir, "r.h5")
        with open(dest + ".part", "wb") as f:
            f.write(FILE_V1[:1000])
        with open(dest + ".part.etag", "w") as f:
            f.write('"v1"')
        Stub.state["file"] = (FILE_V2, '"v2"')  # If-Range "v1" no longer matches: 200, whole
        Stub.state["cut_first_download"] = False
        self.client.download("j1", "results.h5", dest)
        with open(dest, "rb") as f:
            self.assertEqual(f.read(), FILE_V2)
        with open(dest + ".part", "wb") as f:  # every byte already there: 416, kept as is
            f.write(FILE_V2)
        with open(dest + ".part.etag", "w") as f:
            f.write('"v2"')
        os.remove(dest)
        self.client.download("j1", "results.h5", dest)
        with open(dest, "rb") as f:
            self.assertEqual(f.read(), FILE_V2)


class StudyClientTest(unittest.TestCase):
    setUp = ClientTest.setUp
    tearDown = ClientTest.tearDown

    def test_submit_study_waits_and_flattens_the_table(self):
        s = self.client.submit_study({"base": "poiseuille", "axes": [{"refine": {"levels": 2}}]})
        self.assertEqual(s["studyID"], "s1")
        self.assertEqual(Stub.state["study"]["base"], "poiseuille")
        done = self.client.wait_study("s1", timeout=10, poll=0.01)
        self.assertEqual(done["status"], "successful")
        rows = self.client.table("s1")
        self.assertEqual(rows, [{"member": 0, "spacing": 5e-05, "outcome": "completed", "particles": 200,
                                 "wall_seconds": 0.3, "linf_error": 0.0035, "linf_error_error": 0.0035}])

    def test_wait_study_ends_on_a_dismissed_study(self):
        done = self.client.wait_study("s2", timeout=10, poll=0.01)
        self.assertEqual(done["status"], "dismissed")
        self.assertIn("dismissed", done["message"])

    def test_study_events_resume_with_last_event_id(self):
        events = list(self.client.study_events("s1"))
        self.assertEqual([(e.id, e.event) for e in events],
                         [("", "status"), ("1", "member"), ("2", "member"), ("3", "end")])
        self.assertEqual(events[1].data["row"]["wall_seconds"], 0.3)
        self.assertEqual(events[-1].data["status"], "successful")
        second = [r for r in Stub.state["requests"] if r[1] == "/studies/s1/events"][1]
        self.assertEqual(second[2]["last-event-id"], "1")

    def test_a_plot_is_saved_where_asked_making_its_folder(self):
        dest = os.path.join(self.dir, "plots", "error-vs-wall.svg")
        self.assertEqual(self.client.plot("s1", "error-vs-wall", dest), dest)
        with open(dest, "rb") as f:
            self.assertTrue(f.read().startswith(b"<svg"))

    def test_estimate_returns_the_price_and_a_bad_case_its_violations(self):
        e = self.client.estimate({"name": "poiseuille"})
        self.assertEqual(e["particles"]["fluid"], 800)
        self.assertEqual(e["wall_seconds"]["basis"], "same pipeline")
        with self.assertRaises(LiqsphError) as cm:
            self.client.estimate({"name": 3})
        self.assertEqual(cm.exception.status, 422)

    def test_a_bad_study_raises_with_its_violations(self):
        with self.assertRaises(LiqsphError) as cm:
            self.client.submit_study({"base": "poiseuille"})
        self.assertEqual(cm.exception.status, 422)
        self.assertEqual(cm.exception.problem["violations"][0]["rule"], "required")


class SseParserTest(unittest.TestCase):
    def test_any_chunking_and_line_ends(self):
        stream = "id: 7\r\nevent: probe\r\ndata: a\r\ndata: b\r\n\r\nid: 8\rdata:c\r\r: hb\n\n"
        for cut in range(len(stream) + 1):
            p = SseParser()
            events = p.feed(stream[:cut]) + p.feed(stream[cut:])
            self.assertEqual([(e.id, e.event, e.data) for e in events], [("7", "probe", "a\nb"), ("8", "message", "c")])

    def test_retry_bom_and_bad_fields(self):
        p = SseParser()
        events = p.feed("\ufeffretry: 1500\nretry: soon\nweird: x\ndata: 1\n\n")
        self.assertEqual(p.retry_ms, 1500)
        self.assertEqual(events[0].data, 1)  # JSON is parsed


@unittest.skipUnless(all(__import__("importlib").util.find_spec(m) for m in ("h5py", "matplotlib", "numpy")),
                     "h5py/matplotlib not installed")
class InstallDepsTest(unittest.TestCase):
    # Every module the examples import comes from a Debian package that
    # deploy/install-deps.sh installs (plot_probe.py needed matplotlib, which it did not).
    DEBIAN = {"h5py": "python3-h5py", "numpy": "python3-numpy", "matplotlib": "python3-matplotlib"}

    def test_the_examples_imports_are_installed_by_install_deps(self):
        root = os.path.join(os.path.dirname(__file__), "..", "..")
        with open(os.path.join(root, "deploy", "install-deps.sh")) as f:
            packages = set(f.read().split())
        examples = os.path.join(root, "clients", "python", "examples")
        for name in sorted(os.listdir(examples)):
            if not name.endswith(".py"):
                continue
            with open(os.path.join(examples, name)) as f:
                imported = set(re.findall(r"^\s*(?:import|from)\s+(\w+)", f.read(), re.M))
            for module in imported & set(self.DEBIAN):
                self.assertIn(self.DEBIAN[module], packages, "%s imports %s" % (name, module))
            third_party = imported - set(self.DEBIAN) - set(sys.stdlib_module_names) - {"liqsph_client"}
            self.assertEqual(third_party, set(), "%s imports modules install-deps.sh does not know" % name)


class RepointXdmfTest(unittest.TestCase):
    # The daemon's sidecar names results.h5 by file name; ParaView's Xdmf3 reader, given the
    # bare name "results.xdmf", would look for "results.xdmfresults.h5". A downloaded copy
    # names its neighbour by absolute path instead, whatever the client's cwd.
    def test_a_downloaded_sidecar_names_its_neighbour_by_absolute_path(self):
        d = tempfile.mkdtemp(prefix="liqsph-xdmf-")
        try:
            x = os.path.join(d, "results.xdmf")
            with open(x, "w") as f:
                f.write('<DataItem Dimensions="3" Format="XML">0 1 3</DataItem>\n'
                        '<DataItem Dimensions="4" Format="HDF">results.h5:/connectivity</DataItem>\n'
                        '<DataItem Dimensions="4 3" Format="HDF">results.h5:/snapshots/000001/position</DataItem>\n')
            repoint_xdmf(os.path.relpath(x))
            with open(x) as f:
                text = f.read()
            h5 = os.path.join(os.path.realpath(d), "results.h5")
            self.assertIn('Format="HDF">%s:/connectivity<' % h5, text.replace(d, os.path.realpath(d)))
            self.assertEqual(text.count(":/snapshots/000001/position<"), 1)
            self.assertIn(">0 1 3<", text)  # XML items untouched
            self.assertFalse(os.path.exists(x + ".tmp"))
        finally:
            shutil.rmtree(d, ignore_errors=True)


class PlotProbeExampleTest(unittest.TestCase):
    def test_redraws_a_probe_history_as_png(self):
        import h5py
        import numpy as np

        sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "clients", "python", "examples"))
        import plot_probe

        d = tempfile.mkdtemp(prefix="liqsph-plot-")
        try:
            h5 = os.path.join(d, "results.h5")
            with h5py.File(h5, "w") as f:  # the layout of core/io/LAYOUT.md
                f.attrs["case_name"] = "tiny"
                g = f.create_group("probes/toe")
                g.attrs["kind"] = "particle"
                g["time"] = np.linspace(0, 1, 11)
                g["velocity"] = np.stack([np.linspace(0, 1, 11), np.zeros(11)], axis=1)
                g["velocity"].attrs["unit"] = "m/s"
                line = f.create_group("probes/profile")
                line.attrs["kind"] = "line"
                line["coordinates"] = np.array([[0, y, 0] for y in np.linspace(0, 1, 5)])
                line["time"] = np.array([0.0, 0.5])
                line["density"] = np.ones((2, 5))
            png = os.path.join(d, "toe.png")
            self.assertEqual(plot_probe.plot(h5, "toe", None, png), 11)
            with open(png, "rb") as f:
                self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")
            self.assertEqual(plot_probe.plot(h5, "profile", "density", os.path.join(d, "p.png")), 2)
            with self.assertRaises(SystemExit) as e:
                plot_probe.plot(h5, "nope", None, png)
            self.assertIn("probes: profile, toe", str(e.exception))
        finally:
            shutil.rmtree(d, ignore_errors=True)


if __name__ == "__main__":
    unittest.main()
