# `make verify` and `make test` do all set-up on a fresh machine (they create .venv).
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed

.PHONY: install test test-all verify checks lint proofs bench figures clean dist wheel-check search-quick search-full mutation vectors trace claims manifest

install: $(STAMP)

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[dev]'
	touch $(STAMP)

# The fast tier (every test not marked slow, tests/slow/), on 2 workers.
test: install
	$(BIN)/python -m pytest -n 2 -m "not slow"

# Both tiers, on 2 workers.
test-all: install
	$(BIN)/python -m pytest -n 2

lint: install
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .
	$(BIN)/mypy

# Each check's solver budget (s).  thm-2.1-corrected needs about 340 s quiet and took 527 s
# beside the test tiers in make verify (three jobs on two cores), beyond prove's default of
# 300; a check out of time is 'unknown', which the manifest comparison reports.  A budget,
# not a bound of any claim: raised from 900 to 1800 for the headroom under load.
PROVE_TIMEOUT ?= 1800

proofs: install
	$(BIN)/blank-traffic prove --check-manifest --timeout $(PROVE_TIMEOUT) --json proofs-report.json

# The search's quick tier: every claim with its exhaustive and random engines (the symbolic
# engine is `make proofs`), compared with proofs/manifest.json; at most 3 minutes.
search-quick: install
	$(BIN)/blank-traffic search --all --tier quick --check-manifest

# The large tier (a few sites more, more random examples); results in search-full.json.
search-full: install
	$(BIN)/blank-traffic search --all --tier full --json search-full.json

# The sdist and the wheel, in dist/.
dist: install
	rm -rf dist
	$(BIN)/python -m build --outdir dist .

# The wheel installed into fresh virtual environments outside the repository (.ci/wheel-check.sh).
wheel-check: dist
	PYTHON=$(PYTHON) .ci/wheel-check.sh

# The formal checks, lint, the search's quick tier and the wheel check.
checks: lint proofs search-quick wheel-check

# Everything at once, three jobs on the two cores (the formal checks in one process, both
# test tiers on 2 workers, then lint, the quick tier and the wheel check), so that neither
# core waits; every verdict and count compared is independent of the load.
verify: install
	$(MAKE) --no-print-directory -j3 --output-sync=target proofs test-all lint search-quick wheel-check

bench: install
	$(BIN)/python bench/run.py

# docs/figures/: every picture of docs/HYSTERESIS.md with its exact data (about a minute;
# not part of verify; tests/slow/test_experiments_figures.py checks the data is current)
figures: install
	$(BIN)/python -m blank_traffic.experiments.figures docs/figures

clean:
	rm -rf $(VENV) build dist *.egg-info .pytest_cache .mypy_cache .ruff_cache .hypothesis

# Mutation testing (slow: see docs/RELIABILITY.md for the time it takes); TARGET=spec|impl|proofs|all
TARGET ?= all
mutation: install
	$(BIN)/python tools/mutation.py $(TARGET) --max-children 1

# The maintainer scripts of tools/ (tools/README.md, not installed): regenerate the checked-in
# files that tests compare with what the code writes (vectors/*.json, docs/TRACEABILITY.md,
# docs/CLAIMS.md; seconds each).
vectors: install
	$(BIN)/python tools/vectors.py

trace: install
	$(BIN)/python tools/traceability.py

claims: install
	$(BIN)/python tools/claims_doc.py

# Rewrite proofs/manifest.json: every formal check (each with the budget of make proofs) and
# the search's quick tier (long: not part of verify); then the two documents that show it.
manifest: install
	$(BIN)/python tools/manifest.py --timeout $(PROVE_TIMEOUT)
	$(BIN)/python tools/claims_doc.py
	$(BIN)/python tools/traceability.py
