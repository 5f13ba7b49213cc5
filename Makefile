# fdi-drake: `make run` sets up and runs the paper's study; `make test` sets up and runs
# the tests. Both create the virtual environment (.venv) when it is missing.

PYTHON_FOR_VENV := $(shell tools/find-python)
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed

.PHONY: venv run test test-fast diagram isolability bench clean

venv: $(STAMP)

$(STAMP): pyproject.toml
	@test -x $(PY) || $(PYTHON_FOR_VENV) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[test]'
	@touch $(STAMP)

run: venv
	$(VENV)/bin/fdi-drake run scenarios/paper_3dof.yaml --out results/paper_3dof

test: venv
	$(PY) -m pytest -q

test-fast: venv
	$(PY) -m pytest -q -m "not slow"

diagram: venv
	$(VENV)/bin/fdi-drake diagram scenarios/paper_3dof.yaml --out diagrams --name paper_3dof

# Re-makes docs/isolability/ (the README's table); a slow test checks it is current.
isolability: venv
	$(VENV)/bin/fdi-drake isolability scenarios/paper_3dof.yaml --out docs/isolability \
		--methods exhaustive relative+gate relative exhaustive+gate

bench: venv
	$(PY) benchmarks/bench_study.py
	$(PY) benchmarks/bench_isolation.py

clean:
	rm -rf $(VENV) results
