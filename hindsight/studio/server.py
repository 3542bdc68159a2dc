"""The Studio's HTTP server: a Starlette app over one folder, guarded by a session token.

In: the folder, the session token and the job limits. Out: an ASGI app serving the page
(`studio/static/`), and a JSON API: the folder's files (list, read, save, create, rename, delete), live
checks (diagnostics, completion names, explanation, map), synthesis and simulation as jobs in worker
processes, and play steps on a synthesized controller.

The guard (`Guard`): hosts other than localhost are refused (DNS rebinding); every request needs the
token (in the URL once, then a cookie whose name is this instance's own, so two Studios on one host do
not log each other out); a request that changes anything must come from the Studio's own page (its
`Origin` and `Sec-Fetch-Site`, when the browser sends them) and carry exactly `application/json`;
bodies are capped; the page is served under a content security policy that runs only the Studio's own
scripts. A refusal says in words what happened and what to do.

The handlers are module functions over one explicit `StudioState` (`request.app.state.studio`).
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import re
import secrets
from collections.abc import AsyncIterator, Awaitable, Callable
from dataclasses import dataclass, field
from importlib import resources
from typing import Any

from starlette.applications import Starlette
from starlette.concurrency import run_in_threadpool
from starlette.requests import Request
from starlette.responses import JSONResponse, PlainTextResponse, RedirectResponse, Response
from starlette.routing import Route
from starlette.types import ASGIApp, Receive, Scope, Send

from hindsight.compiler.nesting import MAX_NESTING, json_too_deep
from hindsight.studio.analysis import check_map, check_mission, compile_text
from hindsight.studio.files import FileExists, FileRefused, Folder, kind_of
from hindsight.studio.jobs import Job, Jobs
from hindsight.studio.mopsy import MopsyRefused, position, why_not
from hindsight.studio.play import PlayRefused, broken_rules, play_start, play_step

COOKIE_PREFIX = "hindsight_studio_"  # + a digest of the instance's token: one cookie per instance
MAX_BODY = 2_000_000  # bytes; a mission is a few kilobytes, the cap only stops abuse
_STATIC_NAME = re.compile(r"^[a-z][a-z0-9_-]*\.(js|css|svg|html|png)$")
_TYPES = {
    "js": "text/javascript",
    "css": "text/css",
    "svg": "image/svg+xml",
    "html": "text/html",
    "png": "image/png",
}
_HOSTS = frozenset({"127.0.0.1", "localhost"})
_SAFE_METHODS = frozenset({"GET", "HEAD"})
CSP = (
    "default-src 'none'; script-src 'self'; style-src 'self'; img-src 'self' blob: data:; "
    "connect-src 'self'; font-src 'self'; base-uri 'none'; form-action 'none'; frame-ancestors 'none'"
)
NO_TOKEN = "refused: open the Studio with the URL (and its token) that `hindsight studio` printed"
STALE = (
    "This tab belongs to a Studio that has stopped or restarted, so its session has ended. "
    "To reconnect, open the URL (with its token) that `hindsight studio` printed when it started; "
    "unsaved edits in this tab are still here to copy."
)
FOREIGN = "refused: only the Studio's own page may change files or start work (this request came from {})"


def cookie_name(token: str) -> str:
    """Return the session cookie's name for an instance's token (it does not reveal the token)."""
    return COOKIE_PREFIX + hashlib.sha256(token.encode()).hexdigest()[:16]


class Refused(Exception):
    """A request the API turns down: an HTTP status and a message for the page."""

    def __init__(self, status: int, message: str) -> None:
        super().__init__(message)
        self.status = status


@dataclass(frozen=True)
class StudioState:
    """What every handler works on: the folder, the jobs, the session token, and a few compiled specs
    (job id -> the mission's spec, for counter-play; the oldest dropped past four)."""

    folder: Folder
    token: str
    jobs: Jobs
    compiled: dict[str, Any] = field(default_factory=dict)

    @property
    def cookie(self) -> str:
        return cookie_name(self.token)


class Guard:
    """ASGI middleware: localhost only, the session token, and the own page only for a change."""

    def __init__(self, app: ASGIApp, state: StudioState) -> None:
        self.app = app
        self.state = state

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        request = Request(scope)
        host_header = request.headers.get("host") or ""
        host = host_header.rsplit(":", 1)[0].strip("[]")
        if host not in _HOSTS:
            await _refusal(request, 403, "refused: the Studio answers on localhost only")(
                scope, receive, send
            )
            return
        given = request.query_params.get("token")
        if given is not None and self._valid(given) and request.url.path == "/":
            response = RedirectResponse("/", 303)
            response.set_cookie(
                self.state.cookie, self.state.token, httponly=True, samesite="strict", path="/"
            )
            await response(scope, receive, send)
            return
        presented = (
            request.cookies.get(self.state.cookie) or request.headers.get("x-studio-token") or given or ""
        )
        if not self._valid(presented):
            stale = any(name.startswith(COOKIE_PREFIX) for name in request.cookies)
            await _refusal(request, 403, STALE if stale else NO_TOKEN, session="ended")(scope, receive, send)
            return
        if request.method not in _SAFE_METHODS:
            foreign = _foreign(request, host_header)
            if foreign is not None:
                await _refusal(request, 403, FOREIGN.format(foreign))(scope, receive, send)
                return
        await self.app(scope, receive, send)

    def _valid(self, given: str) -> bool:
        return secrets.compare_digest(given.encode("utf-8", "replace"), self.state.token.encode())


def _foreign(request: Request, host_header: str) -> str | None:
    """Return where a changing request came from when that is not the Studio's own page, else None.

    A browser names the page that sent a request (`Origin`, and `Sec-Fetch-Site` in Chromium and
    Firefox); another port of 127.0.0.1 is the same site but not the same origin. A client that is not a
    browser (curl, the tests) sends neither and is let through on its token."""
    site = request.headers.get("sec-fetch-site")
    if site is not None and site != "same-origin":
        return f"a {site} page"
    origin = request.headers.get("origin")
    if origin is not None and origin != f"{request.url.scheme}://{host_header}":
        return f"the page {origin[:80]!r}"
    return None


def _refusal(request: Request, status: int, message: str, **extra: str) -> Response:
    """A refusal as the asker reads it: JSON for the API (the page shows `error`), text otherwise."""
    if request.url.path.startswith("/api/"):
        return JSONResponse({"error": message, **extra}, status)
    return PlainTextResponse(message, status)


Handler = Callable[[Request], Awaitable[Any]]


def api(handler: Handler) -> Callable[[Request], Awaitable[Response]]:
    """Wrap a handler: its value becomes JSON, a Refused or FileRefused a JSON error with a status."""

    async def endpoint(request: Request) -> Response:
        try:
            value = await handler(request)
        except Refused as refused:
            return JSONResponse({"error": str(refused)}, refused.status)
        except FileExists as exists:
            return JSONResponse({"error": str(exists), "exists": True}, 409)
        except (FileRefused, PlayRefused, MopsyRefused) as refused:
            return JSONResponse({"error": str(refused)}, 400)
        if isinstance(value, Response):
            return value
        return JSONResponse(value)

    return endpoint


def is_json(content_type: str) -> bool:
    """Return whether a Content-Type header is exactly `application/json` (parameters aside)."""
    return content_type.split(";", 1)[0].strip().lower() == "application/json"


async def body_json(request: Request) -> dict[str, Any]:
    """Read a JSON object body of at most MAX_BODY bytes, or refuse it."""
    declared = request.headers.get("content-length")
    if declared is not None and (not declared.isdigit() or int(declared) > MAX_BODY):
        raise Refused(413, f"the request body is larger than {MAX_BODY} bytes")
    if not is_json(request.headers.get("content-type", "")):
        raise Refused(415, "send JSON (Content-Type: application/json)")
    chunks, size = [], 0
    async for chunk in request.stream():
        size += len(chunk)
        if size > MAX_BODY:
            raise Refused(413, f"the request body is larger than {MAX_BODY} bytes")
        chunks.append(chunk)
    try:
        text = b"".join(chunks).decode("utf-8")
        deep = json_too_deep(text)
        if deep is not None:  # json.loads recurses: measured first, without recursion
            raise Refused(
                400, f"the request body nests more than {MAX_NESTING} levels deep (at character {deep})"
            )
        data = json.loads(text)
    except ValueError:  # not UTF-8, not JSON, or a number of more digits than int() reads
        raise Refused(400, "the request body is not JSON") from None
    if not isinstance(data, dict):
        raise Refused(400, "the request body must be a JSON object")
    return data


def text_field(data: dict[str, Any], key: str, *, required: bool = True) -> str:
    """Return a string field of a request, or refuse it."""
    value = data.get(key)
    if value is None and not required:
        return ""
    if not isinstance(value, str):
        raise Refused(400, f"'{key}' must be a string")
    return value


def _state(request: Request) -> StudioState:
    state: StudioState = request.app.state.studio
    return state


# ---------------------------------------------------------------- the page


async def index(request: Request) -> Response:
    return _static("index.html")


async def static(request: Request) -> Response:
    return _static(request.path_params["name"])


# ---------------------------------------------------------------- files


async def list_files(request: Request) -> Any:
    folder = _state(request).folder
    listed = await run_in_threadpool(folder.listing)
    runs = await run_in_threadpool(folder.missions_of, listed["scenario"])
    return {"root": folder.root.name, "files": listed, "runs": runs}


async def read_file(request: Request) -> Any:
    path = request.query_params.get("path", "")
    kind = kind_of(path)
    return {"path": path, "kind": kind, "text": _state(request).folder.read(path, kind=kind)}


async def save_file(request: Request) -> Any:
    """Write the editor's text; `exclusive` (Save as) refuses to replace a file that exists."""
    data = await body_json(request)
    path, text = text_field(data, "path"), text_field(data, "text")
    _state(request).folder.write(path, text, kind=kind_of(path), exclusive=data.get("exclusive") is True)
    return {"saved": path}


async def new_file(request: Request) -> Any:
    """Create a file from its kind's template (a mission that compiles); never over an existing one."""
    from hindsight.studio.templates import template

    data = await body_json(request)
    path = text_field(data, "path")
    mission = text_field(data, "mission", required=False) or None
    folder = _state(request).folder
    kind = kind_of(path)
    folder.resolve(path, kind=kind)
    text = await run_in_threadpool(template, folder, path, mission)
    folder.write(path, text, kind=kind, exclusive=True)
    return {"created": path, "kind": kind, "text": text}


async def rename_file(request: Request) -> Any:
    data = await body_json(request)
    path, target = text_field(data, "path"), text_field(data, "to")
    _state(request).folder.rename(path, target)
    return {"renamed": path, "to": target}


async def delete_file(request: Request) -> Any:
    data = await body_json(request)
    path = text_field(data, "path")
    _state(request).folder.delete(path)
    return {"deleted": path}


# ---------------------------------------------------------------- live checks and jobs


async def check(request: Request) -> Any:
    data = await body_json(request)
    path, text = text_field(data, "path"), text_field(data, "text")
    folder = _state(request).folder
    kind = kind_of(path)
    folder.resolve(path, kind=kind)
    if kind == "spec":
        return await run_in_threadpool(check_mission, folder, path, text)
    if kind == "map":
        return await run_in_threadpool(check_map, path, text)
    raise Refused(400, "scenarios are checked when they run")


async def synthesize(request: Request) -> Any:
    data = await body_json(request)
    path, text = text_field(data, "path"), text_field(data, "text")
    state = _state(request)
    state.folder.resolve(path, kind="spec")
    return _started(state.jobs.start("synthesize", str(state.folder.root), path, text))


async def simulate(request: Request) -> Any:
    data = await body_json(request)
    path = text_field(data, "path")
    text = data.get("text")
    if text is not None and not isinstance(text, str):
        raise Refused(400, "'text' must be a string")
    state = _state(request)
    state.folder.resolve(path, kind="scenario")
    return _started(state.jobs.start("simulate", str(state.folder.root), path, text))


async def job(request: Request) -> Any:
    jobs = _state(request).jobs
    found = jobs.get(request.path_params["job"])
    if found is None:
        raise Refused(404, "no such job (the Studio keeps the last few; synthesize again)")
    if request.method == "DELETE":
        jobs.cancel(found.id)
    return found.view()


async def play(request: Request) -> Any:
    data = await body_json(request)
    found = _state(request).jobs.get(text_field(data, "job"))
    if found is None or found.result is None or found.result.get("kind") != "realizable":
        raise Refused(404, "no synthesized controller with that id: synthesize first")
    automaton = found.result["automaton"]
    sensors = data.get("sensors", {})
    if not isinstance(sensors, dict) or not all(isinstance(v, bool) for v in sensors.values()):
        raise Refused(400, "'sensors' must map sensor names to true or false")
    state = data.get("state")
    if state is not None and (not isinstance(state, int) or isinstance(state, bool)):
        raise Refused(400, "'state' must be a state number")
    if state is None:
        answer = play_start(automaton, sensors, data.get("region"))
    else:
        answer = play_step(automaton, state, sensors)
    if not answer["moved"]:  # name the sentences the user's sensors break, as mopsy does
        spec = await _spec_of(_state(request), found)
        answer["because"] = broken_rules(spec, automaton, state, sensors, data.get("region"))
    return answer


async def _spec_of(studio: StudioState, found: Job) -> Any:
    """Return the compiled spec of a synthesis job's mission (a few kept, the oldest dropped)."""
    compiled = studio.compiled
    if found.id not in compiled:
        _, path, text = found.args
        compilation, _ = await run_in_threadpool(compile_text, studio.folder, path, text)
        if compilation is None:
            raise Refused(409, "the mission no longer compiles")
        while len(compiled) >= 4:
            compiled.pop(next(iter(compiled)))
        compiled[found.id] = compilation.spec
    return compiled[found.id]


async def counterplay(request: Request) -> Any:
    data = await body_json(request)
    studio = _state(request)
    found = studio.jobs.get(text_field(data, "job"))
    if found is None or found.result is None or not found.result.get("counter"):
        raise Refused(404, "no counter-strategy with that id: synthesize an unrealizable mission first")
    counter, spec = found.result["counter"], await _spec_of(studio, found)
    state = data.get("state")
    if state is None:
        if not counter["initial"]:
            raise Refused(409, "the counter-strategy has no initial state")
        state = counter["initial"][0]
    if not isinstance(state, int) or isinstance(state, bool):
        raise Refused(400, "'state' must be a state number")
    if data.get("why") is not None:
        return why_not(counter, spec, state, text_field(data, "why"))
    return position(counter, spec, state)


ROUTES = [
    Route("/", index),
    Route("/static/{name}", static),
    Route("/api/files", api(list_files)),
    Route("/api/files/new", api(new_file), methods=["POST"]),
    Route("/api/files/rename", api(rename_file), methods=["POST"]),
    Route("/api/files/delete", api(delete_file), methods=["POST"]),
    Route("/api/file", api(read_file), methods=["GET"]),
    Route("/api/file", api(save_file), methods=["PUT"]),
    Route("/api/check", api(check), methods=["POST"]),
    Route("/api/synthesize", api(synthesize), methods=["POST"]),
    Route("/api/simulate", api(simulate), methods=["POST"]),
    Route("/api/jobs/{job}", api(job), methods=["GET", "DELETE"]),
    Route("/api/play", api(play), methods=["POST"]),
    Route("/api/counterplay", api(counterplay), methods=["POST"]),
]


def create_app(folder: Folder, token: str, jobs: Jobs | None = None) -> Starlette:
    """Return the Studio's app for a folder and a session token."""
    state = StudioState(folder, token, jobs if jobs is not None else Jobs())

    @contextlib.asynccontextmanager
    async def lifespan(app: Starlette) -> AsyncIterator[None]:
        state.jobs.warm()
        yield
        state.jobs.shutdown()

    app = Starlette(routes=ROUTES, lifespan=lifespan)
    app.state.studio = state
    app.state.jobs = state.jobs
    app.add_middleware(Guard, state=state)
    return app


def _started(job: Job | None) -> dict[str, Any]:
    if job is None:
        raise Refused(429, "too many solves are running: wait for one to finish, or cancel it")
    return job.view()


def _static(name: str) -> Response:
    if not _STATIC_NAME.match(name):
        return PlainTextResponse("not found", 404)
    asset = resources.files("hindsight.studio").joinpath("static", name)
    if not asset.is_file():
        return PlainTextResponse("not found", 404)
    extension = name.rsplit(".", 1)[1]
    headers = {
        "Content-Security-Policy": CSP,
        "X-Content-Type-Options": "nosniff",
        "Cache-Control": "no-store",
        "Referrer-Policy": "no-referrer",
    }
    return Response(asset.read_bytes(), media_type=_TYPES[extension], headers=headers)
