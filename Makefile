# Developer and CI entry points. `make test` is what CI runs (through .ci/run);
# it installs what it needs first, so a fresh machine passes.

CARGO ?= cargo
WASM_TARGET := wasm32-unknown-unknown
WASM_BENCH := bench/wasm/Cargo.toml
WASM_BENCH_DIR := $(or $(CARGO_TARGET_DIR),target)/wasm-bench
# The page's Web Worker: the core alone, like the benchmark's, built into the
# same directory with the same Cargo.lock (keep the two in step), so the core
# is compiled once for both.
WASM_WORKER := worker/Cargo.toml
WORKER_WASM := $(WASM_BENCH_DIR)/$(WASM_TARGET)/release/sleigh_worker.wasm
# Both are built with wasm's 128-bit SIMD: the integrator's stage sums run two
# components at a time, each rounded as before, so a cell keeps its bits (the
# map and ensemble tests compare the workers' digests with the frame's). Every
# browser since 2023 runs it; one that cannot load the worker computes in the
# frame, as when a worker fails, so the app itself stays without it.
WASM_CORE := --config 'target.$(WASM_TARGET).rustflags=["-C", "target-feature=+simd128"]'

PORT ?= 8080
TARGET_DIR := $(or $(CARGO_TARGET_DIR),target)
# The page's build for tests and `make serve` (the fast `web` profile), and the
# deploy build of `make dist` (release: thin LTO, one codegen unit, wasm-opt).
WASM_WEB := $(TARGET_DIR)/$(WASM_TARGET)/web/chaplygin_sleigh.wasm
WASM_DIST := $(TARGET_DIR)/$(WASM_TARGET)/release/chaplygin_sleigh.wasm
# The browser tests' window into the page (`app::hook`): the UI tests, the page
# tests and the frame benchmark need it; one set of artifacts serves them all.
FEATURES := --features test-hook

.PHONY: test setup lint unit wasm-smoke bench bench-venv bench-steer presets web dist serve browser py-venv python

# UI snapshots render on the CPU through Mesa's lavapipe (Vulkan).
LAVAPIPE := /usr/share/vulkan/icd.d/lvp_icd.x86_64.json
export VK_ICD_FILENAMES ?= $(if $(wildcard $(LAVAPIPE)),$(LAVAPIPE),)
# Headless: give the window-system libraries a runtime directory to find.
export XDG_RUNTIME_DIR ?= /tmp/xdg-runtime-$(shell id -u)

## Everything: set-up, formatting, clippy (native and wasm32), the doc comments'
## links (rustdoc), all Rust tests (physics, CLI, UI through egui_kittest), the
## core as wasm32 under Node, the built page in headless Chromium on WebGPU and
## on WebGL2, and the Python package (pytest, Dask on a LocalCluster, the example
## notebook).
test: setup lint unit wasm-smoke web browser python

## Idempotent set-up (scripts/setup.sh): wasm32 target, wasm-bindgen CLI, Debian
## packages (lavapipe, Chromium, binaryen), the browser tests' npm packages.
setup:
	@scripts/setup.sh

lint:
	$(CARGO) fmt --all --check
	$(CARGO) clippy --all-targets $(FEATURES) -- -D warnings
	$(CARGO) clippy --lib -- -D warnings
	$(CARGO) clippy --lib --target $(WASM_TARGET) $(FEATURES) -- -D warnings
	RUSTDOCFLAGS="-D warnings" $(CARGO) doc --no-deps --lib

## The Rust tests, then the core alone: `sim` and `lab` (and the CLI) build
## without egui, eframe or wgpu.
unit:
	@mkdir -p $(XDG_RUNTIME_DIR) && chmod 700 $(XDG_RUNTIME_DIR)
	$(CARGO) test $(FEATURES)
	$(CARGO) check --no-default-features

## The simulation core compiled to wasm32 and run once under Node.
wasm-smoke:
	$(CARGO) build --release --target $(WASM_TARGET) --manifest-path $(WASM_BENCH) --target-dir $(WASM_BENCH_DIR) $(WASM_CORE)
	node bench/wasm/run.mjs $(WASM_BENCH_DIR)/$(WASM_TARGET)/release/sleigh_wasm_bench.wasm --smoke

## Figures (docs/BENCHMARKS.md): the long steering trials; the integrator
## (native, SciPy's DOP853 on the same run, wasm32 under Node); the app's frame
## time (simulation, UI, GPU upload; the deploy bundle's size) and the deploy
## page's first frame and frame rates in headless Chromium (bench/page.mjs); and
## the page soaked for ten minutes at 1000x with 1,000 members and a map every
## 30 s (tests/browser/soak.test.mjs; make test runs a minute of it);
## steering: the best open-loop plans an offline search finds for the straight
## blades' seeded goals (plans that can pump too), how near the best plans around
## its own the controller is on the rotated blade, and how much energy pumping
## puts in (benches/steer_bound.rs, about twelve minutes), and the old
## controller against the new on seeded goal sets (bench/steer_table.py, about
## 30 minutes on two cores); steering the swimmers by their gait's mean
## (bench/steer_swim.py, about 7 minutes).
bench: setup bench-venv py-venv dist bench-steer
	SLEIGH_PYTHON=$(abspath $(BENCH_VENV))/bin/python $(CARGO) bench --bench integrate
	$(PY) bench/python.py $(TARGET_DIR)/release/sleigh
	$(CARGO) bench --bench frame $(FEATURES)
	node bench/page.mjs
	$(MAKE) web
	node bench/frame-profile.mjs
	node bench/apptime.mjs
	SOAK_S=600 SLEIGH_BIN=$(abspath $(SLEIGH_BIN)) node --test tests/browser/soak.test.mjs
	$(CARGO) bench --bench steer_bound
	$(CARGO) build --release --bin sleigh
	python3 bench/steer_table.py $(TARGET_DIR)/release/sleigh
	python3 bench/steer_swim.py $(TARGET_DIR)/release/sleigh

## The long steering trials (tests/steer.rs's `#[ignore]`d: far goals, pumping,
## the rotated blade's near and mid-range goals run to arrival), in release:
## `make test` runs their short versions.
bench-steer:
	$(CARGO) test --release --test steer -- --ignored

## SciPy for the benchmark's comparison, in a virtual environment of its own
## (installed once; Debian's python3 has venv and pip reaches PyPI).
BENCH_VENV := $(or $(CARGO_TARGET_DIR),target)/bench-venv
bench-venv:
	@$(BENCH_VENV)/bin/python -c 'import scipy' 2>/dev/null || { python3 -m venv $(BENCH_VENV) && $(BENCH_VENV)/bin/pip install -q scipy; }

## wasm-opt's level for the deploy bundle: -O2 takes about 85 s here (binaryen
## as npm's JavaScript build, one thread) and makes the wasm 12% smaller gzipped;
## -Os and -Oz come out larger gzipped.
WASM_OPT ?= -O2

## The page in dist/ as the tests and `make serve` use it: the app compiled to
## wasm32 with the fast `web` profile (no LTO, parallel codegen) and the test
## hook, bound with wasm-bindgen, and the page's static files. No wasm-opt.
web:
	@scripts/setup.sh --web
	$(CARGO) build --lib --profile web --target $(WASM_TARGET) $(FEATURES)
	rm -rf dist && mkdir -p dist
	wasm-bindgen --target web --no-typescript --out-dir dist $(WASM_WEB)
	$(CARGO) build --release --target $(WASM_TARGET) --manifest-path $(WASM_WORKER) --target-dir $(WASM_BENCH_DIR) $(WASM_CORE)
	cp index.html web/* $(WORKER_WASM) dist/

## The deploy bundle in dist/: the release profile, no test hook, optimised
## with wasm-opt (npm's binaryen: Debian's version 108 breaks the externref
## table wasm-bindgen emits). `make bench` measures this one.
dist:
	@scripts/setup.sh --web
	$(CARGO) build --lib --release --target $(WASM_TARGET)
	rm -rf dist && mkdir -p dist
	wasm-bindgen --target web --no-typescript --out-dir dist $(WASM_DIST)
	node_modules/.bin/wasm-opt $(WASM_OPT) --enable-reference-types --enable-multivalue --enable-mutable-globals --enable-bulk-memory --enable-nontrapping-float-to-int --enable-sign-ext dist/chaplygin_sleigh_bg.wasm -o dist/chaplygin_sleigh_bg.wasm
	$(CARGO) build --release --target $(WASM_TARGET) --manifest-path $(WASM_WORKER) --target-dir $(WASM_BENCH_DIR) $(WASM_CORE)
	cp index.html web/* $(WORKER_WASM) dist/

## The page in headless Chromium (needs dist/ from `make web`); the share test
## compares the page's CSV export with the `sleigh` command line's run. The
## binary is the one the Rust tests build (their dev-dependencies' features
## differ from a plain `cargo build`, which would compile the crate again).
SLEIGH_BIN := $(TARGET_DIR)/debug/sleigh
browser:
	$(CARGO) test $(FEATURES) --no-run --test cli
	SLEIGH_BIN=$(abspath $(SLEIGH_BIN)) node --test --test-concurrency=1 tests/browser/

## Build (the fast `web` profile) and serve the page at http://127.0.0.1:$(PORT)
## (PORT=... for another port).
serve: web
	@echo "serving http://127.0.0.1:$(PORT)"
	python3 -m http.server $(PORT) --bind 127.0.0.1 --directory dist

presets:
	$(CARGO) run --release --bin sleigh -- presets

## The Python package's virtual environment: the test and notebook tools once,
## then `pip install ./python` (maturin builds the core as `sleigh._core`; no
## build isolation, so maturin and cargo's build directory are reused).
PY_VENV := $(TARGET_DIR)/py-venv
PY := $(PY_VENV)/bin/python
PY_TOOLS := maturin numpy pandas tqdm pytest 'dask[distributed]' nbclient ipykernel matplotlib
py-venv:
	@$(PY) -c 'import maturin, numpy, pandas, tqdm, pytest, distributed, nbclient, ipykernel, matplotlib' 2>/dev/null || { python3 -m venv $(PY_VENV) && $(PY) -m pip install -q --upgrade pip && $(PY) -m pip install -q $(PY_TOOLS); }
	PATH=$(abspath $(PY_VENV))/bin:$$PATH CARGO_TARGET_DIR=$(abspath $(TARGET_DIR))/python $(PY) -m pip install -q --no-build-isolation ./python

## The Python package's tests, against the CLI the Rust tests built.
python: py-venv
	$(CARGO) fmt --manifest-path python/Cargo.toml --check
	$(CARGO) clippy --manifest-path python/Cargo.toml --target-dir $(TARGET_DIR)/python -- -D warnings
	$(CARGO) test $(FEATURES) --no-run --test cli
	cd python/tests && SLEIGH_BIN=$(abspath $(SLEIGH_BIN)) MPLBACKEND=Agg $(abspath $(PY)) -m pytest -q .
