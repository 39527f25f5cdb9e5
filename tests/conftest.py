"""Hypothesis runs derandomized: the same inputs, the same outcome, on every machine."""

from hypothesis import HealthCheck, settings

settings.register_profile(
    "blank-traffic",
    derandomize=True,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
    print_blob=True,
)
settings.load_profile("blank-traffic")
