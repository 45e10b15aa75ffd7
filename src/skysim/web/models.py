"""Request and response bodies of the ground-station API (pydantic, shown in OpenAPI)."""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field

from skysim.web.limits import MAX_COMMAND_CHARS, MAX_WEB_DRONES
from skysim.web.pattern import MAX_PATTERN_POINTS

Point = Annotated[list[float], Field(min_length=3, max_length=3)]


class CommandIn(BaseModel):
    """A plain-language command for the swarm."""

    model_config = ConfigDict(extra="forbid")
    text: str = Field(min_length=1, max_length=MAX_COMMAND_CHARS,
                      examples=["Form a circle of radius 3m at height 2m centered at zero."])
    source: Literal["text", "voice"] = Field(
        "text", description="typed, or a transcript of POST /api/voice the person sent")


class PatternIn(BaseModel):
    """Points clicked on the top view, [x, y, z] m each (world frame: X forward, Y left)."""

    model_config = ConfigDict(extra="forbid")
    points: list[Point] = Field(min_length=1, max_length=MAX_PATTERN_POINTS)


class ConfirmIn(BaseModel):
    """A person's answer to a plan awaiting confirmation (a local model's); strict: only a
    JSON true flies ("yes" or 1 is refused, not read as true)."""

    model_config = ConfigDict(extra="forbid", strict=True)
    id: int = Field(description="the command's id")
    fly: bool = Field(description="true: fly the plan; false: cancel it (nothing moves)")


class SettingsIn(BaseModel):
    """Settings to change; leave a field out (or null) to keep it."""

    model_config = ConfigDict(extra="forbid")
    planner: str | None = Field(None, max_length=100)
    model: str | None = Field(None, max_length=100)
    filter: str | None = Field(None, max_length=100, description="apf, cbf, none, ...")
    backend: str | None = Field(None, max_length=100)
    drones: int | None = Field(None, ge=1, le=MAX_WEB_DRONES, description="add/remove live")
    paused: bool | None = None
    time_scale: float | None = Field(None, ge=0.05, le=20.0,
                                     description="simulated seconds per wall second")


class StepInfo(BaseModel):
    """One step of a command of several ("take off, then form a circle, then land")."""

    command: str
    status: str = Field(description="pending, planning, flying, converged, stalled, "
                                    "time_limit, rejected, failed, skipped, superseded, ...")
    read_back: str = Field("", description="what the step flies, in words")


class CommandInfo(BaseModel):
    """One command and what became of it."""

    id: int
    text: str
    source: str = Field(description="text, voice, canvas or control")
    status: str = Field(description="planning, awaiting_confirmation, flying, converged, "
                                    "stalled, rejected, failed, cancelled, superseded, "
                                    "stopped, interrupted or held")
    submitted_s: float
    planner: str | None
    latency_s: float | None
    notes: list[str]
    warnings: list[str]
    reason: str
    applied_s: float | None
    convergence_time_s: float | None
    message: str = Field(description="what happened, in words: 'converged in 14.2 s'")
    read_back: str = Field("", description="the plan read back in words ('read back: ...')")
    steps: list[StepInfo] = Field([], description="each step, for a command of several")
    step: int | None = Field(None, description="index of the current step in steps")


class VoiceOut(BaseModel):
    """What POST /api/voice heard; nothing is flown until it is sent as a command."""

    transcript: str = Field(description="lower-case words ('' when nothing was recognised)")
    command: str = Field(description="the transcript as the planner reads it (spoken forms "
                                     "joined: 'three d cube' -> '3d cube'); the page puts it "
                                     "in the command box")
    confidence: float = Field(description="how sure the transcriber is, 0..1")
    duration_s: float = Field(description="length of the recording, s")
    transcriber: str = Field(description="pocketsphinx, openai, ...")
    understood: bool = Field(description="confidence >= min_confidence and not empty: the "
                                         "page may fly it (on Send, or on release)")
    min_confidence: float = Field(description="the threshold, voice.min_confidence")
    latency_s: float = Field(description="time the transcription took, s")
    did_you_mean: str | None = Field(None, description="when not understood: the nearest "
                                                       "command the planner understands")
    reason: str | None = Field(None, description="when not understood: why, in words")


class ErrorOut(BaseModel):
    """Every error reply: one line saying what was wrong."""

    error: str


class StateOut(BaseModel):
    """The swarm now (the same object the WebSocket streams, with goals and the log)."""

    model_config = ConfigDict(extra="allow")
    type: str = "state"
    t: float
    n: int
    episode: int
    status: str = Field(description="paused, planning, confirming, flying or holding")
    filter: str
    positions: list[list[float]]
    goals: list[list[float]] = []
    stats: dict[str, Any]
    health: dict[str, Any] = Field(default_factory=dict, description="ok, failed_ticks, "
                                   "last_error, since_last_tick_s: the 20 Hz loop's health")
    log: list[CommandInfo] = []
