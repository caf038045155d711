"""A small client for liqsphd, the liqsph simulation service, using only the standard library.

    from liqsph_client import Client
    c = Client()                                   # $LIQSPH_SERVER or http://127.0.0.1:8080
    job = c.submit("cases/dam-break.json")         # statusInfo of the new job
    for ev in c.events(job["jobID"]):              # Server-Sent Events, resumed on disconnect
        print(ev.event, ev.data)
    final = c.wait(job["jobID"])                   # or poll until it ends
    c.download(job["jobID"], "results.h5", "out/results.h5")   # resumes with Range

The API follows OGC API - Processes 1.0 (statusInfo with jobID, status
accepted|running|successful|failed|dismissed, progress, links; 201 + Location: /jobs/{id}).
Routes are those of the daemon (server/router.cpp on the service branch): POST /jobs,
GET /jobs/{id}, DELETE /jobs/{id}, GET /jobs/{id}/events, GET /jobs/{id}/results and
GET /jobs/{id}/results/{results.h5|results.xdmf}. Errors come back as
application/problem+json (RFC 9457) and are raised as LiqsphError.
"""

import http.client
import json
import os
import re
import time
import urllib.error
import urllib.parse
import urllib.request

from liqsph_sse import Event, SseParser  # re-exported: the stream's parser lives there

__all__ = ["Client", "Event", "LiqsphError", "SseParser", "TERMINAL_STATUSES", "DEFAULT_SERVER"]

# server/config.hpp: the daemon listens on 127.0.0.1:8080 unless told otherwise.
DEFAULT_SERVER = "http://127.0.0.1:8080"
TERMINAL_STATUSES = ("successful", "failed", "dismissed")


class LiqsphError(Exception):
    """An error answer of the daemon (`status`, and the problem document as `problem`) or a
    failure to reach it (`status` None)."""

    def __init__(self, message, status=None, problem=None):
        super().__init__(message)
        self.status = status
        self.problem = problem or {}


class Client:
    def __init__(self, server=None, token=None, timeout=30.0):
        self.server = (server or os.environ.get("LIQSPH_SERVER") or DEFAULT_SERVER).rstrip("/")
        if not self.server.startswith(("http://", "https://")):
            raise ValueError("the server URL must start with http:// or https://: %r" % self.server)
        self.token = token if token is not None else os.environ.get("LIQSPH_TOKEN")
        self.timeout = timeout

    # -- plumbing -----------------------------------------------------------------------
    def _url(self, path):
        return self.server + path

    @staticmethod
    def _job(job_id):
        return "/jobs/" + urllib.parse.quote(str(job_id), safe="")

    def _request(self, method, path, body=None, headers=None, timeout=None):
        h = {"Accept": "application/json"}
        if self.token:
            h["Authorization"] = "Bearer " + self.token
        h.update(headers or {})
        req = urllib.request.Request(self._url(path), data=body, headers=h, method=method)
        try:
            return urllib.request.urlopen(req, timeout=timeout or self.timeout)
        except urllib.error.HTTPError as e:
            raise self._error(e) from None
        except (urllib.error.URLError, OSError) as e:
            raise LiqsphError("cannot reach %s: %s" % (self.server, getattr(e, "reason", e))) from None

    @staticmethod
    def _error(e):
        raw = e.read()
        try:
            problem = json.loads(raw.decode("utf-8"))
        except (ValueError, UnicodeDecodeError):
            problem = {}
        if not isinstance(problem, dict):
            problem = {}
        text = "%d %s" % (e.code, problem.get("title") or e.reason)
        if problem.get("detail"):
            text += ": " + str(problem["detail"])
        for v in problem.get("violations") or []:
            if isinstance(v, dict):
                text += "\n  %s: [%s] %s" % (v.get("pointer") or "(root)", v.get("rule", ""), v.get("message", ""))
        err = LiqsphError(text, e.code, problem)
        err.headers = e.headers
        return err

    def _json(self, method, path, body=None, headers=None):
        with self._request(method, path, body, headers) as r:
            return json.loads(r.read().decode("utf-8"))

    # -- the API ------------------------------------------------------------------------
    def submit(self, case, idempotency_key=None):
        """POST /jobs. `case` is a dict, a JSON text or a path to a case file. Returns the new
        job's statusInfo (with a repeat Idempotency-Key: the first job's)."""
        body = _document_body(case)
        headers = {"Content-Type": "application/json"}
        if idempotency_key:
            headers["Idempotency-Key"] = idempotency_key
        with self._request("POST", "/jobs", body, headers) as r:
            info = json.loads(r.read().decode("utf-8"))
            if "jobID" not in info and r.headers.get("Location"):  # 201 + Location: /jobs/{id}
                info["jobID"] = r.headers["Location"].rstrip("/").rsplit("/", 1)[-1]
            return info

    def status(self, job_id):
        """GET /jobs/{id}: the OGC statusInfo."""
        return self._json("GET", self._job(job_id))

    def cancel(self, job_id):
        """POST /jobs/{id}/cancel: stops a queued or running job and keeps what it computed
        (the job ends as failed, "cancelled by the client"; its results stay readable).
        Returns the statusInfo: still running for a running job (it stops within one step:
        wait() for the end), failed for a queued one. A finished job raises 409."""
        return self._json("POST", self._job(job_id) + "/cancel", b"")

    def dismiss(self, job_id):
        """DELETE /jobs/{id} (OGC dismiss): ends the job, stopping it if it runs, and frees its
        results. Afterwards the job and its results answer 410 Gone."""
        return self._json("DELETE", self._job(job_id))

    def results(self, job_id):
        """GET /jobs/{id}/results: the links to what exists now (404 until the run began; marked partial until it ended)."""
        return self._json("GET", self._job(job_id) + "/results")

    def wait(self, job_id, timeout=None, on_status=None, default_poll=1.0):
        """Polls GET /jobs/{id} until the job is successful, failed or dismissed, sleeping as
        the server's Retry-After says. Returns the last statusInfo; raises TimeoutError."""
        deadline = None if timeout is None else time.monotonic() + timeout
        while True:
            try:
                with self._request("GET", self._job(job_id)) as r:
                    info = json.loads(r.read().decode("utf-8"))
                    retry = _retry_after(r.headers.get("Retry-After"), default_poll)
            except LiqsphError as e:
                if e.status != 410:
                    raise
                # Dismissed meanwhile: the job is gone (410), which is an end like any other.
                info = {"jobID": job_id, "status": "dismissed", "message": str(e)}
                if on_status:
                    on_status(info)
                return info
            if on_status:
                on_status(info)
            if info.get("status") in TERMINAL_STATUSES:
                return info
            if deadline is not None and time.monotonic() + retry > deadline:
                raise TimeoutError("job %s still %s after %s s" % (job_id, info.get("status"), timeout))
            time.sleep(retry)

    # -- studies (issue 10) ---------------------------------------------------------------
    def submit_study(self, study):
        """POST /studies. `study` (a dict, a JSON text or a path to a study file, see
        schemas/study.schema.json) names a base case and its axes; every member is validated
        before any is queued. Returns the study: studyID, status, members (each with its
        jobID) and the table so far."""
        body = _document_body(study)
        return self._json("POST", "/studies", body, {"Content-Type": "application/json"})

    def study(self, study_id):
        """GET /studies/{id}: status, members and the table so far."""
        return self._json("GET", "/studies/" + urllib.parse.quote(str(study_id), safe=""))

    def dismiss_study(self, study_id):
        """DELETE /studies/{id}: dismisses every member."""
        return self._json("DELETE", "/studies/" + urllib.parse.quote(str(study_id), safe=""))

    def wait_study(self, study_id, timeout=None, poll=1.0):
        """Polls GET /studies/{id} until no member is queued or running. Returns the study
        (a dismissed one as {"studyID", "status": "dismissed", "message"}: its table is gone);
        raises TimeoutError."""
        deadline = None if timeout is None else time.monotonic() + timeout
        while True:
            try:
                s = self.study(study_id)
            except LiqsphError as e:
                if e.status != 410:
                    raise
                # Dismissed meanwhile: the study is gone (410), as a dismissed job is.
                return {"studyID": study_id, "status": "dismissed", "message": str(e)}
            if s.get("status") not in ("accepted", "running"):
                return s
            if deadline is not None and time.monotonic() + poll > deadline:
                raise TimeoutError("study %s still %s after %s s" % (study_id, s.get("status"), timeout))
            time.sleep(poll)

    def table(self, study_id):
        """The study's table as a list of flat dicts, one per finished member: member, the
        axis values, outcome, particles, steps, wall_seconds, ..., and for each quantity q
        its value (q) and its error (q + "_error"); the analysis (observed order, Richardson
        value, GCI, next level) is in study(study_id)["table"]["analysis"]."""
        return table_rows(self.study(study_id)["table"])

    def study_events(self, study_id, last_event_id=None, max_failures=10, idle_timeout=120.0):
        """GET /studies/{id}/events as Server-Sent Events: yields Event(id, event, data), one
        "member" event per finished member (its status, axis values and table row; the ids
        count the members in the order they finished), "status" events as members start, and
        "end" with the analysis. Reconnects with Last-Event-ID like events()."""
        return self._sse("/studies/" + urllib.parse.quote(str(study_id), safe="") + "/events", "study " + str(study_id),
                         last_event_id, max_failures, idle_timeout)

    def plot(self, study_id, name, dest=None):
        """GET /studies/{id}/plots/{name}.svg (name: "error-vs-wall", "cost-vs-particles" or
        "<quantity>-vs-spacing", as the study's links list them) to `dest` (default
        name + ".svg"), making its folder. Returns the path."""
        dest = dest or name + ".svg"
        with self._request("GET", "/studies/%s/plots/%s.svg" % (urllib.parse.quote(str(study_id), safe=""),
                                                                 urllib.parse.quote(name, safe=""))) as resp:
            data = resp.read()
        folder = os.path.dirname(os.path.abspath(dest))
        os.makedirs(folder, exist_ok=True)
        with open(dest, "wb") as f:
            f.write(data)
        return dest

    # -- estimates (issue 10 section 4) -----------------------------------------------------
    def estimate(self, case):
        """POST /estimate: what `case` (a dict, a JSON text or a path to a case file) will cost on
        this server, without running it: particles, the time step and its bound, steps,
        memory and wall_seconds {predicted, low, high, basis, calibrating_runs}."""
        return self._json("POST", "/estimate", _document_body(case), {"Content-Type": "application/json"})

    def events(self, job_id, last_event_id=None, max_failures=10, idle_timeout=120.0):
        """GET /jobs/{id}/events as Server-Sent Events: yields Event(id, event, data) until the
        "end" event. A dropped connection is reopened after the stream's `retry:` delay with
        Last-Event-ID, which the daemon resumes from without loss."""
        return self._sse(self._job(job_id) + "/events", "job " + str(job_id), last_event_id, max_failures, idle_timeout)

    def _sse(self, path, what, last_event_id, max_failures, idle_timeout):
        last = "" if last_event_id is None else str(last_event_id)
        retry_s, failures = 2.0, 0
        while True:
            parser = SseParser()
            got_any = False
            headers = {"Accept": "text/event-stream"}
            if last:
                headers["Last-Event-ID"] = last
            try:
                resp = self._request("GET", path, headers=headers, timeout=idle_timeout)
            except LiqsphError as e:
                if e.status == 503 and failures < max_failures:  # too many streams: come back later
                    failures += 1
                    time.sleep(_retry_after(getattr(e, "headers", {}).get("Retry-After"), 5.0))
                    continue
                if e.status is not None or failures >= max_failures:
                    raise
                failures += 1
                time.sleep(retry_s)
                continue
            try:
                with resp:
                    while True:
                        chunk = resp.read1(65536) if hasattr(resp, "read1") else resp.read(1)
                        if not chunk:
                            break
                        for ev in parser.feed(chunk.decode("utf-8", errors="replace")):
                            got_any = True
                            if ev.id:
                                last = ev.id
                            yield ev
                            if ev.event == "end":
                                return
            except (OSError, http.client.HTTPException):
                pass  # the connection broke: reconnect below
            if parser.retry_ms is not None:
                retry_s = parser.retry_ms / 1000.0
            failures = 0 if got_any else failures + 1
            if failures > max_failures:
                raise LiqsphError("the event stream of %s keeps failing (last event id %r)" % (what, last))
            time.sleep(retry_s)

    def download(self, job_id, name="results.h5", dest=None, retries=5, chunk_size=1 << 20):
        """GET /jobs/{id}/results/{name} to `dest` (default: `name` in the current directory;
        missing folders are created).
        Bytes go to `dest + ".part"`, with the ETag in `dest + ".part.etag"`. A broken transfer
        (or an earlier call) resumes with `Range: bytes=N-` and `If-Range: <etag>`, so a file
        that changed on the server comes whole again instead of spliced. Returns dest."""
        dest = dest or name
        part, tag = dest + ".part", dest + ".part.etag"
        # The folder is made as needed ("out/results.h5" in a fresh clone): a failed open
        # would otherwise be taken for a cut transfer and retried until it gave up.
        folder = os.path.dirname(dest)
        if folder:
            os.makedirs(folder, exist_ok=True)
        path = self._job(job_id) + "/results/" + urllib.parse.quote(name, safe="")
        for attempt in range(retries + 1):
            have = os.path.getsize(part) if os.path.exists(part) else 0
            etag = ""
            if have and os.path.exists(tag):
                with open(tag) as f:
                    etag = f.read().strip()
            headers = {"Accept": "*/*"}
            if have and etag and not etag.startswith("W/"):  # If-Range needs a strong validator
                headers["Range"] = "bytes=%d-" % have
                headers["If-Range"] = etag
            try:
                resp = self._request("GET", path, headers=headers)
            except LiqsphError as e:
                if e.status == 416 and "Range" in headers:
                    total = _content_range_total(e.headers.get("Content-Range", ""))
                    if total == have:  # we already hold every byte
                        return _finish(part, tag, dest)
                    os.remove(part)  # ours is longer than the file: start over
                    continue
                if e.status is None and attempt < retries:
                    time.sleep(min(2 ** attempt, 10))
                    continue
                raise
            with resp:
                total = None
                if resp.status == 206:
                    first = _content_range_first(resp.headers.get("Content-Range", ""))
                    if first != have:  # not where we stopped: fetch it whole
                        os.remove(part)
                        continue
                    mode, written = "ab", have
                    total = _content_range_total(resp.headers.get("Content-Range", ""))
                else:  # 200: the whole file (no Range asked, or If-Range did not match)
                    mode, written = "wb", 0
                    if resp.headers.get("Content-Length", "").isdigit():
                        total = int(resp.headers["Content-Length"])
                with open(tag, "w") as f:
                    f.write(resp.headers.get("ETag", ""))
                try:
                    with open(part, mode) as out:
                        while True:
                            block = resp.read(chunk_size)
                            if not block:
                                break
                            out.write(block)
                            written += len(block)
                except (OSError, http.client.HTTPException):
                    pass  # a cut transfer (IncompleteRead, reset): keep the bytes, resume below
            if total is None or written == total:
                return _finish(part, tag, dest)
            if attempt < retries:
                time.sleep(min(2 ** attempt, 10) * 0.1)
        raise LiqsphError("download of %s for job %s did not complete after %d attempts" % (name, job_id, retries + 1))


def table_rows(table):
    """A study table (GET /studies/{id} "table", or study.json of `liqsph study`) as flat
    dicts, one per member."""
    rows = []
    for m in table.get("members", []):
        row = {"member": m["member"]}
        row.update(m.get("axis_values", {}))
        for k, v in m.items():
            if k not in ("member", "axis_values", "quantities", "errors"):
                row[k] = v
        for q, v in m.get("quantities", {}).items():
            row[q] = v
            row[q + "_error"] = m.get("errors", {}).get(q)
        rows.append(row)
    return rows


def _document_body(doc):
    """A dict, bytes, a JSON text or a path to a JSON file, as the bytes to send."""
    if isinstance(doc, dict):
        return json.dumps(doc).encode("utf-8")
    if isinstance(doc, (bytes, bytearray)):
        return bytes(doc)
    if isinstance(doc, str) and doc.lstrip().startswith("{"):
        return doc.encode("utf-8")
    with open(doc, "rb") as f:
        return f.read()


def _retry_after(value, default):
    try:
        return max(0.0, float(value))
    except (TypeError, ValueError):
        return default


def _content_range_total(value):
    # "bytes 0-99/1000" or "bytes */1000"
    total = value.rpartition("/")[2].strip()
    return int(total) if total.isdigit() else None


def _content_range_first(value):
    if not value.startswith("bytes "):
        return None
    first = value[6:].partition("-")[0].strip()
    return int(first) if first.isdigit() else None


def _finish(part, tag, dest):
    os.replace(part, dest)
    if os.path.exists(tag):
        os.remove(tag)
    if dest.endswith(".xdmf"):
        repoint_xdmf(dest)
    return dest


_HDF_ITEM = re.compile(r'(Format="HDF">)([^<:]*)(:)')


def repoint_xdmf(xdmf_path):
    """Makes the sidecar at `xdmf_path` name the .h5 of the same stem beside it by its
    absolute path. The daemon's sidecar names it by file name, which ParaView 5.11's Xdmf3
    reader cannot resolve when the sidecar is opened by its bare name (it looks for
    'results.xdmfresults.h5' and aborts); `liqsph xdmf FILE` does the same."""
    h5 = os.path.abspath(os.path.splitext(xdmf_path)[0] + ".h5")
    if any(c in h5 for c in ':<>&"\''):  # XDMF splits "file:dataset" at the first ':'
        return xdmf_path
    with open(xdmf_path, encoding="utf-8") as f:
        text = f.read()
    tmp = xdmf_path + ".tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(_HDF_ITEM.sub(lambda m: m.group(1) + h5 + m.group(3), text))
    os.replace(tmp, xdmf_path)
    return xdmf_path


if __name__ == "__main__":
    import argparse
    import sys

    ap = argparse.ArgumentParser(description="liqsphd client: submit a case, follow it, download its results")
    ap.add_argument("case", help="a case JSON file")
    ap.add_argument("--server", help="default $LIQSPH_SERVER or " + DEFAULT_SERVER)
    ap.add_argument("--token", help="default $LIQSPH_TOKEN")
    ap.add_argument("--out", default=".", help="directory for results.h5 and results.xdmf")
    args = ap.parse_args()
    client = Client(args.server, args.token)
    job = client.submit(args.case)
    print("job", job["jobID"], job.get("status"))
    for ev in client.events(job["jobID"]):
        if ev.event == "progress" and isinstance(ev.data, dict):
            print("  %5.1f %%  t = %.5g s  step %s" % (ev.data.get("progress", 0), ev.data.get("time", 0), ev.data.get("step")))
        elif ev.event == "end":
            print("end:", ev.data.get("status") if isinstance(ev.data, dict) else ev.data)
    final = client.status(job["jobID"])
    if final.get("status") != "successful":
        sys.exit("job %s: %s" % (final.get("status"), final.get("message")))
    os.makedirs(args.out, exist_ok=True)
    for name in ("results.h5", "results.xdmf"):
        print(client.download(job["jobID"], name, os.path.join(args.out, name)))
