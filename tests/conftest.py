"""Hypothesis runs derandomized: the same inputs, the same outcome, on every machine."""

import signal

from hypothesis import HealthCheck, settings

settings.register_profile(
    "blank-traffic",
    derandomize=True,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
    print_blob=True,
)
settings.load_profile("blank-traffic")

# A test run started in the background by a shell inherits SIGINT ignored, and so would every
# process it starts: Python then installs no KeyboardInterrupt, and the Ctrl-C tests of the
# command line (SIGINT to a child) would time out.  Children must start as a terminal's do.
if signal.getsignal(signal.SIGINT) is signal.SIG_IGN:
    signal.signal(signal.SIGINT, signal.default_int_handler)
