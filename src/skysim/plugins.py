"""Where every planner, safety filter and backend is registered by name.

Core implementations are imported (numpy/scipy only); adapters that need an optional SDK
are registered lazily as "module:factory" so importing SkySim never imports the SDK.
"""

from __future__ import annotations

_loaded = False


def load_plugins() -> None:
    """Register everything once (idempotent)."""
    global _loaded
    if _loaded:
        return
    import skysim.backends.kinematic  # noqa: F401
    import skysim.planners.offline  # noqa: F401
    import skysim.safety  # noqa: F401
    import skysim.safety.cbf  # noqa: F401  (numpy/scipy only; osqp is imported on use)
    from skysim.safety.base import FILTERS

    # Lazy adapters, one line each:
    #   FILTERS.register_lazy("cbf", "skysim.safety.cbf:CbfFilter")
    FILTERS.register_lazy("orca", "skysim.safety.orca:OrcaFilter")
    from skysim.backends.base import BACKENDS

    BACKENDS.register_lazy("quadrotor", "skysim.backends.quadrotor:make_quadrotor_backend")
    BACKENDS.register_lazy("ros2", "skysim.ros2.backend:Ros2Backend")
    from skysim.planners.base import PLANNERS

    PLANNERS.register_lazy("auto", "skysim.planners.auto:make_auto_planner")
    PLANNERS.register_lazy("gemini", "skysim.planners.llm.gemini_planner:make_gemini_planner")
    PLANNERS.register_lazy("openai", "skysim.planners.llm.openai_planner:make_openai_planner")
    PLANNERS.register_lazy("local", "skysim.planners.llm.local_planner:make_local_planner")
    _loaded = True
