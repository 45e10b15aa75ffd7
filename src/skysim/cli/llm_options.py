"""The LLM planner flags shared by ``plan``, ``run``, ``serve``, the ROS 2 bridge and the
experiments.

``--llm-model``, ``--llm-base-url``, ``--llm-timeout SECONDS``, ``--llm-mode
coordinates|program``, ``--llm-retries K``: each overrides the same field of ``[llm]``.
"""

from __future__ import annotations

import argparse
from dataclasses import replace

from skysim.config import Config
from skysim.config.llm import LLM_MODES

_FLAGS = {"llm_model": "model", "llm_base_url": "base_url", "llm_timeout": "timeout_s",
          "llm_mode": "mode", "llm_retries": "retries"}


def add_llm_options(parser: argparse.ArgumentParser) -> None:
    """Add the ``--llm-*`` flags to ``parser``."""
    group = parser.add_argument_group("LLM planners (gemini, openai, local)")
    group.add_argument("--llm-model", metavar="NAME|PATH",
                       help="model name (gemini/openai) or GGUF path, smollm2 or gemma3 "
                            "(local); default per planner")
    group.add_argument("--llm-base-url", metavar="URL",
                       help="API endpoint, e.g. http://localhost:11434/v1 for Ollama")
    group.add_argument("--llm-timeout", type=float, metavar="SECONDS",
                       help="per-request time limit, s (default 30)")
    group.add_argument("--llm-mode", choices=LLM_MODES,
                       help="answer format: program (JSON formation program, default) or "
                            "coordinates (the paper's list of N [x, y, z])")
    group.add_argument("--llm-retries", type=int, metavar="K",
                       help="re-ask an invalid answer with its error K times (default 2)")


def llm_config_from_args(config: Config, args: argparse.Namespace) -> Config:
    """``config`` with each given ``--llm-*`` flag applied to ``config.llm``."""
    updates = {field: getattr(args, flag) for flag, field in _FLAGS.items()
               if getattr(args, flag, None) is not None}
    return replace(config, llm=replace(config.llm, **updates)) if updates else config
