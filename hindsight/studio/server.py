"""The Studio's HTTP server: a Starlette app over one folder, guarded by a session token.

In: the folder, the session token and the job limits. Out: an ASGI app serving the page
(`studio/static/`), and a JSON API: the folder's files (read, save), live checks (diagnostics,
completion names, explanation, map), synthesis and simulation as jobs in worker processes, and play
steps on a synthesized controller. Every request needs the token (in the URL once, then a cookie);
hosts other than localhost are refused (DNS rebinding); bodies are capped; the page is served under a
content security policy that runs only the Studio's own scripts.
"""

from __future__ import annotations

import contextlib
import json
import re
import secrets
from collections.abc import AsyncIterator, Awaitable, Callable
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
from hindsight.studio.files import KINDS, FileRefused, Folder
from hindsight.studio.jobs import Job, Jobs
from hindsight.studio.mopsy import MopsyRefused, position, why_not
from hindsight.studio.play import PlayRefused, play_start, play_step

COOKIE = "hindsight_studio"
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
CSP = (
    "default-src 'none'; script-src 'self'; style-src 'self'; img-src 'self' blob: data:; "
    "connect-src 'self'; font-src 'self'; base-uri 'none'; form-action 'none'; frame-ancestors 'none'"
)


class Refused(Exception):
    """A request the API turns down: an HTTP status and a message for the page."""

    def __init__(self, status: int, message: str) -> None:
        super().__init__(message)
        self.status = status


class TokenGuard:
    """ASGI middleware: every request must carry the session token (query, cookie or header)."""

    def __init__(self, app: ASGIApp, token: str) -> None:
        self.app = app
        self.token = token

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        request = Request(scope)
        host = (request.headers.get("host") or "").rsplit(":", 1)[0].strip("[]")
        if host not in _HOSTS:
            await PlainTextResponse("refused: the Studio answers on localhost only", 403)(
                scope, receive, send
            )
            return
        given = request.query_params.get("token")
        if given is not None and self._valid(given) and request.url.path == "/":
            response = RedirectResponse("/", 303)
            response.set_cookie(COOKIE, self.token, httponly=True, samesite="strict", path="/")
            await response(scope, receive, send)
            return
        presented = request.cookies.get(COOKIE) or request.headers.get("x-studio-token") or given or ""
        if not self._valid(presented):
            message = "refused: open the Studio with the URL (and its token) that `hindsight studio` printed"
            await PlainTextResponse(message, 403)(scope, receive, send)
            return
        await self.app(scope, receive, send)

    def _valid(self, given: str) -> bool:
        return secrets.compare_digest(given.encode("utf-8", "replace"), self.token.encode())


Handler = Callable[[Request], Awaitable[Any]]


def api(handler: Handler) -> Callable[[Request], Awaitable[Response]]:
    """Wrap a handler: its value becomes JSON, a Refused or FileRefused a JSON error with a status."""

    async def endpoint(request: Request) -> Response:
        try:
            value = await handler(request)
        except Refused as refused:
            return JSONResponse({"error": str(refused)}, refused.status)
        except (FileRefused, PlayRefused, MopsyRefused) as refused:
            return JSONResponse({"error": str(refused)}, 400)
        if isinstance(value, Response):
            return value
        return JSONResponse(value)

    return endpoint


async def body_json(request: Request) -> dict[str, Any]:
    """Read a JSON object body of at most MAX_BODY bytes, or refuse it."""
    declared = request.headers.get("content-length")
    if declared is not None and (not declared.isdigit() or int(declared) > MAX_BODY):
        raise Refused(413, f"the request body is larger than {MAX_BODY} bytes")
    if "application/json" not in request.headers.get("content-type", ""):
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


def kind_of(path: str) -> str:
    """Return the kind (spec, map, scenario) of a path by its suffix, or refuse it."""
    for kind, suffix in KINDS.items():
        if path.endswith(suffix):
            return kind
    raise Refused(400, f"the Studio opens {', '.join(KINDS.values())} files only")


def create_app(folder: Folder, token: str, jobs: Jobs | None = None) -> Starlette:
    """Return the Studio's app for a folder and a session token."""
    jobs = jobs if jobs is not None else Jobs()
    root = str(folder.root)

    async def index(request: Request) -> Response:
        return _static("index.html")

    async def static(request: Request) -> Response:
        return _static(request.path_params["name"])

    async def files(request: Request) -> Any:
        return {"root": folder.root.name, "files": folder.listing()}

    async def read_file(request: Request) -> Any:
        path = request.query_params.get("path", "")
        kind = kind_of(path)
        return {"path": path, "kind": kind, "text": folder.read(path, kind=kind)}

    async def save_file(request: Request) -> Any:
        data = await body_json(request)
        path, text = text_field(data, "path"), text_field(data, "text")
        kind = kind_of(path)
        folder.write(path, text, kind=kind)
        return {"saved": path}

    async def check(request: Request) -> Any:
        data = await body_json(request)
        path, text = text_field(data, "path"), text_field(data, "text")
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
        folder.resolve(path, kind="spec")
        return _started(jobs.start("synthesize", root, path, text))

    async def simulate(request: Request) -> Any:
        data = await body_json(request)
        path = text_field(data, "path")
        text = data.get("text")
        if text is not None and not isinstance(text, str):
            raise Refused(400, "'text' must be a string")
        folder.resolve(path, kind="scenario")
        return _started(jobs.start("simulate", root, path, text))

    async def job(request: Request) -> Any:
        found = jobs.get(request.path_params["job"])
        if found is None:
            raise Refused(404, "no such job")
        if request.method == "DELETE":
            jobs.cancel(found.id)
        return found.view()

    async def play(request: Request) -> Any:
        data = await body_json(request)
        found = jobs.get(text_field(data, "job"))
        if found is None or found.result is None or found.result.get("kind") != "realizable":
            raise Refused(404, "no synthesized controller with that id: synthesize first")
        automaton = found.result["automaton"]
        sensors = data.get("sensors", {})
        if not isinstance(sensors, dict) or not all(isinstance(v, bool) for v in sensors.values()):
            raise Refused(400, "'sensors' must map sensor names to true or false")
        state = data.get("state")
        if state is None:
            return play_start(automaton, sensors, data.get("region"))
        if not isinstance(state, int) or isinstance(state, bool):
            raise Refused(400, "'state' must be a state number")
        return play_step(automaton, state, sensors)

    compiled: dict[str, Any] = {}  # job id -> the mission's spec, for counter-play (a few kept)

    async def counterplay(request: Request) -> Any:
        data = await body_json(request)
        found = jobs.get(text_field(data, "job"))
        if found is None or found.result is None or not found.result.get("counter"):
            raise Refused(404, "no counter-strategy with that id: synthesize an unrealizable mission first")
        if found.id not in compiled:
            _, path, text = found.args
            compilation, _ = await run_in_threadpool(compile_text, folder, path, text)
            if compilation is None:
                raise Refused(409, "the mission no longer compiles")
            while len(compiled) >= 4:
                compiled.pop(next(iter(compiled)))
            compiled[found.id] = compilation.spec
        counter, spec = found.result["counter"], compiled[found.id]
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

    routes = [
        Route("/", index),
        Route("/static/{name}", static),
        Route("/api/files", api(files)),
        Route("/api/file", api(read_file), methods=["GET"]),
        Route("/api/file", api(save_file), methods=["PUT"]),
        Route("/api/check", api(check), methods=["POST"]),
        Route("/api/synthesize", api(synthesize), methods=["POST"]),
        Route("/api/simulate", api(simulate), methods=["POST"]),
        Route("/api/jobs/{job}", api(job), methods=["GET", "DELETE"]),
        Route("/api/play", api(play), methods=["POST"]),
        Route("/api/counterplay", api(counterplay), methods=["POST"]),
    ]

    @contextlib.asynccontextmanager
    async def lifespan(app: Starlette) -> AsyncIterator[None]:
        jobs.warm()
        yield
        jobs.shutdown()

    app = Starlette(routes=routes, lifespan=lifespan)
    app.state.jobs = jobs
    app.add_middleware(TokenGuard, token=token)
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
