"""The replies the client returns, as TypedDicts (plain dicts at run time, typed for checkers).

Members a reply may leave out are in the `total=False` base of each type; openapi/openapi.yaml
describes every member."""

from __future__ import annotations

from typing import Any, Dict, List, TypedDict, Union


class Health(TypedDict):
    status: str


class LoadFailure(TypedDict, total=False):
    path: str
    error: str


class Ready(TypedDict, total=False):
    status: str
    scenes: int
    failed: List[LoadFailure]
    load_seconds: float
    model: Dict[str, Any]


class SceneSummary(TypedDict, total=False):
    id: str
    version: str
    format: str
    dataset: str
    objects: int
    rooms: int
    frames: int
    owner: str


class SceneList(TypedDict):
    scenes: List[SceneSummary]
    failed: List[LoadFailure]
    load_seconds: float


class ToolReply(TypedDict):
    """A symbolic tool's reply: `result` is the tool's own (see GET /v1/tools)."""
    scene_id: str
    tool: str
    result: Dict[str, Any]
    scene_version: str


class Timings(TypedDict):
    parse: float
    evidence: float
    model: float
    total: float


class _AnswerRequired(TypedDict):
    scene_id: str
    scene_version: str
    answer: Union[str, float, None]  # the option letter, a number, or None when a model is needed
    answer_text: str
    family: str
    module: str
    backbone: str
    needs_model: bool
    timings_ms: Timings


class AnswerResult(_AnswerRequired, total=False):
    needs_model_reason: str
    evidence: Dict[str, Any]
    model: Dict[str, Any]


class SceneWritten(TypedDict, total=False):
    id: str
    created: bool
    owner: str
    format: str
    objects: int
    rooms: int
    frames: int
    appended: int
    scene_version: str


class SceneDeleted(TypedDict):
    id: str
    deleted: bool
    scene_version: str


class ReloadReport(TypedDict):
    added: List[str]
    replaced: List[str]
    removed: List[str]
    unchanged: List[str]
    kept: List[str]
    skipped: List[str]
    failed: List[LoadFailure]
    seconds: float
