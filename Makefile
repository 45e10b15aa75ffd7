# Everything runs from a local virtual environment; nothing needs to be activated.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
DEMO   := "Form a circle of radius 3m at height 2m centered at zero."

.PHONY: setup demo test lint bench experiment clean

# llama-cpp-python is built from source; a native build crashes with SIGILL on CPUs that
# advertise instructions (AMX) they cannot run, so build it portable (AVX2/FMA/F16C/BMI2).
LLAMA_CMAKE_ARGS := -DGGML_NATIVE=OFF -DGGML_AVX=ON -DGGML_AVX2=ON -DGGML_FMA=ON -DGGML_F16C=ON -DGGML_BMI2=ON
$(BIN)/python:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip

# Everything (every adapter, the local LLM build, test tools): what `make test` needs.
$(BIN)/.installed: pyproject.toml | $(BIN)/python
	CMAKE_ARGS="$(LLAMA_CMAKE_ARGS)" $(BIN)/python -m pip install --quiet -e '.[all,test]'
	touch $@

# Just the core and its plots: enough for the demo, in about a minute.
$(BIN)/.installed-demo: pyproject.toml | $(BIN)/python
	$(BIN)/python -m pip install --quiet -e '.[plots]'
	touch $@

setup: $(BIN)/.installed

demo: $(BIN)/.installed-demo
	$(BIN)/skysim run $(DEMO) --drones 10 --out runs/demo

lint: setup
	$(BIN)/ruff check src tests benchmarks

# The solo tests (wall-clock measurements that bring their own load) run after the rest.
test: lint
	$(BIN)/python -m pytest -n 2 -q -m "not solo"
	$(BIN)/python -m pytest -q -m solo

bench: setup
	$(BIN)/skysim bench control --drones 30,300,1000 --json runs/bench_control.json
	$(BIN)/skysim bench sim --drones 10,30,100,300,1000 --json runs/bench_sim.json

experiment: setup
	$(BIN)/skysim experiment paper --out runs/paper

clean:
	rm -rf $(VENV) runs build dist src/*.egg-info
