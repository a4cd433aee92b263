# Entry points of the repository. `make demo` and `make test` work on a fresh Debian 12 machine
# with Rust (rustup), gcc and python3: scripts/bootstrap installs what is missing (libclang-dev,
# the Windows target with mingw-w64 and wine, a Python venv in .venv with the repository's package
# pcvalve, editable, and the pinned packages of requirements.txt).
#
#   make demo    pack the FMUs, produce the report in target/report, the test rig's (direct, SSP
#                engines and ECCO, hydraulic lines) in target/report/rig with the rig's SSP files
#                in target/ssp, and small design studies in target/report/study
#   make test    format and lint checks (Rust and Python), Rust tests, pack the FMUs, the Windows DLLs under wine,
#                Python tests against the FMUs and the cross-check tree
#   make fmu     build and pack target/fmu/*.fmu (linux64 and win64 binaries) and the FMI
#                cross-check tree target/cross-check with FMPy's results
#   make bench   cargo bench --bench fig6 and Fig. 6 through fmpy (CS, ME, RK4); figures in target/bench/
#   make study   a design study on Dask: STUDY=studies/<name>.toml OUT=<dir> [SAMPLES=<n>]
#                [SCHEDULER=tcp://HOST:PORT] (default: the tolerance study into target/study/)
#   make study-bench  samples/s of the study runner: serial loop, Dask with 1 and 2 workers
#   make reliability  the long reliability runs (fuzzing, API sequences, stress, valgrind; over an hour)
#   make clean   remove build outputs (target/); `make distclean` also removes .venv

SHELL := /bin/bash
.SHELLFLAGS := -eu -o pipefail -c
.DEFAULT_GOAL := help

CARGO ?= cargo
# fmu-pack writes to <cargo target dir>/fmu, so follow CARGO_TARGET_DIR when it is set.
TARGET_DIR := $(or $(CARGO_TARGET_DIR),target)
FMU := $(TARGET_DIR)/fmu/PCFlowControlValve.fmu
REPORT := $(TARGET_DIR)/report
PY := .venv/bin/python
BENCH_OUT := $(TARGET_DIR)/bench/fig6.txt
BENCH_IF_OUT := $(TARGET_DIR)/bench/interfaces.txt
PYTEST_ARGS ?= -q
# What ruff checks and formats: the package and its tests.
PY_SOURCES := python tests/python

export FMU_PATH := $(abspath $(FMU))

PACK := $(CARGO) run --release -p fmu-pack
# FMPy imports the cross-check tree that fmu-pack writes next to the FMUs.
CROSS_CHECK := $(PY) -m pcvalve.cross_check $(TARGET_DIR)/cross-check

# The design studies (python -m pcvalve.study): the study file, the output folder, an optional
# sample count and the address of a running Dask scheduler (default: a LocalCluster here).
STUDY ?= studies/tolerance.toml
OUT ?= $(TARGET_DIR)/study/$(basename $(notdir $(STUDY)))
SAMPLES ?=
SCHEDULER ?=
STUDY_ARGS = $(if $(SAMPLES),--samples $(SAMPLES)) $(if $(SCHEDULER),--scheduler $(SCHEDULER))
# The small studies of `make demo` (name:samples, empty: the study's own count), computed afresh.
DEMO_STUDIES := tolerance:300 temperature: damper_map:

.PHONY: help bootstrap fmu test demo bench reliability clean distclean study study-bench

help:
	@echo "make demo       pack the FMU and write the report to $(REPORT)"
	@echo "make test       fmt, clippy, ruff, cargo test, pack the FMUs, Windows DLLs under wine, pytest tests/python"
	@echo "make fmu        build and pack the FMUs ($(FMU), ...) and $(TARGET_DIR)/cross-check"
	@echo "make bench      cargo bench --bench fig6, Fig. 6 through fmpy (figures in $(TARGET_DIR)/bench)"
	@echo "make study      STUDY=studies/<name>.toml OUT=<dir> [SAMPLES=<n>] [SCHEDULER=tcp://HOST:PORT]"
	@echo "make study-bench  samples/s of the study runner (serial, Dask 1 and 2 workers)"
	@echo "make reliability  long runs: scripts/reliability all (over an hour; docs/RELIABILITY.md)"
	@echo "make clean      remove target/ (make distclean also removes .venv)"

bootstrap:
	@echo "==> bootstrap: install libclang-dev, the Windows target, mingw-w64, wine and the Python venv .venv if missing"
	@bash scripts/bootstrap

fmu: bootstrap
	@echo "==> fmu: $(PACK) (writes $(FMU) and the other FMUs, linux64 and win64)"
	$(PACK)
	@test -f "$(FMU)" || { echo "error: fmu-pack did not write $(FMU)" >&2; exit 1; }
	@echo "==> fmu: FMPy imports the cross-check tree: $(CROSS_CHECK)"
	$(CROSS_CHECK)

# One step after the other; the first failure stops the run with make's non-zero exit.
# pytest exits 5 when it collects no test, which counts as a failure here too.
test: bootstrap
	@echo "==> test: cargo fmt --all --check"
	$(CARGO) fmt --all --check
	@echo "==> test: $(PY) -m ruff check $(PY_SOURCES)"
	$(PY) -m ruff check $(PY_SOURCES)
	@echo "==> test: $(PY) -m ruff format --check $(PY_SOURCES)"
	$(PY) -m ruff format --check $(PY_SOURCES)
	@echo "==> test: cargo clippy --workspace --all-targets -- -D warnings"
	$(CARGO) clippy --workspace --all-targets -- -D warnings
	@echo "==> test: cargo test --workspace --release"
	$(CARGO) test --workspace --release
	@echo "==> test: pack the FMUs: $(PACK)"
	$(PACK)
	@test -f "$(FMU)" || { echo "error: fmu-pack did not write $(FMU)" >&2; exit 1; }
	@echo "==> test: FMPy imports the cross-check tree: $(CROSS_CHECK)"
	$(CROSS_CHECK)
	@echo "==> test: the Windows DLLs under wine: scripts/windows/test (prints the time it adds)"
	bash scripts/windows/test
	@echo "==> test: $(PY) -m pytest tests/python $(PYTEST_ARGS) (FMU: $(FMU))"
	$(PY) -m pytest tests/python $(PYTEST_ARGS)
	@echo "==> test: all steps passed"

demo: fmu
	@mkdir -p "$(REPORT)"
	@echo "==> demo: the paper's scenarios: $(PY) -m pcvalve.report --out $(REPORT)"
	$(PY) -m pcvalve.report --out "$(REPORT)"
	@echo "==> demo: the test rig (pump, accumulator, bypass and PC valve): $(PY) -m pcvalve.rig --out $(REPORT)/rig"
	$(PY) -m pcvalve.rig --out "$(REPORT)/rig"
	@echo "==> demo: the rig as an SSP file ($(TARGET_DIR)/ssp), its engines and ECCO: $(PY) -m pcvalve.ssp --out $(REPORT)/rig"
	$(PY) -m pcvalve.ssp --out "$(REPORT)/rig"
	@for s in $(DEMO_STUDIES); do \
	    name=$${s%%:*}; n=$${s#*:}; \
	    echo "==> demo: study $$name: $(PY) -m pcvalve.study studies/$$name.toml --out $(REPORT)/study/$$name $${n:+--samples $$n}"; \
	    rm -rf "$(REPORT)/study/$$name"; \
	    $(PY) -m pcvalve.study studies/$$name.toml --out "$(REPORT)/study/$$name" $${n:+--samples $$n} --no-progress; \
	done
	@echo "==> demo: the rig with lines (TLM) against the direct rig, and its SSP file ($(TARGET_DIR)/ssp) in fmpy and libcosim: $(PY) -m pcvalve.rig.tlm_report --out $(REPORT)/rig"
	$(PY) -m pcvalve.rig.tlm_report --out "$(REPORT)/rig"
	@echo "==> demo: done; results in $(REPORT)/"

# The benchmark prints its figures; they are kept in $(BENCH_OUT), not in the docs.
bench: bootstrap
	@echo "==> bench: cargo bench --bench fig6 (figures also in $(BENCH_OUT))"
	@mkdir -p "$(dir $(BENCH_OUT))"
	$(CARGO) bench --bench fig6 | tee "$(BENCH_OUT)"
	@echo "==> bench: Fig. 6 through fmpy as CS, ME and the paper's RK4 (figures also in $(BENCH_IF_OUT))"
	$(PACK)
	$(PY) -m pcvalve.bench_interfaces "$(FMU)" | tee "$(BENCH_IF_OUT)"

study: fmu
	@echo "==> study: $(PY) -m pcvalve.study $(STUDY) --out $(OUT) $(STUDY_ARGS)"
	$(PY) -m pcvalve.study "$(STUDY)" --out "$(OUT)" $(STUDY_ARGS)

study-bench: bootstrap
	@echo "==> study-bench: $(PY) -m pcvalve.study.bench (figures also in $(TARGET_DIR)/bench/study.txt)"
	$(PACK)
	@mkdir -p "$(TARGET_DIR)/bench"
	$(PY) -m pcvalve.study.bench | tee "$(TARGET_DIR)/bench/study.txt"

reliability: bootstrap
	@echo "==> reliability: scripts/reliability all (fuzzing, API sequences, stress, valgrind)"
	bash scripts/reliability all

clean:
	@echo "==> clean: cargo clean (removes $(TARGET_DIR)/, with the FMU and the report)"
	$(CARGO) clean

distclean: clean
	@echo "==> distclean: remove .venv"
	rm -rf .venv
