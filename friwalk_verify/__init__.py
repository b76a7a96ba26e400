"""friwalk-verify: machine-checked analysis of the FriWalk bang-bang path follower."""
__version__ = "0.1.0"


def __getattr__(name: str) -> object:
    """Lazy public API: ``verify``, ``simulate`` and ``simulate_batch`` import on first use."""
    if name == "verify":
        from friwalk_verify.verification import verify

        return verify
    if name in ("simulate", "simulate_batch"):
        from friwalk_verify import simulation

        return getattr(simulation, name)
    raise AttributeError(f"module 'friwalk_verify' has no attribute {name!r}")
